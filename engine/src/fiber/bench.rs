//! Wall-time measurement of one realization (what `runner bench` reports): seeded and sized
//! from its arguments, single-threaded, never asserted in tests.

use super::*;
use std::time::Instant;

/// Cost and accuracy of one measured run.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BenchResult {
    /// Fiber length λ (units of the flow's length scale).
    pub length: f64,
    /// Grid points N.
    pub points: usize,
    /// Time step requested (turnover times).
    pub dt: f64,
    /// Order of the BDF/IMEX stepper.
    pub bdf_order: usize,
    /// Whether contact forces were on.
    pub contact: bool,
    /// Simulated time reached (the duration, unless the run failed).
    pub reached: f64,
    /// Wall time of the run (one core).
    pub wall_seconds: f64,
    /// Wall time per turnover time of simulated time.
    pub seconds_per_turnover: f64,
    /// Largest relative length error |L − λ|/λ over the run.
    pub worst_length_error: f64,
    /// Steps taken.
    pub steps: u64,
    /// Where the wall time went, per stage of a step.
    pub stages: StageTimers,
    /// Contact neighbour-list rebuilds, and candidate pairs at the end.
    pub contact_rebuilds: u64,
    /// Candidate contact pairs in the last neighbour list.
    pub contact_candidates: usize,
    /// `None` when the run completed.
    pub error: Option<String>,
}

/// Runs `spec` with `seed` for `duration` turnover times (no sample consumer).
pub fn measure(spec: &SceneSpec, seed: u64, duration: f64) -> Result<BenchResult, FiberError> {
    let mut sim = Simulation::new(spec, seed, 4.0)?;
    let clock = Instant::now();
    let outcome = sim.run_sampled(duration, &mut |_| true);
    let wall = clock.elapsed().as_secs_f64();
    Ok(BenchResult {
        length: spec.physics.length,
        points: spec.numerics.points,
        dt: sim.dt(),
        bdf_order: spec.numerics.bdf_order,
        contact: spec.physics.contact_force.is_some(),
        reached: sim.time(),
        wall_seconds: wall,
        seconds_per_turnover: wall / sim.time().max(f64::MIN_POSITIVE),
        worst_length_error: sim.worst_diagnostics().length_error,
        steps: sim.worst_diagnostics().steps,
        stages: sim.timers().clone(),
        contact_rebuilds: sim.contact_list_stats().0,
        contact_candidates: sim.contact_list_stats().1,
        error: outcome.err().map(|e| e.to_string()),
    })
}
