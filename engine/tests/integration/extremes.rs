//! Issue 10: the extremes of every physical parameter. Each case states which of the two
//! outcomes it expects and checks it:
//! - `Runs`: completes with a relative length error below 1e-3 and no strand passage (with
//!   contact on, a passage would have stopped it with `SelfCrossing`);
//! - `Stops`: ends with the typed error (`Unstable` or `SelfCrossing`) naming a time within the
//!   run and a cause.
//!
//! In both, no sample handed out holds a non-finite value, so no NaN can reach a cache file or
//! a report. Sizes: a few seconds each in release on 2 cores.

use engine::fiber::*;
use engine::flow::FlowSpec;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    Runs,
    Stops,
}

fn scene(length: f64, points: usize) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            length,
            ..Physics::default()
        },
        numerics: Numerics {
            points,
            ..Numerics::default()
        },
        initial: Initial::RandomStraight,
    }
}

/// Runs `spec` for `duration` turnover times and checks the expected outcome.
fn check(name: &str, spec: &SceneSpec, duration: f64, expect: Expect) -> Simulation {
    let mut sim = Simulation::new(spec, 7, 4.0).unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut non_finite = None;
    let result = sim.run_sampled(duration, &mut |s| {
        let finite = s.positions.iter().flatten().all(|v| v.is_finite())
            && s.diagnostics.length_error.is_finite()
            && s.diagnostics.max_stretch_error.is_finite();
        if !finite && non_finite.is_none() {
            non_finite = Some(s.time);
        }
        true
    });
    assert_eq!(non_finite, None, "{name}: a sample with a non-finite value");
    let worst = sim.worst_diagnostics().clone();
    eprintln!(
        "{name}: {:?} at t = {:.2}, length error {:.2e}, stretch {:.2e}, min distance {:.4}, recoveries {}",
        result.as_ref().err().map(|e| e.to_string()),
        sim.time(),
        worst.length_error,
        worst.max_stretch_error,
        worst.min_distance.min(1.0),
        sim.recoveries().len()
    );
    match expect {
        Expect::Runs => {
            if let Err(e) = &result {
                panic!("{name}: expected to run, stopped: {e}");
            }
            assert!(
                worst.length_error < 1e-3,
                "{name}: length error {:.3e}",
                worst.length_error
            );
            // Within one step of the end: after a recovery whose dt is doubled again at the
            // last sample, `run_sampled` takes one step past `until` (known; see issue 10's
            // note: the fix moves a rollback point, so it waits for a numerics version bump).
            assert!(
                sim.time() > duration - 1e-6 && sim.time() < duration + spec.numerics.dt + 1e-9,
                "{name}: ended at {}",
                sim.time()
            );
        }
        Expect::Stops => {
            let e = result.expect_err(&format!("{name}: expected a typed failure"));
            let t = e
                .time()
                .unwrap_or_else(|| panic!("{name}: {e} names no time"));
            assert!(t > 0.0 && t <= duration + 1e-9, "{name}: time {t}");
            let text = e.to_string();
            assert!(text.contains("t = "), "{name}: {text}");
            assert!(matches!(
                e,
                FiberError::Unstable { .. } | FiberError::SelfCrossing { .. }
            ));
        }
    }
    sim
}

/// Settings the engine refuses before computing, naming the field.
fn refused(name: &str, spec: &SceneSpec, field: &str) {
    match Simulation::new(spec, 7, 4.0) {
        Err(FiberError::InvalidSetting { field: f, message }) => {
            assert_eq!(f, field, "{name}: {message}");
            assert!(!message.is_empty());
        }
        Err(e) => panic!("{name}: expected a refusal naming `{field}`, got {e}"),
        Ok(_) => panic!("{name}: expected a refusal naming `{field}`"),
    }
}

fn with(length: f64, points: usize, edit: impl FnOnce(&mut SceneSpec)) -> SceneSpec {
    let mut s = scene(length, points);
    edit(&mut s);
    s
}

#[test]
fn rigidity_from_1e_5_to_10_runs() {
    for gamma in [1e-5, 10.0] {
        let s = with(4.0, 256, |s| s.physics.rigidity = gamma);
        check(&format!("Γ = {gamma}"), &s, 5.0, Expect::Runs);
    }
}

#[test]
fn length_from_0_5_to_24_runs() {
    check("λ = 0.5", &scene(0.5, 64), 10.0, Expect::Runs);
    check("λ = 24", &scene(24.0, 1536), 1.5, Expect::Runs);
}

#[test]
fn stokes_from_0_to_1_runs_and_bdf3_below_its_window_is_refused() {
    for st in [0.0, 1.0] {
        let s = with(4.0, 256, |s| s.physics.stokes = st);
        check(&format!("St = {st}"), &s, 10.0, Expect::Runs);
    }
    let s = with(4.0, 256, |s| {
        s.physics.stokes = 1.0;
        s.numerics.bdf_order = 3;
    });
    refused("St = 1, BDF3, dt = 2e-3", &s, "dt");
}

#[test]
fn radius_from_2e_3_to_5e_2_runs_and_a_fat_short_fiber_is_refused() {
    // r0 = 2e-3 needs a spacing ≤ 4e-3 (the resolution rule): λ = 1 keeps N at 314.
    let n = points_for_spacing(1.0, 4e-3, 0.25);
    let s = with(1.0, n, |s| s.physics.radius = 2e-3);
    check("r0 = 2e-3", &s, 5.0, Expect::Runs);
    let s = with(4.0, 256, |s| s.physics.radius = 5e-2);
    check("r0 = 5e-2", &s, 10.0, Expect::Runs);
    let s = with(0.3, 64, |s| s.physics.radius = 5e-2);
    refused("r0 = 5e-2, λ = 0.3", &s, "radius");
}

/// A λ = 6 fiber wound into a helix of radius 0.15 and pitch 0.019 < 2 r0: every turn
/// presses on the next from the start (a 0.3 × 0.3 × 0.13 box).
fn packed(f0: f64, flow: FlowSpec) -> SceneSpec {
    with(6.0, 384, |s| {
        s.physics.contact_force = Some(f0);
        s.flow = flow;
        s.initial = Initial::Curve(packed_helix(6.0, 0.15, 0.019));
    })
}

#[test]
fn a_long_fiber_packed_into_a_small_box_runs_in_a_flow_and_at_rest() {
    let l7 = FlowSpec::from_label("L7").unwrap();
    for (name, flow) in [
        ("packed helix, L7", l7),
        ("packed helix, at rest", FlowSpec::None),
    ] {
        let sim = check(name, &packed(1e3, flow), 3.0, Expect::Runs);
        // The turns were in range from the start and stayed apart.
        let d = sim.worst_diagnostics().min_distance;
        assert!(d < 0.02 && d > 0.015, "{name}: min distance {d}");
    }
}

#[test]
fn contact_force_1e5_in_a_packed_fiber_runs_with_recovery() {
    // Measured: one to two returns to a sample at a halved dt (the stiffer contact stretches
    // the fiber up to ~4e-2 locally), then it completes.
    let l7 = FlowSpec::from_label("L7").unwrap();
    let sim = check(
        "F0 = 1e5, packed",
        &packed(1e5, l7.clone()),
        3.0,
        Expect::Runs,
    );
    assert!(sim.worst_diagnostics().min_distance > 0.015);
    // Without recovery the same start stops with the typed error.
    let mut s = packed(1e5, l7);
    s.numerics.recovery_levels = 0;
    check("F0 = 1e5, packed, no recovery", &s, 3.0, Expect::Stops);
}

#[test]
fn a_helix_too_tight_for_the_grid_stops_at_once_naming_the_curve() {
    // Radius 0.06 at 64 points per unit length: the grid cannot follow the curvature, the
    // length error exceeds 1e-3 in the first step, every recovery level fails too.
    let s = with(6.0, 384, |s| {
        s.initial = Initial::Curve(packed_helix(6.0, 0.06, 0.021))
    });
    let mut sim = Simulation::new(&s, 7, 4.0).unwrap();
    let e = sim.run_sampled(1.0, &mut |_| true).unwrap_err();
    assert!(e.time().is_some_and(|t| t < 0.01), "{e}");
    assert!(e.to_string().contains("initial curve"), "{e}");
    check("tight helix", &s, 1.0, Expect::Stops);
}

/// A trefoil tied with its strands 3 r0 apart (knotted part ≈ 0.68, 2.1 times the ideal
/// trefoil's 16.372 × 2r0 = 0.327), at λ = 6 in L7: its tightest bends have a radius of
/// curvature ≈ 0.03. At 128 points per unit length (spacing 0.008) the engine carries it: the
/// knot stays a trefoil, no strand passes, the length error stays below 1e-3, and over these
/// 4 turnover times at Γ = 1e-3 the located knotted portion stays between the ideal bound and
/// its initial size (measured over 20: 0.46 to 2.6, the knot swells; at Γ = 1e-4 the flow pulls
/// it to 0.27, below the bound, which a soft contact allows). At the default 64 per unit length
/// (spacing 0.016, two spacings per bend radius) the grid cannot follow it and the run stops at
/// once with the typed error naming the initial curve.
#[test]
fn a_tight_trefoil_needs_the_fine_grid_and_then_stays_tied() {
    let tied = |points: usize| {
        with(6.0, points, |s| {
            s.initial = Initial::Curve(open_trefoil(6.0, 0.03, 0.02));
        })
    };
    let coarse = tied(384);
    let mut sim = Simulation::new(&coarse, 7, 4.0).unwrap();
    let e = sim.run_sampled(1.0, &mut |_| true).unwrap_err();
    assert!(e.time().is_some_and(|t| t < 0.01), "{e}");
    assert!(e.to_string().contains("initial curve"), "{e}");

    let fine = tied(768);
    let mut analyzer = engine::knot::KnotAnalyzer::new(engine::knot::KnotOptions {
        locate: true,
        ..Default::default()
    });
    let mut sizes = Vec::new();
    let mut sim = Simulation::new(&fine, 7, 4.0).unwrap();
    sim.run_sampled(4.0, &mut |s| {
        let r = analyzer.analyze_open(s.positions).unwrap();
        let name = r.knot.to_string();
        assert!(name.ends_with("3_1"), "t = {}: {name}", s.time);
        sizes.push(r.portion.map_or(f64::NAN, |p| p.length));
        true
    })
    .unwrap();
    let worst = sim.worst_diagnostics();
    assert!(worst.length_error < 1e-3, "{}", worst.length_error);
    let bound = 16.372 * 2.0 * 1e-2;
    let smallest = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        smallest > bound && smallest < 0.7,
        "smallest knotted portion {smallest} (bound {bound}), sizes {sizes:?}"
    );
}

/// Issue 10: an overdamped (St = 0) realization in dense contact that numerics-4 could not
/// carry: λ = 10 in L7 at dt = 4e-3, the `convergence_overdamped` scene, with the seed of the
/// realization that failed there at t = 477.4 on the stretch bound after 22 recoveries (its
/// stretch flipped sign from step to step beside 5–8 contact pairs: the tangential part of the
/// pair force was explicit, k dt ≈ 25). Applying the whole mobile force implicitly, it runs
/// 500 turnover times (measured: 2 recoveries at numerics-5, 10 at numerics-6). About a minute
/// in release.
#[test]
fn an_overdamped_fiber_in_dense_contact_runs_where_an_explicit_tangential_force_failed() {
    let s = with(10.0, 640, |s| {
        s.physics.stokes = 0.0;
        s.numerics.dt = 4e-3;
    });
    let mut sim = Simulation::new(&s, 14281834277224401883, 4.0).unwrap();
    let result = sim.run_sampled(500.0, &mut |_| true);
    let worst = sim.worst_diagnostics();
    assert!(result.is_ok(), "{:?}", result.err().map(|e| e.to_string()));
    assert!(
        worst.length_error < 1e-3,
        "length error {}",
        worst.length_error
    );
    assert!(
        worst.min_distance > 1.5e-2,
        "strands at {}",
        worst.min_distance
    );
    let recoveries = sim.recoveries().len();
    eprintln!(
        "St = 0, λ = 10: length error {:.2e}, stretch {:.2e}, min distance {:.4}, {recoveries} recoveries",
        worst.length_error, worst.max_stretch_error, worst.min_distance
    );
    // Fewer than the 22 after which numerics-4 failed on this realization. The count is the
    // trajectory's: 2 at numerics-5, 10 at numerics-6 (round-off sends the chaotic run
    // elsewhere; 9 of them on the stretch bound in tight states after t = 349).
    assert!(recoveries < 22, "{recoveries} recoveries");
}
