//! Every manifest in `experiments/` is valid under each of its profiles, and the quickstart is
//! sized for a few minutes on a 2-core machine under the runner's cost model.

use runner::manifest::{load, LoadOptions};
use std::path::PathBuf;

fn experiments() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_experiment_is_valid_in_every_profile() {
    let files = experiments();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
        .collect();
    for expected in [
        "quickstart",
        "fig1",
        "fig2a",
        "fig2b",
        "fig3",
        "fig4",
        "fig5",
        "fig6",
        "fig7",
        "fig8",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "experiments/{expected}.yaml is missing"
        );
    }
    for f in &files {
        let base = load(f, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            base.name,
            f.file_stem().unwrap().to_string_lossy(),
            "name matches the file"
        );
        let profiles: &[&str] = if base.name == "quickstart" || base.name == "quickstart_target" {
            &["quick", "local"]
        } else if base.name == "stress" || base.name == "resolution" {
            // Not paper figures: the engine's long-run benchmark (issue 8) and the grid
            // resolution study (issue 25), which have no paper-scale protocol.
            &["full", "local", "quick"]
        } else {
            &["paper", "local", "quick"]
        };
        for p in profiles {
            let plan = load(
                f,
                &LoadOptions {
                    profile: Some(p.to_string()),
                },
            )
            .unwrap_or_else(|e| panic!("{e}"));
            assert!(!plan.tasks.is_empty());
            if *p == "paper" {
                // The paper's protocol: 10^4 turnover times, 4 samples each, 512 realizations.
                assert_eq!(
                    (
                        plan.run.duration,
                        plan.run.samples_per_time,
                        plan.run.realizations
                    ),
                    (1e4, 4.0, 512),
                    "{}",
                    f.display()
                );
            }
        }
    }
}

/// The README promises a quickstart of 12 realizations (3 lengths × 4) of 300 turnover times
/// that runs in minutes, long enough that each length holds about 20 knotting events (issue 21:
/// at λ = 4–6 and 200 turnover times its points held 1, 1 and 5). This checks the plan's shape
/// and that the cost model (measured on a 2-core machine) puts it at a few minutes there; the
/// time itself is measured by running it (`runner experiments/quickstart.yaml`,
/// docs/accuracy-and-performance.md), never asserted in a test.
#[test]
fn quickstart_plan_is_twelve_short_realizations_estimated_at_minutes_on_two_cores() {
    let f = experiments()
        .into_iter()
        .find(|p| p.ends_with("quickstart.yaml"))
        .unwrap();
    let plan = load(&f, &LoadOptions::default()).unwrap();
    assert_eq!(plan.points.len(), 3, "lengths swept");
    assert_eq!(plan.tasks.len(), 12, "realizations in all");
    assert_eq!(plan.run.duration, 300.0);
    assert!(
        plan.points.iter().all(|p| p.spec.physics.length >= 6.0),
        "lengths with a knotting event every ~60 turnover times or more often"
    );
    let wall = plan.estimate.core_seconds / 2.0;
    assert!(wall > 60.0 && wall < 600.0, "estimated {wall} s on 2 cores");
}

/// Issue 9: each figure's local profile fits the budget on this 2-core machine under
/// the plan's cost model: 60 min for the Γ and λ sweeps (fig2a, fig2b), 30 min for the others.
#[test]
fn every_local_profile_fits_its_budget_on_two_cores() {
    for f in experiments() {
        let name = f.file_stem().unwrap().to_string_lossy().to_string();
        if !name.starts_with("fig") {
            continue;
        }
        let opts = LoadOptions {
            profile: Some("local".into()),
        };
        let plan = load(&f, &opts).unwrap();
        let wall_minutes = plan.estimate.core_seconds / 2.0 / 60.0;
        let budget = if name.starts_with("fig2") { 60.0 } else { 30.0 };
        assert!(
            wall_minutes <= budget * 1.02,
            "{name}: {wall_minutes:.1} min on 2 cores, budget {budget} min"
        );
    }
}

#[test]
fn fig4_sweeps_the_fourteen_flows_of_table_i() {
    let f = experiments()
        .into_iter()
        .find(|p| p.ends_with("fig4.yaml"))
        .unwrap();
    let plan = load(&f, &LoadOptions::default()).unwrap();
    assert_eq!(plan.points.len(), 14);
    let mut specs: Vec<_> = plan
        .points
        .iter()
        .map(|p| format!("{:?}", p.spec.flow))
        .collect();
    specs.dedup();
    assert_eq!(specs.len(), 14);
    assert!(plan
        .points
        .iter()
        .all(|p| p.spec.physics.length == 4.0 && p.spec.physics.rigidity == 2e-3));
}

/// Issue 9: every committed report whose compact results are committed regenerates from them
/// alone (an empty cache, nothing simulated), byte for byte. A failure means the committed
/// report is stale: render it again with `runner report experiments/NAME.yaml --profile P`
/// (cheap: it reads `results/NAME/P.jsonl`) and commit it.
#[test]
fn committed_reports_regenerate_byte_identically_from_committed_compact_results() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = Vec::new();
    for manifest in experiments() {
        let name = manifest.file_stem().unwrap().to_string_lossy().to_string();
        let Ok(entries) = std::fs::read_dir(root.join("results").join(&name)) else {
            continue;
        };
        for file in entries.map(|e| e.unwrap().path()) {
            if file.extension().is_none_or(|e| e != "jsonl") {
                continue;
            }
            let profile = file.file_stem().unwrap().to_string_lossy().to_string();
            let results =
                runner::results::ResultsFile::read(&file).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(results.header.name, name, "{}", file.display());
            // Each profile's report has its own stem; results without a committed report are
            // checked for parsing only.
            let stem = load(
                &manifest,
                &LoadOptions {
                    profile: Some(profile.clone()),
                },
            )
            .unwrap()
            .report_stem;
            let Ok(committed_md) =
                std::fs::read_to_string(root.join("results/reports").join(format!("{stem}.md")))
            else {
                continue;
            };
            assert!(
                committed_md.contains(&format!("| Profile | `{profile}` |")),
                "results/reports/{stem}.md is not of profile {profile}"
            );
            let out = tempfile::tempdir().unwrap();
            let run = std::process::Command::new(super::run_cache::BIN)
                .args(["report", "--profile", &profile, "--cache-dir"])
                .arg(out.path().join("no-cache"))
                .arg("--reports-dir")
                .arg(out.path().join("reports"))
                .arg("--results")
                .arg(&file)
                .arg(&manifest)
                .current_dir(&root)
                .output()
                .unwrap();
            assert!(
                run.status.success(),
                "{}",
                String::from_utf8_lossy(&run.stderr)
            );
            assert!(
                !out.path().join("no-cache").exists(),
                "the report computed something"
            );
            let fresh = out.path().join("reports");
            let stale = |what: &str| {
                format!(
                    "{what}: results/reports/{stem} is stale; run `runner report experiments/{name}.yaml --profile {profile}` and commit it"
                )
            };
            assert!(
                std::fs::read_to_string(fresh.join(format!("{stem}.md"))).unwrap() == committed_md,
                "{}",
                stale(&format!("{stem}.md"))
            );
            let dir = root.join("results/reports").join(&stem);
            let mut files: Vec<_> = std::fs::read_dir(fresh.join(&stem))
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            files.sort();
            let mut committed: Vec<_> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            committed.sort();
            assert_eq!(files, committed, "{}", stale("the list of figure files"));
            for f in &files {
                assert!(
                    std::fs::read(fresh.join(&stem).join(f)).unwrap()
                        == std::fs::read(dir.join(f)).unwrap(),
                    "{}",
                    stale(&f.to_string_lossy())
                );
            }
            checked.push(format!("{name}/{profile}"));
        }
    }
    assert!(
        checked.iter().any(|c| c == "quickstart/base"),
        "the quickstart's compact results are committed: {checked:?}"
    );
}

/// Issue 9: a numerics bump changes every key, and the committed reports could no longer be
/// rendered until every figure was recomputed. The committed quickstart results relabelled as
/// an earlier version's (keys, seeds and settings of the plan keyed at it) render the committed
/// report again, byte for byte but for the engine-version row and the keys; the figures exactly.
#[test]
fn committed_quickstart_report_renders_after_a_numerics_bump() {
    use super::results::{relabelled, OLDER};
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let manifest = root.join("experiments/quickstart.yaml");
    let plan = load(&manifest, &LoadOptions::default()).unwrap();
    let committed =
        runner::results::ResultsFile::read(&root.join("results/quickstart/base.jsonl")).unwrap();
    // The committed results may themselves be of an earlier version than this runner's.
    let stored = committed.header.engine_version.clone();
    let plan = plan
        .with_engine_version(&stored)
        .unwrap()
        .with_key_scheme(runner::results::scheme_of_version(committed.header.version))
        .unwrap();
    let older = relabelled(&committed, &plan, OLDER, None);
    let out = tempfile::tempdir().unwrap();
    older.write(&out.path().join("older.jsonl")).unwrap();
    let run = std::process::Command::new(super::run_cache::BIN)
        .args(["report", "--cache-dir"])
        .arg(out.path().join("no-cache"))
        .arg("--reports-dir")
        .arg(out.path().join("reports"))
        .arg("--results")
        .arg(out.path().join("older.jsonl"))
        .arg(&manifest)
        .current_dir(&root)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // Back to this runner's names: the older keys, and the row that names both versions.
    let this = engine::NUMERICS_VERSION;
    let stored_row = if stored == this {
        format!("`{this}`")
    } else {
        format!("`{stored}` (this runner: `{this}`; `runner run` would recompute)")
    };
    let back = |text: &str| {
        let mut text = text
            .replace(
                &format!("`{OLDER}` (this runner: `{this}`; `runner run` would recompute)"),
                &stored_row,
            )
            .replace(OLDER, &stored);
        for (o, c) in older.realizations.iter().zip(&committed.realizations) {
            assert_ne!(o.key, c.key);
            text = text.replace(&o.key, &c.key);
        }
        text
    };
    // The report lists keys sorted: other keys, another order.
    let sorted_keys = |text: &str| {
        let is_key = |l: &str| l.len() == 64 && l.bytes().all(|b| b.is_ascii_hexdigit());
        let mut lines: Vec<&str> = text.split('\n').collect();
        let mut i = 0;
        while i < lines.len() {
            let run = lines[i..].iter().take_while(|l| is_key(l)).count();
            lines[i..i + run].sort();
            i += run.max(1);
        }
        lines.join("\n")
    };
    let fresh = out.path().join("reports");
    let md = std::fs::read_to_string(fresh.join("quickstart.md")).unwrap();
    assert!(md.contains(&format!(
        "| Engine version | `{OLDER}` (this runner: `{this}`; `runner run` would recompute) |"
    )));
    let committed_md = std::fs::read_to_string(root.join("results/reports/quickstart.md")).unwrap();
    assert!(
        sorted_keys(&back(&md)) == committed_md,
        "the report of the relabelled results differs from the committed one beyond the version and keys"
    );
    let dir = root.join("results/reports/quickstart");
    let mut files = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name();
        let (a, b) = (
            std::fs::read(fresh.join("quickstart").join(&name)).unwrap(),
            std::fs::read(dir.join(&name)).unwrap(),
        );
        if name == "summary.json" {
            let mut a: serde_json::Value =
                serde_json::from_str(&back(std::str::from_utf8(&a).unwrap())).unwrap();
            let mut b: serde_json::Value = serde_json::from_slice(&b).unwrap();
            assert_eq!(a["runner_engine_version"], this);
            // Set in the committed one too when its results are older than this runner.
            b.as_object_mut().unwrap().remove("runner_engine_version");
            let a = a.as_object_mut().unwrap();
            a.remove("runner_engine_version");
            a["cache_keys"]
                .as_array_mut()
                .unwrap()
                .sort_by(|x, y| x.as_str().cmp(&y.as_str()));
            assert!(
                serde_json::Value::Object(a.clone()) == b,
                "summary.json differs"
            );
        } else {
            assert!(a == b, "{name:?} differs");
        }
        files += 1;
    }
    assert!(files > 10, "{files} files");
}
