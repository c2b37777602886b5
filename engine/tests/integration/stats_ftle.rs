//! FTLE against flows with known exponents.

use engine::flow::{finite_time_lyapunov, FlowSpec, LinearFlow};

#[test]
fn hyperbolic_flow_has_exponent_one() {
    // u = (x, −y, 0): F(T) = diag(e^T, e^−T, 1), so ln σ_max / T = 1 exactly.
    let flow = LinearFlow([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.0]]);
    for horizon in [1.0, 5.0, 40.0] {
        let e = finite_time_lyapunov(&flow, horizon, 8, 1);
        // RK4 with h = 5e-3: relative error of e^h per step ~ h⁵/120 ≈ 3e-14.
        assert!((e.mean - 1.0).abs() < 1e-9, "T = {horizon}: {}", e.mean);
        assert!(e.std_error < 1e-9);
    }
}

#[test]
fn rotation_has_exponent_zero_and_shear_decays_as_log_t_over_t() {
    let rotation = LinearFlow([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
    let e = finite_time_lyapunov(&rotation, 20.0, 4, 2);
    assert!(e.mean.abs() < 1e-9, "rotation: {}", e.mean);

    let shear = LinearFlow([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
    for horizon in [2.0, 10.0, 500.0] {
        let e = finite_time_lyapunov(&shear, horizon, 2, 3);
        // F = [[1, T], [0, 1]]: σ_max = (T + √(T² + 4)) / 2.
        let exact = ((horizon + (horizon * horizon + 4.0).sqrt()) / 2.0).ln() / horizon;
        assert!(
            (e.mean - exact).abs() < 1e-9,
            "T = {horizon}: {} vs {exact}",
            e.mean
        );
    }
    let long = finite_time_lyapunov(&shear, 500.0, 1, 3).mean;
    assert!(long < 0.015, "shear FTLE should tend to 0, got {long}");
}

#[test]
fn chaotic_abc_flow_keeps_its_exponent_and_roberts_flow_loses_it() {
    // L10 (the largest FTLE of Alexakis 2011 among the study's flows) is chaotic: ln σ_max grows
    // linearly in T and the FTLE settles. The Roberts flow is two-dimensional (integrable in the
    // plane): ln σ_max grows only like ln T, so its FTLE decays (Favier: "its FTLE is zero"),
    // as (ln 400 / 400) / (ln 100 / 100) ≈ 0.33 between T = 100 and 400.
    let chaotic = FlowSpec::from_label("L10").unwrap().build().unwrap();
    let roberts = FlowSpec::from_label("RF").unwrap().build().unwrap();
    let c100 = finite_time_lyapunov(chaotic.as_ref(), 100.0, 16, 7).mean;
    let c400 = finite_time_lyapunov(chaotic.as_ref(), 400.0, 16, 7).mean;
    let r100 = finite_time_lyapunov(roberts.as_ref(), 100.0, 16, 7).mean;
    let r400 = finite_time_lyapunov(roberts.as_ref(), 400.0, 16, 7).mean;
    println!("L10: {c100:.4} → {c400:.4}; RF: {r100:.4} → {r400:.4}");
    assert!(
        c400 > 0.2 && c400 / c100 > 0.75,
        "L10 FTLE should settle: {c100} → {c400}"
    );
    assert!(
        r400 / r100 < 0.45,
        "RF FTLE should decay like ln T / T: {r100} → {r400}"
    );
    assert!(r400 < 0.1 * c400);
}

#[test]
fn ftle_is_deterministic_in_its_seed() {
    let abc = FlowSpec::from_label("L7").unwrap().build().unwrap();
    let a = finite_time_lyapunov(abc.as_ref(), 5.0, 6, 11);
    let b = finite_time_lyapunov(abc.as_ref(), 5.0, 6, 11);
    let c = finite_time_lyapunov(abc.as_ref(), 5.0, 6, 12);
    assert_eq!(a.mean.to_bits(), b.mean.to_bits());
    assert_ne!(a.mean.to_bits(), c.mean.to_bits());
}
