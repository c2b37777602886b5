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
