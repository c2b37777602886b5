//! The report's words: the laws as written, parameter symbols, why a fit was refused, and
//! the note on the scale of the run.

use crate::report::analysis::{CurveFit, PointStats};
use crate::report::ReportInput;
use engine::stats::{FitError, FitModel};

pub fn law_text(model: FitModel) -> &'static str {
    match model {
        FitModel::GammaExponential => "P = α exp(−β Γ²)",
        FitModel::LengthPowerLaw => "P = A (λ − λc)^δ",
    }
}

/// The paper's symbol for a parameter name.
pub fn symbol(parameter: &str) -> &str {
    match parameter {
        "alpha" => "α",
        "beta" => "β",
        "lambda_c" => "λc",
        "delta" => "δ",
        other => other,
    }
}

/// One sentence: why a fit was not made.
pub fn refusal_sentence(e: &FitError) -> String {
    let reason = match e {
        FitError::TooThin(r) => format!("Refused, too thin: {r}."),
        FitError::IllConditioned(r) => format!("Refused, ill-conditioned: {r}."),
        FitError::NoConvergence(r) => format!("Refused, no convergence: {r}."),
        FitError::Unbounded(r) => format!("Refused, not bounded by the data: {r}."),
        FitError::InvalidInput(r) => format!("Refused, invalid input: {r}."),
        FitError::AtBound(r) => format!("Not tested: {r}."),
    };
    reason
}

/// The points read from later than `input.transient` and from when, `500 at length = 12, …`
/// (by `run.transient_law`); none without any.
pub(super) fn later_transients(input: &ReportInput, points: &[PointStats]) -> Option<String> {
    let later: Vec<String> = points
        .iter()
        .map(|p| (p, input.transient_at(&p.point)))
        .filter(|&(_, t)| t > input.transient)
        .map(|(p, t)| format!("{} at {}", crate::format::sig(t), p.label))
        .collect();
    (!later.is_empty()).then(|| later.join(", "))
}

pub(super) fn scale_note(input: &ReportInput, points: &[PointStats], fits: &[CurveFit]) -> String {
    use crate::format::sig;
    let per_point: Vec<f64> = points
        .iter()
        .map(|p| p.estimate.samples as f64 / input.samples_per_time.max(f64::MIN_POSITIVE))
        .collect();
    let least = per_point.iter().copied().fold(f64::INFINITY, f64::min);
    let events: usize = points.iter().map(|p| p.lifetimes.events()).sum();
    let refused = fits.iter().filter(|f| f.outcome.is_err()).count();
    let mut note = format!(
        "Profile `{}`: {} realization(s) found of {} planned, {} turnover time(s) of samples per realization after a transient of {}{}; \
         the thinnest point holds {} turnover time(s) in all, and {} knotting event(s) were seen over the whole sweep. ",
        input.profile,
        input.records.len(),
        input.planned,
        sig(input.duration - input.transient),
        sig(input.transient),
        later_transients(input, points)
            .map_or(String::new(), |l| format!(" (and {l}, by `run.transient_law`)")),
        sig(if least.is_finite() { least } else { 0.0 }),
        events,
    );
    note.push_str(
        "Favier's probabilities lie between 1e-5 and 1e-2 and come from very long integrations; a probability p estimated from \
         n_eff effective samples has a relative error of about 1/√(p·n_eff), so points with few knotting events carry \
         little weight and fits of small runs can differ from the paper's values well beyond their quoted intervals if the \
         model itself is not yet right (the intervals only account for sampling noise between realizations). ",
    );
    if refused > 0 {
        note.push_str(&format!(
            "{refused} fit(s) were refused as too thin rather than reported as numbers."
        ));
    }
    note
}
