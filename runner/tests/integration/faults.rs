//! Faults that lose nothing (issue 26), through the real binary: a read-only cache folder, a
//! write that fails half-way (the file-size limit, which every user can set, stands in for a
//! full disk: `write` fails with EFBIG where a full disk gives ENOSPC), a compact results file
//! that cannot be written, and SIGTERM followed by a requeue. Each ends in an error naming the
//! file, or in a resume; finished realizations are never lost or misread.
//!
//! Permission bits do not bind root, so when the suite runs as root the runner is started as
//! user `nobody` for the permission tests ([`unprivileged`]); where it cannot be, they print
//! SKIPPED and the size-limit test still injects its fault.

use crate::run_cache::{
    all_complete, computed, count_ending, manifest, wait_for, Workspace, BIN, DELAY_ENV,
};
use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const NOBODY: u32 = 65534;

fn chmod(path: &Path, mode: u32) {
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap();
}

/// Whether permission bits bind this process (they do not for root): a folder without write
/// permission is made and written into.
fn permissions_bind(dir: &Path) -> bool {
    let probe = dir.join("probe");
    std::fs::create_dir(&probe).unwrap();
    chmod(&probe, 0o555);
    let bound = std::fs::File::create(probe.join("f")).is_err();
    chmod(&probe, 0o755);
    std::fs::remove_dir_all(&probe).unwrap();
    bound
}

/// `cmd` such that permission bits bind it: as it is, or as user `nobody` when this test runs
/// as root. The workspace becomes readable by everyone so that `nobody` can read the manifest.
/// `None` (with the reason printed) where root cannot start the runner as `nobody`: only then
/// is a permission test skipped.
fn unprivileged(ws: &Workspace, mut cmd: Command) -> Option<Command> {
    chmod(&ws.path(""), 0o755);
    if permissions_bind(&ws.path("")) {
        return Some(cmd);
    }
    let as_nobody = Command::new(BIN)
        .arg("--help")
        .uid(NOBODY)
        .gid(NOBODY)
        .stdout(Stdio::null())
        .status();
    if !as_nobody.as_ref().is_ok_and(|s| s.success()) {
        eprintln!("SKIPPED: running as root and the runner cannot run as nobody ({as_nobody:?}): permission bits would not bind");
        return None;
    }
    cmd.uid(NOBODY).gid(NOBODY);
    Some(cmd)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Every file of a folder, by name.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let bytes = std::fs::read(e.path()).unwrap();
            (e.file_name().to_string_lossy().to_string(), bytes)
        })
        .collect()
}

/// A run that stopped at once (exit 1), naming `path` as not writable, without a panic;
/// returns its stderr.
fn refused_as_not_writable(out: Output, path: &Path) -> String {
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(&path.display().to_string()), "{err}");
    assert!(err.contains("not writable"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn a_read_only_cache_folder_is_refused_by_name_and_its_records_still_serve() {
    let ws = Workspace::new();
    let two = ws.write("two.yaml", &manifest("T", "[1e-3, 1e-2]", 2.0));
    let three = ws.write("three.yaml", &manifest("T", "[1e-3, 1e-2, 3e-2]", 2.0));
    ws.run(&two, "cache", &["--no-report"]);
    ws.run(&three, "reference", &["--no-report"]);
    let dir = ws.path("cache");
    let before = files(&dir);
    chmod(&dir, 0o555);
    std::fs::create_dir(ws.path("reports")).unwrap();
    chmod(&ws.path("reports"), 0o777);

    // Two realizations are missing: the run stops before computing them, naming the folder.
    let mut run = ws.command(&three, "cache", &["--no-report"]);
    run.stdout(Stdio::null()).stderr(Stdio::piped());
    let Some(mut run) = unprivileged(&ws, run) else {
        return;
    };
    let err = refused_as_not_writable(run.output().unwrap(), &dir);
    assert!(!err.contains("] computed "), "nothing is computed: {err}");

    // Reading it still works: status counts the four finished realizations, and the report
    // of the manifest it holds renders from it.
    let mut status = Command::new(BIN);
    status
        .current_dir(ws.path(""))
        .args(["status", "--cache-dir"])
        .arg(&dir)
        .arg(&three);
    let Some(mut status) = unprivileged(&ws, status) else {
        return;
    };
    let st = status.output().unwrap();
    let text = String::from_utf8_lossy(&st.stdout);
    assert!(st.status.success(), "{}", stderr(&st));
    assert!(text.contains("total: 4 completed, 0 failed"), "{text}");
    let mut report_cmd = Command::new(BIN);
    report_cmd
        .current_dir(ws.path(""))
        .args(["report", "--cache-dir"])
        .arg(&dir)
        .arg("--reports-dir")
        .arg(ws.path("reports"))
        .arg("--templates-dir")
        .arg(crate::run_cache::TEMPLATES)
        .arg(&two);
    let Some(mut report_cmd) = unprivileged(&ws, report_cmd) else {
        return;
    };
    let rendered = report_cmd.output().unwrap();
    assert!(rendered.status.success(), "{}", stderr(&rendered));
    assert_eq!(files(&dir), before, "the cache is left as it was");

    // Writable again, the run computes only the two missing realizations.
    chmod(&dir, 0o755);
    let resumed = ws.run(&three, "cache", &["--no-report"]);
    assert_eq!(computed(&resumed), 2);
    assert_eq!(ws.hashes(&three, "cache"), ws.hashes(&three, "reference"));
}

/// The runner under a file-size limit of `blocks` 512-byte blocks, with SIGXFSZ ignored so that
/// a write past it fails with EFBIG instead of killing the process (as a full disk fails with
/// ENOSPC).
fn size_limited(cmd: Command, blocks: u32) -> Command {
    let program = cmd.get_program().to_owned();
    let args: Vec<_> = cmd.get_args().map(|a| a.to_owned()).collect();
    let mut sh = Command::new("sh");
    sh.arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {blocks} && exec \"$0\" \"$@\""
        ))
        .arg(program)
        .args(args);
    if let Some(d) = cmd.get_current_dir() {
        sh.current_dir(d);
    }
    for (k, v) in cmd.get_envs() {
        match v {
            Some(v) => sh.env(k, v),
            None => sh.env_remove(k),
        };
    }
    sh
}

#[test]
fn a_write_that_fails_half_way_leaves_no_torn_record_and_the_rerun_completes() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    ws.run(&m, "reference", &["--no-report"]);
    let reference = ws.hashes(&m, "reference");
    assert!(all_complete(&reference));
    let sizes: Vec<u64> = std::fs::read_dir(ws.path("reference"))
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .collect();
    let smallest = *sizes.iter().min().unwrap();
    // A limit below every record: each record's write fails part-way through.
    let blocks = (smallest / 512 / 2).max(1) as u32;

    let mut run = ws.command(&m, "full", &["--no-report", "--jobs", "1"]);
    run.stdout(Stdio::null()).stderr(Stdio::piped());
    let out = size_limited(run, blocks).output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let dir = ws.path("full");
    assert!(err.contains(&dir.display().to_string()), "{err}");
    assert!(err.contains("File too large"), "{err}");
    // No record is torn: every `<key>.json` there is whole (status reads each one), and no
    // temporary file or claim is left behind.
    let partial = ws.hashes(&m, "full");
    assert!(
        !all_complete(&partial),
        "the limit must stop the records: {err}"
    );
    assert!(
        partial.values().all(|d| d.len() == 64 || d == "-"),
        "{partial:?}"
    );
    assert_eq!(count_ending(&dir, ".tmp"), 0);
    assert_eq!(count_ending(&dir, ".lease"), 0);

    let resumed = ws.run(&m, "full", &["--no-report"]);
    assert!(computed(&resumed) > 0);
    assert_eq!(ws.hashes(&m, "full"), reference);
}

#[test]
fn a_results_file_that_cannot_be_written_is_refused_before_any_work() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 2.0));
    for d in ["cache", "reports", "results"] {
        std::fs::create_dir(ws.path(d)).unwrap();
        chmod(&ws.path(d), 0o777);
    }
    // Its folder is read-only, so the file can be neither created nor replaced.
    let results = ws.path("results/tiny.jsonl");
    chmod(&ws.path("results"), 0o555);

    let mut run = ws.command(&m, "cache", &["--jobs", "2"]);
    run.arg("--results").arg(&results);
    run.stdout(Stdio::null()).stderr(Stdio::piped());
    let Some(mut run) = unprivileged(&ws, run) else {
        return;
    };
    let err = refused_as_not_writable(run.output().unwrap(), &results);
    assert!(!err.contains("] computed "), "no work is wasted: {err}");
    assert!(files(&ws.path("cache")).is_empty(), "nothing is started");
    assert_eq!(count_ending(&ws.path("results"), ".tmp"), 0);
    assert!(!results.exists());
}

#[test]
fn a_results_file_that_becomes_unwritable_during_the_run_loses_no_realization() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 2.0));
    for d in ["cache", "reports", "results"] {
        std::fs::create_dir(ws.path(d)).unwrap();
        chmod(&ws.path(d), 0o777);
    }
    let results = ws.path("results/tiny.jsonl");
    let mut run = ws.command(&m, "cache", &["--jobs", "2"]);
    run.arg("--results").arg(&results).env(DELAY_ENV, "5");
    run.stdout(Stdio::null()).stderr(Stdio::piped());
    let Some(mut run) = unprivileged(&ws, run) else {
        return;
    };
    let child = run.spawn().unwrap();
    // A checkpoint means the start-up probe is past: the folder turns read-only mid-run.
    let cache = ws.path("cache");
    wait_for("a checkpoint", Duration::from_secs(60), || {
        count_ending(&cache, ".ckpt.json") > 0
    });
    chmod(&ws.path("results"), 0o555);
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(&results.display().to_string()), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(computed(&out), 4, "{err}");
    assert!(
        all_complete(&ws.hashes(&m, "cache")),
        "every realization is kept in the cache"
    );
    assert!(!results.exists());
    assert_eq!(count_ending(&ws.path("results"), ".tmp"), 0);

    // `export-results` to it fails the same way, with the cache full.
    let mut export = Command::new(BIN);
    export
        .current_dir(ws.path(""))
        .args(["export-results", "--cache-dir"])
        .arg(ws.path("cache"))
        .arg("--out")
        .arg(&results)
        .arg(&m);
    let Some(mut export) = unprivileged(&ws, export) else {
        return;
    };
    let exported = export.output().unwrap();
    assert_eq!(exported.status.code(), Some(1), "{}", stderr(&exported));
    assert!(stderr(&exported).contains(&results.display().to_string()));

    // Writable again, a rerun computes nothing and writes the file from the cache.
    chmod(&ws.path("results"), 0o755);
    let mut again = ws.command(&m, "cache", &[]);
    again.arg("--results").arg(&results);
    let again = again.output().unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(computed(&again), 0);
    let written = std::fs::read_to_string(&results).unwrap();
    assert_eq!(
        written.lines().count(),
        1 + 4,
        "a header and four realizations"
    );
}

#[test]
fn sigterm_then_requeue_resumes_from_the_checkpoint_and_matches_an_uninterrupted_run() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    ws.run(&m, "reference", &["--no-report"]);
    let reference = ws.hashes(&m, "reference");

    // An array task (shard 0 of 1, as `runner slurm` starts it), slowed so that the signal
    // lands inside its realizations.
    let task = || {
        let mut c = ws.command(&m, "cache", &["--shard", "0/1", "--jobs", "2"]);
        c.stdout(Stdio::null()).stderr(Stdio::piped());
        c
    };
    let child = task().env(DELAY_ENV, "15").spawn().unwrap();
    let dir = ws.path("cache");
    wait_for("a checkpoint", Duration::from_secs(60), || {
        count_ending(&dir, ".ckpt.json") > 0
    });
    // What Slurm sends before a preemption or at `scancel`.
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "a clean stop: {err}");
    assert!(err.contains("stopping"), "{err}");
    assert!(
        !all_complete(&ws.hashes(&m, "cache")),
        "the signal must interrupt"
    );
    assert!(count_ending(&dir, ".ckpt.json") > 0, "checkpoints are kept");
    assert_eq!(
        count_ending(&dir, ".lease"),
        0,
        "claims are released for the requeue"
    );

    // The requeued task is the same command: it resumes at once (no claim to wait out).
    let requeued = task().output().unwrap();
    let log = stderr(&requeued);
    assert!(requeued.status.success(), "{log}");
    assert!(log.contains("resuming"), "{log}");
    assert!(!log.contains("waiting for"), "{log}");
    assert_eq!(ws.hashes(&m, "cache"), reference);
    // One checkpoint per realization stays: its end state, from which a longer request
    // extends the trajectory (issue 24).
    assert_eq!(count_ending(&dir, ".ckpt.json"), reference.len());
}
