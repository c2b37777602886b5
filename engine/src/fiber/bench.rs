//! Wall-time measurement of one realization (what `runner bench` reports): seeded and sized
//! from its arguments, single-threaded, never asserted in tests.

use super::*;
use crate::knot::{KnotAnalyzer, KnotOptions};
use std::time::Instant;

/// Cost and accuracy of one measured run.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BenchResult {
    /// Fiber length λ (units of the flow's length scale).
    pub length: f64,
    /// Grid points N.
    pub points: usize,
    /// Stokes number St (0: the overdamped model).
    pub stokes: f64,
    /// Time step used (turnover times).
    pub dt: f64,
    /// Order of the BDF/IMEX stepper.
    pub bdf_order: usize,
    /// Finite-difference order.
    pub fd_order: usize,
    /// Whether contact forces were on.
    pub contact: bool,
    /// Whether contact was linearly implicit (Woodbury correction).
    pub implicit_contact: bool,
    /// Whether every sample (4 per turnover time) was knot-analysed, as a manifest run does.
    pub knots: bool,
    /// Samples found knotted (0 when `knots` is off).
    pub knotted_samples: usize,
    /// Samples handed out (4 per turnover time, t = 0 included).
    pub samples: usize,
    /// Simulated time reached (the duration, unless the run failed).
    pub reached: f64,
    /// Wall time of the run (one core).
    pub wall_seconds: f64,
    /// Wall time per turnover time of simulated time.
    pub seconds_per_turnover: f64,
    /// Largest relative length error |L − λ|/λ over the run.
    pub worst_length_error: f64,
    /// Smallest contact distance over the run (the range 2 r0 when no pair came closer).
    pub min_distance: f64,
    /// Steps taken.
    pub steps: u64,
    /// Where the wall time went, per stage of a step.
    pub stages: StageTimers,
    /// Contact neighbour-list rebuilds.
    pub contact_rebuilds: u64,
    /// Candidate contact pairs in the last neighbour list.
    pub contact_candidates: usize,
    /// Most pairs in range at once (the size of the Woodbury correction).
    pub max_active_pairs: usize,
    /// Mean GMRES iterations per implicit-contact correction (0 when none was needed).
    pub mean_contact_iterations: f64,
    /// Implicit-contact corrections solved (with at least one pair and a non-zero right side).
    pub contact_solves: u64,
    /// Mean pairs per implicit-contact correction (the size m of its GMRES system).
    pub mean_contact_pairs: f64,
    /// `None` when the run completed.
    pub error: Option<String>,
    /// Positions at the end (not serialised: `runner bench --final` writes them).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub final_positions: Vec<[f64; 3]>,
}

/// Runs `spec` with `seed` for `duration` turnover times at 4 samples per turnover time;
/// `knots` analyses every sample as a manifest run would.
pub fn measure(
    spec: &SceneSpec,
    seed: u64,
    duration: f64,
    knots: Option<&KnotOptions>,
) -> Result<BenchResult, FiberError> {
    let mut sim = Simulation::new(spec, seed, 4.0)?;
    let mut analyzer = knots.map(|o| KnotAnalyzer::new(o.clone()));
    let (mut samples, mut knotted, mut knot_seconds) = (0, 0, 0.0);
    let clock = Instant::now();
    let outcome = sim.run_sampled(duration, &mut |s| {
        samples += 1;
        if let Some(a) = analyzer.as_mut() {
            let t = Instant::now();
            if a.analyze_open(s.positions).is_ok_and(|r| r.is_knotted()) {
                knotted += 1;
            }
            knot_seconds += t.elapsed().as_secs_f64();
        }
        true
    });
    let wall = clock.elapsed().as_secs_f64();
    sim.add_knot_time(knot_seconds);
    let worst = sim.worst_diagnostics();
    Ok(BenchResult {
        length: spec.physics.length,
        points: spec.numerics.points,
        stokes: spec.physics.stokes,
        dt: sim.dt(),
        bdf_order: spec.numerics.bdf_order,
        fd_order: spec.numerics.fd_order,
        contact: spec.physics.contact_force.is_some(),
        implicit_contact: spec.numerics.implicit_contact,
        knots: knots.is_some(),
        knotted_samples: knotted,
        samples,
        reached: sim.time(),
        wall_seconds: wall,
        seconds_per_turnover: wall / sim.time().max(f64::MIN_POSITIVE),
        worst_length_error: worst.length_error,
        min_distance: worst.min_distance,
        steps: worst.steps,
        stages: sim.timers().clone(),
        contact_rebuilds: sim.contact_list_stats().0,
        contact_candidates: sim.contact_list_stats().1,
        max_active_pairs: worst.active_contacts,
        mean_contact_iterations: {
            let (solves, iterations) = sim.contact_solve_stats();
            iterations as f64 / solves.max(1) as f64
        },
        contact_solves: sim.contact_solve_stats().0,
        mean_contact_pairs: {
            let (solves, pairs) = sim.contact_pair_stats();
            pairs as f64 / solves.max(1) as f64
        },
        error: outcome.err().map(|e| e.to_string()),
        final_positions: sim.positions().to_vec(),
    })
}
