//! Reports (issue 4): Markdown from tera templates plus SVG figures, rendered from cached
//! records alone. PLACEHOLDER: the types below are the interface the runner codes against.

use crate::record::RealizationRecord;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest's `report:` block.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// Template file name in `templates/` (default `default.md.tera`).
    pub template: Option<String>,
    /// Fits to compute, e.g. `[gamma_exponential, length_power_law]`.
    #[serde(default)]
    pub fits: Vec<String>,
}

/// Everything a report needs; built by the runner from the manifest and the cache.
#[derive(Clone, Debug)]
pub struct ReportInput {
    pub name: String,
    pub title: String,
    pub description: String,
    pub profile: String,
    /// The manifest as written (YAML text).
    pub manifest_text: String,
    pub engine_version: String,
    /// Names of the swept parameters, in manifest order.
    pub sweep_keys: Vec<String>,
    pub duration: f64,
    pub transient: f64,
    pub samples_per_time: f64,
    pub settings: ReportSettings,
    /// Every realization of the plan found in the cache (missing ones are simply absent).
    pub records: Vec<RealizationRecord>,
    /// Realizations planned in total (to say how many are missing).
    pub planned: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("template {0}: {1}")]
    Template(String, String),
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
}

/// Renders `<out_dir>/<name>.md` and its SVG figures (in `<out_dir>/<name>/`); returns the
/// Markdown path.
pub fn render_report(
    input: &ReportInput,
    template_dir: &Path,
    out_dir: &Path,
) -> Result<PathBuf, ReportError> {
    let _ = template_dir;
    let path = out_dir.join(format!("{}.md", input.name));
    std::fs::create_dir_all(out_dir).map_err(|e| ReportError::Io(out_dir.to_path_buf(), e))?;
    std::fs::write(
        &path,
        format!("# {}\n\n(report placeholder)\n", input.title),
    )
    .map_err(|e| ReportError::Io(path.clone(), e))?;
    Ok(path)
}
