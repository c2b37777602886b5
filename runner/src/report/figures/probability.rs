//! Knot probability against the swept parameters, the fit insets, and against the FTLE
//! (Favier Figs. 2, 4).

use super::{error_point, FigureInput, FigureWriter, BARS};
use crate::format::sig;
use crate::plots::{self, Curve, ErrorPoint, Scale};
use crate::report::analysis::{self, CurveFit, PointStats};
use crate::report::{ReportError, ReportInput};
use engine::stats::FitModel;

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let numeric_keys: Vec<&String> = super::numeric_keys(f.input, f.points)
        .into_iter()
        .filter(|k| analysis::is_abscissa(f.points, &f.input.sweep_keys, k))
        .collect();
    for key in numeric_keys {
        let curves = along(w, f, key)?;
        match key.as_str() {
            "rigidity" => gamma_squared(w, &curves)?,
            "length" => lambda_minus_lambda_c(w, f)?,
            _ => {}
        }
    }
    versus_ftle(w, f)
}

/// P versus one numeric sweep key, with the fits along it; returns the curves drawn.
fn along(w: &mut FigureWriter, f: &FigureInput, key: &str) -> Result<Vec<Curve>, ReportError> {
    let FigureInput {
        input,
        points,
        fits,
        ..
    } = *f;
    let fit_model = [FitModel::GammaExponential, FitModel::LengthPowerLaw]
        .into_iter()
        .find(|m| analysis::abscissa(*m) == key);
    let curves: Vec<Curve> = analysis::curves_along(points, &input.sweep_keys, key)
        .into_iter()
        .map(|(label, members)| {
            let xs: Vec<f64> = members
                .iter()
                .filter_map(|&i| points[i].coordinate(key))
                .collect();
            let curve_fit =
                fit_model.and_then(|m| fits.iter().find(|f| f.model == m && f.curve == label));
            let fit = curve_fit.and_then(|f| fit_line(f, &xs));
            let reference = curve_fit.and_then(|f| paper_line(f, &xs));
            Curve {
                fit_label: format!("{label}: our fit"),
                reference_label: curve_fit.map_or_else(String::new, paper_label),
                points: members
                    .iter()
                    .map(|&i| {
                        error_point(&points[i], points[i].coordinate(key).unwrap_or(f64::NAN))
                    })
                    .collect(),
                label,
                fit,
                reference,
            }
        })
        .collect();
    // Γ and r₀ are swept over decades (Favier Figs. 2a and 8).
    let log_x = matches!(key, "rigidity" | "radius");
    let figure_key = format!("probability_{key}");
    let symbol = axis_symbol(key);
    // Favier Fig. 8 marks the main text's r₀ = 1e-2 with a vertical gray line.
    let vertical = (key == "radius").then_some((PAPER_RADIUS, "r₀ = 1e-2, the paper's main text"));
    let drawn = if curves.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
        plots::error_plot(
            &w.path(&figure_key),
            &format!("Knot probability P versus {symbol}"),
            &symbol,
            "P",
            (if log_x { Scale::Log } else { Scale::Linear }, Scale::Log),
            &curves,
            vertical,
        )?;
        Ok(())
    } else {
        Err("no knotted sample at any point".to_string())
    };
    let fit_text = if fit_model.is_some() { LINES } else { "" };
    let marker_text = if vertical.is_some() {
        " Gray line: r₀ = 1e-2, the radius of the paper's main text (its Fig. 8 marks it so)."
    } else {
        ""
    };
    w.add(
        &figure_key,
        &format!("Knot probability vs {symbol}"),
        format!("Log scale. {BARS}{fit_text}{marker_text}"),
        drawn,
    )?;

    Ok(curves)
}

/// Favier Fig. 2a inset: P versus Γ², where an exponential in Γ² is a straight line.
fn gamma_squared(w: &mut FigureWriter, curves: &[Curve]) -> Result<(), ReportError> {
    let square = |v: &Option<Vec<(f64, f64)>>| {
        v.as_ref()
            .map(|f| f.iter().map(|&(x, y)| (x * x, y)).collect())
    };
    let squared: Vec<Curve> = curves
        .iter()
        .map(|c| Curve {
            points: c
                .points
                .iter()
                .map(|p| ErrorPoint {
                    x: p.x * p.x,
                    ..p.clone()
                })
                .collect(),
            fit: square(&c.fit),
            reference: square(&c.reference),
            ..c.clone()
        })
        .collect();
    let drawn = if squared.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
        plots::error_plot(
            &w.path("probability_gamma_squared"),
            "Knot probability P versus Γ²",
            "Γ²",
            "P",
            (Scale::Linear, Scale::Log),
            &squared,
            None,
        )?;
        Ok(())
    } else {
        Err("no knotted sample at any point".to_string())
    };
    w.add(
        "probability_gamma_squared",
        "Knot probability vs Γ² (lin-log)",
        format!("Favier Fig. 2a inset: an exponential in Γ² is a straight line. {BARS}{LINES}"),
        drawn,
    )?;
    Ok(())
}

/// Favier Fig. 2b inset: P versus λ − λc on log-log axes, where the power law is straight.
fn lambda_minus_lambda_c(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput { points, fits, .. } = *f;
    let mut curves_lc = Vec::new();
    let mut paper_threshold = false;
    for f in fits.iter().filter(|f| f.model == FitModel::LengthPowerLaw) {
        let Some(law) = PowerLaw::chosen(f) else {
            continue;
        };
        paper_threshold |= law.paper;
        curves_lc.extend(law.curve(points, f));
    }
    let drawn = if curves_lc.iter().any(|c| !c.points.is_empty()) {
        plots::error_plot(
            &w.path("probability_lambda_minus_lambda_c"),
            "Knot probability P versus λ − λc",
            "λ − λc",
            "P",
            (Scale::Log, Scale::Log),
            &curves_lc,
            None,
        )?;
        Ok(())
    } else {
        Err("neither a constrained fit nor the paper's λc is available".to_string())
    };
    let whose = if paper_threshold {
        " Where our λc is unconstrained or the fit was refused, the paper's λc and δ are \
         used (A fitted), as the legend says, and the line is dotted (the paper's law); \
         dashed: our fit, where our λc is constrained."
    } else {
        " Dashed: our fit."
    };
    w.add(
        "probability_lambda_minus_lambda_c",
        "Knot probability vs λ − λc (log-log)",
        format!("Favier Fig. 2b inset: the power law is a straight line of slope δ.{whose} {BARS}"),
        drawn,
    )?;
    Ok(())
}

/// The power law A (λ − λc)^δ drawn for one length fit: ours where our λc is constrained,
/// else the paper's (`paper`), with λc and δ as the legend prints them.
struct PowerLaw {
    lc: f64,
    amplitude: f64,
    delta: f64,
    whose: &'static str,
    lc_text: String,
    delta_text: String,
    paper: bool,
}

impl PowerLaw {
    /// `None` when our λc is not constrained and the paper gives none.
    fn chosen(f: &CurveFit) -> Option<Self> {
        let ours = f.outcome.as_ref().ok().filter(|fit| fit.constrains(1));
        // The paper's values as it prints them (2.1, not 2.10).
        let printed = |name: &str, v: f64| {
            f.paper
                .iter()
                .flatten()
                .find(|q| q.parameter == name)
                .map_or_else(|| sig(v), |q| q.printed.to_string())
        };
        let (p, whose, lc_text, delta_text, paper) = match (ours, &f.paper_params) {
            (Some(fit), _) => {
                let p = &fit.params;
                (p, "our", sig(p[1]), sig(p[2]), false)
            }
            (None, Some(p)) => {
                let (lc, d) = (printed("lambda_c", p[1]), printed("delta", p[2]));
                (p, "the paper's", lc, d, true)
            }
            (None, None) => return None,
        };
        Some(PowerLaw {
            lc: p[1],
            amplitude: p[0],
            delta: p[2],
            whose,
            lc_text,
            delta_text,
            paper,
        })
    }

    /// The fit's points at λ − λc > 0 with the law through them (dashed when ours, dotted
    /// when the paper's, the one convention in every panel); `None` without such a point.
    fn curve(&self, points: &[PointStats], f: &CurveFit) -> Option<Curve> {
        let pts: Vec<ErrorPoint> = f
            .members
            .iter()
            .filter_map(|&i| {
                let x = points[i].coordinate("length")? - self.lc;
                (x > 0.0).then(|| error_point(&points[i], x))
            })
            .collect();
        if pts.is_empty() {
            return None;
        }
        let xmax = pts.iter().map(|p| p.x).fold(0.0, f64::max);
        let xmin = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
        let line = (0..=60)
            .map(|k| {
                let x = xmin * (xmax / xmin).powf(k as f64 / 60.0);
                (x, self.amplitude * x.powf(self.delta))
            })
            .collect();
        let whose = self.whose;
        let line_label = format!("A (λ − λc)^δ, {whose} δ = {}", self.delta_text);
        let (fit, fit_label, reference, reference_label) = if self.paper {
            (None, String::new(), Some(line), line_label)
        } else {
            (Some(line), line_label, None, String::new())
        };
        Some(Curve {
            label: format!("{} ({whose} λc = {})", f.curve, self.lc_text),
            points: pts,
            fit,
            fit_label,
            reference,
            reference_label,
        })
    }
}

/// P versus the FTLE when several flows are compared (Favier Fig. 4), from the FTLE cache
/// (`runner ftle`): the report integrates nothing.
fn versus_ftle(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput { input, points, .. } = *f;
    let flows: Vec<&PointStats> = points.iter().filter(|p| p.scene.is_some()).collect();
    let mut distinct: Vec<&str> = flows.iter().map(|p| p.flow.as_str()).collect();
    distinct.sort_unstable();
    distinct.dedup();
    if !(input.sweep_keys.iter().any(|k| k == "flow") || distinct.len() > 1) {
        return Ok(());
    }
    let (curves, missing) = ftle_curves(input, &flows);
    let pts: Vec<ErrorPoint> = curves.iter().flat_map(|c| c.points.clone()).collect();
    let drawn = if pts.iter().any(|p| p.y > 0.0) {
        plots::error_plot(
            &w.path("probability_ftle"),
            "Knot probability vs FTLE",
            "FTLE σ (1/turnover time)",
            "P",
            (Scale::Linear, Scale::Log),
            &curves,
            None,
        )?;
        Ok(())
    } else {
        Err("no knotted sample for any flow".to_string())
    };
    let drawn = match drawn {
        Err(_) if !missing.is_empty() && missing.len() == distinct.len() => Err(format!(
            "no cached FTLE for these flows: run `runner ftle {}` first",
            missing.join(" ")
        )),
        other => other,
    };
    let caption = ftle_caption(input, &missing);
    w.add(
        "probability_ftle",
        "Knot probability vs finite-time Lyapunov exponent",
        caption,
        drawn,
    )?;
    Ok(())
}

/// The points at their flow's cached FTLE, one curve per combination of the other sweep keys,
/// and the flows without a cached FTLE.
fn ftle_curves(input: &ReportInput, flows: &[&PointStats]) -> (Vec<Curve>, Vec<String>) {
    let mut missing: Vec<String> = Vec::new();
    let mut curves: Vec<Curve> = Vec::new();
    for p in flows {
        let Some(row) = input
            .ftle
            .iter()
            .find(|r| r.settings.flow == p.flow)
            .and_then(|r| r.longest())
        else {
            if !missing.contains(&p.flow) {
                missing.push(p.flow.clone());
            }
            continue;
        };
        let ftle = row.mean;
        let label = analysis::curve_label(p, &input.sweep_keys, "flow");
        let label = if label.is_empty() {
            "flows".to_string()
        } else {
            label
        };
        // Each point named by its flow, as in Favier Fig. 4.
        let point = ErrorPoint {
            tag: p.flow.clone(),
            ..error_point(p, ftle)
        };
        match curves.iter_mut().find(|c| c.label == label) {
            Some(c) => c.points.push(point),
            None => curves.push(Curve {
                label,
                points: vec![point],
                fit: None,
                ..Curve::default()
            }),
        }
    }
    (curves, missing)
}

/// The FTLE figure's caption: how the FTLE was measured and the flows left out.
fn ftle_caption(input: &ReportInput, missing: &[String]) -> String {
    let settings = input.ftle.first().map(|r| &r.settings);
    let measured = settings.map_or_else(String::new, |s| {
        format!(
            " FTLE measured here by `runner ftle`: {} tracers, horizon {} turnover times, largest \
             singular value of the deformation gradient (the table below gives the horizon \
             dependence and the chaotic fraction).",
            s.tracers,
            s.horizons.last().copied().unwrap_or(f64::NAN)
        )
    });
    let missing_text = if missing.is_empty() {
        String::new()
    } else {
        format!(
            " Left out for want of a cached FTLE: {} (run `runner ftle {}`).",
            missing.join(", "),
            missing.join(" ")
        )
    };
    format!("Favier Fig. 4. The paper took its FTLE values from Alexakis (2011), which is not available here, so values are not compared, only the ranking (see the FTLE table).{measured}{missing_text} {BARS}")
}

/// The radius of Favier's main text, marked in his Fig. 8.
const PAPER_RADIUS: f64 = 1e-2;

/// What the lines of a probability figure mean, the same in every panel.
const LINES: &str =
    " Dashed: our weighted least-squares fit of the law in the fit table, drawn only \
                     where the fit was made and constrains at least one parameter. Dotted: the \
                     paper's law with its quoted parameters (for λ, A fitted to our points with \
                     its λc and δ held fixed).";

/// The symbol of a swept parameter for axis labels.
pub(super) fn axis_symbol(key: &str) -> String {
    match key {
        "rigidity" => "Γ".into(),
        "length" => "λ".into(),
        "radius" => "r₀".into(),
        "stokes" => "St".into(),
        other => other.into(),
    }
}

/// Sample abscissae across the curve's range (the fitted points and `xs`), on the law's side
/// of λc.
fn law_line(model: FitModel, params: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let lo = match model {
        FitModel::GammaExponential => lo,
        FitModel::LengthPowerLaw => lo.max(params[1] + 1e-3 * (hi - params[1]).abs()),
    };
    (0..=80)
        .map(|k| {
            let x = lo + (hi - lo) * k as f64 / 80.0;
            (x, model.evaluate(params, x))
        })
        .collect()
}

fn span(xs: &[f64]) -> (f64, f64) {
    (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Our fitted law over the fitted range; `None` when the fit was refused or constrains none
/// of its parameters (a curve through unconstrained values would read as a result).
fn fit_line(f: &CurveFit, xs: &[f64]) -> Option<Vec<(f64, f64)>> {
    let fit = f.outcome.as_ref().ok()?;
    if !(0..fit.params.len()).any(|k| fit.constrains(k)) {
        return None;
    }
    let (lo, hi) = span(&fit.x_used);
    let lo = match f.model {
        FitModel::GammaExponential => lo,
        FitModel::LengthPowerLaw => lo.min(span(xs).0),
    };
    Some(law_line(f.model, &fit.params, lo, hi))
}

/// The paper's law over the curve's range.
fn paper_line(f: &CurveFit, xs: &[f64]) -> Option<Vec<(f64, f64)>> {
    let params = f.paper_params.as_ref()?;
    let (lo, hi) = span(xs);
    Some(law_line(f.model, params, lo, hi))
}

fn paper_label(f: &CurveFit) -> String {
    let Some(paper) = &f.paper else {
        return String::new();
    };
    let values: Vec<String> = paper
        .iter()
        .map(|v| {
            let symbol = match v.parameter {
                "alpha" => "α",
                "beta" => "β",
                "lambda_c" => "λc",
                "delta" => "δ",
                other => other,
            };
            format!("{symbol} = {}", v.printed)
        })
        .collect();
    let a = if f.model == FitModel::LengthPowerLaw {
        ", A fitted"
    } else {
        ""
    };
    format!("Favier: {}{a}", values.join(", "))
}
