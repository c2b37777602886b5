//! Initial curves given as points: any smooth curve starts a run (its end layers are brought to
//! the free-end conditions); kinks, overlaps and NaN are refused naming the point.

use engine::fiber::*;
use engine::flow::FlowSpec;

fn helix(points: usize, turns: f64) -> Vec<[f64; 3]> {
    (0..points)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * turns * k as f64 / (points - 1) as f64;
            [
                0.3 * a.cos(),
                0.3 * a.sin(),
                0.15 * a / (2.0 * std::f64::consts::PI),
            ]
        })
        .collect()
}

fn spec(curve: Vec<[f64; 3]>) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            length: 2.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 128,
            recovery_levels: 0,
            ..Numerics::default()
        },
        initial: Initial::Curve(curve),
    }
}

/// Curvature magnitude |X_ss| at grid point i from three neighbours (second difference).
fn curvature(x: &[[f64; 3]], s: &[f64], i: usize) -> f64 {
    let (h1, h2) = (s[i] - s[i - 1], s[i + 1] - s[i]);
    let c: Vec<f64> = (0..3)
        .map(|k| {
            2.0 * (h1 * x[i + 1][k] - (h1 + h2) * x[i][k] + h2 * x[i - 1][k])
                / (h1 * h2 * (h1 + h2))
        })
        .collect();
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
}

#[test]
fn a_helical_arc_from_points_runs_with_straightened_end_layers() {
    let sim0 = Simulation::new(&spec(helix(60, 1.2)), 1, 4.0).unwrap();
    let (x, s) = (sim0.positions().to_vec(), sim0.arclength().to_vec());
    let n = x.len();
    // The helix's curvature is r/(r² + c²) with c = pitch/2π, divided by the factor that
    // rescales the curve to λ = 2.
    let h = helix(60, 1.2);
    let given: f64 = h
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    let expected = 0.3 / (0.09 + (0.15f64 / (2.0 * std::f64::consts::PI)).powi(2)) * given / 2.0;
    let bulk = curvature(&x, &s, n / 2);
    assert!(
        (bulk - expected).abs() < 0.03 * expected,
        "{bulk} vs {expected}"
    );
    // Straightened at both ends: the curvature falls from the bulk value to near zero.
    assert!(curvature(&x, &s, 1) < 0.05 * bulk && curvature(&x, &s, n - 2) < 0.05 * bulk);
    // Segment lengths are the grid's (the length is exact before the first step).
    for i in 0..n - 1 {
        let d: f64 = (0..3)
            .map(|k| (x[i + 1][k] - x[i][k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((d - (s[i + 1] - s[i])).abs() < 1e-12);
    }
    let mut sim = sim0;
    sim.run_sampled(2.0, &mut |_| true).unwrap();
    assert!(sim.worst_diagnostics().length_error < 1e-3);
}

#[test]
fn kinks_overlaps_and_nan_are_refused_naming_the_point() {
    // A corner of 120° between two finely sampled straight legs (points 1–100, 101–200).
    let mut corner: Vec<[f64; 3]> = (0..100).map(|k| [k as f64 * 0.01, 0.0, 0.0]).collect();
    let (c, sn) = (120f64.to_radians().cos(), 120f64.to_radians().sin());
    corner.extend((1..=100).map(|k| [0.99 + k as f64 * 0.01 * c, k as f64 * 0.01 * sn, 0.0]));
    let e = check_curve(&corner, 2.0, 0.01).unwrap_err();
    assert!(
        e.message.contains("kink") && (99..=102).contains(&e.point),
        "{e:?}"
    );
    // A smooth curve is accepted.
    assert!(check_curve(&helix(60, 1.2), 2.0, 0.01).is_ok());

    let mut nan = helix(60, 1.2);
    nan[7][1] = f64::NAN;
    assert_eq!(check_curve(&nan, 2.0, 0.01).unwrap_err().point, 8);

    // A hairpin whose legs lie 0.002 apart (less than r0 = 0.01 after scaling).
    let mut hairpin: Vec<[f64; 3]> = (0..40).map(|k| [k as f64 * 0.025, 0.0, 0.0]).collect();
    hairpin.extend((0..40).rev().map(|k| [k as f64 * 0.025, 0.3, 0.0]));
    let mut crossing = hairpin.clone();
    for p in crossing.iter_mut().skip(40) {
        p[1] = 0.002;
    }
    let e = check_curve(&crossing, 2.0, 0.01).unwrap_err();
    assert!(
        e.message.contains("overlaps") || e.message.contains("kink"),
        "{e:?}"
    );
    assert!(matches!(
        Simulation::new(&spec(crossing), 1, 4.0),
        Err(FiberError::InvalidSetting { .. })
    ));
}
