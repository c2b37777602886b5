//! Issue 10: a scene that needs only the dynamics turns knot analysis off
//! (`analysis: {knots: false}`); the run completes, its records hold no knot series, and no
//! NaN reaches a cache file or the report.

use super::run_cache::Workspace;
use std::path::Path;

fn files_under(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            files_under(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// A cache record (not a checkpoint, which also holds a series).
fn is_record(f: &std::path::Path) -> bool {
    let name = f.to_string_lossy();
    name.ends_with(".json") && !name.ends_with(".ckpt.json")
}

#[test]
fn knots_off_runs_the_dynamics_and_writes_no_series() {
    let w = Workspace::new();
    let m = w.write(
        "dyn.yaml",
        "name: dyn\nscene:\n  flow: L7\n  length: 1\n  points: 32\n  contact_force: off\n\
         run:\n  duration: 2\n  transient: 0.5\n  realizations: 2\n  checkpoint_every: 1\n\
         analysis:\n  knots: false\n",
    );
    w.run(&m, "cache", &["--quiet"]);
    let mut files = Vec::new();
    files_under(&w.path("cache"), &mut files);
    files_under(&w.path("reports"), &mut files);
    let mut records = 0;
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        assert!(
            !text.contains("NaN") && !text.contains("nan,"),
            "{} holds a NaN",
            f.display()
        );
        if is_record(f) {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
            if let Some(series) = v.get("series") {
                records += 1;
                assert_eq!(series["time"].as_array().map(Vec::len), Some(0));
                assert_eq!(v["outcome"]["status"], "completed", "{v}");
            }
        }
    }
    assert_eq!(records, 2, "two records expected in {files:?}");
    // Issue 9: the final conformation was labelled the unknot 0_1 although no knot was
    // analysed. The record stores no knot, and the report says the knots were not analysed.
    let record = files
        .iter()
        .find(|f| f.starts_with(w.path("cache")) && is_record(f))
        .unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(record).unwrap()).unwrap();
    let last = v["snapshots"].as_array().unwrap().last().unwrap().clone();
    assert!(last["knot"].is_null(), "{last}");
    let md = std::fs::read_to_string(w.path("reports/dyn.md")).unwrap();
    assert!(
        md.contains("| Knot analysis | **off** for 2 realization(s)"),
        "{md}"
    );
    for f in ["conformations.svg", "conformations.csv", "summary.json"] {
        let text = std::fs::read_to_string(w.path("reports/dyn").join(f)).unwrap();
        assert!(!text.contains("0_1"), "{f} claims the unknot");
    }
    assert!(!md.contains("0_1"), "the report claims the unknot: {md}");
    let svg = std::fs::read_to_string(w.path("reports/dyn/conformations.svg")).unwrap();
    assert!(svg.contains("knots not analysed at t = 2"), "{svg}");
    let caption = md.split("### Fiber conformations").nth(1).unwrap();
    assert!(
        caption.contains("Knots were not analysed") && !caption.contains("Blue: unknotted part"),
        "{caption}"
    );
    let csv = std::fs::read_to_string(w.path("reports/dyn/conformations.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(
        row.ends_with(','),
        "no knotted flag without analysis: {row}"
    );
    // The same scene with analysis on is another key: both records are computed anew.
    let text = std::fs::read_to_string(&m).unwrap();
    let on = w.write(
        "on.yaml",
        &text.replace("  knots: false\n", "  locate: false\n"),
    );
    w.run(&on, "cache", &["--quiet"]);
    let mut after = Vec::new();
    files_under(&w.path("cache"), &mut after);
    let analysed: Vec<_> = after
        .iter()
        .filter(|f| is_record(f))
        .filter_map(|f| std::fs::read_to_string(f).ok())
        .filter_map(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .filter(|v| {
            v["series"]["time"]
                .as_array()
                .is_some_and(|a| !a.is_empty())
        })
        .collect();
    assert_eq!(analysed.len(), 2);
}
