//! `runner converge` on a tiny study through the real binary: the report, the observed time
//! order of BDF2 (2 within a tolerance), the Pareto figure and its data, and a clear error for
//! a reference that is not among the values.

use super::run_cache::{Workspace, BIN};
use std::process::Command;

const STUDY: &str = "name: tiny_orders\ntitle: Tiny\nhorizon: 0.5\n\
scene:\n  flow: L7\n  length: 1\n  points: 48\n  contact_force: off\n  seed: 2\n\
studies:\n  - name: time\n    scene: {penalty: 100}\n    vary: dt\n    values: [4.0e-3, 2.0e-3, 1.0e-3]\n    reference_scene: {dt: 1.25e-4}\n";

fn converge(w: &Workspace, file: &str) -> std::process::Output {
    Command::new(BIN)
        .arg("converge")
        .arg(w.path(file))
        .arg("--reports-dir")
        .arg(w.path("reports"))
        .arg("--cache-dir")
        .arg(w.path("cache"))
        .output()
        .unwrap()
}

#[test]
fn converge_measures_the_time_order_of_bdf2() {
    let w = Workspace::new();
    w.write("study.yaml", STUDY);
    let out = converge(&w, "study.yaml");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(w.path("reports/tiny_orders.md")).unwrap();
    assert!(text.contains("(reference)"), "{text}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(w.path("reports/tiny_orders/results.json")).unwrap(),
    )
    .unwrap();
    let runs = json.as_array().unwrap();
    assert_eq!(runs.len(), 4);
    // The penalty rate is held at K = 100 < 1/(2 dt) for every dt.
    assert!(runs.iter().all(|r| r["penalty_rate"] == 100.0));
    for r in &runs[1..3] {
        let order = r["order"].as_f64().unwrap();
        assert!((order - 2.0).abs() < 0.25, "observed order {order}");
    }
    assert!(w.path("reports/tiny_orders/pareto.svg").exists());
    assert!(w.path("reports/tiny_orders/pareto.csv").exists());
    assert!(!text.contains("NaN"));
    // A reference value that is not among the values is refused, naming the study.
    w.write(
        "bad.yaml",
        &STUDY.replace("reference_scene: {dt: 1.25e-4}", "reference: 5.0e-4"),
    );
    let out = converge(&w, "bad.yaml");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("study `time`") && err.contains("not among its values"),
        "{err}"
    );
}

/// The probability part reads a manifest's committed compact results as `runner report` does,
/// also at an earlier numerics version, with the version named; it read only the cache, so after
/// a numerics bump every committed point showed as "not run".
#[test]
fn converge_reads_committed_compact_results_of_an_earlier_version() {
    use super::results::{relabelled, OLDER};
    use runner::results::ResultsFile;
    let w = Workspace::new();
    let m = w.write(
        "m.yaml",
        &super::run_cache::manifest("P", "[1e-3, 1e-2]", 3.0),
    );
    w.run(&m, "results/cache", &["--jobs", "2"]);
    let plan = runner::manifest::load(&m, &Default::default()).unwrap();
    let file = w.path("results/tiny/base.jsonl");
    relabelled(&ResultsFile::read(&file).unwrap(), &plan, OLDER, None)
        .write(&file)
        .unwrap();
    std::fs::remove_dir_all(w.path("results/cache")).unwrap();
    w.write(
        "study.yaml",
        &format!(
            "{STUDY}probability:\n  manifests: [m.yaml]\n  profile: base\n  reference: {{rigidity: 1.0e-2}}\n  margin: 0.2\n"
        ),
    );
    let out = Command::new(BIN)
        .args(["converge", "study.yaml", "--reports-dir", "reports"])
        .args(["--cache-dir", "results/cache"])
        .current_dir(w.path(""))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(w.path("reports/tiny_orders.md")).unwrap();
    let section = &text[text
        .find("## Knot probability")
        .expect("probability section")..];
    assert!(section.contains(&format!("`{OLDER}`")), "{section}");
    let rows: Vec<&str> = section
        .lines()
        .filter(|l| l.starts_with("| {\"manifest\""))
        .collect();
    assert_eq!(rows.len(), 2, "{section}");
    // `--profile` selects the manifests' profile; one they lack is refused, named.
    let out = Command::new(BIN)
        .args(["converge", "study.yaml", "--profile", "equivalence"])
        .args(["--reports-dir", "reports", "--cache-dir", "results/cache"])
        .current_dir(w.path(""))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("equivalence"), "{err}");
    for row in rows {
        // Two realizations per point, read from the compact results, none failed.
        let cells: Vec<&str> = row.split(" | ").collect();
        assert_eq!((cells[1], cells[2]), ("2", "0"), "{row}");
        assert!(!row.contains("not run"), "{row}");
    }
}
