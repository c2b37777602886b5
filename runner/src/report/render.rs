//! Rendering: number formatting for tables, the tera template, and the files written.

use super::data::ReportData;
use super::ReportError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::format::sig;

/// Tera filter `sig`: a number (or null, for a missing value) with [`sig`]'s formatting.
fn sig_filter(value: &tera::Value, _: &HashMap<String, tera::Value>) -> tera::Result<tera::Value> {
    Ok(tera::Value::String(match value {
        tera::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), sig),
        tera::Value::Null => "—".into(),
        tera::Value::Array(items) => {
            let parts: Vec<String> = items
                .iter()
                .map(|v| v.as_f64().map_or_else(|| "—".into(), sig))
                .collect();
            format!("[{}]", parts.join(", "))
        }
        other => other
            .as_str()
            .map_or_else(|| other.to_string(), str::to_string),
    }))
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut source = e.source();
    while let Some(inner) = source {
        s.push_str(": ");
        s.push_str(&inner.to_string());
        source = inner.source();
    }
    s
}

/// Writes `summary.json` (the typed report data) in `figure_dir` and the Markdown from the
/// template; returns the Markdown path.
pub fn write(
    data: &ReportData,
    template_path: &Path,
    template_name: &str,
    figure_dir: &Path,
    markdown: PathBuf,
) -> Result<PathBuf, ReportError> {
    let template_text = std::fs::read_to_string(template_path)
        .map_err(|e| ReportError::Io(template_path.to_path_buf(), e))?;
    let summary_path = figure_dir.join("summary.json");
    let summary = serde_json::to_string_pretty(data).expect("the report data are plain data");
    std::fs::write(&summary_path, summary + "\n")
        .map_err(|e| ReportError::Io(summary_path.clone(), e))?;

    let mut tera = tera::Tera::default();
    tera.register_filter("sig", sig_filter);
    tera.add_raw_template(template_name, &template_text)
        .map_err(|e| ReportError::Template(template_path.display().to_string(), error_chain(&e)))?;
    let mut ctx = tera::Context::from_serialize(data)
        .map_err(|e| ReportError::Template(template_name.to_string(), error_chain(&e)))?;
    // The figure folder's name (the report's file stem), which the summary does not hold.
    let stem = figure_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned());
    ctx.insert("stem", &stem.unwrap_or_default());
    let text = tera
        .render(template_name, &ctx)
        .map_err(|e| ReportError::Template(template_path.display().to_string(), error_chain(&e)))?;
    std::fs::write(&markdown, text).map_err(|e| ReportError::Io(markdown.clone(), e))?;
    Ok(markdown)
}
