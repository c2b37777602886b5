//! Compact results (issue 9): a report rendered from them, with no cache, is byte-identical to
//! the report rendered from the cache, and a damaged file is refused with the line named.

use super::report::{gamma_sweep, render, templates};
use super::run_cache::{manifest, Workspace, BIN, TEMPLATES};
use runner::results::{Header, ResultsFile};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

/// Every file under `dir` (relative path → bytes).
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn runner(ws: &Workspace, args: &[&str], manifest: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .arg("--templates-dir")
        .arg(TEMPLATES)
        .arg(manifest)
        .current_dir(ws.path(""))
        .output()
        .unwrap()
}

#[test]
fn report_from_compact_results_without_the_cache_is_byte_identical() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("Compact", "[1e-3, 1e-2]", 3.0));
    ws.run(&m, "results/cache", &["--jobs", "2"]);
    let written_by_run = std::fs::read(ws.path("results/tiny/base.jsonl"))
        .expect("runner run writes the compact results beside its report");
    let from_cache = tree(&ws.path("reports"));
    // The report, its summary and the one figure a knot-free run draws (conformations).
    assert!(
        from_cache.contains_key("tiny.md")
            && from_cache.contains_key("tiny/summary.json")
            && from_cache.contains_key("tiny/conformations.svg"),
        "{:?}",
        from_cache.keys()
    );

    let export = Command::new(BIN)
        .args(["export-results", "--cache-dir"])
        .arg(ws.path("results/cache"))
        .arg(&m)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&export.stdout);
    assert!(
        export.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&export.stderr)
    );
    assert!(said.contains("4 of 4 realizations"), "{said}");
    assert!(
        said.contains("compact results: results/tiny/base.jsonl"),
        "{said}"
    );
    let file = ws.path("results/tiny/base.jsonl");
    let bytes = std::fs::read(&file).unwrap();
    assert_eq!(bytes, written_by_run);
    assert_eq!(
        bytes.iter().filter(|&&b| b == b'\n').count(),
        5,
        "header + 4 lines"
    );

    // The records carry the build's commit and their dates, and the report prints them.
    let compact = ResultsFile::read(&file).unwrap();
    let computed = compact.realizations[0]
        .computed
        .clone()
        .expect("provenance recorded");
    assert_eq!(computed.commit, runner::provenance::build_commit());
    let md = String::from_utf8_lossy(&from_cache["tiny.md"]).to_string();
    assert!(
        md.contains(&computed.commit),
        "commit missing from the report"
    );
    assert!(
        md.contains(&computed.started[..10]),
        "date missing from the report"
    );

    // `plan` and `status` say how much of the plan the compact results hold.
    for cmd in ["plan", "status"] {
        let out = Command::new(BIN)
            .args([cmd, "--cache-dir"])
            .arg(ws.path("results/cache"))
            .arg(&m)
            .current_dir(ws.path(""))
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(
            said.contains("compact results results/tiny/base.jsonl: 4 of 4 realizations"),
            "{cmd}: {said}"
        );
    }

    // Exporting again gives the same bytes.
    let again = Command::new(BIN)
        .args(["export-results", "--cache-dir"])
        .arg(ws.path("results/cache"))
        .arg(&m)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    assert!(again.status.success());
    assert_eq!(std::fs::read(&file).unwrap(), bytes);

    // Where both hold a realization, the compact results win: their provenance is the report's.
    let fake = "f".repeat(40);
    let edited = String::from_utf8(bytes.clone())
        .unwrap()
        .replace(&computed.commit, &fake);
    std::fs::write(ws.path("edited.jsonl"), edited).unwrap();
    let out = runner(
        &ws,
        &[
            "report",
            "--cache-dir",
            "results/cache",
            "--reports-dir",
            "edited",
            "--results",
            "edited.jsonl",
        ],
        &m,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(ws.path("edited/tiny.md")).unwrap();
    assert!(md.contains(&fake) && !md.contains(&computed.commit), "{md}");

    std::fs::remove_dir_all(ws.path("results/cache")).unwrap();
    std::fs::remove_dir_all(ws.path("reports")).unwrap();
    let out = runner(
        &ws,
        &[
            "report",
            "--cache-dir",
            "results/cache",
            "--reports-dir",
            "reports",
        ],
        &m,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("4 realization(s) read from the compact results"),
        "{err}"
    );
    let from_compact = tree(&ws.path("reports"));
    assert_eq!(
        from_compact.keys().collect::<Vec<_>>(),
        from_cache.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in &from_cache {
        assert!(from_compact[name] == *bytes, "{name} differs");
    }
    assert!(
        !ws.path("results/cache").exists(),
        "report must compute nothing"
    );
}

/// The synthetic sweep with the keys that its settings hash to (as the cache's are).
fn keyed_sweep() -> runner::report::ReportInput {
    let mut input = gamma_sweep();
    for r in &mut input.records {
        r.key = r.settings.key().unwrap();
    }
    input
}

#[test]
fn synthetic_records_survive_the_file_and_render_the_same_report() {
    let input = keyed_sweep();
    let file = ResultsFile {
        header: Header {
            format: runner::results::FORMAT.into(),
            version: runner::results::VERSION,
            name: input.name.clone(),
            profile: input.profile.clone(),
            engine_version: engine::NUMERICS_VERSION.into(),
            realizations: 0,
            ftle: input.ftle.clone(),
            targets: Vec::new(),
        },
        realizations: input.records.clone(),
    };
    // A record whose key is not its settings' is refused.
    let mut forged = file.clone();
    forged.realizations[0].key = "0".repeat(64);
    let e = forged.to_bytes().unwrap_err().to_string();
    assert!(e.contains("is not that of its settings"), "{e}");
    let bytes = file.to_bytes().unwrap();
    let back =
        ResultsFile::parse(Path::new("x.jsonl"), std::str::from_utf8(&bytes).unwrap()).unwrap();
    assert_eq!(
        back.realizations, input.records,
        "records come back exactly"
    );
    // Knotted series with located portions compress well: runs, not one entry per sample.
    let json_size: usize = input
        .records
        .iter()
        .map(|r| serde_json::to_vec(r).unwrap().len())
        .sum();
    assert!(
        bytes.len() * 3 < json_size,
        "{} vs {json_size}",
        bytes.len()
    );

    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    render(&input, &templates(), a.path()).unwrap();
    let decoded = runner::report::ReportInput {
        records: back.realizations,
        ftle: back.header.ftle,
        ..input.clone()
    };
    render(&decoded, &templates(), b.path()).unwrap();
    let (ta, tb) = (tree(a.path()), tree(b.path()));
    assert_eq!(ta.len(), tb.len());
    for (name, bytes) in &ta {
        assert!(tb[name] == *bytes, "{name} differs");
    }
}

#[test]
fn damaged_results_files_are_refused_with_the_line_named() {
    let input = keyed_sweep();
    let file = ResultsFile {
        header: Header {
            format: runner::results::FORMAT.into(),
            version: runner::results::VERSION,
            name: "gamma".into(),
            profile: "test".into(),
            engine_version: engine::NUMERICS_VERSION.into(),
            realizations: 0,
            ftle: Vec::new(),
            targets: Vec::new(),
        },
        realizations: input.records[..3].to_vec(),
    };
    let text = String::from_utf8(file.to_bytes().unwrap()).unwrap();
    let parse = |t: &str| {
        ResultsFile::parse(Path::new("r.jsonl"), t)
            .unwrap_err()
            .to_string()
    };
    let lines: Vec<&str> = text.lines().collect();

    let truncated = lines[..3].join("\n");
    assert!(
        parse(&truncated).contains("line 1: header field `realizations` is 3, but 2 lines follow")
    );
    let cut = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    assert!(parse(&cut).contains("r.jsonl, line 3:"), "{}", parse(&cut));
    let newer = text.replacen("\"version\":2", "\"version\":3", 1);
    assert!(
        parse(&newer).contains("`version` is 3, this runner reads versions 1 and 2"),
        "{}",
        parse(&newer)
    );
    // A version 1 file (keyed with durations) holding records of format 2 is refused, never
    // read under the other key scheme.
    let older = text.replacen("\"version\":2", "\"version\":1", 1);
    assert!(
        parse(&older).contains("line 2: a realization of record format 2 in a version 1 file"),
        "{}",
        parse(&older)
    );
    assert!(parse("{\"a\": 1}").contains("`format` is missing"));
    // A result edited by hand: its settings no longer hash to its key.
    let edited = text.replacen("\"realization\":0", "\"realization\":7", 2);
    assert!(
        parse(&edited).contains("is not that of its settings"),
        "{}",
        parse(&edited)
    );
    let unknown = text.replacen("\"seed\":", "\"sed\":1,\"seed\":", 1);
    assert!(
        parse(&unknown).contains("line 2: unknown field `sed`"),
        "{}",
        parse(&unknown)
    );

    // Through the binary: exit ≠ 0 and the message, no panic.
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("Damaged", "[1e-3]", 1.0));
    std::fs::write(ws.path("bad.jsonl"), &cut).unwrap();
    let out = runner(&ws, &["report", "--results", "bad.jsonl"], &m);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.jsonl, line 3:"));
}

/// Issue 9: `runner run` recomputed every realization that only the committed compact results
/// held (a fresh clone has no cache). They count as done, for `run` and for `plan`; moving the
/// file away computes them again.
#[test]
fn regression_issue_9_run_does_not_recompute_what_the_compact_results_hold() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("Committed", "[1e-3, 1e-2]", 3.0));
    let first = ws.run(&m, "results/cache", &["--jobs", "2"]);
    assert_eq!(super::run_cache::computed(&first), 4);
    let report = tree(&ws.path("reports"));
    assert!(ws.path("results/tiny/base.jsonl").is_file());

    // A fresh clone: the committed compact results and no cache.
    std::fs::remove_dir_all(ws.path("results/cache")).unwrap();
    let plan = Command::new(BIN)
        .args(["plan", "--cache-dir", "results/cache"])
        .arg(&m)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&plan.stdout);
    assert!(
        said.contains("4 realizations, 4 cached (4 of them only in the compact results), 0 to run"),
        "{said}"
    );
    assert!(said.contains("2/2 cached"), "{said}");
    let again = ws.run(&m, "results/cache", &["--jobs", "2"]);
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(super::run_cache::computed(&again), 0, "{err}");
    assert!(
        err.contains("cached 4 (4 of them only in the compact results)"),
        "{err}"
    );
    assert_eq!(
        super::run_cache::count_ending(&ws.path("results/cache"), ".json"),
        0,
        "nothing was written to the cache"
    );
    let rerendered = tree(&ws.path("reports"));
    assert_eq!(
        rerendered.keys().collect::<Vec<_>>(),
        report.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in &report {
        assert!(rerendered[name] == *bytes, "{name} differs");
    }

    // Moving the file away forces a fresh run.
    std::fs::rename(ws.path("results/tiny/base.jsonl"), ws.path("moved.jsonl")).unwrap();
    let fresh = ws.run(&m, "results/cache", &["--jobs", "2"]);
    assert_eq!(super::run_cache::computed(&fresh), 4);

    // A damaged file is refused before anything is computed, with the fix named.
    std::fs::remove_dir_all(ws.path("results/cache")).unwrap();
    std::fs::write(ws.path("results/tiny/base.jsonl"), "not json\n").unwrap();
    let out = ws
        .command(&m, "results/cache", &["--jobs", "2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("base.jsonl") && err.contains("move it away"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        super::run_cache::count_ending(&ws.path("results/cache"), ".json"),
        0
    );
}

/// A numerics version no runner has: the synthetic earlier version of these tests.
pub(crate) const OLDER: &str = "knotflow-numerics-test-0";

/// `file`'s realizations as a runner of numerics `version` would have stored them: each keyed,
/// seeded and set by `plan` rekeyed at `version` (the library's own route), its provenance
/// marked with `commit` (when given) so that a report shows whose realizations it drew.
pub(crate) fn relabelled(
    file: &ResultsFile,
    plan: &runner::plan::Plan,
    version: &str,
    commit: Option<&str>,
) -> ResultsFile {
    let older = plan.with_engine_version(version).unwrap();
    let mut out = file.clone();
    out.header.engine_version = version.into();
    for r in &mut out.realizations {
        let i = plan.tasks.iter().position(|t| t.key == r.key).unwrap();
        let t = &older.tasks[i];
        (r.key, r.seed, r.settings) = (t.key.clone(), t.seed, older.settings(t));
        r.engine_version = version.into();
        if let Some(c) = commit {
            r.computed.as_mut().unwrap().commit = c.into();
        }
    }
    out
}

/// Issue 9: a numerics bump changes every key, so committed compact results of the earlier
/// version matched nothing and the committed report could not be rendered until recomputed.
/// `report` renders them at their version and says so; `run`, `plan` and `status` do not count
/// them as done, and `run` recomputes them and exports the new ones. Once the cache holds the
/// new version's realizations the report shows those.
#[test]
fn compact_results_of_an_earlier_numerics_version_render_but_are_not_done() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("Older", "[1e-3, 1e-2]", 3.0));
    ws.run(&m, "results/cache", &["--jobs", "2"]);
    let current = tree(&ws.path("reports"));
    let plan = runner::manifest::load(&m, &Default::default()).unwrap();
    let file = ws.path("results/tiny/base.jsonl");
    let fake = "e".repeat(40);
    let mut older = relabelled(
        &ResultsFile::read(&file).unwrap(),
        &plan,
        OLDER,
        Some(&fake),
    );
    // Their FTLE too is keyed by the numerics version: the report finds it at theirs.
    older.header.ftle = vec![runner::ftle::FtleResult {
        settings: runner::ftle::FtleSettings {
            engine: OLDER.into(),
            ..runner::ftle::FtleSettings::default_for("L7").unwrap()
        },
        rows: vec![runner::ftle::HorizonRow {
            horizon: 100.0,
            mean: 0.0123,
            std_error: 0.0004,
            chaotic_fraction: 0.5,
            chaotic_mean: Some(0.0246),
        }],
    }];
    older.write(&file).unwrap();
    let older_bytes = std::fs::read(&file).unwrap();
    std::fs::remove_dir_all(ws.path("results/cache")).unwrap();

    let out = runner(
        &ws,
        &[
            "report",
            "--cache-dir",
            "results/cache",
            "--reports-dir",
            "older",
        ],
        &m,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains(&format!("the report shows them at `{OLDER}`"))
            && err.contains("4 realization(s) read from the compact results"),
        "{err}"
    );
    let md = std::fs::read_to_string(ws.path("older/tiny.md")).unwrap();
    let row = format!(
        "| Engine version | `{OLDER}` (this runner: `{}`; `runner run` would recompute) |",
        engine::NUMERICS_VERSION
    );
    assert!(md.contains(&row), "{md}");
    assert!(
        md.contains("| Realizations found / planned | 4 / 4 |"),
        "{md}"
    );
    assert!(md.contains(&fake), "the older realizations' provenance");
    assert!(
        md.contains("## Finite-time Lyapunov exponents") && md.contains("| 0.0123 |"),
        "{md}"
    );
    assert!(md.contains(&older.realizations[0].key) && !md.contains(&plan.tasks[0].key));
    let summary = std::fs::read_to_string(ws.path("older/tiny/summary.json")).unwrap();
    assert!(
        summary.contains(&format!(
            "\"runner_engine_version\": \"{}\"",
            engine::NUMERICS_VERSION
        )),
        "{summary}"
    );
    // Same series, same statistics: every figure and its data are those of the current report.
    let shown = tree(&ws.path("older"));
    let figures: Vec<&String> = current
        .keys()
        .filter(|k| k.ends_with(".csv") || k.ends_with(".svg"))
        .collect();
    assert!(
        figures.iter().any(|k| k.ends_with("conformations.svg")),
        "{figures:?}"
    );
    for k in figures {
        assert!(shown[k] == current[k], "{k} differs");
    }

    // Not done for this runner: `plan` and `status` say so, and why.
    for cmd in ["plan", "status"] {
        let out = runner_plain(&ws, &[cmd, "--cache-dir", "results/cache"], &m);
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{cmd}: {said}");
        assert!(
            said.contains("base.jsonl: 0 of 4 realizations")
                && said.contains(&format!("computed with engine numerics `{OLDER}`"))
                && said.contains("`report` shows the 4 of them"),
            "{cmd}: {said}"
        );
    }
    let said = String::from_utf8_lossy(
        &runner_plain(&ws, &["plan", "--cache-dir", "results/cache"], &m).stdout,
    )
    .to_string();
    assert!(
        said.contains("4 realizations, 0 cached, 4 to run"),
        "{said}"
    );
    let said = String::from_utf8_lossy(
        &runner_plain(&ws, &["status", "--cache-dir", "results/cache"], &m).stdout,
    )
    .to_string();
    assert!(
        said.contains(
            "total: 0 completed, 0 failed, 0 running, 0 stale claims, 0 paused, 4 missing of 4"
        ),
        "{said}"
    );

    // While other runners hold every realization, `run --no-wait` computes nothing: its report
    // shows the older results, and it leaves their file as it is (the two on disk agree).
    std::fs::create_dir_all(ws.path("results/cache")).unwrap();
    let now = runner::lease::unix_now();
    for t in &plan.tasks {
        let lease = runner::lease::Lease {
            host: "another-host".into(),
            pid: 1,
            token: "t".into(),
            started: now,
            heartbeat: now + 3600.0,
        };
        std::fs::write(
            ws.path(&format!("results/cache/{}.lease", t.key)),
            serde_json::to_vec(&lease).unwrap(),
        )
        .unwrap();
    }
    let busy = ws.run(&m, "results/cache", &["--jobs", "2", "--no-wait"]);
    let err = String::from_utf8_lossy(&busy.stderr);
    assert_eq!(super::run_cache::computed(&busy), 0, "{err}");
    assert!(err.contains("none of them counts as done"), "{err}");
    assert!(
        err.contains("left to other runners 4") && err.contains("base.jsonl left as it is"),
        "{err}"
    );
    let md = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    assert!(md.contains(&row), "{md}");
    assert_eq!(std::fs::read(&file).unwrap(), older_bytes);
    for t in &plan.tasks {
        std::fs::remove_file(ws.path(&format!("results/cache/{}.lease", t.key))).unwrap();
    }

    // `run` recomputes them all, renders this runner's and exports them over the older file.
    let again = ws.run(&m, "results/cache", &["--jobs", "2"]);
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(super::run_cache::computed(&again), 4, "{err}");
    assert!(
        err.contains(&format!(
            "none of them belong to it, only the 4 realization(s) the cache holds at `{}` are used",
            engine::NUMERICS_VERSION
        )),
        "{err}"
    );
    let md = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    let plain = format!("| Engine version | `{}` |", engine::NUMERICS_VERSION);
    assert!(md.contains(&plain) && !md.contains(&fake), "{md}");
    let exported = ResultsFile::read(&file).unwrap();
    assert_eq!(exported.header.engine_version, engine::NUMERICS_VERSION);
    assert_eq!(exported.realizations.len(), 4);
    assert!(
        !std::fs::read_to_string(ws.path("reports/tiny/summary.json"))
            .unwrap()
            .contains("runner_engine_version")
    );

    // The cache now holds this version's realizations: they win over older compact results.
    std::fs::write(ws.path("older.jsonl"), &older_bytes).unwrap();
    let out = runner(
        &ws,
        &[
            "report",
            "--cache-dir",
            "results/cache",
            "--reports-dir",
            "newer",
            "--results",
            "older.jsonl",
        ],
        &m,
    );
    assert!(out.status.success());
    let md = std::fs::read_to_string(ws.path("newer/tiny.md")).unwrap();
    assert!(md.contains(&plain) && !md.contains(&fake), "{md}");
    assert!(
        md.contains("| Realizations found / planned | 4 / 4 |"),
        "{md}"
    );
}

/// `runner CMD ARGS MANIFEST` in the workspace, without report flags.
fn runner_plain(ws: &Workspace, args: &[&str], manifest: &Path) -> Output {
    Command::new(BIN)
        .args(args)
        .arg(manifest)
        .current_dir(ws.path(""))
        .output()
        .unwrap()
}

/// Issue 9: `status` listed realizations held only in the compact results as missing, while
/// `run` and `plan` count them as done. It counts them as `run` does (a failed one as failed)
/// and says how many came from there.
#[test]
fn regression_issue_9_status_counts_compact_results_as_done() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("Status", "[1e-3, 1e-2]", 3.0));
    ws.run(&m, "results/cache", &["--jobs", "2"]);
    let plan = runner::manifest::load(&m, &Default::default()).unwrap();
    // One realization stays in the cache; the others are held only in the compact results.
    for t in &plan.tasks[1..] {
        std::fs::remove_file(ws.path(&format!("results/cache/{}.json", t.key))).unwrap();
    }
    let status = |extra: &[&str]| {
        let mut args = vec!["status", "--cache-dir", "results/cache"];
        args.extend_from_slice(extra);
        let out = runner_plain(&ws, &args, &m);
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let said = status(&[]);
    assert!(
        said.contains("total: 4 completed, 0 failed, 0 running, 0 stale claims, 0 paused, 0 missing (3 of the completed and failed only in the compact results) of 4"),
        "{said}"
    );
    // Point 0 keeps its cached realization 0: one of its two is from the compact results.
    assert!(
        said.contains("0 missing (1 of the completed and failed only in the compact results)")
            && said
                .contains("0 missing (2 of the completed and failed only in the compact results)"),
        "{said}"
    );

    // A failed realization in the compact results counts as failed, not completed.
    let mut file = ResultsFile::read(&ws.path("results/tiny/base.jsonl")).unwrap();
    let last = file.realizations.last_mut().unwrap();
    assert_eq!(last.key, plan.tasks[3].key);
    last.outcome = runner::record::Outcome::Failed {
        error: "test".into(),
        time: Some(1.0),
        recoveries: Vec::new(),
    };
    file.write(&ws.path("failed.jsonl")).unwrap();
    let said = status(&["--results", "failed.jsonl"]);
    assert!(
        said.contains(
            "total: 3 completed, 1 failed, 0 running, 0 stale claims, 0 paused, 0 missing (3 of"
        ),
        "{said}"
    );

    // Without the file they are to compute again, from the end states the cache keeps
    // (paused); an unreadable file is said, not a panic.
    std::fs::write(ws.path("bad.jsonl"), "not json\n").unwrap();
    let said = status(&["--results", "bad.jsonl"]);
    assert!(
        said.contains(
            "total: 1 completed, 0 failed, 0 running, 0 stale claims, 3 paused, 0 missing of 4"
        ),
        "{said}"
    );
    assert!(
        said.contains("warning: ") && said.contains("bad.jsonl, line 1"),
        "{said}"
    );
}
