//! Every rule on a scene's settings lives in `SceneSpec::validate` and its parts: each refusal
//! names the field (as a typed `Setting`), carries the value and says what to use instead, and
//! `Simulation::new` refuses the same settings with the same field.

use engine::fiber::*;
use engine::flow::FlowSpec;

/// A valid scene: L7, λ = 4 at 256 points (spacing below 2 r0), contact on.
fn good() -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics::default(),
        numerics: Numerics::default(),
        initial: Initial::RandomStraight,
    }
}

fn with(edit: impl FnOnce(&mut SceneSpec)) -> SceneSpec {
    let mut s = good();
    edit(&mut s);
    s
}

#[test]
fn every_rule_names_its_field_and_value_and_the_engine_refuses_the_same() {
    type Edit = fn(&mut SceneSpec);
    let cases: Vec<(&str, Edit, Setting, &str)> = vec![
        ("St < 0", |s| s.physics.stokes = -1.0, Setting::Stokes, "-1"),
        (
            "Γ = 0",
            |s| s.physics.rigidity = 0.0,
            Setting::Rigidity,
            "0",
        ),
        (
            "Γ NaN",
            |s| s.physics.rigidity = f64::NAN,
            Setting::Rigidity,
            "NaN",
        ),
        ("λ < 0", |s| s.physics.length = -2.0, Setting::Length, "-2"),
        ("r0 = 0", |s| s.physics.radius = 0.0, Setting::Radius, "0"),
        (
            "F0 < 0",
            |s| s.physics.contact_force = Some(-5.0),
            Setting::ContactForce,
            "-5",
        ),
        (
            "K < 0",
            |s| s.physics.penalty = -3.0,
            Setting::Penalty,
            "-3",
        ),
        (
            "r0 not small against λ",
            |s| {
                s.physics.length = 0.3;
                s.physics.radius = 0.05;
                s.numerics.points = 64;
            },
            Setting::Radius,
            "0.05",
        ),
        (
            "FD order 5",
            |s| s.numerics.fd_order = 5,
            Setting::FdOrder,
            "5",
        ),
        (
            "BDF order 4",
            |s| s.numerics.bdf_order = 4,
            Setting::BdfOrder,
            "4",
        ),
        (
            "BDF order 0",
            |s| s.numerics.bdf_order = 0,
            Setting::BdfOrder,
            "0",
        ),
        (
            "N below the stencils",
            |s| s.numerics.points = 11,
            Setting::Points,
            "11",
        ),
        (
            "N beyond the limit",
            |s| s.numerics.points = MAX_POINTS + 1,
            Setting::Points,
            "200001",
        ),
        ("dt = 0", |s| s.numerics.dt = 0.0, Setting::Dt, "0"),
        (
            "dt = ∞",
            |s| s.numerics.dt = f64::INFINITY,
            Setting::Dt,
            "inf",
        ),
        (
            "clustering 1",
            |s| s.numerics.grid_clustering = 1.0,
            Setting::GridClustering,
            "1",
        ),
        (
            "clustering < 0",
            |s| s.numerics.grid_clustering = -0.1,
            Setting::GridClustering,
            "-0.1",
        ),
        (
            "length tolerance 0",
            |s| s.numerics.max_length_error = 0.0,
            Setting::MaxLengthError,
            "0",
        ),
        (
            "stretch tolerance < 0",
            |s| s.numerics.max_stretch_error = -1.0,
            Setting::MaxStretchError,
            "-1",
        ),
        (
            "recovery levels",
            |s| s.numerics.recovery_levels = 64,
            Setting::RecoveryLevels,
            "64",
        ),
        (
            "spreading 0",
            |s| s.numerics.contact_spreading = 0.0,
            Setting::ContactSpreading,
            "0",
        ),
        (
            "BDF3 inside its window",
            |s| {
                s.numerics.bdf_order = 3;
                s.numerics.dt = 1e-3;
            },
            Setting::Dt,
            "0.001",
        ),
        (
            "mode 0",
            |s| {
                s.initial = Initial::Mode {
                    mode: 0,
                    amplitude: 0.1,
                }
            },
            Setting::InitialMode,
            "0",
        ),
        (
            "amplitude NaN",
            |s| {
                s.initial = Initial::Mode {
                    mode: 2,
                    amplitude: f64::NAN,
                }
            },
            Setting::InitialAmplitude,
            "NaN",
        ),
        (
            "amplitude too large for the mode",
            |s| {
                s.initial = Initial::Mode {
                    mode: 3,
                    amplitude: 2.0,
                }
            },
            Setting::InitialAmplitude,
            "2",
        ),
        (
            "a curve of three points",
            |s| s.initial = Initial::Curve(vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]),
            Setting::InitialCurve,
            "3",
        ),
    ];
    for (name, edit, field, value) in cases {
        let spec = with(edit);
        let e = spec.validate().expect_err(name);
        assert_eq!(e.field, field, "{name}: {e}");
        assert_eq!(e.value, value, "{name}: {e}");
        assert!(
            e.message.contains(value),
            "{name}: the message names the value: {e}"
        );
        assert!(e.to_string().contains(field.name()), "{name}: {e}");
        match Simulation::new(&spec, 1, 4.0) {
            Err(FiberError::InvalidSetting { field: f, message }) => {
                assert_eq!(f, field.name(), "{name}");
                assert_eq!(message, e.message, "{name}: one rule, one wording");
            }
            Err(other) => panic!("{name}: refused with {other}"),
            Ok(_) => panic!("{name}: Simulation::new accepted what validate refuses"),
        }
    }
}

#[test]
fn the_parts_validate_alone_and_the_good_scene_passes() {
    assert_eq!(good().validate(), Ok(()));
    assert_eq!(Physics::default().validate(), Ok(()));
    assert_eq!(Numerics::default().validate(), Ok(()));
    // The smallest grid the stencils allow, and the edges of each range, pass.
    let edges = Numerics {
        points: 8,
        fd_order: 2,
        grid_clustering: 0.0,
        ..Numerics::default()
    };
    assert_eq!(edges.validate(), Ok(()));
    let edges = Physics {
        stokes: 0.0,
        penalty: 0.0,
        contact_force: None,
        ..Physics::default()
    };
    assert_eq!(edges.validate(), Ok(()));
    // Numerics alone says which rule of its own breaks.
    let coarse = Numerics {
        points: 7,
        fd_order: 2,
        ..Numerics::default()
    };
    let e = coarse.validate().unwrap_err();
    assert_eq!((e.field, e.value.as_str()), (Setting::Points, "7"));
    assert!(e.message.contains("at least 8"), "{e}");
}

#[test]
fn contact_resolution_is_refused_by_validate_and_left_to_the_caller_by_the_engine() {
    // λ = 8 at 64 points: spacing ≈ 0.16 > 2 r0 = 0.02.
    let spec = with(|s| {
        s.physics.length = 8.0;
        s.numerics.points = 64;
    });
    assert_eq!(spec.validate_runnable(), Ok(()));
    let e = spec.validate().unwrap_err();
    assert_eq!(e.field, Setting::Points);
    let needed = points_for_spacing(8.0, 0.02, spec.numerics.grid_clustering);
    assert!(
        e.message.contains(&format!("at least {needed} points")),
        "{e}"
    );
    assert!(Simulation::new(&spec, 1, 4.0).is_ok());
    // Contact off: no resolution needed.
    let ghost = with(|s| {
        s.physics.length = 8.0;
        s.numerics.points = 64;
        s.physics.contact_force = None;
    });
    assert_eq!(ghost.validate(), Ok(()));
}

#[test]
fn samples_per_time_is_refused_naming_it() {
    for bad in [0.0, -4.0, f64::NAN] {
        let e = validate_samples_per_time(bad).unwrap_err();
        assert_eq!(e.field, Setting::SamplesPerTime);
        match Simulation::new(&good(), 1, bad) {
            Err(FiberError::InvalidSetting { field, .. }) => assert_eq!(field, "samples_per_time"),
            _ => panic!("samples_per_time = {bad} accepted"),
        }
    }
    assert_eq!(validate_samples_per_time(4.0), Ok(()));
}

#[test]
fn a_checkpoint_refined_beyond_the_scene_is_refused_not_a_panic() {
    let spec = with(|s| {
        s.physics.length = 2.0;
        s.physics.contact_force = None;
        s.numerics.points = 64;
    });
    let sim = Simulation::new(&spec, 1, 4.0).unwrap();
    let mut cp = sim.checkpoint();
    cp.refinement = 70;
    cp.dt = sim.dt() / f64::powi(2.0, 70);
    match Simulation::restore(&spec, &cp, 4.0) {
        Err(FiberError::CheckpointMismatch(m)) => assert!(m.contains("recovery_levels"), "{m}"),
        Err(e) => panic!("refused with {e}"),
        Ok(_) => panic!("a checkpoint refined 70 times was accepted"),
    }
}

#[test]
fn a_radius_too_small_to_resolve_is_refused_at_once_naming_the_radius() {
    // Without the bound, finding the points needed at r0 = 1e-9 builds grids of ~8e9 points.
    for radius in [1e-9, 1e-300, 5e-6] {
        let spec = with(|s| {
            s.physics.length = 8.0;
            s.physics.radius = radius;
        });
        let e = spec.validate().unwrap_err();
        assert_eq!(e.field, Setting::Radius, "r0 = {radius}: {e}");
        assert!(e.message.contains("grid points"), "{e}");
    }
    // Just inside the point limit the usual resolution rule answers instead.
    let spec = with(|s| {
        s.physics.length = 8.0;
        s.physics.radius = 1e-4;
    });
    assert_eq!(spec.validate().unwrap_err().field, Setting::Points);
}
