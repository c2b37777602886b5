//! Reports render from hand-built records alone (no simulation), contain every table and
//! figure of the template, and every SVG is well-formed XML. roxmltree (dev-only) is a small,
//! dependency-free XML parser: it checks well-formedness strictly, which a regex could not.

use engine::fiber::{Diagnostics, Initial, Numerics, Physics, SceneSpec};
use engine::flow::FlowSpec;
use engine::stats::KnotSeries;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runner::record::{Outcome, RealizationRecord, Snapshot};
use runner::report::{render_report, render_report_with, ReportInput, ReportSettings};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

/// Renders with the test's unknotting table.
pub(crate) fn render(
    input: &ReportInput,
    templates: &Path,
    out: &Path,
) -> Result<PathBuf, runner::report::ReportError> {
    render_report_with(input, templates, out, Some(unknotting))
}

pub(crate) fn templates() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../templates")
}

fn unknotting(name: &str) -> Option<u32> {
    match name {
        "3_1" | "4_1" | "5_2" => Some(1),
        "5_1" => Some(2),
        _ => None,
    }
}

fn scene(flow: &str, rigidity: f64, length: f64, contact: bool) -> SceneSpec {
    SceneSpec {
        flow: FlowSpec::from_label(flow).unwrap().normalised().unwrap(),
        physics: Physics {
            rigidity,
            length,
            contact_force: contact.then_some(1e3),
            ..Physics::default()
        },
        numerics: Numerics {
            points: 128,
            ..Numerics::default()
        },
        initial: Initial::RandomStraight,
    }
}

/// A record whose knotted indicator is a telegraph process with stationary fraction `p`.
fn record(
    rng: &mut ChaCha8Rng,
    point: Map<String, Value>,
    spec: &SceneSpec,
    realization: usize,
    samples: usize,
    p: f64,
) -> RealizationRecord {
    let names = ["3_1", "-3_1", "+3_1", "4_1", "5_1", "5_2", "3_1#4_1"];
    let n = spec.numerics.points as i64;
    let mut series = KnotSeries::new();
    let mut state = rng.gen::<f64>() < p;
    let mut name = names[0];
    let rate = 0.2;
    for i in 0..samples {
        let flip = if state { (1.0 - p) * rate } else { p * rate };
        if rng.gen::<f64>() < flip {
            state = !state;
            name = names[rng.gen_range(0..names.len())];
        }
        let t = 5.0 + i as f64 * 0.25;
        if state {
            let start = rng.gen_range(0..n / 2);
            let end = start + rng.gen_range(10..n / 2);
            series.push(
                t,
                &name.parse().unwrap(),
                Some((
                    start as usize,
                    end as usize,
                    (end - start) as f64 * spec.physics.length / (n - 1) as f64,
                )),
            );
        } else {
            series.push(t, &engine::knot::KnotName::Unknot, None);
        }
    }
    let helix: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let s = i as f64 / 10.0;
            [s.cos() * (1.0 + 0.1 * s), s.sin(), 0.05 * s]
        })
        .collect();
    RealizationRecord {
        key: format!("{:064x}", rng.gen::<u128>()),
        engine_version: engine::NUMERICS_VERSION.into(),
        settings: runner::settings::TaskSettings {
            analysis: runner::settings::AnalysisSettings {
                knot: engine::knot::KnotOptions::default(),
                snapshots: 6,
                knots: true,
                transition_interval: None,
            },
            engine: engine::NUMERICS_VERSION.into(),
            realization,
            run: runner::settings::RunIdentity {
                duration: None,
                transient: None,
                samples_per_time: 4.0,
            },
            scene: spec.clone(),
        },
        point,
        realization,
        seed: realization as u64,
        duration: Some(10005.0),
        outcome: if realization == 5 {
            Outcome::Failed {
                error: "numerical instability at t = 9: test".into(),
                time: Some(9.0),
                recoveries: Vec::new(),
            }
        } else {
            Outcome::Completed
        },
        computed: Some(runner::provenance::Computed {
            commit: "0123456789abcdef0123456789abcdef01234567".into(),
            tree: runner::provenance::Tree::Clean,
            started: runner::provenance::format_utc(1_797_000_000 + 60 * realization as i64),
            finished: runner::provenance::format_utc(1_797_000_100 + 60 * realization as i64),
            cpu_seconds: None,
        }),
        wall_seconds: 12.5,
        steps: 1000,
        diagnostics: Diagnostics::default(),
        series,
        snapshots: vec![
            Snapshot {
                time: 7.0,
                knot: Some("3_1".parse().unwrap()),
                start: 10,
                end: 60,
                positions: helix.clone(),
            },
            Snapshot {
                time: 8.0,
                knot: Some("0_1".parse().unwrap()),
                start: -1,
                end: -1,
                positions: helix,
            },
        ],
        transition: Vec::new(),
        knot_limits: Vec::new(),
    }
}

fn input(
    name: &str,
    sweep_keys: &[&str],
    records: Vec<RealizationRecord>,
    fits: &[&str],
) -> ReportInput {
    ReportInput {
        name: name.into(),
        stem: None,
        title: format!("Test report {name}"),
        description: "Hand-built records with a known knot probability.".into(),
        profile: "test".into(),
        manifest_text: "name: test\nsweep: {rigidity: [1e-3, 2e-3]}\n".into(),
        engine_version: engine::NUMERICS_VERSION.into(),
        runner_engine_version: None,
        sweep_keys: sweep_keys.iter().map(|s| s.to_string()).collect(),
        duration: 10005.0,
        transient: 5.0,
        transient_law: None,
        samples_per_time: 4.0,
        settings: ReportSettings {
            template: None,
            fits: fits.iter().map(|s| s.to_string()).collect(),
            fit_range: Default::default(),
            panels: Vec::new(),
        },
        planned: records.len() + 2,
        records,
        ftle: Vec::new(),
        targets: Vec::new(),
        elsewhere: Vec::new(),
    }
}

/// FTLE of `flows` from a small computation through a temporary cache.
fn tiny_ftle(flows: &[&str]) -> Vec<runner::ftle::FtleResult> {
    let cache = tempfile::tempdir().unwrap();
    flows
        .iter()
        .map(|f| {
            let settings = runner::ftle::FtleSettings {
                horizons: vec![5.0, 10.0],
                tracers: 8,
                ..runner::ftle::FtleSettings::default_for(f).unwrap()
            };
            runner::ftle::compute(cache.path(), &settings).unwrap()
        })
        .collect()
}

pub(crate) fn gamma_sweep() -> ReportInput {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut records = Vec::new();
    for (flow, alpha, beta) in [("L7", 2.6e-2, 9.6e4), ("L11", 1.4e-2, 2.4e4)] {
        for rigidity in [5e-4, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3] {
            let spec = scene(flow, rigidity, 4.0, true);
            let p = alpha * (-beta * rigidity * rigidity).exp();
            for r in 0..6 {
                let point: Map<String, Value> = [
                    ("flow".to_string(), json!(flow)),
                    ("rigidity".to_string(), json!(rigidity)),
                ]
                .into_iter()
                .collect();
                records.push(record(&mut rng, point, &spec, r, 20_000, p));
            }
        }
    }
    ReportInput {
        ftle: tiny_ftle(&["L7", "L11"]),
        ..input(
            "gamma",
            &["flow", "rigidity"],
            records,
            &["gamma_exponential"],
        )
    }
}

/// Every `![..](file)` link of the Markdown.
fn image_links(md: &str) -> Vec<String> {
    md.match_indices("](")
        .filter_map(|(i, _)| {
            let rest = &md[i + 2..];
            let end = rest.find(')')?;
            let link = &rest[..end];
            link.ends_with(".svg").then(|| link.to_string())
        })
        .collect()
}

fn check_figures(md: &str, out: &Path, expected: &[&str]) {
    let links = image_links(md);
    for key in expected {
        assert!(
            links.iter().any(|l| l.ends_with(&format!("/{key}.svg"))),
            "figure {key} missing from the report: {links:?}"
        );
    }
    for link in &links {
        let path = out.join(link);
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(
            doc.descendants().any(|n| n.has_tag_name("text")),
            "{} has no text",
            path.display()
        );
    }
}

/// `report.fit_range` fits a stretch of the abscissa: the points outside it are left out of
/// the fit (the Points column counts the fitted ones) and the text names the stretch; a
/// stretch without two points refuses the fit, saying so.
#[test]
fn a_fit_range_leaves_the_points_outside_it_out_of_the_fit() {
    let dir = tempfile::tempdir().unwrap();
    let l7_row = |range: Option<[f64; 2]>| {
        let mut input = gamma_sweep();
        input.settings.fit_range = range
            .map(|r| [("rigidity".to_string(), r)].into_iter().collect())
            .unwrap_or_default();
        let md =
            std::fs::read_to_string(render(&input, &templates(), dir.path()).unwrap()).unwrap();
        let row = md
            .lines()
            .find(|l| l.starts_with("| flow = L7 | P = α exp(−β Γ²) |"))
            .unwrap()
            .to_string();
        (md, row)
    };
    let (md, row) = l7_row(None);
    assert!(
        md.contains("A law is\nfitted to all its points. Intervals"),
        "{md}"
    );
    assert!(row.ends_with("| 6 |"), "{row}");
    // The sweep's Γ run from 5e-4 to 5e-3: the range drops the first.
    let (md, row) = l7_row(Some([1e-3, 1e-2]));
    assert!(
        md.contains("abscissa: rigidity from 0.001 to 0.01 (the points outside"),
        "{md}"
    );
    assert!(row.ends_with("| 5 |"), "{row}");
    let (_, row) = l7_row(Some([6e-3, 1e-2]));
    assert!(
        row.contains(
            "**Refused, too thin: 0 point(s) with rigidity in report.fit_range [0.006, 0.01]"
        ),
        "{row}"
    );
}

#[test]
fn gamma_sweep_report_has_every_table_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let input = gamma_sweep();
    if let Ok(keep) = std::env::var("KNOTFLOW_KEEP_REPORT") {
        render(&input, &templates(), Path::new(&keep)).unwrap();
    }
    let md_path = render(&input, &templates(), dir.path()).unwrap();
    let md = std::fs::read_to_string(&md_path).unwrap();
    for heading in [
        "## What was run",
        "## Knot probability",
        "## Fits",
        "## Knot types",
        "## Knot lifetimes and sizes",
        "## Figures",
    ] {
        assert!(md.contains(heading), "missing {heading}");
    }
    for header in [
        "| Point | Flow | N | Realizations |",
        "| Curve | Law | Parameter |",
        "| Point | Knotted samples |",
        "| Knot | Crossings |",
        "| Point | Knot events |",
        "| Point | Located knotted samples |",
    ] {
        assert!(md.contains(header), "missing table {header}");
    }
    // Both error bars, per point: 12 points.
    let rows = md.lines().filter(|l| l.starts_with("| flow = ")).count();
    assert!(rows >= 12, "{rows} point rows");
    assert!(md.contains(engine::NUMERICS_VERSION) && md.contains(&input.records[0].key));
    assert!(md.contains("2 missing from the cache") && md.contains("numerical instability"));
    // Fitted parameters next to the paper's (β = 9.6e4 for L7 prints as 96000).
    assert!(
        md.contains("| flow = L7 | P = α exp(−β Γ²) | beta |"),
        "{md}"
    );
    // The paper's values as its caption prints them, each with a verdict.
    assert!(md.contains("9.6×10⁴") && md.contains("2.4×10⁴"), "{md}");
    let beta_row = md
        .lines()
        .find(|l| l.starts_with("| flow = L7 | P = α exp(−β Γ²) | beta |"))
        .unwrap();
    assert!(beta_row.contains("**consistent**"), "{beta_row}");
    // The synthetic α is ten times the paper's: the verdict must say so.
    let alpha_row = md
        .lines()
        .find(|l| l.starts_with("| flow = L7 | P = α exp(−β Γ²) | alpha |"))
        .unwrap();
    assert!(alpha_row.contains("**inconsistent**"), "{alpha_row}");
    assert!(
        !md.contains("too thin"),
        "the synthetic data are rich enough to fit"
    );
    assert!(md.contains("3_1#4_1") || md.contains("composite"));
    check_figures(
        &md,
        dir.path(),
        &[
            "probability_rigidity",
            "probability_gamma_squared",
            "probability_ftle",
            "knot_crossing",
            "knot_types",
            "knot_unknotting",
            "knot_lifetimes",
            "knot_sizes",
            "kymograph",
            "conformations",
        ],
    );
    assert!(!md.contains("Not drawn"), "every figure has data here");
    // Provenance from the records: the numerics, the seed rule, how to render again.
    assert!(
        md.contains("dt = 0.00200 (requested") && md.contains("BDF order"),
        "{md}"
    );
    assert!(md.contains(
        "`cargo run --release --bin runner -- report experiments/gamma.yaml --profile test`"
    ));
    assert!(md.contains("first 8 bytes (big-endian u64) of its cache key"));
    // Every drawn figure has its data as CSV beside it, with numbers numpy can read.
    let csv = std::fs::read_to_string(dir.path().join("gamma/probability_rigidity.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "series,kind,Γ,P,binomial_error,low_95,high_95,upper_bound_95"
    );
    let first: Vec<&str> = lines
        .next()
        .unwrap()
        .split("\",")
        .nth(2)
        .unwrap()
        .split(',')
        .collect();
    assert!(
        first[1].parse::<f64>().is_ok() && first[2].parse::<f64>().is_ok(),
        "{first:?}"
    );
    assert!(md.contains("Data: [`gamma/knot_types.csv`](gamma/knot_types.csv)"));
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("gamma/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["probability_rows"].as_array().unwrap().len(), 12);
}

#[test]
fn fitted_beta_of_synthetic_sweep_brackets_the_generating_value() {
    let dir = tempfile::tempdir().unwrap();
    render(&gamma_sweep(), &templates(), dir.path()).unwrap();
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("gamma/summary.json")).unwrap(),
    )
    .unwrap();
    let row = summary["fit_rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["curve"] == "flow = L7" && r["parameter"] == "beta")
        .unwrap()
        .clone();
    // Typed numbers, loadable as data (not strings).
    let interval: Vec<f64> = row["interval_95"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect();
    assert!(row["value"].is_f64() && row["points"].is_u64(), "{row}");
    let p = &summary["probability_rows"][0];
    assert!(p["p"].is_f64() && p["binomial"].is_f64(), "{p}");
    assert!(interval[0] <= 9.6e4 && 9.6e4 <= interval[1], "{row}");
}

#[test]
fn length_sweep_report_fits_the_power_law_and_draws_the_inset() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut records = Vec::new();
    for length in [2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0] {
        let spec = scene("L7", 1e-3, length, true);
        // Five times the paper's scale of P, so that 6 × 20 000 samples constrain λc.
        let p: f64 = if length > 2.1 {
            3e-4 * (length - 2.1f64).powf(2.9)
        } else {
            0.0
        };
        for r in 0..6 {
            let point: Map<String, Value> = [("length".to_string(), json!(length))]
                .into_iter()
                .collect();
            records.push(record(&mut rng, point, &spec, r, 20_000, p));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let input = input("length", &["length"], records, &[]);
    if let Ok(keep) = std::env::var("KNOTFLOW_KEEP_REPORT") {
        render(&input, &templates(), Path::new(&keep)).unwrap();
    }
    let md = std::fs::read_to_string(render(&input, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("| flow = L7 | P = A (λ − λc)^δ | lambda_c |"),
        "{md}"
    );
    // Fig. 3c is at the paper's λ = 10, not pooled over the sweep.
    assert!(
        md.contains("Favier Fig. 3c, at length = 10, the λ nearest the paper's 10."),
        "{md}"
    );
    // As the caption prints them (not "2.10"), with the text's digits named.
    let row = |p: &str| {
        md.lines()
            .find(|l| l.starts_with(&format!("| flow = L7 | P = A (λ − λc)^δ | {p} |")))
            .unwrap_or_else(|| panic!("no {p} row in {md}"))
            .to_string()
    };
    assert!(
        row("lambda_c").contains("| 2.1 | **consistent** |"),
        "{}",
        row("lambda_c")
    );
    assert!(
        row("delta").contains("| 2.9 | **consistent** |"),
        "{}",
        row("delta")
    );
    assert!(row("A").contains("not quoted;"), "{}", row("A"));
    assert!(md.contains("the text of Sec. III C gives 2.07; 2.1 is compared"));
    check_figures(
        &md,
        dir.path(),
        &[
            "probability_length",
            "probability_lambda_minus_lambda_c",
            "knot_crossing",
            "kymograph",
        ],
    );
    let inset = md
        .split("### Knot probability vs λ − λc")
        .nth(1)
        .unwrap()
        .split("###")
        .next()
        .unwrap();
    assert!(!inset.contains("Not drawn"), "{inset}");
}

#[test]
fn thin_statistics_say_so_and_every_figure_still_exists() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut records = Vec::new();
    for (i, rigidity) in [1e-3, 2e-3, 3e-3].into_iter().enumerate() {
        let spec = scene("L7", rigidity, 4.0, true);
        let point: Map<String, Value> = [("rigidity".to_string(), json!(rigidity))]
            .into_iter()
            .collect();
        // One knotted point only.
        records.push(record(
            &mut rng,
            point,
            &spec,
            0,
            400,
            if i == 0 { 0.05 } else { 0.0 },
        ));
    }
    let dir = tempfile::tempdir().unwrap();
    let md = std::fs::read_to_string(
        render(
            &input("thin", &["rigidity"], records, &["gamma_exponential"]),
            &templates(),
            dir.path(),
        )
        .unwrap(),
    )
    .unwrap();
    assert!(md.contains("**Refused, too thin:"), "{md}");
    check_figures(&md, dir.path(), &["probability_rigidity", "knot_lifetimes"]);

    // No records at all: still a report, every figure says why it is empty (in words: no
    // placeholder figure is written).
    let empty = input("empty", &["rigidity"], Vec::new(), &[]);
    let md = std::fs::read_to_string(render(&empty, &templates(), dir.path()).unwrap()).unwrap();
    assert!(md.contains("Realizations found / planned | 0 / 2"));
    assert!(md.contains("Not drawn"));
    assert!(image_links(&md).is_empty(), "{md}");
    for key in ["knot_types", "kymograph", "conformations"] {
        assert!(
            !dir.path().join(format!("empty/{key}.svg")).exists(),
            "{key}"
        );
    }
}

#[test]
fn reports_are_reproducible_and_bad_settings_are_named() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let input = gamma_sweep();
    let ma = std::fs::read(render(&input, &templates(), a.path()).unwrap()).unwrap();
    let mb = std::fs::read(render(&input, &templates(), b.path()).unwrap()).unwrap();
    assert_eq!(ma, mb);
    for f in ["probability_rigidity.svg", "kymograph.svg", "summary.json"] {
        assert_eq!(
            std::fs::read(a.path().join("gamma").join(f)).unwrap(),
            std::fs::read(b.path().join("gamma").join(f)).unwrap(),
            "{f}"
        );
    }
    let mut bad = input.clone();
    bad.settings.fits = vec!["cubic".into()];
    let e = render(&bad, &templates(), a.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("report.fits") && e.contains("cubic"), "{e}");
    bad.settings.fits.clear();
    bad.settings.template = Some("missing.md.tera".into());
    let e = render(&bad, &templates(), a.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.md.tera"), "{e}");
}

#[test]
fn flow_sweep_compares_flows_by_ftle_and_reads_numeric_labels() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut records = Vec::new();
    // YAML reads `flow: 111` as a number: it is still a label, not a numeric axis.
    for (flow, value, p) in [
        ("111", json!(111), 0.002),
        ("L7", json!("L7"), 0.01),
        ("RF", json!("RF"), 0.004),
    ] {
        let spec = scene(flow, 2e-3, 4.0, true);
        for r in 0..3 {
            let point: Map<String, Value> =
                [("flow".to_string(), value.clone())].into_iter().collect();
            records.push(record(&mut rng, point, &spec, r, 4000, p));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    // Without cached FTLE the figure is not drawn, and says which command fills the cache.
    let mut flows = input("flows", &["flow"], records, &[]);
    let md = std::fs::read_to_string(render(&flows, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("no cached FTLE for these flows: run `runner ftle"),
        "{md}"
    );
    // A small FTLE computation through the cache (the report itself integrates nothing).
    let cache = tempfile::tempdir().unwrap();
    for f in ["111", "L7", "RF"] {
        let settings = runner::ftle::FtleSettings {
            horizons: vec![5.0, 10.0],
            tracers: 8,
            ..runner::ftle::FtleSettings::default_for(f).unwrap()
        };
        let computed = runner::ftle::compute(cache.path(), &settings).unwrap();
        assert_eq!(
            runner::ftle::load(cache.path(), &settings),
            Some(computed.clone())
        );
        flows.ftle.push(computed);
    }
    let md = std::fs::read_to_string(render(&flows, &templates(), dir.path()).unwrap()).unwrap();
    assert!(md.contains("## Finite-time Lyapunov exponents") && md.contains("| RF | 8 | 10 |"));
    assert!(md.contains("RF zero (paper)"), "{md}");
    assert!(!md.contains("probability_flow.svg"));
    assert!(md.contains("| flow = 111 | 111 |"), "{md}");
    assert!(md.contains("No fit was asked for"));
    check_figures(&md, dir.path(), &["probability_ftle", "knot_types"]);
    let ftle = std::fs::read_to_string(dir.path().join("flows/probability_ftle.svg")).unwrap();
    assert_eq!(
        ftle.matches("<circle").count(),
        3 + 1,
        "three flows and one legend marker"
    );
}

#[test]
fn without_a_knot_table_unknotting_numbers_are_left_out_and_said_so() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let spec = scene("L7", 1e-3, 4.0, true);
    let point: Map<String, Value> = [("rigidity".to_string(), json!(1e-3))]
        .into_iter()
        .collect();
    let records = (0..3)
        .map(|r| record(&mut rng, point.clone(), &spec, r, 3000, 0.05))
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let md = std::fs::read_to_string(
        render_report(
            &input("plain", &["rigidity"], records, &[]),
            &templates(),
            dir.path(),
        )
        .unwrap(),
    )
    .unwrap();
    assert!(md.contains("No unknotting-number table was given to the report."));
    assert!(
        md.contains("| 3_1 | 3 |") && md.contains("| ? |"),
        "unknown unknotting numbers show as ?"
    );
    check_figures(&md, dir.path(), &["knot_types"]);
    // Without the table the inset is not drawn, and its caption says why (no placeholder).
    assert!(!image_links(&md)
        .iter()
        .any(|l| l.ends_with("/knot_unknotting.svg")));
    assert!(md.contains("**Not drawn: no unknotting-number table was given to the report.**"));
}

/// Issue 9: the quickstart's three lengths were fitted with three parameters and the result
/// printed beside the paper's numbers.
#[test]
fn regression_issue_9_three_lengths_are_refused_and_axes_carry_symbols() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut records = Vec::new();
    for length in [4.0, 5.0, 6.0] {
        let spec = scene("L7", 1e-3, length, true);
        let p = 6e-5 * (length - 2.1f64).powf(2.9);
        for r in 0..4 {
            let point: Map<String, Value> = [("length".to_string(), json!(length))]
                .into_iter()
                .collect();
            records.push(record(&mut rng, point, &spec, r, 20_000, p));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let input = input("three", &["length"], records, &["length_power_law"]);
    let md = std::fs::read_to_string(render(&input, &templates(), dir.path()).unwrap()).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| flow = L7 | P = A (λ − λc)^δ |"))
        .unwrap();
    assert!(
        row.contains("**Refused, too thin: 3 point(s) with knots, at least 5 needed.**"),
        "{row}"
    );
    assert!(row.contains("λc = 2.1, δ = 2.9") && row.contains("not compared"));
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("three/summary.json")).unwrap(),
    )
    .unwrap();
    let fit = &summary["fit_rows"][0];
    assert!(
        fit["value"].is_null() && fit["constrained"] == false,
        "{fit}"
    );
    // Axis labels are symbols, and log axes are labelled by decade only.
    let svg = std::fs::read_to_string(dir.path().join("three/probability_length.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    assert!(texts.contains(&"λ") && texts.contains(&"P"), "{texts:?}");
    assert!(
        texts.iter().any(|t| t.starts_with("10⁻")),
        "decade ticks on the log axis: {texts:?}"
    );
    assert!(!texts.iter().any(|t| t.contains("e-")), "{texts:?}");
    // The paper's law is drawn (A fitted at its λc, δ) and explained in the legend.
    assert!(
        texts
            .iter()
            .any(|t| t.contains("Favier: λc = 2.1, δ = 2.9, A fitted")),
        "{texts:?}"
    );
    // The λ − λc panel uses the paper's λc and δ (ours are unconstrained) as it prints them.
    let svg = std::fs::read_to_string(
        dir.path()
            .join("three/probability_lambda_minus_lambda_c.svg"),
    )
    .unwrap();
    assert!(
        svg.contains("the paper&apos;s λc = 2.1)") && svg.contains("the paper&apos;s δ = 2.9"),
        "{svg}"
    );
    assert!(!svg.contains("2.10") && !svg.contains("2.90"));
}

/// The verdicts of the paper's statements in `summary.json`: statement prefix → verdicts.
fn claim_verdicts(input: &ReportInput) -> Vec<(String, String, String)> {
    let dir = tempfile::tempdir().unwrap();
    render(input, &templates(), dir.path()).unwrap();
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join(&input.name).join("summary.json")).unwrap(),
    )
    .unwrap();
    summary["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["claim"].as_str().unwrap().to_string(),
                c["ours"].as_str().unwrap().to_string(),
                c["verdict"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

fn verdict_of(claims: &[(String, String, String)], prefix: &str) -> String {
    let found: Vec<_> = claims.iter().filter(|c| c.0.starts_with(prefix)).collect();
    assert_eq!(found.len(), 1, "{prefix}: {claims:?}");
    found[0].2.clone()
}

#[test]
fn the_papers_statements_get_verdicts_that_follow_the_data() {
    // Flows: L7 first is consistent; another flow far above L7 is inconsistent.
    let flows = |l7: f64, l10: f64, rf: f64| {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut records = Vec::new();
        for (flow, p) in [("L7", l7), ("L10", l10), ("RF", rf)] {
            let spec = scene(flow, 2e-3, 4.0, true);
            for r in 0..4 {
                let point: Map<String, Value> =
                    [("flow".to_string(), json!(flow))].into_iter().collect();
                records.push(record(&mut rng, point, &spec, r, 20_000, p));
            }
        }
        claim_verdicts(&input("flows", &["flow"], records, &[]))
    };
    let claims = flows(0.03, 0.005, 0.002);
    assert_eq!(
        verdict_of(&claims, "L7 is the most knot-prone"),
        "supported"
    );
    // The synthetic types: 3_1 in either chirality is 3 of 7 names, so trefoils lead, but not
    // by enough episodes to be significant (the statements' own tests give each outcome).
    assert_eq!(
        verdict_of(&claims, "The trefoil 3_1"),
        "not constrained at this scale"
    );
    // The synthetic sizes start at 10 grid spacings, close to 16.372 × 2r₀: the verdict
    // follows the printed ratio.
    let tight = claims
        .iter()
        .find(|c| c.0.starts_with("Knots stay"))
        .unwrap();
    let ratio: f64 = tight
        .1
        .split(") = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let expected = if ratio > 1.0 {
        "consistent"
    } else {
        "inconsistent"
    };
    assert_eq!(tight.2, expected, "{tight:?}");
    let claims = flows(0.005, 0.05, 0.002);
    assert_eq!(
        verdict_of(&claims, "L7 is the most knot-prone"),
        "inconsistent"
    );
    assert!(claims
        .iter()
        .any(|c| c.1.contains("the highest other, L10")));
    // No knots in any flow: no ranking, the bounds instead.
    let claims = flows(0.0, 0.0, 0.0);
    assert_eq!(
        verdict_of(&claims, "L7 is the most knot-prone"),
        "not constrained at this scale"
    );
    // Each flow then has only its bound on n_eff (20 000 samples, 4 per turnover time).
    assert!(
        claims
            .iter()
            .any(|c| c.1.contains("P < 1.50e-4 at 95 %") && c.1.contains("not below L7 at 95 %")),
        "{claims:?}"
    );
    // The other statements, each made to come out all three ways on synthetic points, are
    // tested beside their code (`report/favier/statements/tests.rs`).
}

/// Issue 9: with some 80 knot types (λ = 10 in the paper's Fig. 3c) the type chart's labels
/// overlapped. The chart keeps every type of at most 6 crossings and the most frequent others,
/// 24 bars at most, and says what it pooled; the CSV still holds every type.
#[test]
fn regression_issue_9_many_knot_types_are_cut_to_a_legible_chart() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let spec = scene("L7", 1e-3, 10.0, true);
    let point: Map<String, Value> = [("length".to_string(), json!(10.0))].into_iter().collect();
    let mut rec = record(&mut rng, point, &spec, 0, 10, 0.0);
    let mut names: Vec<String> = ["3_1", "4_1", "5_1", "5_2", "6_1", "6_2", "6_3"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    names.extend((1..=7).map(|i| format!("7_{i}")));
    names.extend((1..=21).map(|i| format!("8_{i}")));
    names.extend((1..=45).map(|i| format!("9_{i}")));
    assert_eq!(names.len(), 80);
    // Types of ≤ 6 crossings are the rarest here (1 sample each): kept by the rule, not by
    // their counts; the others fall with their index, so 7_1 … 8_10 are the 17 most frequent.
    let count = |i: usize| if i < 7 { 1 } else { 200 - 2 * i };
    let mut series = KnotSeries::new();
    let mut t = 5.0;
    for (i, name) in names.iter().enumerate() {
        for _ in 0..count(i) {
            series.push(t, &name.parse().unwrap(), None);
            t += 0.25;
        }
        series.push(t, &engine::knot::KnotName::Unknot, None);
        t += 0.25;
    }
    rec.series = series;
    let expected: Vec<&String> = names[..7 + 7 + 10].iter().collect();
    let pooled_samples: usize = (24..80).map(count).sum();

    let dir = tempfile::tempdir().unwrap();
    let input = input("many", &["length"], vec![rec], &[]);
    if let Ok(keep) = std::env::var("KNOTFLOW_KEEP_REPORT") {
        render(&input, &templates(), Path::new(&keep)).unwrap();
    }
    let md = std::fs::read_to_string(render(&input, &templates(), dir.path()).unwrap()).unwrap();
    let svg = std::fs::read_to_string(dir.path().join("many/knot_types.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    let bar_labels: Vec<&str> = texts
        .iter()
        .copied()
        .filter(|t| names.iter().any(|n| n == t))
        .collect();
    assert_eq!(bar_labels, expected, "the bars drawn, in knot order");
    assert!(
        texts.iter().any(|t| t.contains(&format!(
            "24 of 80 types drawn, 56 pooled as others (n = {pooled_samples})"
        ))),
        "{texts:?}"
    );
    let caption = md
        .split("### Knot types within their crossing number")
        .nth(1)
        .unwrap();
    assert!(
        caption.contains(&format!(
            "Not drawn: the other 56 types, {pooled_samples} samples"
        )),
        "{caption}"
    );
    assert!(md.contains(&format!(
        "draws 24 of the 80 types seen there; the other 56 ({pooled_samples} samples) are pooled"
    )));
    // The CSV: every type, its status, and the pooled remainder summed in an `others` row.
    let csv = std::fs::read_to_string(dir.path().join("many/knot_types.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 81, "80 types and the others row");
    for name in &names {
        assert!(
            rows.iter().any(|r| r.starts_with(&format!("\"{name}\","))),
            "{name} missing from the CSV"
        );
    }
    assert_eq!(
        rows.iter().filter(|r| r.ends_with(",\"drawn\"")).count(),
        24
    );
    assert_eq!(
        rows.iter()
            .filter(|r| r.ends_with(",\"pooled into others\""))
            .count(),
        56
    );
    let others: Vec<&str> = rows[80].split(',').collect();
    assert_eq!(others[0], "\"others\"");
    assert_eq!(others[4], pooled_samples.to_string(), "{}", rows[80]);
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("many/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["type_cut"]["pooled"], 56);
    assert_eq!(summary["type_cut"]["pooled_samples"], pooled_samples);
    assert_eq!(summary["type_rows"].as_array().unwrap().len(), 80);
}

/// `rec` with a located trefoil at three frames 10 turnover times apart, of sizes `sizes`, kept
/// as its tight-knot transition (the series holds the same samples, as a run's would).
fn with_transition(mut rec: RealizationRecord, sizes: [f64; 3]) -> RealizationRecord {
    rec.settings.analysis.transition_interval = Some(10.0);
    let positions = rec.snapshots[0].positions.clone();
    let mut series = KnotSeries::new();
    rec.transition.clear();
    for (k, size) in sizes.into_iter().enumerate() {
        let t = 5.0 + 10.0 * k as f64;
        series.push(t, &"3_1".parse().unwrap(), Some((10, 60, size)));
        rec.transition.push(Snapshot {
            time: t,
            knot: Some("3_1".parse().unwrap()),
            start: 10,
            end: 60,
            positions: positions.clone(),
        });
    }
    rec.series = series;
    rec
}

/// Appends `n` samples of `name` after the series' last sample, followed by an unknot.
fn push_knot(rec: &mut RealizationRecord, name: &str, n: usize) {
    let mut t = rec.series.time.last().copied().unwrap_or(5.0);
    for _ in 0..n {
        t += 0.25;
        rec.series.push(t, &name.parse().unwrap(), None);
    }
    rec.series
        .push(t + 0.25, &engine::knot::KnotName::Unknot, None);
}

/// Issue 9: Favier's Fig. 6b (a tight-knot transition) and Fig. 7 (composite knots) had no
/// panels. Asked for in `report.panels`, they are drawn from the records, the choice said in
/// the caption, or say why not.
#[test]
fn tight_transition_and_composite_panels_come_from_the_records_or_say_why_not() {
    use runner::settings::Panel;
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let at = |rng: &mut ChaCha8Rng, length: f64, realization: usize, sizes: [f64; 3]| {
        let point: Map<String, Value> = [("length".to_string(), json!(length))]
            .into_iter()
            .collect();
        let spec = scene("L7", 1e-3, length, true);
        with_transition(record(rng, point, &spec, realization, 10, 0.0), sizes)
    };
    // The smallest knot of all is at λ = 8; of those at λ = 6, realizations 1 and 2 tie.
    let mut records = vec![
        at(&mut rng, 8.0, 0, [1.0, 0.7, 0.5]),
        at(&mut rng, 6.0, 0, [3.0, 2.0, 1.5]),
        at(&mut rng, 6.0, 1, [3.0, 2.0, 1.0]),
        at(&mut rng, 6.0, 2, [2.5, 1.8, 1.0]),
    ];
    push_knot(&mut records[2], "3_1#5_2", 3);
    push_knot(&mut records[3], "3_1#5_2", 1);
    push_knot(&mut records[3], "3_1#5_2", 1);
    push_knot(&mut records[3], "3_1#4_1", 1);
    let composite_at = records[3].series.time[records[3].series.len() - 4];
    let mut snap = records[3].snapshots[0].clone();
    snap.time = composite_at;
    snap.knot = Some("3_1#5_2".parse().unwrap());
    records[3].snapshots.push(snap);

    // The tightest of all is drawn, whatever its λ; of equals, the first in plan order.
    use runner::report::analysis::transition_example;
    assert_eq!(transition_example(&records), Some(0));
    assert_eq!(transition_example(&records[1..]), Some(1));
    // The compact results keep the drawn transition only.
    let mut kept = records.clone();
    runner::report::analysis::retain_snapshots(&mut kept);
    let with: Vec<usize> = (0..4).filter(|&i| !kept[i].transition.is_empty()).collect();
    assert_eq!(with, [0]);

    let mut asked = input("panels", &["length"], records.clone(), &[]);
    asked.settings.panels = vec![Panel::TightTransition, Panel::CompositeKnots];
    let dir = tempfile::tempdir().unwrap();
    if let Ok(keep) = std::env::var("KNOTFLOW_KEEP_REPORT") {
        render(&asked, &templates(), Path::new(&keep)).unwrap();
    }
    let md = std::fs::read_to_string(render(&asked, &templates(), dir.path()).unwrap()).unwrap();
    check_figures(&md, dir.path(), &["tight_transition", "composite_knots"]);
    let section = |title: &str| {
        md.split(&format!("### {title}\n"))
            .nth(1)
            .unwrap_or_else(|| panic!("no {title} in {md}"))
            .split("###")
            .next()
            .unwrap()
            .to_string()
    };
    let tight = section("Tight-knot transition");
    assert!(!tight.contains("Not drawn"), "{tight}");
    // r0 = 0.01: the bound is 16.372 × 0.02 = 0.327, and 0.5 is 1.53 times it.
    assert!(
        tight.contains("realization #0 at length = 8")
            && tight.contains("goes 1.00 → 0.700 → 0.500")
            && tight.contains("1.53 × the ideal")
            && tight.contains("10 turnover times apart"),
        "{tight}"
    );
    let svg = std::fs::read_to_string(dir.path().join("panels/tight_transition.svg")).unwrap();
    for t in ["t = 5.00", "t = 15.0", "t = 25.0", "ℓ = 1.00"] {
        assert!(svg.contains(t), "{t} missing from the transition's panels");
    }
    let csv = std::fs::read_to_string(dir.path().join("panels/tight_transition.csv")).unwrap();
    let knotted = csv.lines().filter(|l| l.ends_with(",1")).count();
    assert_eq!(
        knotted,
        3 * 51,
        "the red portion, points 10..=60 of each frame"
    );

    let composite = section("Composite knots");
    assert!(!composite.contains("Not drawn"), "{composite}");
    assert!(
        composite.contains("4 appearance(s) (runs of consecutive samples) in 6 knotted samples")
            && composite.contains("in 2 of 4 realizations")
            && composite.contains(
                "3_1#5_2: 3 appearance(s), 5 samples; 3_1#4_1: 1 appearance(s), 1 samples"
            )
            && composite.contains("3_1#5_2, in plan order: realization #2 at length = 6"),
        "{composite}"
    );
    assert!(md.contains("| 3_1#5_2 | 5 | 3 | 2 |"), "{md}");
    let svg = std::fs::read_to_string(dir.path().join("panels/composite_knots.svg")).unwrap();
    assert!(svg.contains("3_1#5_2 at t = "), "{svg}");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("panels/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["composites"]["appearances"], 4);

    // Not asked for: neither panel.
    let plain = input("plain", &["length"], records, &[]);
    let md = std::fs::read_to_string(render(&plain, &templates(), dir.path()).unwrap()).unwrap();
    assert!(!md.contains("### Tight-knot transition") && !md.contains("### Composite knots"));
    assert!(!md.contains("**Composite knots**"));

    // Asked for, but the data hold none: each says why.
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    let point: Map<String, Value> = [("length".to_string(), json!(6.0))].into_iter().collect();
    let spec = scene("L7", 1e-3, 6.0, true);
    let bare: Vec<RealizationRecord> = (0..2)
        .map(|r| record(&mut rng, point.clone(), &spec, r, 400, 0.0))
        .collect();
    let mut none = input("none", &["length"], bare.clone(), &[]);
    none.settings.panels = vec![Panel::TightTransition, Panel::CompositeKnots];
    let md = std::fs::read_to_string(render(&none, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("**Not drawn: these records kept no frames: they were computed without analysis.transition_interval.**"),
        "{md}"
    );
    assert!(
        md.contains("**Not drawn: no composite knot was seen in these records.**"),
        "{md}"
    );
    let not_drawn = |md: &str| {
        for key in ["tight_transition", "composite_knots"] {
            assert!(!md.contains(&format!("/{key}.svg")), "{key} is linked");
            assert!(
                !dir.path().join(format!("none/{key}.svg")).exists(),
                "{key}"
            );
        }
    };
    not_drawn(&md);
    // Frames asked for but no knot framed; a composite seen but none of its conformations kept.
    let mut framed = bare;
    for r in &mut framed {
        r.settings.analysis.transition_interval = Some(10.0);
    }
    push_knot(&mut framed[1], "3_1#5_2", 2);
    let mut none = input("none", &["length"], framed, &[]);
    none.settings.panels = vec![Panel::TightTransition, Panel::CompositeKnots];
    let md = std::fs::read_to_string(render(&none, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("**Not drawn: no realization had a located knot at a frame with two frames before it (frames every 10 turnover times).**"),
        "{md}"
    );
    assert!(
        md.contains("**Not drawn: composite knots were seen, but no conformation of one was kept"),
        "{md}"
    );
    not_drawn(&md);
}

/// Issue 9 (fig8 at numerics-3): a point where every realization failed early holds a few
/// samples of tangled states and P = 0; it carried "P falls as r₀ grows" alone. Such a point
/// supports no statement, and the report names it.
#[test]
fn a_point_whose_realizations_mostly_failed_supports_no_statement() {
    let radii = |largest_fails: bool| {
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        let mut records = Vec::new();
        // The largest r₀ holds enough samples that its bound on n_eff (n / 4) is below P = 0.02.
        for (radius, p, samples) in [(5e-3, 0.02, 20_000), (1e-2, 0.02, 20_000), (4e-2, 0.0, 500)] {
            let mut spec = scene("L7", 1e-3, 4.0, true);
            spec.physics.radius = radius;
            for r in 0..4 {
                let point: Map<String, Value> = [("radius".to_string(), json!(radius))]
                    .into_iter()
                    .collect();
                let mut rec = record(&mut rng, point, &spec, r, samples, p);
                if radius == 4e-2 && (largest_fails || r == 5) {
                    rec.outcome = Outcome::Failed {
                        error: "numerical instability at t = 12: stretch".into(),
                        time: Some(12.0),
                        recoveries: Vec::new(),
                    };
                }
                records.push(rec);
            }
        }
        input("radii", &["radius"], records, &[])
    };
    // Taken at face value, the all-failed point makes the trend significant.
    let claims = claim_verdicts(&radii(false));
    assert_eq!(verdict_of(&claims, "P falls rapidly"), "consistent");
    let failing = radii(true);
    let claims = claim_verdicts(&failing);
    assert_eq!(
        verdict_of(&claims, "P falls rapidly"),
        "not constrained at this scale",
        "{claims:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let md = std::fs::read_to_string(render(&failing, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("half or more of their realizations failed")
            && md.contains("radius = 0.04 (4 of 4 failed)"),
        "{md}"
    );
}

/// Issue 9 (fig8): in a zipped sweep r₀ sets the points per unit length, so P is drawn against
/// r₀ alone, as one curve (log r₀), and not against the points per unit length.
#[test]
fn a_zipped_sweep_draws_one_curve_against_its_first_key() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut records = Vec::new();
    for (radius, per_length) in [(5e-3, 128), (1e-2, 64), (2e-2, 64), (4e-2, 64)] {
        let mut spec = scene("L7", 1e-3, 4.0, true);
        spec.physics.radius = radius;
        for r in 0..4 {
            let point: Map<String, Value> = [
                ("radius".to_string(), json!(radius)),
                ("points_per_length".to_string(), json!(per_length)),
            ]
            .into_iter()
            .collect();
            records.push(record(&mut rng, point, &spec, r, 4_000, 0.01));
        }
    }
    let zipped = input("zipped", &["radius", "points_per_length"], records, &[]);
    let dir = tempfile::tempdir().unwrap();
    render(&zipped, &templates(), dir.path()).unwrap();
    let figures = dir.path().join("zipped");
    assert!(!figures.join("probability_points_per_length.svg").exists());
    let csv = std::fs::read_to_string(figures.join("probability_radius.csv")).unwrap();
    let series: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .filter(|l| l.contains("\"point\""))
        .map(|l| l.split("\",").next().unwrap())
        .collect();
    assert_eq!(series.len(), 1, "one curve along r₀: {series:?}");
    assert_eq!(csv.lines().filter(|l| l.contains("\"point\"")).count(), 4);
}

/// The series labels of an error plot's or line plot's CSV, with the kinds of its rows.
fn csv_series(csv: &str) -> Vec<(String, String)> {
    csv.lines()
        .skip(1)
        .filter_map(|l| {
            let rest = l.strip_prefix('"')?;
            let (label, rest) = rest.split_once('"')?;
            let kind = rest.trim_start_matches(',').split(',').next()?;
            Some((label.to_string(), kind.trim_matches('"').to_string()))
        })
        .collect()
}

/// Issue 21, item 5: defects a reader of fig5 saw. A sweep of `contact_force: [1e3, off]`
/// drew P against contact_force (one number, on an axis from 900 to 1100, contact off left
/// out); the lifetime PDFs mixed λ and bin widths (the paper's panel is λ = 12 alone); the knot
/// types and their inset pooled different physics; the λ − λc inset drew the paper's law dashed,
/// the dash of our fit elsewhere; a fit that constrains nothing was drawn; `simulated_time` was
/// the analysed time.
#[test]
fn regression_issue_21_contact_sweep_figures_hold_one_physics_each() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut records = Vec::new();
    for contact in [true, false] {
        for length in [4.0, 6.0, 8.0, 10.0, 12.0] {
            let spec = scene("L7", 1e-3, length, contact);
            let p = 2e-3 * (length - 2.1f64).powf(if contact { 2.0 } else { 1.6 });
            for r in 0..4 {
                let point: Map<String, Value> = [
                    (
                        "contact_force".to_string(),
                        if contact { json!(1000.0) } else { json!("off") },
                    ),
                    ("length".to_string(), json!(length)),
                ]
                .into_iter()
                .collect();
                records.push(record(&mut rng, point, &spec, r, 4_000, p));
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let input = input(
        "contact",
        &["contact_force", "length"],
        records,
        &["length_power_law"],
    );
    let md = std::fs::read_to_string(render(&input, &templates(), dir.path()).unwrap()).unwrap();
    let figures = dir.path().join("contact");
    // No axis of one number: P is drawn against λ, with a curve for contact on and off.
    assert!(!figures.join("probability_contact_force.svg").exists());
    assert!(!md.contains("versus contact_force") && !md.contains("vs contact_force"));
    let along_length = std::fs::read_to_string(figures.join("probability_length.csv")).unwrap();
    let curves: std::collections::BTreeSet<String> = csv_series(&along_length)
        .into_iter()
        .map(|(l, _)| l)
        .collect();
    assert_eq!(
        curves.iter().collect::<Vec<_>>(),
        [
            "flow = L7, contact_force = 1000",
            "flow = L7, contact_force = off"
        ],
        "{along_length}"
    );
    // Knots by crossing number run along λ too, not along contact_force.
    let crossing = std::fs::read_to_string(figures.join("knot_crossing.csv")).unwrap();
    assert!(crossing.starts_with("series,λ,"), "{crossing}");

    // Lifetimes: the points at λ = 12 alone, on and off, in one set of bins.
    let lifetimes = std::fs::read_to_string(figures.join("knot_lifetimes.csv")).unwrap();
    let rows = csv_series(&lifetimes);
    let labels: std::collections::BTreeSet<&str> = rows.iter().map(|(l, _)| l.as_str()).collect();
    assert_eq!(labels.len(), 2, "{lifetimes}");
    assert!(
        labels.iter().all(|l| l.contains("length = 12")),
        "{labels:?}"
    );
    let centres: Vec<f64> = lifetimes
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let caption = md
        .split("### PDF of knot lifetimes")
        .nth(1)
        .unwrap()
        .split("###")
        .next()
        .unwrap();
    assert!(caption.contains("at λ = 12, as the paper's"), "{caption}");
    let width: f64 = caption
        .split("linear bins of ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no bin width in {caption}"));
    let first = centres[0];
    assert!(
        centres
            .iter()
            .all(|c| ((c - first) / width - ((c - first) / width).round()).abs() < 1e-6),
        "every curve's bins lie on one lattice of width {width}: {centres:?}"
    );

    // Fig. 3c and its inset: one point, named.
    for title in [
        "### Knot types within their crossing number",
        "### Fraction of knots by unknotting number",
    ] {
        let caption = md.split(title).nth(1).unwrap().split("###").next().unwrap();
        assert!(
            caption
                .contains(", at contact_force = 1000, length = 10, the λ nearest the paper's 10")
                || caption.contains(
                    ", at contact_force = off, length = 10, the λ nearest the paper's 10"
                ),
            "{caption}"
        );
        assert!(!caption.contains("pooled over all points"), "{caption}");
    }

    // The λ − λc inset: our λc dashed (a `fit` line), the paper's dotted (a `paper` line),
    // as in P(λ); and P(λ) draws our fit only where it constrains a parameter.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(figures.join("summary.json")).unwrap())
            .unwrap();
    let inset =
        std::fs::read_to_string(figures.join("probability_lambda_minus_lambda_c.csv")).unwrap();
    let mut lines_seen = 0;
    for (label, kind) in csv_series(&inset).iter().filter(|(_, k)| k != "point") {
        lines_seen += 1;
        let expected = if label.contains("the paper's λc") {
            "paper"
        } else {
            "fit"
        };
        assert_eq!(kind, expected, "{label}");
    }
    assert!(lines_seen > 0, "{inset}");
    for curve in &curves {
        let constrained = summary["fit_rows"]
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r["curve"] == curve.as_str() && r["constrained"] == true);
        let drawn = csv_series(&along_length)
            .iter()
            .any(|(l, k)| l == curve && k == "fit");
        assert_eq!(drawn, constrained, "{curve}: fit line drawn {drawn}");
    }

    // The run totals: analysed (after the transients) and simulated (with them).
    let samples = summary["total_samples"].as_f64().unwrap();
    assert_eq!(summary["analysed_time"].as_f64().unwrap(), samples / 4.0);
    let simulated: f64 = summary["health_rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["simulated"].as_f64().unwrap())
        .sum();
    assert_eq!(summary["simulated_time"].as_f64().unwrap(), simulated);
    assert!(simulated > samples / 4.0, "{simulated} vs {samples}");
    assert!(md.contains(&format!(
        "({} turnover times after the transients;",
        runner::format::sig(samples / 4.0)
    )));
}

/// Issue 21, item 5: fig3a drew three conformations of one realization (two trefoils and a
/// 5_2), where the paper shows one example of each knot type seen at λ = 6; fig8 had no mark
/// at the main text's r₀ = 1e-2; figures without data were pictures of the sentence "Not drawn".
#[test]
fn regression_issue_21_knot_examples_radius_mark_and_no_placeholder_figures() {
    use runner::settings::Panel;
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let mut records = Vec::new();
    for length in [4.0, 6.0, 8.0] {
        let spec = scene("L7", 1e-3, length, true);
        for r in 0..3 {
            let point: Map<String, Value> = [("length".to_string(), json!(length))]
                .into_iter()
                .collect();
            let mut rec = record(&mut rng, point, &spec, r, 2_000, 0.05);
            // At λ = 6: 5_2 and +3_1 in #0, -3_1 (the same type) and 4_1 in #1, 7_2 in #2.
            let kept: &[&str] = match (length == 6.0, r) {
                (true, 0) => &["5_2", "+3_1"],
                (true, 1) => &["-3_1", "4_1"],
                (true, _) => &["7_2"],
                _ => &["6_1"],
            };
            let template = rec.snapshots[0].clone();
            rec.snapshots = kept
                .iter()
                .enumerate()
                .map(|(k, name)| Snapshot {
                    time: 10.0 + k as f64,
                    knot: Some(name.parse().unwrap()),
                    ..template.clone()
                })
                .collect();
            records.push(rec);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let mut lengths = input("examples", &["length"], records, &[]);
    lengths.settings.panels = vec![Panel::KnotExamples];
    let md = std::fs::read_to_string(render(&lengths, &templates(), dir.path()).unwrap()).unwrap();
    assert!(
        md.contains("Here, at length = 6: one conformation of each prime type the records kept there (4 type(s); ")
            && md.contains("of each the first in plan order: 3_1, 4_1, 5_2, 7_2."),
        "{md}"
    );
    let svg = std::fs::read_to_string(dir.path().join("examples/knot_examples.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let titles: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .filter(|t| t.contains(" at t = "))
        .collect();
    assert_eq!(titles.len(), 4, "{titles:?}");
    // Times to three significant digits, as everywhere in a report.
    assert!(
        titles[0].starts_with("+3_1 at t = 11.0 (length = 6, #0)"),
        "{titles:?}"
    );
    // Conformations (Fig. 1a) come from one realization.
    let conformations = md.split("### Fiber conformations").nth(1).unwrap();
    assert!(conformations.contains("up to three conformations of one realization (#"));
    assert!(conformations.contains("the flow being periodic with period 1"));
    assert!(!md.contains("2π-periodic"));

    // r₀ swept: the paper's r₀ = 1e-2 is marked.
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut records = Vec::new();
    for radius in [5e-3, 2e-2, 4e-2] {
        let mut spec = scene("L7", 1e-3, 4.0, true);
        spec.physics.radius = radius;
        for r in 0..2 {
            let point: Map<String, Value> = [("radius".to_string(), json!(radius))]
                .into_iter()
                .collect();
            records.push(record(&mut rng, point, &spec, r, 2_000, 0.01));
        }
    }
    let radii = input("radii", &["radius"], records, &[]);
    let md = std::fs::read_to_string(render(&radii, &templates(), dir.path()).unwrap()).unwrap();
    assert!(md.contains("Gray line: r₀ = 1e-2, the radius of the paper's main text"));
    let svg = std::fs::read_to_string(dir.path().join("radii/probability_radius.svg")).unwrap();
    assert!(
        svg.contains("r₀ = 1e-2, the paper&apos;s main text")
            || svg.contains("r₀ = 1e-2, the paper's main text"),
        "{svg}"
    );
    let grey = shapes_of(&svg, "#969696");
    assert!(
        grey.iter().any(|s| s.len() == 2 && s[0].0 == s[1].0),
        "a vertical grey line: {grey:?}"
    );

    // Not drawn: the report says why, and no figure or CSV is written for it.
    let empty = input("empty_21", &["length"], Vec::new(), &[]);
    let md = std::fs::read_to_string(render(&empty, &templates(), dir.path()).unwrap()).unwrap();
    for key in [
        "knot_types",
        "kymograph",
        "conformations",
        "probability_length",
    ] {
        assert!(!md.contains(&format!("/{key}.svg")), "{key} is linked");
        assert!(
            !dir.path().join(format!("empty_21/{key}.svg")).exists(),
            "{key}.svg"
        );
        assert!(
            !dir.path().join(format!("empty_21/{key}.csv")).exists(),
            "{key}.csv"
        );
    }
    assert!(md.contains("**Not drawn: no record in the cache") || md.contains("**Not drawn: "));
}

/// Points of every polyline stroked in `colour`.
fn shapes_of(svg: &str, colour: &str) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect()
        })
        .collect()
}
