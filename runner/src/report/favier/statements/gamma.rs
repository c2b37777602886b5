//! Statements along Γ and λ: the onset of knots in Γ, the plateau at small Γ, the absence
//! of knots below λ = 1.5.

use super::*;

/// The paper's law P = α exp(−β Γ²) for `p`'s flow, where its Fig. 2a caption quotes α and β.
fn paper_gamma_law(p: &PointStats) -> Option<(f64, f64)> {
    let v = paper_values(FitModel::GammaExponential, &p.flow, p.contact())?;
    let get = |n: &str| v.iter().find(|x| x.parameter == n).map(|x| x.value);
    Some((get("alpha")?, get("beta")?))
}

/// Knots at Γ > 10^(−1.5) contradict the onset; knots between 10^(−2.5) and 10^(−1.5) support
/// it where a point above could have contradicted it; no knot in that band says nothing unless
/// the paper's own law expects three or more there (detection-limited: its expected count is
/// given).
pub(super) fn first_knots_in_gamma(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    curves_along(points, keys, "rigidity")
        .into_iter()
        .filter(|(_, m)| m.len() >= 2)
        .map(|(curve, members)| onset_on_curve(points, &curve, &members))
        .collect()
}

/// [`first_knots_in_gamma`] on one curve along Γ.
fn onset_on_curve(points: &[PointStats], curve: &str, members: &[usize]) -> ClaimRow {
    const CLAIM: &str = "The first knots appear at Γ ≈ 10⁻² (≈ taken as within half a decade, 3.2×10⁻³ to 3.2×10⁻²)";
    const SOURCE: &str = "Sec. III B, for L7, L11 and 111";
    let half_decade = 10f64.sqrt();
    let (band_low, band_high) = (1e-2 / half_decade, 1e-2 * half_decade);
    let gamma = |i: usize| gamma_of(&points[i]);
    let knotted = |i: &usize| points[*i].estimate.knotted > 0;
    let above: Vec<usize> = members
        .iter()
        .copied()
        .filter(|&i| gamma(i) > band_high)
        .collect();
    let band: Vec<usize> = members
        .iter()
        .copied()
        .filter(|&i| (band_low..=band_high).contains(&gamma(i)))
        .collect();
    let list = |ids: &[usize]| {
        ids.iter()
            .map(|&i| format!("{} at Γ = {}", p_text(&points[i]), sig(gamma(i))))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if above.iter().any(knotted) {
        let k: Vec<usize> = above.iter().copied().filter(|i| knotted(i)).collect();
        return row(
            CLAIM,
            SOURCE,
            format!("{curve}: knots above 3.2×10⁻² ({})", list(&k)),
            INCONSISTENT,
        );
    }
    let expected = expected_under_paper(points, &band);
    let mut ours = format!("{curve}: ");
    ours.push_str(&if band.is_empty() {
        "no point between 3.2×10⁻³ and 3.2×10⁻²".to_string()
    } else {
        list(&band)
    });
    if !above.is_empty() {
        ours.push_str(&format!("; above 3.2×10⁻²: {}", list(&above)));
    }
    ours.push_str(&expected_text(points, &expected));
    let in_band = band.iter().any(knotted);
    let verdict = if in_band && !above.is_empty() {
        CONSISTENT
    } else if !in_band && expected.iter().any(|&(_, e)| e >= 3.0) {
        INCONSISTENT
    } else {
        ours.push_str(if in_band {
            "; no point above 3.2×10⁻² could have contradicted the onset"
        } else {
            "; detection-limited: no knot in the band is what the paper's law predicts \
             at this number of samples (3 expected are needed to see one at 95 %)"
        });
        UNCONSTRAINED
    };
    row(CLAIM, SOURCE, ours, verdict)
}

fn gamma_of(p: &PointStats) -> f64 {
    p.coordinate("rigidity").unwrap_or(f64::NAN)
}

/// Expected independent knotted samples under the paper's law, per point of `band` where the
/// paper gives the law.
fn expected_under_paper(points: &[PointStats], band: &[usize]) -> Vec<(usize, f64)> {
    band.iter()
        .filter_map(|&i| {
            let (alpha, beta) = paper_gamma_law(&points[i])?;
            let g = gamma_of(&points[i]);
            let p = alpha * (-beta * g * g).exp();
            Some((i, p * independent_samples(&points[i])))
        })
        .collect()
}

fn expected_text(points: &[PointStats], expected: &[(usize, f64)]) -> String {
    if expected.is_empty() {
        return String::new();
    }
    format!(
        "; the paper's own law α exp(−βΓ²) expects {} independent knotted sample(s) there",
        expected
            .iter()
            .map(|&(i, e)| format!("{} at Γ = {}", sig(e), sig(gamma_of(&points[i]))))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Below the Γ where the paper's law has fallen to half its plateau α (Γ ≤ √(ln 2 / β)), P
/// stays roughly constant: the points there against their common mean (χ², 5 %), supported
/// only where that mean is known to better than ±50 % (so that a factor-2 step would show).
pub(super) fn plateau_at_small_gamma(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str = "At small Γ, P saturates and stays roughly constant (the plateau of P(Γ))";
    const SOURCE: &str =
        "Sec. III B and Fig. 2a; the plateau taken where the paper's law is within 2× of α";
    curves_along(points, keys, "rigidity")
        .into_iter()
        .filter_map(|(curve, members)| {
            let (_, beta) = paper_gamma_law(&points[members[0]])?;
            let edge = (2f64.ln() / beta).sqrt();
            let gamma = |i: usize| points[i].coordinate("rigidity").unwrap_or(f64::NAN);
            let flat: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&i| gamma(i) <= edge)
                .collect();
            if flat.len() < 2 {
                return None;
            }
            let shown = flat
                .iter()
                .map(|&i| format!("{} at Γ = {}", p_text(&points[i]), sig(gamma(i))))
                .collect::<Vec<_>>()
                .join(", ");
            let estimates: Vec<Bracketed> = flat.iter().map(|&i| est(&points[i])).collect();
            let Some(c) = common_mean(&estimates) else {
                return Some(row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}, Γ ≤ {}: {shown}; no knot at any", sig(edge)),
                    UNCONSTRAINED,
                ));
            };
            let verdict = if c.p_value < 0.05 {
                INCONSISTENT
            } else if c.std_error < 0.5 * c.mean {
                CONSISTENT
            } else {
                UNCONSTRAINED
            };
            Some(row(
                CLAIM,
                SOURCE,
                format!(
                    "{curve}, Γ ≤ {}: {shown}; against their common mean {} ± {}: χ² = {} on {} dof, p = {}",
                    sig(edge),
                    sig(c.mean),
                    sig(c.std_error),
                    sig(c.chi2),
                    c.dof,
                    sig(c.p_value)
                ),
                verdict,
            ))
        })
        .collect()
}

/// Tested where the paper claims it, at λ < 1.5 (its λ = 1 and 1.25): a knot there contradicts
/// it; none is consistent, with the bound; a sweep that starts at 1.5 or above says nothing.
pub(super) fn no_knots_below_1_5(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str =
        "No knot for λ < 1.5, after 5×10⁶ independent conformations (P below about 6×10⁻⁷ at 95 %)";
    const SOURCE: &str = "Sec. III C";
    curves_along(points, keys, "length")
        .into_iter()
        .map(|(curve, members)| {
            let length = |i: usize| points[i].coordinate("length").unwrap_or(f64::NAN);
            let short: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&i| length(i) < 1.5 - 1e-9)
                .collect();
            if short.is_empty() {
                let least = members
                    .iter()
                    .map(|&i| length(i))
                    .fold(f64::INFINITY, f64::min);
                return row(
                    CLAIM,
                    SOURCE,
                    format!(
                        "{curve}: the sweep starts at λ = {}, not below 1.5 where the claim is made",
                        sig(least)
                    ),
                    UNCONSTRAINED,
                );
            }
            let shown = short
                .iter()
                .map(|&i| format!("{} at λ = {}", p_text(&points[i]), sig(length(i))))
                .collect::<Vec<_>>()
                .join(", ");
            if short.iter().any(|&i| points[i].estimate.knotted > 0) {
                row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}: knots at λ < 1.5 ({shown})"),
                    INCONSISTENT,
                )
            } else {
                row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}: no knot ({shown}; a weaker bound than the paper's)"),
                    CONSISTENT,
                )
            }
        })
        .collect()
}
