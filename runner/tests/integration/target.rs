//! Issue 24, item 3: precision-targeted runs. The rounds are decided on prefixes of the
//! realizations in index order, so any `-j` gives the same realizations and the same P; a
//! target the cache already settles computes nothing; a point without knots runs to its budget
//! and reports its bound; the realizations pool with those of a fixed-count run.

use crate::run_cache::{count_ending, manifest, Workspace};
use runner::results::ResultsFile;
use runner::target::{Standing, TargetSummary};
use std::process::Output;

/// The tiny sweep (no knot at λ = 1) with 2 × 2 turnover times first and a budget of 32 per
/// point: realizations are added up to 8 (2 × 2, 4 × 2, 8 × 2), then, nothing setting a time
/// scale, extended from their end states (8 × 4).
fn target_manifest() -> String {
    manifest("Target", "[1e-3, 1e-2]", 2.0).replace(
        "  checkpoint_every: 1\n",
        "  checkpoint_every: 1\n  target: {relative_error: 0.3, max_turnover_times: 32}\n",
    )
}

fn summaries(ws: &Workspace, results: &str) -> Vec<TargetSummary> {
    ResultsFile::read(&ws.path(results)).unwrap().header.targets
}

/// Every "computed N" of a run's rounds, added up.
fn computed_in_all_rounds(out: &Output) -> usize {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter_map(|l| {
            l.split("] computed ")
                .nth(1)?
                .split(' ')
                .next()?
                .parse::<usize>()
                .ok()
        })
        .sum()
}

#[test]
fn a_target_run_gives_the_same_realizations_and_p_with_j1_and_j2() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    let one = ws.run(&m, "one", &["--jobs", "1", "--results", "one.jsonl"]);
    let two = ws.run(&m, "two", &["--jobs", "2", "--results", "two.jsonl"]);
    // Per point 2 + 2 + 4 realizations computed, then 8 extended.
    assert_eq!(computed_in_all_rounds(&one), 32);
    assert_eq!(computed_in_all_rounds(&two), 32);
    // The same keys and result digests, the same P bits and standing.
    let (h1, h2) = (ws.hashes(&m, "one"), ws.hashes(&m, "two"));
    assert_eq!(h1.len(), 16);
    assert_eq!(h1, h2);
    let (s1, s2) = (summaries(&ws, "one.jsonl"), summaries(&ws, "two.jsonl"));
    assert_eq!(s1.len(), 2);
    assert_eq!(s1, s2);
    for s in &s1 {
        assert_eq!((s.realizations, s.duration, s.rounds), (8, 4.0, 4));
    }
    assert_eq!(
        serde_json::to_string(&s1).unwrap(),
        serde_json::to_string(&s2).unwrap(),
        "P and its interval bit for bit"
    );
}

#[test]
fn a_point_without_knots_spends_its_budget_and_reports_its_bound() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    let out = ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    for s in summaries(&ws, "r.jsonl") {
        assert_eq!(s.standing, Standing::BudgetSpent);
        assert!(s.turnover_times <= s.max_turnover_times);
        assert_eq!(s.turnover_times, 32.0);
        assert_eq!(s.relative_error, None, "P = 0 has no relative error");
        let bound = s.upper_bound_95.expect("a bound at P = 0");
        assert!(bound > 0.0 && bound < 1.0, "{bound}");
        assert_eq!(s.interval_95, Some([0.0, bound]));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("budget spent") && stdout.contains("no knot: P <"),
        "{stdout}"
    );
}

/// `run.target.budget_law` raises the budget where it says, and only there: the point at
/// Γ = 1e-2 runs one round more (its 8 realizations extended to 8 turnover times), the other
/// stops at the common budget, and both report their own.
#[test]
fn a_budget_law_raises_the_budget_of_its_points_only() {
    let ws = Workspace::new();
    let text = target_manifest().replace(
        "max_turnover_times: 32}",
        "max_turnover_times: 32, budget_law: {by: rigidity, points: [[1e-3, 0], [1e-2, 64]]}}",
    );
    let m = ws.write("m.yaml", &text);
    let out = ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    // 2 + 2 + 4 realizations then 8 extended at each point, and 8 extended again at 1e-2.
    assert_eq!(computed_in_all_rounds(&out), 40, "{out:?}");
    let s = summaries(&ws, "r.jsonl");
    let got: Vec<_> = s
        .iter()
        .map(|s| (s.max_turnover_times, s.turnover_times, s.rounds, s.standing))
        .collect();
    assert_eq!(
        got,
        [
            (32.0, 32.0, 4, Standing::BudgetSpent),
            (64.0, 64.0, 5, Standing::BudgetSpent)
        ]
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("at most 32 turnover times per point (64 at {\"rigidity\":0.01} by run.target.budget_law)"),
        "{stdout}"
    );
}

#[test]
fn a_target_the_cache_settles_computes_nothing_and_pools_with_a_fixed_run() {
    let ws = Workspace::new();
    // A fixed run of the target's last size first: every round reads a prefix of its
    // trajectories, and the target run computes nothing.
    let fixed = ws.write(
        "fixed.yaml",
        &manifest("Target", "[1e-3, 1e-2]", 4.0).replace("realizations: 2", "realizations: 8"),
    );
    ws.run(&fixed, "cache", &["--no-report"]);
    let m = ws.write("m.yaml", &target_manifest());
    let first = ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    assert_eq!(computed_in_all_rounds(&first), 0);
    assert_eq!(summaries(&ws, "r.jsonl").len(), 2);
    let files = ws.cache_files("cache");
    // Settled: nothing computed, nothing in the cache changed, the same summaries.
    let before = summaries(&ws, "r.jsonl");
    let again = ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    assert_eq!(computed_in_all_rounds(&again), 0);
    assert!(!String::from_utf8_lossy(&again.stderr).contains("to run on"));
    assert_eq!(ws.cache_files("cache"), files);
    assert_eq!(summaries(&ws, "r.jsonl"), before);
    // `plan` sees the settled plan: 8 realizations of 4 per point, all cached.
    let text = plan_with_results(&ws, &m);
    assert!(
        text.contains("total: 16 realizations, 16 cached, 0 to run"),
        "{text}"
    );
    assert!(text.contains("estimate of the target"), "{text}");
    // Both points have a complete pilot in the cache: its measured rate prices them.
    assert_eq!(text.matches("CPU at the pilot's rate").count(), 2, "{text}");
}

/// `runner slurm` writes the array of the current round, and nothing once the target is settled.
#[test]
fn slurm_submits_the_current_round_until_the_target_is_settled() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    let slurm = |cache: &str, out: &str| {
        std::process::Command::new(crate::run_cache::BIN)
            .args(["slurm", "--shards", "2", "--cache-dir"])
            .arg(ws.path(cache))
            .arg("--out")
            .arg(ws.path(out))
            .arg(&m)
            .current_dir(ws.path(""))
            .output()
            .unwrap()
    };
    let first = slurm("cache", "first.sbatch");
    let text = String::from_utf8_lossy(&first.stdout);
    assert!(first.status.success(), "{text}");
    assert!(text.contains("round 1 of 2 × 2 to run"), "{text}");
    let script = std::fs::read_to_string(ws.path("first.sbatch")).unwrap();
    assert!(
        script.contains("--shard \"$SLURM_ARRAY_TASK_ID/2\""),
        "{script}"
    );
    // Each array task computes its shard of the round, and only of that round.
    for shard in ["0/2", "1/2"] {
        ws.run(&m, "cache", &["--shard", shard, "--jobs", "1"]);
    }
    assert_eq!(
        ws.hashes(&m, "cache").len(),
        2 * 4,
        "round 2 is next: 4 per point"
    );
    let second = slurm("cache", "second.sbatch");
    let text = String::from_utf8_lossy(&second.stdout);
    assert!(text.contains("round 2 of 4 × 2 to run"), "{text}");
    ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    let settled = slurm("cache", "settled.sbatch");
    let text = String::from_utf8_lossy(&settled.stdout);
    assert!(
        settled.status.success() && text.contains("nothing to submit"),
        "{text}"
    );
    assert!(!ws.path("settled.sbatch").exists());
}

/// The report of a target run has the target table (each point's size, spending and
/// statistics) and sends the duration row to it; `plan` names the round; a fixed run's report
/// has neither.
#[test]
fn a_target_report_tables_each_points_target_and_a_fixed_report_does_not() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    let report = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    assert!(report.contains("| Target relative error | Budget (turnover times) |"));
    assert!(report.contains(
        "| Duration per realization | per point: see the target table (transient 0.5 discarded) |"
    ));
    // No knot at either point: each spends its 32 turnover times in 4 rounds, 8 × 4 at the
    // end, with P's upper bound and no relative error.
    for s in summaries(&ws, "r.jsonl") {
        let bound = runner::format::sig(s.upper_bound_95.unwrap());
        let row = format!(
            " | 0.3 | 32 | budget spent | 4 | 8 × 4 | 32 | no knot: < {bound} (95 % upper bound) | — |\n"
        );
        assert!(report.contains(&row), "{row} not in\n{report}");
    }
    let rows = report
        .matches(" | 0.3 | 32 | budget spent | 4 | 8 × 4 | 32 |")
        .count();
    assert_eq!(rows, 2, "{report}");

    let text = plan_with_results(&ws, &m);
    assert!(
        text.contains("\nrun: precision target, round 4 ("),
        "{text}"
    );
    assert!(!text.contains("run: duration"), "{text}");

    let fixed = ws.write(
        "fixed.yaml",
        &crate::run_cache::manifest("Fixed", "[1e-3]", 2.0),
    );
    ws.run(&fixed, "cache", &["--jobs", "2"]);
    let report = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    assert!(report.contains("# Fixed"), "{report}");
    assert!(!report.contains("Precision target"), "{report}");
    assert!(
        report
            .contains("| Duration per realization | 2 turnover times (transient 0.5 discarded) |"),
        "{report}"
    );
}

/// `runner plan` of manifest `m` against the workspace's `r.jsonl` and `cache`: its stdout.
fn plan_with_results(ws: &Workspace, m: &std::path::Path) -> String {
    let plan = std::process::Command::new(crate::run_cache::BIN)
        .args(["plan", "--results"])
        .arg(ws.path("r.jsonl"))
        .arg("--cache-dir")
        .arg(ws.path("cache"))
        .arg(m)
        .output()
        .unwrap();
    String::from_utf8_lossy(&plan.stdout).into_owned()
}

/// The tiny sweep's target with every round adding realizations (`extend: false`), 2 × 2
/// turnover times first, and a budget of `budget` turnover times per point.
fn adding_manifest(budget: u32) -> String {
    manifest("Target", "[1e-3, 1e-2]", 2.0).replace(
        "  checkpoint_every: 1\n",
        &format!(
            "  checkpoint_every: 1\n  target: {{relative_error: 0.3, max_turnover_times: {budget}, extend: false}}\n"
        ),
    )
}

/// A compact results file's lines as JSON, without the realizations' own timings and dates
/// (`computed`, `wall_seconds`): what two runs of the same realizations share bit for bit.
fn without_timings(ws: &Workspace, results: &str) -> Vec<serde_json::Value> {
    std::fs::read_to_string(ws.path(results))
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            if let Some(o) = v.as_object_mut() {
                o.remove("computed");
                o.remove("wall_seconds");
            }
            v
        })
        .collect()
}

/// Issue 24, item 4: committed results that grow. A committed target whose rounds add
/// realizations is raised on a machine without the cache (the compact results only, which
/// hold no end state): only the new realizations are computed, and the compact results are
/// those of a run of the larger target from scratch, whatever `-j`.
#[test]
fn committed_results_grow_by_new_realizations_only() {
    let ws = Workspace::new();
    let small = ws.write("small.yaml", &adding_manifest(8));
    let first = ws.run(&small, "first", &["--jobs", "2", "--results", "r.jsonl"]);
    // 2 × 2, then 4 × 2: the budget of 8.
    assert_eq!(computed_in_all_rounds(&first), 2 * 4);
    for s in summaries(&ws, "r.jsonl") {
        assert_eq!(
            (s.standing, s.realizations, s.duration),
            (Standing::BudgetSpent, 4, 2.0)
        );
    }
    // A fresh machine: the committed compact results, no cache. 4 → 8 → 16 realizations of 2.
    let large = ws.write("large.yaml", &adding_manifest(32));
    let grown = ws.run(&large, "fresh", &["--jobs", "2", "--results", "r.jsonl"]);
    assert_eq!(computed_in_all_rounds(&grown), 2 * 12, "only the new ones");
    let records = |cache: &str| {
        count_ending(&ws.path(cache), ".json") - count_ending(&ws.path(cache), ".ckpt.json")
    };
    assert_eq!(records("fresh"), 2 * 12);
    for s in summaries(&ws, "r.jsonl") {
        assert_eq!(
            (s.standing, s.realizations, s.duration),
            (Standing::BudgetSpent, 16, 2.0)
        );
        assert_eq!(s.rounds, 4);
    }
    // The same target from scratch, on one core.
    let scratch = ws.run(&large, "scratch", &["--jobs", "1", "--results", "s.jsonl"]);
    assert_eq!(computed_in_all_rounds(&scratch), 2 * 16);
    assert_eq!(
        without_timings(&ws, "r.jsonl"),
        without_timings(&ws, "s.jsonl")
    );
    // Written again from the same records, the file is the same bytes.
    let before = std::fs::read(ws.path("r.jsonl")).unwrap();
    let again = ws.run(&large, "fresh", &["--jobs", "2", "--results", "r.jsonl"]);
    assert_eq!(computed_in_all_rounds(&again), 0);
    assert_eq!(std::fs::read(ws.path("r.jsonl")).unwrap(), before);
}

/// Issue 24, item 2: a report lists the other committed results that hold its points'
/// configurations (whatever their length), with their realizations, turnover times and P;
/// never its own file, and nothing where there are none.
#[test]
fn a_report_lists_the_same_configurations_in_other_committed_results() {
    let ws = Workspace::new();
    // `other` runs Γ = 1e-3 only, 3 turnover times; `tiny` both, 2.
    let other = ws.write(
        "other.yaml",
        &manifest("Other", "[1e-3]", 3.0).replace("name: tiny", "name: other"),
    );
    ws.run(&other, "c1", &["--jobs", "2"]);
    let alone = std::fs::read_to_string(ws.path("reports/other.md")).unwrap();
    assert!(!alone.contains("other committed results"), "{alone}");
    let m = ws.write("m.yaml", &manifest("Mine", "[1e-3, 1e-2]", 2.0));
    ws.run(&m, "c2", &["--jobs", "2"]);
    assert!(ws.path("results/tiny/base.jsonl").is_file());
    let report = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    assert!(report.contains("other committed results"), "{report}");
    let rows: Vec<&str> = report
        .lines()
        .filter(|l| l.contains("| `other/base` |"))
        .collect();
    assert_eq!(rows.len(), 1, "Γ = 1e-3 only: {report}");
    let numerics = format!("| `{}` | 2 | 2 | 6.00 | 0 [0, ", engine::NUMERICS_VERSION);
    assert!(rows[0].contains(&numerics), "{}", rows[0]);
    assert!(
        !report.contains("`tiny/base`"),
        "its own file is not listed"
    );
    // Rendered again, `other` lists `tiny`'s realizations of Γ = 1e-3 (2 × 2 turnover times).
    let again = std::process::Command::new(crate::run_cache::BIN)
        .args(["report", "--cache-dir"])
        .arg(ws.path("c1"))
        .arg("--reports-dir")
        .arg(ws.path("reports"))
        .arg("--templates-dir")
        .arg(crate::run_cache::TEMPLATES)
        .arg(&other)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    assert!(again.status.success());
    let listed = std::fs::read_to_string(ws.path("reports/other.md")).unwrap();
    let rows: Vec<&str> = listed
        .lines()
        .filter(|l| l.contains("| `tiny/base` |"))
        .collect();
    assert_eq!(rows.len(), 1, "{listed}");
    assert!(rows[0].contains("| 2 | 2 | 4.00 | 0 [0, "), "{}", rows[0]);
}

/// After a numerics bump a target campaign's compact results are of the earlier version, and
/// this runner has computed none of its first round: the report replays the rounds at the
/// results' version and shows the campaign where it stood (4 rounds, 8 × 4 per point), not
/// this runner's first round (2 × 2), while `plan` starts this runner's campaign at round 1.
#[test]
fn a_target_report_after_a_numerics_bump_shows_the_rounds_it_ran() {
    use crate::results::{relabelled, OLDER};
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    let plan = runner::manifest::load(&m, &Default::default()).unwrap();
    let cache = runner::cache::Cache::new(ws.path("cache"));
    let (last_round, _) =
        runner::target::at_current_round(&plan, &cache, &ws.path("r.jsonl")).unwrap();
    let file = ResultsFile::read(&ws.path("r.jsonl")).unwrap();
    relabelled(&file, &last_round, OLDER, None)
        .write(&ws.path("older.jsonl"))
        .unwrap();
    // `runner SUB` on the older results, from an empty cache.
    let older_run = |sub: &str, extra: &[&str]| {
        std::process::Command::new(crate::run_cache::BIN)
            .arg(sub)
            .arg("--cache-dir")
            .arg(ws.path("empty-cache"))
            .arg("--results")
            .arg(ws.path("older.jsonl"))
            .args(extra)
            .arg(&m)
            .current_dir(ws.path(""))
            .output()
            .unwrap()
    };
    let reports = ws.path("older-reports");
    let out = older_run(
        "report",
        &[
            "--reports-dir",
            reports.to_str().unwrap(),
            "--templates-dir",
            crate::run_cache::TEMPLATES,
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = std::fs::read_to_string(ws.path("older-reports/tiny.md")).unwrap();
    assert!(
        report.contains(&format!("| Engine version | `{OLDER}` (this runner: `")),
        "{report}"
    );
    let rows = report
        .matches(" | 0.3 | 32 | budget spent | 4 | 8 × 4 | 32 |")
        .count();
    assert_eq!(rows, 2, "{report}");
    assert!(
        report.contains("| Realizations found / planned | 16 / 16 |"),
        "{report}"
    );

    let plan_text = older_run("plan", &[]);
    let text = String::from_utf8_lossy(&plan_text.stdout);
    assert!(
        text.contains("\nrun: precision target, round 1 ("),
        "{text}"
    );
}

/// `--only` runs the rounds of the selected points alone, with the keys of the whole plan and
/// no compact results; the whole run then computes only the rest and ends with the
/// realizations of a run made in one go.
#[test]
fn a_run_of_some_points_is_part_of_the_whole_plan() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    let part = ws.run(
        &m,
        "cache",
        &[
            "--jobs",
            "2",
            "--only",
            "rigidity=1e-3",
            "--results",
            "r.jsonl",
        ],
    );
    // The point's 2 + 2 + 4 realizations, then its 8 extended: half of the whole run's 32.
    assert_eq!(computed_in_all_rounds(&part), 16, "{part:?}");
    assert!(
        !ws.path("r.jsonl").exists(),
        "a part writes no compact results"
    );
    let rest = ws.run(&m, "cache", &["--jobs", "2", "--results", "r.jsonl"]);
    assert_eq!(computed_in_all_rounds(&rest), 16);
    ws.run(&m, "one", &["--jobs", "2", "--results", "one.jsonl"]);
    assert_eq!(ws.hashes(&m, "cache"), ws.hashes(&m, "one"));
    assert_eq!(summaries(&ws, "r.jsonl"), summaries(&ws, "one.jsonl"));
}

/// A point run ahead of the others (`--only`) keeps every round it ran in the compact
/// results, though the plan's lockstep round is still the first: a run from them alone (a
/// fresh cache, as on a new machine) computes only the other point's realizations and ends
/// with the standing of a run made in one go.
#[test]
fn compact_results_keep_the_rounds_a_point_ran_ahead() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &target_manifest());
    let part = ws.run(&m, "cache", &["--jobs", "2", "--only", "rigidity=1e-3"]);
    assert_eq!(computed_in_all_rounds(&part), 16, "{part:?}");
    let export = std::process::Command::new(env!("CARGO_BIN_EXE_runner"))
        .args(["export-results", "--cache-dir"])
        .arg(ws.path("cache"))
        .arg("--out")
        .arg(ws.path("part.jsonl"))
        .arg(&m)
        .output()
        .unwrap();
    assert!(export.status.success(), "{export:?}");
    // Counted against the points' own rounds: 8 of the point's 8 and the other's first 2.
    let said = String::from_utf8_lossy(&export.stdout);
    assert!(said.contains("8 of 10 realizations"), "{said}");
    // The point's final 8 realizations, not the 2 of the plan's first round.
    let kept = ResultsFile::read(&ws.path("part.jsonl")).unwrap();
    assert_eq!(kept.realizations.len(), 8);
    let resumed = ws.run(&m, "fresh", &["--jobs", "2", "--results", "part.jsonl"]);
    assert_eq!(computed_in_all_rounds(&resumed), 16, "{resumed:?}");
    ws.run(&m, "one", &["--jobs", "2", "--results", "one.jsonl"]);
    assert_eq!(summaries(&ws, "part.jsonl"), summaries(&ws, "one.jsonl"));
}
