//! Physics of the fiber integrator against analytic results and measured convergence orders.

use engine::fiber::*;
use engine::flow::FlowSpec;

fn scene(flow: FlowSpec, physics: Physics, numerics: Numerics, initial: Initial) -> SceneSpec {
    SceneSpec {
        flow,
        physics,
        numerics,
        initial,
    }
}

fn quiet(stokes: f64, rigidity: f64, length: f64) -> Physics {
    Physics {
        stokes,
        rigidity,
        length,
        radius: 0.01,
        contact_force: None,
        penalty: 1e3,
        contact_normalised_to: None,
    }
}

/// Projection of y(s) on free–free mode `beta` (trapezoid quadrature on the grid).
fn modal_amplitude(s: &[f64], x: &[[f64; 3]], beta: f64, length: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..s.len() - 1 {
        let h = s[i + 1] - s[i];
        for j in [i, i + 1] {
            let p = free_free_mode(beta, length, s[j]).0;
            num += 0.5 * h * x[j][1] * p;
            den += 0.5 * h * p * p;
        }
    }
    num / den
}

/// Test 1: decay rates of the first three free–free modes match the slow root of
/// St r² + r + Γ k⁴ = 0, within 1 %, for St = 0 and St = 1e-2.
#[test]
fn free_free_modes_relax_at_the_beam_rates() {
    for (stokes, dt) in [(0.0, 1e-3), (1e-2, 2e-3)] {
        for mode in 1..=3 {
            let (gamma, length) = (1e-3, 1.0);
            let spec = scene(
                FlowSpec::None,
                quiet(stokes, gamma, length),
                Numerics {
                    points: 64,
                    dt,
                    ..Numerics::default()
                },
                Initial::Mode {
                    mode,
                    amplitude: 1e-3,
                },
            );
            let beta = free_free_wavenumber(mode);
            let g = gamma * (beta / length).powi(4);
            let r = if stokes > 0.0 {
                (-1.0 + (1.0 - 4.0 * stokes * g).sqrt()) / (2.0 * stokes)
            } else {
                -g
            };
            let mut sim = Simulation::new(&spec, 1, 100.0).unwrap();
            // Wait for the fast root (−1/St) to die out, then fit over two e-folds.
            let t1 = 0.3_f64.max(0.3 / -r).min(1.0);
            sim.run_sampled(t1, &mut |_| true).unwrap();
            let (ta, a1) = (
                sim.time(),
                modal_amplitude(sim.arclength(), sim.positions(), beta, length),
            );
            sim.run_sampled(t1 + 2.0 / -r, &mut |_| true).unwrap();
            let a2 = modal_amplitude(sim.arclength(), sim.positions(), beta, length);
            let rate = (a2 / a1).ln() / (sim.time() - ta);
            let rel = (rate - r).abs() / r.abs();
            assert!(
                rel < 0.01,
                "St={stokes} mode {mode}: rate {rate:.5} vs {r:.5} (rel {rel:.2e})"
            );
            assert!(sim.worst_diagnostics().length_error < 1e-6);
        }
    }
}

/// Test 2: a straight fiber at rest in a uniform flow: the normal velocity relaxes at rate
/// 1/St, the tangential at 1/(2 St). The fiber lies along x; the flow has both components.
#[test]
fn uniform_flow_relaxation_rates() {
    let st = 1e-2;
    let u = [0.6, 0.0, 0.8];
    let spec = scene(
        FlowSpec::Uniform(u),
        quiet(st, 1e-2, 1.0),
        Numerics {
            points: 32,
            dt: 2e-4,
            bdf_order: 2,
            ..Numerics::default()
        },
        Initial::Mode {
            mode: 1,
            amplitude: 0.0,
        },
    );
    let mut sim = Simulation::new(&spec, 0, 1000.0).unwrap();
    for t in [0.5 * st, st, 2.0 * st] {
        sim.run_sampled(t, &mut |_| true).unwrap();
        let v = sim.velocities();
        let mean = |k: usize| v.iter().map(|p| p[k]).sum::<f64>() / v.len() as f64;
        let normal = u[2] * (1.0 - (-t / st).exp());
        let tangential = u[0] * (1.0 - (-t / (2.0 * st)).exp());
        assert!(
            (mean(2) - normal).abs() < 1e-3 * u[2],
            "normal at t={t}: {} vs {normal}",
            mean(2)
        );
        assert!(
            (mean(0) - tangential).abs() < 1e-3 * u[0],
            "tangential at t={t}: {} vs {tangential}",
            mean(0)
        );
    }
}

/// Test 3: a very stiff fiber in a rigid-rotation linear flow turns with it; length is kept.
#[test]
fn stiff_fiber_rotates_rigidly() {
    let omega = 1.0;
    let g = [[0.0, -omega, 0.0], [omega, 0.0, 0.0], [0.0, 0.0, 0.0]];
    for stokes in [0.0, 1e-2] {
        let spec = scene(
            FlowSpec::Linear(g),
            quiet(stokes, 10.0, 1.0),
            Numerics {
                points: 48,
                dt: 2e-3,
                ..Numerics::default()
            },
            Initial::Mode {
                mode: 1,
                amplitude: 0.0,
            },
        );
        let mut sim = Simulation::new(&spec, 0, 10.0).unwrap();
        let x0 = sim.positions().to_vec();
        let t = 1.0;
        sim.run_sampled(t, &mut |_| true).unwrap();
        // With inertia the fiber lags the flow by ≈ St ω at steady rotation.
        let angle = omega * t
            - if stokes > 0.0 {
                (stokes * omega).atan()
            } else {
                0.0
            };
        let (c, s) = (angle.cos(), angle.sin());
        let err = x0
            .iter()
            .zip(sim.positions())
            .map(|(p, q)| {
                ((c * p[0] - s * p[1] - q[0]).powi(2)
                    + (s * p[0] + c * p[1] - q[1]).powi(2)
                    + q[2].powi(2))
                .sqrt()
            })
            .fold(0.0, f64::max);
        let tol = if stokes > 0.0 { 2e-3 } else { 1e-5 };
        assert!(
            err < tol,
            "St={stokes}: max deviation from rigid rotation {err:.2e}"
        );
        // BDF3 chords of the rotation shorten the fiber at O(dt³) per unit time.
        assert!(
            sim.worst_diagnostics().length_error < 1e-5,
            "{:?}",
            sim.worst_diagnostics()
        );
    }
}

/// Space convergence: end-point position at a short time in flow L7, versus a fine grid.
#[test]
fn space_convergence_matches_fd_order() {
    for order in [2, 4, 6] {
        let run = |n: usize| {
            let spec = scene(
                FlowSpec::from_label("L7").unwrap(),
                quiet(0.0, 1e-2, 1.0),
                Numerics {
                    points: n,
                    dt: 2e-4,
                    fd_order: order,
                    // The coarsest grids (20 points at order 2) carry a discretisation length
                    // error above the default 1e-3 bound by construction.
                    max_length_error: 1e-1,
                    ..Numerics::default()
                },
                Initial::Mode {
                    mode: 2,
                    amplitude: 0.05,
                },
            );
            let mut sim = Simulation::new(&spec, 0, 20.0).unwrap();
            sim.run_sampled(0.05, &mut |_| true).unwrap();
            let x = sim.positions();
            [x[0], x[n - 1]]
        };
        let reference = run(160);
        let err = |n: usize| {
            let r = run(n);
            (0..2)
                .flat_map(|e| (0..3).map(move |k| (e, k)))
                .map(|(e, k)| (r[e][k] - reference[e][k]).abs())
                .fold(0.0, f64::max)
        };
        let ns = [20, 28, 40];
        let errs: Vec<f64> = ns.iter().map(|&n| err(n)).collect();
        let slope = fit_slope(
            &ns.map(|n| (n as f64).ln()),
            &errs.iter().map(|e| e.ln()).collect::<Vec<_>>(),
        );
        assert!(
            (-slope - order as f64).abs() < 0.5 || -slope > order as f64,
            "fd_order {order}: observed {:.2} ({errs:?})",
            -slope
        );
    }
}

fn fit_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Observed order of `run` (the modal amplitude after 0.2 time units at step dt) against a
/// run at 1/16 of the finest step: the slope of log error against log dt, and the errors.
fn observed_time_order(run: impl Fn(f64) -> f64) -> (f64, Vec<f64>) {
    let reference = run(0.2 / 1600.0);
    let dts = [0.2 / 25.0, 0.2 / 50.0, 0.2 / 100.0];
    let errs: Vec<f64> = dts.iter().map(|&dt| (run(dt) - reference).abs()).collect();
    let slope = fit_slope(
        &dts.map(f64::ln),
        &errs.iter().map(|e| e.ln()).collect::<Vec<_>>(),
    );
    (slope, errs)
}

/// Overdamped relaxation of free-free mode 3 in a quiescent fluid, amplitude 1e-3.
fn mode3_relaxation(gamma: f64, length: f64, n: usize, dt: f64, order: usize) -> SceneSpec {
    scene(
        FlowSpec::None,
        quiet(0.0, gamma, length),
        Numerics {
            points: n,
            dt,
            bdf_order: order,
            ..Numerics::default()
        },
        Initial::Mode {
            mode: 3,
            amplitude: 1e-3,
        },
    )
}

/// Time convergence: overdamped relaxation of mode 3 started from an exact (smooth) history,
/// so that the start-up does not pollute the observed order; versus a fine-dt reference.
#[test]
fn time_convergence_matches_bdf_order() {
    let (gamma, length, n) = (1e-3, 1.0, 48);
    let beta = free_free_wavenumber(3);
    let r = -gamma * (beta / length).powi(4);
    for order in 1..=3 {
        let run = |dt: f64| {
            let spec = mode3_relaxation(gamma, length, n, dt, order);
            let sim = Simulation::new(&spec, 0, 1.0 / dt).unwrap();
            let shape: Vec<[f64; 3]> = sim.positions().to_vec();
            let mut cp = sim.checkpoint();
            let level = |j: usize| -> Vec<[f64; 3]> {
                let f = (-r * j as f64 * dt).exp();
                shape.iter().map(|p| [p[0], p[1] * f, p[2]]).collect()
            };
            let vel = |j: usize| -> Vec<[f64; 3]> {
                let f = (-r * j as f64 * dt).exp();
                shape.iter().map(|p| [0.0, r * p[1] * f, 0.0]).collect()
            };
            cp.x = History {
                levels: (0..order).map(level).collect(),
            };
            cp.v = History {
                levels: (0..order).map(vel).collect(),
            };
            cp.explicit = History {
                levels: vec![vec![[0.0; 3]; n]; order - 1],
            };
            cp.tension = History {
                levels: vec![vec![0.0; n]; order - 1],
            };
            let mut sim = Simulation::restore(&spec, &cp, 1.0 / dt).unwrap();
            sim.run_sampled(0.2, &mut |_| true).unwrap();
            modal_amplitude(sim.arclength(), sim.positions(), beta, length)
        };
        let (slope, errs) = observed_time_order(run);
        assert!(
            (slope - order as f64).abs() < 0.5,
            "BDF{order}: observed {slope:.2} ({errs:?})"
        );
    }
}

/// The same relaxation started the way runs start, from one level: BDF2's own ramp keeps its
/// order, and BDF3's substepped start keeps order 3 (its plain ramp, one BDF1 and one BDF2
/// step, gave 1.97–2.01 in the convergence study).
#[test]
fn time_order_holds_from_a_cold_start() {
    let (gamma, length, n) = (1e-3, 1.0, 48);
    let beta = free_free_wavenumber(3);
    for order in [2, 3] {
        let run = |dt: f64| {
            let spec = mode3_relaxation(gamma, length, n, dt, order);
            let mut sim = Simulation::new(&spec, 0, 1.0 / dt).unwrap();
            sim.run_sampled(0.2, &mut |_| true).unwrap();
            modal_amplitude(sim.arclength(), sim.positions(), beta, length)
        };
        let (slope, errs) = observed_time_order(run);
        eprintln!("BDF{order} from a cold start: observed order {slope:.2} ({errs:?})");
        assert!(
            (slope - order as f64).abs() < 0.4,
            "BDF{order} from a cold start: observed {slope:.2} ({errs:?})"
        );
    }
}

fn l7_scene(length: f64, points: usize) -> SceneSpec {
    scene(
        FlowSpec::from_label("L7").unwrap(),
        Physics {
            length,
            ..Physics::default()
        },
        Numerics {
            points,
            ..Numerics::default()
        },
        Initial::RandomStraight,
    )
}

/// Test 6: same seed → bit-identical trajectory; checkpoint/restore → bit-identical continuation.
#[test]
fn determinism_and_checkpoint_restore() {
    let spec = l7_scene(2.0, 128);
    let run = |until: f64| {
        let mut sim = Simulation::new(&spec, 42, 4.0).unwrap();
        sim.run_sampled(until, &mut |_| true).unwrap();
        sim
    };
    let a = run(2.0);
    let b = run(2.0);
    assert_eq!(a.positions(), b.positions());
    let half = run(1.0);
    // Round-trip through JSON, as the runner stores it.
    let text = serde_json::to_string(&half.checkpoint()).unwrap();
    let cp: Checkpoint = serde_json::from_str(&text).unwrap();
    let mut resumed = Simulation::restore(&spec, &cp, 4.0).unwrap();
    resumed.run_sampled(2.0, &mut |_| true).unwrap();
    assert_eq!(resumed.positions(), a.positions());
    assert_eq!(resumed.time(), a.time());
    let other = Simulation::new(&spec, 43, 4.0).unwrap();
    assert_ne!(
        other.positions(),
        Simulation::new(&spec, 42, 4.0).unwrap().positions()
    );
}

/// BDF3 with inertia and dt < St/6 is rejected with an error naming `dt`.
#[test]
fn unstable_bdf3_window_is_rejected() {
    let spec = scene(
        FlowSpec::None,
        quiet(1e-2, 1e-3, 1.0),
        Numerics {
            points: 32,
            dt: 1e-3,
            bdf_order: 3,
            ..Numerics::default()
        },
        Initial::RandomStraight,
    );
    match Simulation::new(&spec, 0, 4.0) {
        Err(FiberError::InvalidSetting { field, .. }) => assert_eq!(field, "dt"),
        other => panic!("expected an InvalidSetting error, got {:?}", other.err()),
    }
}

/// Test 4: flow L7, λ = 4, Γ = 1e-3, with contact, 100 turnover times: relative length error
/// < 1e-3 at every sample and no self-crossing (a crossing would stop the run with
/// `FiberError::SelfCrossing`).
#[test]
fn l7_with_contact_keeps_length_and_topology_for_100_turnovers() {
    for seed in [3, 11] {
        let spec = l7_scene(4.0, 256);
        let mut sim = Simulation::new(&spec, seed, 4.0).unwrap();
        let mut worst: f64 = 0.0;
        let mut contacts = 0;
        sim.run_sampled(100.0, &mut |s| {
            worst = worst.max(s.diagnostics.length_error);
            contacts += s.diagnostics.active_contacts;
            true
        })
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert!(
            worst < 1e-3,
            "seed {seed}: length error {worst:.2e} at a sample"
        );
        assert!(
            sim.worst_diagnostics().length_error < 1e-3,
            "{:?}",
            sim.worst_diagnostics()
        );
        eprintln!("seed {seed}: worst length error {worst:.2e}, contact-sample count {contacts}, min distance {:.4}", sim.worst_diagnostics().min_distance);
    }
}

/// The inertial and overdamped models (each with its own tension equation) agree as St → 0:
/// in flow L7 the difference of the two trajectories shrinks in proportion to St.
#[test]
fn inertial_model_tends_to_the_overdamped_one() {
    let run = |stokes: f64| {
        let spec = scene(
            FlowSpec::from_label("L7").unwrap(),
            quiet(stokes, 1e-2, 1.0),
            Numerics {
                points: 64,
                dt: 5e-5,
                bdf_order: 2,
                ..Numerics::default()
            },
            Initial::Mode {
                mode: 2,
                amplitude: 0.05,
            },
        );
        let mut sim = Simulation::new(&spec, 0, 10.0).unwrap();
        sim.run_sampled(0.3, &mut |_| true).unwrap();
        assert!(
            sim.worst_diagnostics().length_error < 1e-6,
            "St={stokes}: {:?}",
            sim.worst_diagnostics()
        );
        sim.positions().to_vec()
    };
    let overdamped = run(0.0);
    let gap = |st: f64| {
        run(st)
            .iter()
            .zip(&overdamped)
            .map(|(p, q)| (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    };
    let (g1, g2) = (gap(2e-3), gap(1e-3));
    eprintln!("inertial vs overdamped: gap {g1:.3e} at St = 2e-3, {g2:.3e} at St = 1e-3");
    // First order in St: halving St halves the gap (within 20 %), and the gap is small.
    assert!(
        (g1 / g2 - 2.0).abs() < 0.4,
        "gaps {g1:.3e} (St = 2e-3) and {g2:.3e} (St = 1e-3)"
    );
    assert!(g2 < 1e-2, "gap {g2:.3e}");
}

/// Strand passage detection in a real run: with a contact force far too weak to keep the
/// strands apart (F0 = 1 instead of 1e3), the fiber passes through itself and the run stops
/// with `FiberError::SelfCrossing` — the topology change is reported, not hidden.
#[test]
fn weak_contact_crossing_is_reported() {
    let mut spec = l7_scene(4.0, 256);
    spec.physics.contact_force = Some(1.0);
    let mut crossings = 0;
    for seed in [3, 11] {
        let mut sim = Simulation::new(&spec, seed, 4.0).unwrap();
        match sim.run_sampled(40.0, &mut |_| true) {
            Err(FiberError::SelfCrossing { i, j, .. }) => {
                assert!(j >= i + 2, "segments {i} and {j} are not distant");
                crossings += 1;
            }
            Ok(()) => {}
            Err(e) => panic!("seed {seed}: unexpected {e}"),
        }
    }
    assert!(crossings > 0, "no strand passage was detected with F0 = 1");
}
