//! Whether two sets of estimates agree: the χ² of their standardised differences and its
//! survival probability (used to compare two models or two numerical settings point by point).

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error ~1e-15).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection keeps the series in its accurate range.
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + G + 0.5;
    let sum = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |acc, (i, c)| acc + c / (x + i as f64 + 1.0));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// Q(a, x) = Γ(a, x)/Γ(a), the upper regularised incomplete gamma function: the series of P
/// below x < a + 1, the continued fraction (modified Lentz) above.
fn upper_regularised_gamma(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let prefactor = (a * x.ln() - x - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * prefactor).max(0.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        prefactor * h
    }
}

/// P(χ²_k ≥ chi2): the probability that k independent standard normal differences give a χ²
/// at least this large.
pub fn chi2_survival(chi2: f64, dof: usize) -> f64 {
    assert!(dof > 0, "χ² needs at least one degree of freedom");
    upper_regularised_gamma(0.5 * dof as f64, 0.5 * chi2)
}

/// The standardised difference (b − a)/√(σa² + σb²) of two independent estimates, or `None`
/// when neither has an error (two exact values carry no test).
pub fn standardised_difference(a: (f64, f64), b: (f64, f64)) -> Option<f64> {
    let s = (a.1 * a.1 + b.1 * b.1).sqrt();
    (s > 0.0 && s.is_finite()).then(|| (b.0 - a.0) / s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Γ(n) = (n − 1)! and Γ(½) = √π.
    #[test]
    fn ln_gamma_matches_factorials_and_half() {
        let mut fact = 1.0f64;
        for n in 1..20 {
            if n > 1 {
                fact *= (n - 1) as f64;
            }
            let rel = (ln_gamma(n as f64) - fact.ln()).abs() / fact.ln().abs().max(1.0);
            assert!(rel < 1e-13, "Γ({n}): {rel}");
        }
        let half = ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln();
        assert!(half.abs() < 1e-13, "{half}");
    }

    /// Closed forms: k = 2 gives e^(−x/2); k = 4 gives e^(−x/2)(1 + x/2); k = 1 gives
    /// erfc(√(x/2)), checked at the two-sided normal quantiles (x = 1.96², 2.576²).
    #[test]
    fn chi2_survival_matches_closed_forms() {
        for x in [0.01, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, 80.0] {
            let two = chi2_survival(x, 2);
            assert!(
                ((two - (-x / 2.0).exp()) / (-x / 2.0f64).exp()).abs() < 1e-12,
                "k=2, x={x}: {two}"
            );
            let four = chi2_survival(x, 4);
            let exact = (-x / 2.0).exp() * (1.0 + x / 2.0);
            assert!(
                ((four - exact) / exact).abs() < 1e-12,
                "k=4, x={x}: {four} vs {exact}"
            );
        }
        for (z, p) in [(1.959_963_984_540_054, 0.05), (2.575_829_303_548_901, 0.01)] {
            let q = chi2_survival(z * z, 1);
            assert!((q - p).abs() < 1e-12, "z = {z}: {q}");
        }
        assert_eq!(chi2_survival(0.0, 3), 1.0);
    }

    #[test]
    fn standardised_difference_needs_an_error() {
        assert_eq!(standardised_difference((0.1, 0.0), (0.2, 0.0)), None);
        let z = standardised_difference((0.1, 0.03), (0.2, 0.04)).unwrap();
        assert!((z - 2.0).abs() < 1e-12, "{z}");
    }
}
