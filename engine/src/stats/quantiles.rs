//! Quantiles for small-sample intervals: Student's t (few realizations) and the gamma
//! distribution (Poisson limits on a few knotting episodes), each from its regularised
//! incomplete function by bisection, so that they hold for any degrees of freedom or count.

/// ln Γ(x) for x > 0: Stirling's series (to the x⁻⁷ term) at x + k ≥ 10, brought back by
/// the recurrence Γ(x + 1) = x Γ(x); relative error below 1e-12.
fn ln_gamma(x: f64) -> f64 {
    let (mut z, mut shift) = (x, 0.0);
    while z < 10.0 {
        shift += z.ln();
        z += 1.0;
    }
    let (inv, inv2) = (1.0 / z, 1.0 / (z * z));
    let series = inv * (1.0 / 12.0 - inv2 * (1.0 / 360.0 - inv2 * (1.0 / 1260.0 - inv2 / 1680.0)));
    (z - 0.5) * z.ln() - z + 0.5 * (2.0 * std::f64::consts::PI).ln() + series - shift
}

/// Continued fraction of the incomplete beta function (modified Lentz), converging for
/// x < (a + 1)/(a + b + 2).
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
    let mut h = d;
    for m in 1..500 {
        let m = m as f64;
        // Even step d_{2m}, then odd step d_{2m+1}.
        for coefficient in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 / guard(1.0 + coefficient * d);
            c = guard(1.0 + coefficient / c);
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// I_x(a, b), the regularised incomplete beta function.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// P(a, x) = γ(a, x)/Γ(a), the regularised lower incomplete gamma function: its series below
/// x < a + 1, one minus the continued fraction of Q above.
fn lower_incomplete_gamma(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let front = (a * x.ln() - x - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut k) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            k += 1.0;
            term *= x / k;
            sum += term;
            if term < sum * 1e-16 {
                break;
            }
        }
        (front * sum).min(1.0)
    } else {
        const TINY: f64 = 1e-300;
        let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = 1.0 / guard(an * d + b);
            c = guard(b + an / c);
            h *= d * c;
            if (d * c - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (1.0 - front * h).max(0.0)
    }
}

/// Root of a non-decreasing `cdf(x) = probability` between `low` and `high` by bisection
/// (to relative 1e-13: the cdfs are smooth and monotone, so bisection cannot fail).
fn invert(cdf: impl Fn(f64) -> f64, probability: f64, mut low: f64, mut high: f64) -> f64 {
    while cdf(high) < probability {
        low = high;
        high *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if cdf(mid) < probability {
            low = mid;
        } else {
            high = mid;
        }
        if high - low <= 1e-13 * high.abs().max(1e-300) {
            break;
        }
    }
    0.5 * (low + high)
}

/// The `probability` quantile of Student's t with `dof` degrees of freedom (dof > 0, not
/// necessarily whole). Uses P(|T| > t) = I_{ν/(ν+t²)}(ν/2, ½).
pub fn student_t_quantile(probability: f64, dof: f64) -> f64 {
    assert!(
        dof > 0.0 && probability > 0.0 && probability < 1.0,
        "t quantile needs dof > 0 and 0 < probability < 1, got dof {dof}, probability {probability}"
    );
    if probability < 0.5 {
        return -student_t_quantile(1.0 - probability, dof);
    }
    let upper_tail = 2.0 * (1.0 - probability);
    let two_sided_tail = |t: f64| incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
    // Tail probability falls with t: invert 1 − tail, which rises.
    invert(|t| 1.0 - two_sided_tail(t), 1.0 - upper_tail, 0.0, 4.0)
}

/// The `probability` quantile of the gamma distribution of shape `shape` > 0 and unit scale
/// (½ χ² with 2·shape degrees of freedom): the Poisson limits of a count come from it.
pub fn gamma_quantile(probability: f64, shape: f64) -> f64 {
    assert!(
        shape > 0.0 && probability > 0.0 && probability < 1.0,
        "gamma quantile needs shape > 0 and 0 < probability < 1, got shape {shape}, probability {probability}"
    );
    invert(
        |x| lower_incomplete_gamma(shape, x),
        probability,
        0.0,
        shape + 4.0,
    )
}

/// Exact (Garwood) central 95 % limits on the mean of a Poisson count, for a count that may be
/// fractional (an effective number of episodes): [½χ²(2c; 0.025), ½χ²(2c + 2; 0.975)], the
/// lower limit 0 for c = 0.
pub fn poisson_limits_95(count: f64) -> (f64, f64) {
    let low = if count > 0.0 {
        gamma_quantile(0.025, count)
    } else {
        0.0
    };
    (low, gamma_quantile(0.975, count + 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Γ(n) = (n − 1)! and Γ(½) = √π, below and above the recurrence's threshold.
    #[test]
    fn ln_gamma_matches_factorials_and_half() {
        let mut factorial = 1.0f64;
        for n in 1..30 {
            if n > 1 {
                factorial *= (n - 1) as f64;
            }
            let error = (ln_gamma(n as f64) - factorial.ln()).abs();
            assert!(error < 1e-12 * factorial.ln().max(1.0), "Γ({n}): {error}");
        }
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    }

    /// Tables of t_{0.975} (and the closed forms for ν = 1, 2: tan(π(p − ½)) and
    /// (2p − 1)/√(2p(1 − p))), and the normal limit.
    #[test]
    fn t_quantiles_match_the_tables() {
        for (dof, t) in [
            (1.0, 12.706_204_736_174_7),
            (2.0, 4.302_652_729_749_46),
            (3.0, 3.182_446_305_284_26),
            (4.0, 2.776_445_105_197_8),
            (5.0, 2.570_581_835_636_31),
            (10.0, 2.228_138_851_986_27),
            (30.0, 2.042_272_456_301_24),
            (100.0, 1.983_971_518_523_55),
            (1e7, 1.959_964_2),
        ] {
            let q = student_t_quantile(0.975, dof);
            assert!((q / t - 1.0).abs() < 1e-7, "ν = {dof}: {q} vs {t}");
        }
        for p in [0.6, 0.8, 0.9, 0.99, 0.999] {
            let cauchy = (std::f64::consts::PI * (p - 0.5)).tan();
            let two = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
            assert!(
                (student_t_quantile(p, 1.0) / cauchy - 1.0).abs() < 1e-8,
                "{p}"
            );
            assert!((student_t_quantile(p, 2.0) / two - 1.0).abs() < 1e-8, "{p}");
            assert_eq!(
                student_t_quantile(1.0 - p, 3.0),
                -student_t_quantile(p, 3.0)
            );
        }
        // ν = 3, 95 % one-sided: 2.353363.
        assert!((student_t_quantile(0.95, 3.0) - 2.353_363_434_8).abs() < 1e-8);
    }

    /// Shape 1 is the exponential (quantile −ln(1 − p)); Garwood limits of 0, 1 and 10 counts:
    /// 0 → [0, −ln 0.025], 1 → [−ln 0.975, ½χ²₄(0.975) = 11.14329/2], 10 → ½χ² table values.
    #[test]
    fn gamma_quantiles_and_poisson_limits_match_the_tables() {
        for p in [0.01, 0.025, 0.5, 0.975, 0.999] {
            let q = gamma_quantile(p, 1.0);
            assert!((q / -(1.0 - p).ln() - 1.0).abs() < 1e-9, "{p}: {q}");
        }
        for (count, low, high) in [
            (0.0, 0.0, -(0.025f64.ln())),
            (1.0, -(0.975f64.ln()), 11.143_287 / 2.0),
            (10.0, 9.590_777 / 2.0, 36.780_71 / 2.0),
        ] {
            let (l, h) = poisson_limits_95(count);
            assert!((l - low).abs() < 1e-6 * low.max(1.0), "{count}: low {l}");
            assert!((h / high - 1.0).abs() < 1e-6, "{count}: high {h}");
        }
        // A fractional count lies between its neighbours.
        let (l, h) = poisson_limits_95(2.5);
        let (l2, h2) = poisson_limits_95(2.0);
        let (l3, h3) = poisson_limits_95(3.0);
        assert!(l2 < l && l < l3 && h2 < h && h < h3);
    }
}
