//! Human-readable numbers, durations, byte counts and flow names, shared by every layer: the
//! tables, `summary.json` labels and figures, the plan's estimates and the progress line. A
//! neutral module (it imports nothing of the runner), so that formatting never makes one layer
//! depend on another; no templating or plotting here, so that it builds without `reports`.

use engine::flow::{FlowSpec, TABLE_I};

/// Significant-figure formatting for tables (`—` for missing values).
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

pub fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), sig)
}

/// Compact number for tick labels.
pub fn short_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{v:.1e}");
        s.replace(".0e", "e")
    }
}

/// Human-readable duration.
pub fn format_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86400.0)
    }
}

/// Human-readable byte count.
pub fn format_bytes(b: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = b;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    format!("{v:.1} {}", UNITS[u])
}

/// Table I label of a flow (coefficients compared after normalisation), else a description.
pub fn flow_label(flow: &FlowSpec) -> String {
    match flow.normalised() {
        Ok(FlowSpec::Abc(c)) => TABLE_I
            .iter()
            .find(|row| {
                let FlowSpec::Abc(d) = FlowSpec::Abc(row.abc())
                    .normalised()
                    .unwrap_or(FlowSpec::None)
                else {
                    return false;
                };
                (0..3).all(|k| (c[k] - d[k]).abs() < 2e-3)
            })
            .map_or_else(
                || format!("ABC({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]),
                |row| row.label.to_string(),
            ),
        Ok(FlowSpec::None) => "none".into(),
        Ok(FlowSpec::Uniform(_)) => "uniform".into(),
        Ok(FlowSpec::Linear(_)) => "linear".into(),
        Err(_) => "invalid".into(),
    }
}
