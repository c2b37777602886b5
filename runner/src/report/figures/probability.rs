//! Knot probability against the swept parameters, the fit insets, and against the FTLE
//! (Favier Figs. 2, 4).

use super::{error_point, FigureInput, FigureWriter, BARS};
use crate::plots::{self, Curve, ErrorPoint, Scale};
use crate::report::analysis::{self, CurveFit, PointStats};
use crate::report::render::sig;
use crate::report::ReportError;
use engine::stats::FitModel;

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput {
        input,
        points,
        fits,
        ..
    } = *f;
    let bars = BARS;
    let numeric_keys: Vec<&String> = input
        .sweep_keys
        .iter()
        // `flow: 111` reads as a number but is a label.
        .filter(|k| k.as_str() != "flow")
        .filter(|k| {
            points
                .iter()
                .any(|p| p.point.get(*k).is_some_and(|v| v.is_number()))
        })
        .collect();

    // Probability versus each numeric sweep key, with the fits along it.
    for key in &numeric_keys {
        let fit_model = [FitModel::GammaExponential, FitModel::LengthPowerLaw]
            .into_iter()
            .find(|m| analysis::abscissa(*m) == key.as_str());
        let curves: Vec<Curve> = analysis::curves_along(points, &input.sweep_keys, key)
            .into_iter()
            .map(|(label, members)| {
                let xs: Vec<f64> = members
                    .iter()
                    .filter_map(|&i| points[i].coordinate(key))
                    .collect();
                let fit = fit_model.and_then(|m| fit_line(fits, m, &label, &xs));
                Curve {
                    label,
                    points: members
                        .iter()
                        .map(|&i| {
                            error_point(&points[i], points[i].coordinate(key).unwrap_or(f64::NAN))
                        })
                        .collect(),
                    fit,
                }
            })
            .collect();
        let log_x = key.as_str() == "rigidity";
        let figure_key = format!("probability_{key}");
        let drawn = if curves.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
            plots::error_plot(
                &w.path(&figure_key),
                &format!("Knot probability vs {key}"),
                key,
                "knot probability",
                (if log_x { Scale::Log } else { Scale::Linear }, Scale::Log),
                &curves,
            )?;
            Ok(())
        } else {
            Err("no knotted sample at any point".to_string())
        };
        let fit_text = if fit_model.is_some() {
            " Dashed: weighted least-squares fit of the law in the fit table."
        } else {
            ""
        };
        w.add(
            &figure_key,
            &format!("Knot probability vs {key}"),
            format!("Log scale. {bars}{fit_text}"),
            drawn,
        )?;

        if key.as_str() == "rigidity" {
            let squared: Vec<Curve> = curves
                .iter()
                .map(|c| Curve {
                    label: c.label.clone(),
                    points: c
                        .points
                        .iter()
                        .map(|p| ErrorPoint {
                            x: p.x * p.x,
                            ..p.clone()
                        })
                        .collect(),
                    fit: c
                        .fit
                        .as_ref()
                        .map(|f| f.iter().map(|&(x, y)| (x * x, y)).collect()),
                })
                .collect();
            let drawn = if squared.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
                plots::error_plot(
                    &w.path("probability_gamma_squared"),
                    "Knot probability vs rigidity squared",
                    "rigidity^2",
                    "knot probability",
                    (Scale::Linear, Scale::Log),
                    &squared,
                )?;
                Ok(())
            } else {
                Err("no knotted sample at any point".to_string())
            };
            w.add(
                "probability_gamma_squared",
                "Knot probability vs Γ² (lin-log)",
                format!("Favier Fig. 2a inset: an exponential in Γ² is a straight line. {bars}"),
                drawn,
            )?;
        }
        if key.as_str() == "length" {
            let mut curves_lc = Vec::new();
            for f in fits.iter().filter(|f| f.model == FitModel::LengthPowerLaw) {
                let Ok(fit) = &f.outcome else { continue };
                let lc = fit.params[1];
                let pts: Vec<ErrorPoint> = f
                    .members
                    .iter()
                    .filter_map(|&i| {
                        let x = points[i].coordinate("length")? - lc;
                        (x > 0.0).then(|| error_point(&points[i], x))
                    })
                    .collect();
                let xmax = pts.iter().map(|p| p.x).fold(0.0, f64::max);
                let xmin = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
                let line = (0..=60)
                    .map(|k| {
                        let x = xmin * (xmax / xmin).powf(k as f64 / 60.0);
                        (x, fit.params[0] * x.powf(fit.params[2]))
                    })
                    .collect();
                curves_lc.push(Curve {
                    label: format!("{} (λc = {})", f.curve, sig(lc)),
                    points: pts,
                    fit: Some(line),
                });
            }
            let drawn = if curves_lc.iter().any(|c| !c.points.is_empty()) {
                plots::error_plot(
                    &w.path("probability_lambda_minus_lambda_c"),
                    "Knot probability vs length above threshold",
                    "lambda - lambda_c",
                    "knot probability",
                    (Scale::Log, Scale::Log),
                    &curves_lc,
                )?;
                Ok(())
            } else {
                Err("no power-law fit succeeded (see the fit table)".to_string())
            };
            w.add(
                "probability_lambda_minus_lambda_c",
                "Knot probability vs λ − λc (log-log)",
                format!(
                    "Favier Fig. 2b inset: the power law is a straight line of slope δ. {bars}"
                ),
                drawn,
            )?;
        }
    }

    // Probability versus FTLE when several flows are compared (Favier Fig. 5).
    let flows: Vec<&PointStats> = points.iter().filter(|p| p.scene.is_some()).collect();
    let mut distinct: Vec<&str> = flows.iter().map(|p| p.flow.as_str()).collect();
    distinct.sort_unstable();
    distinct.dedup();
    if input.sweep_keys.iter().any(|k| k == "flow") || distinct.len() > 1 {
        let mut ftle_of: Vec<(String, f64)> = Vec::new();
        // Flows whose FTLE is Alexakis' (Table I reference) rather than measured here.
        let mut referenced: Vec<String> = Vec::new();
        let mut curves: Vec<Curve> = Vec::new();
        for p in &flows {
            let ftle = match ftle_of.iter().find(|(f, _)| *f == p.flow) {
                Some((_, v)) => *v,
                None => {
                    let reference = engine::flow::TABLE_I
                        .iter()
                        .find(|row| row.label == p.flow)
                        .and_then(|row| row.ftle_reference);
                    let v = match reference {
                        Some(v) => {
                            referenced.push(p.flow.clone());
                            v
                        }
                        None => {
                            let Ok(flow) = p.scene.as_ref().expect("filtered").flow.build() else {
                                continue;
                            };
                            engine::flow::finite_time_lyapunov(
                                flow.as_ref(),
                                FTLE_HORIZON,
                                FTLE_TRACERS,
                                1,
                            )
                            .mean
                        }
                    };
                    ftle_of.push((p.flow.clone(), v));
                    v
                }
            };
            let label = analysis::curve_label(p, &input.sweep_keys, "flow");
            let label = if label.is_empty() {
                "flows".to_string()
            } else {
                label
            };
            match curves.iter_mut().find(|c| c.label == label) {
                Some(c) => c.points.push(error_point(p, ftle)),
                None => curves.push(Curve {
                    label,
                    points: vec![error_point(p, ftle)],
                    fit: None,
                }),
            }
        }
        let pts: Vec<ErrorPoint> = curves.iter().flat_map(|c| c.points.clone()).collect();
        let drawn = if pts.iter().any(|p| p.y > 0.0) {
            plots::error_plot(
                &w.path("probability_ftle"),
                "Knot probability vs FTLE",
                "FTLE (1/turnover time)",
                "knot probability",
                (Scale::Linear, Scale::Log),
                &curves,
            )?;
            Ok(())
        } else {
            Err("no knotted sample for any flow".to_string())
        };
        w.add("probability_ftle", "Knot probability vs finite-time Lyapunov exponent", format!("Favier Fig. 5. FTLE from Alexakis (2011) where Table I has it ({}); otherwise measured here ({FTLE_TRACERS} tracers, horizon {FTLE_HORIZON} turnover times, largest singular value of the deformation gradient; not Alexakis' definition, so compare trends, not values). {bars}", if referenced.is_empty() { "none here".to_string() } else { referenced.join(", ") }), drawn)?;
    }

    Ok(())
}

/// Tracers and horizon for the FTLE of each flow in the report (cheap: well under a second
/// per flow; the horizon is long enough for regular flows to fall well below chaotic ones).
const FTLE_TRACERS: usize = 32;
const FTLE_HORIZON: f64 = 50.0;

/// Points of the fitted curve for `label`, spanning the fitted range.
fn fit_line(
    fits: &[CurveFit],
    model: FitModel,
    label: &str,
    xs: &[f64],
) -> Option<Vec<(f64, f64)>> {
    let f = fits.iter().find(|f| f.model == model && f.curve == label)?;
    let fit = f.outcome.as_ref().ok()?;
    let lo = fit
        .x_used
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(xs.iter().copied().fold(f64::INFINITY, f64::min));
    let hi = fit.x_used.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = match model {
        FitModel::GammaExponential => fit.x_used.iter().copied().fold(f64::INFINITY, f64::min),
        FitModel::LengthPowerLaw => lo.max(fit.params[1]),
    };
    Some(
        (0..=80)
            .map(|k| {
                let x = lo + (hi - lo) * k as f64 / 80.0;
                (x, model.evaluate(&fit.params, x))
            })
            .collect(),
    )
}
