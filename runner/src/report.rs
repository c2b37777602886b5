//! Reports (issue 4): Markdown from tera templates plus SVG figures, rendered from cached
//! records alone (no simulation). [`render_report`] writes `<out>/<name>.md`, the figures in
//! `<out>/<name>/`, and `<out>/<name>/summary.json` with every number of the tables.

//!
//! Layers: [`analysis`] turns records into per-point statistics and fits; [`data`] holds the
//! typed report data (what `summary.json` serialises); [`figures`] draws one family of figures
//! per module; [`render`](mod@render) formats numbers and fills the template.

pub mod analysis;
pub mod data;
pub mod favier;
#[cfg(feature = "reports")]
pub mod figures;
pub mod health;
#[cfg(feature = "reports")]
pub mod render;

#[cfg(feature = "reports")]
use engine::stats::FitGuard;
#[cfg(feature = "reports")]
use std::path::Path;
use std::path::PathBuf;

/// The manifest's `report:` block (defined with the other settings, so that the manifest
/// layer need not depend on this one).
pub use crate::settings::ReportSettings;

/// Unknotting number of a prime knot by name without chirality (`3_1` → 1); `None` if unknown.
pub type UnknottingLookup = fn(&str) -> Option<u32>;

/// Everything a report needs (gathered below this layer, from the plan, the cache and
/// compact results).
pub use crate::gather::ReportInput;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("template {0}: {1}")]
    Template(String, String),
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[cfg(feature = "reports")]
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
    #[error("report.fits: unknown fit `{0}`: expected gamma_exponential or length_power_law")]
    UnknownFit(String),
}

/// Default template name.
pub const DEFAULT_TEMPLATE: &str = "default.md.tera";

#[cfg(feature = "reports")]
/// Renders `<out_dir>/<name>.md` and its SVG figures (in `<out_dir>/<name>/`); returns the
/// Markdown path. Without a knot table: unknotting numbers are left out (see
/// [`render_report_with`]).
pub fn render_report(
    input: &ReportInput,
    template_dir: &Path,
    out_dir: &Path,
) -> Result<PathBuf, ReportError> {
    render_report_with(input, template_dir, out_dir, None)
}

#[cfg(feature = "reports")]
/// [`render_report`] with unknotting numbers from `unknotting` (the knot table's lookup, e.g.
/// `|name| table.unknotting(&name.parse().ok()?)?.exact()` with `table` the engine's knot table).
pub fn render_report_with(
    input: &ReportInput,
    template_dir: &Path,
    out_dir: &Path,
    unknotting: Option<UnknottingLookup>,
) -> Result<PathBuf, ReportError> {
    // Only the conformations that compact results keep, so that a report from the cache and
    // one from the committed compact results are the same bytes.
    let mut retained = input.clone();
    analysis::retain_snapshots(&mut retained.records);
    let input = &retained;
    let template_name = input
        .settings
        .template
        .clone()
        .unwrap_or_else(|| DEFAULT_TEMPLATE.to_string());
    let template_path = template_dir.join(&template_name);
    if !template_path.is_file() {
        return Err(ReportError::Io(
            template_path.clone(),
            std::io::Error::new(std::io::ErrorKind::NotFound, "template not found"),
        ));
    }
    let (models, unknown) = analysis::fits_to_make(&input.settings.fits, &input.sweep_keys);
    if let Some(name) = unknown.into_iter().next() {
        return Err(ReportError::UnknownFit(name));
    }

    let stem = input.file_stem();
    let figure_dir = out_dir.join(stem);
    std::fs::create_dir_all(&figure_dir).map_err(|e| ReportError::Io(figure_dir.clone(), e))?;

    let points = analysis::group_points(&input.records, &input.sweep_keys);
    let fits = analysis::fit_curves(
        &points,
        &input.sweep_keys,
        &models,
        &input.settings.fit_range,
        &FitGuard::default(),
    );
    let pooled = data::pooled_types(&points);
    let lookup = |name: &str| unknotting.and_then(|f| f(name));
    let within = pooled.within_crossing(&lookup);
    let type_point = data::knot_type_point(&points, &input.sweep_keys);
    let figure_types = type_point.map(|i| points[i].types.within_crossing(&lookup));
    let mut report = data::build(
        input,
        &points,
        &fits,
        &within,
        type_point.zip(figure_types.as_deref()),
    );

    let mut writer = figures::FigureWriter::new(&figure_dir, stem);
    figures::draw_all(
        &mut writer,
        &figures::FigureInput {
            input,
            unknotting,
            points: &points,
            fits: &fits,
            type_point: type_point.zip(figure_types.as_deref()),
        },
    )?;
    report.figures = writer.figures;
    render::write(
        &report,
        &template_path,
        &template_name,
        &figure_dir,
        out_dir.join(format!("{stem}.md")),
    )
}

#[cfg(feature = "reports")]
/// Renders a report into `reports_dir`, with unknotting numbers from the knot table.
pub fn render(
    input: &ReportInput,
    templates: &Path,
    reports_dir: &Path,
) -> Result<PathBuf, ReportError> {
    render_report_with(input, templates, reports_dir, Some(unknotting_number))
}

/// Unknotting number of a prime knot name as the analyser prints it (`3_1`, `+5_2`, `-7_4`),
/// from the KnotInfo table; `None` for composites and for knots whose number is only bounded.
pub fn unknotting_number(name: &str) -> Option<u32> {
    let t = engine::knot::table::table();
    t.unknotting(&name.parse().ok()?)?.exact()
}
