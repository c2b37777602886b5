//! Recovery from a failed step: the run returns to the last sample with dt halved, finishes,
//! and stays deterministic through a checkpoint taken while the step is refined.

use engine::fiber::*;
use engine::flow::FlowSpec;

fn spec(max_stretch_error: f64, recovery_levels: u32) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            length: 2.0,
            contact_force: None,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 96,
            dt: 1e-2,
            max_stretch_error,
            recovery_levels,
            ..Numerics::default()
        },
        initial: Initial::Mode {
            mode: 2,
            amplitude: 0.2,
        },
    }
}

/// Worst stretch error over a run at step `dt` with no bound.
fn worst_stretch(dt: f64) -> f64 {
    let mut s = spec(1.0, 0);
    s.numerics.dt = dt;
    let mut sim = Simulation::new(&s, 1, 4.0).unwrap();
    sim.run_sampled(3.0, &mut |_| true).unwrap();
    sim.worst_diagnostics().max_stretch_error
}

#[test]
fn a_failed_step_is_retried_at_half_the_step_and_the_run_completes() {
    // A bound between what dt and dt/2 reach: dt fails, dt/2 passes.
    let (coarse, fine) = (worst_stretch(1e-2), worst_stretch(5e-3));
    assert!(
        fine < 0.7 * coarse,
        "stretch error {fine} at dt/2 vs {coarse} at dt"
    );
    let bound = (coarse * fine).sqrt();

    // Without recovery the bound ends the run with a typed error naming the cause.
    let mut strict = Simulation::new(&spec(bound, 0), 1, 4.0).unwrap();
    match strict.run_sampled(3.0, &mut |_| true) {
        Err(FiberError::Unstable { cause, time, .. }) => {
            assert!(cause.contains("max_stretch_error"), "{cause}");
            assert!(time > 0.0 && time < 3.0);
        }
        other => panic!("expected an instability, got {other:?}"),
    }

    let mut times = Vec::new();
    let mut sim = Simulation::new(&spec(bound, 3), 1, 4.0).unwrap();
    sim.run_sampled(3.0, &mut |s| {
        times.push(s.time);
        true
    })
    .unwrap();
    assert!((sim.time() - 3.0).abs() < 1e-9);
    // Every sample exactly once, in order, on the sample grid.
    assert_eq!(times.len(), 13);
    for (k, t) in times.iter().enumerate() {
        assert!((t - 0.25 * k as f64).abs() < 1e-9, "sample {k} at {t}");
    }
    let rec = sim.recoveries();
    assert!(!rec.is_empty());
    for r in rec {
        assert!(r.restarted_at <= r.failed_at && r.failed_at - r.restarted_at <= 0.25 + 1e-9);
        assert!(r.dt < 1e-2 && r.dt >= 1e-2 / 8.0);
        assert!(r.cause.contains("max_stretch_error"));
    }
    assert!(sim.worst_diagnostics().max_stretch_error <= bound);
    assert!(sim.worst_diagnostics().length_error < 1e-3);

    // Bit-identical whether or not the run is cut by a checkpoint, including one taken
    // while the step is refined.
    let first = rec[0].restarted_at;
    let cut = first + 0.25;
    let mut a = Simulation::new(&spec(bound, 3), 1, 4.0).unwrap();
    a.run_sampled(cut, &mut |_| true).unwrap();
    let cp: Checkpoint =
        serde_json::from_str(&serde_json::to_string(&a.checkpoint()).unwrap()).unwrap();
    assert!(
        cp.refinement > 0,
        "the checkpoint should fall in a refined span"
    );
    let mut b = Simulation::restore(&spec(bound, 3), &cp, 4.0).unwrap();
    b.run_sampled(3.0, &mut |_| true).unwrap();
    assert_eq!(b.positions(), sim.positions());
    assert_eq!(b.recoveries(), sim.recoveries());
}

#[test]
fn a_run_ends_exactly_at_its_horizon_when_the_step_is_coarsened_on_the_last_sample() {
    let (coarse, fine) = (worst_stretch(1e-2), worst_stretch(5e-3));
    let bound = (coarse * fine).sqrt();
    let mut s = spec(bound, 3);
    // Coarsen after every refined sample, so some horizon lands on a coarsening.
    s.numerics.recovery_samples = 0;
    let mut coarsened_at_end = 0;
    for k in 2..=12 {
        let until = 0.25 * k as f64;
        let mut sim = Simulation::new(&s, 1, 4.0).unwrap();
        let mut last = f64::NAN;
        sim.run_sampled(until, &mut |x| {
            last = x.time;
            true
        })
        .unwrap();
        assert!(
            (sim.time() - until).abs() < 1e-9,
            "horizon {until}: stopped at {}",
            sim.time()
        );
        assert!((last - until).abs() < 1e-9, "last sample at {last}");
        let cp = sim.checkpoint();
        if cp.refinement == 0 && !sim.recoveries().is_empty() {
            coarsened_at_end += 1;
        }
    }
    assert!(coarsened_at_end > 0, "no horizon exercised the coarsening");
}
