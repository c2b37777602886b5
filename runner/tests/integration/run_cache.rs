//! End-to-end behaviour of `runner run` on tiny scenes through the real binary: reuse of the
//! cache, selective recomputation, thread-count independence, resume after SIGKILL and Ctrl-C,
//! and two runners sharing one cache.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_runner");
pub(crate) const TEMPLATES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../templates");
/// Test hook of the runner (see `runner::execute::SAMPLE_DELAY_ENV`).
pub(crate) const DELAY_ENV: &str = "KNOTFLOW_TEST_SAMPLE_DELAY_MS";

pub(crate) fn manifest(title: &str, rigidities: &str, duration: f64) -> String {
    format!(
        "name: tiny\ntitle: {title}\nscene:\n  flow: L7\n  length: 1\n  points: 32\n  contact_force: off\n\
         run:\n  duration: {duration}\n  transient: 0.5\n  realizations: 2\n  checkpoint_every: 1\n\
         sweep:\n  rigidity: {rigidities}\n"
    )
}

pub(crate) struct Workspace {
    dir: tempfile::TempDir,
}

impl Workspace {
    pub(crate) fn new() -> Self {
        Self {
            dir: tempfile::tempdir().unwrap(),
        }
    }
    pub(crate) fn path(&self, p: &str) -> PathBuf {
        self.dir.path().join(p)
    }
    pub(crate) fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }
    pub(crate) fn command(&self, manifest: &Path, cache: &str, extra: &[&str]) -> Command {
        let mut c = Command::new(BIN);
        c.arg(manifest)
            .arg("--cache-dir")
            .arg(self.path(cache))
            .arg("--reports-dir")
            .arg(self.path("reports"))
            .arg("--templates-dir")
            .arg(TEMPLATES)
            .args(extra)
            .current_dir(self.dir.path());
        c
    }
    pub(crate) fn run(&self, manifest: &Path, cache: &str, extra: &[&str]) -> Output {
        let out = self.command(manifest, cache, extra).output().unwrap();
        assert!(
            out.status.success(),
            "runner failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    }
    /// key → result digest, from `runner status --hashes`.
    pub(crate) fn hashes(&self, manifest: &Path, cache: &str) -> BTreeMap<String, String> {
        let out = Command::new(BIN)
            .args(["status", "--hashes", "--cache-dir"])
            .arg(self.path(cache))
            .arg(manifest)
            .output()
            .unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| {
                let (k, d) = l.split_once(' ')?;
                (k.len() == 64 && k.chars().all(|c| c.is_ascii_hexdigit()))
                    .then(|| (k.to_string(), d.to_string()))
            })
            .collect()
    }
    pub(crate) fn cache_files(&self, cache: &str) -> BTreeMap<String, Vec<u8>> {
        std::fs::read_dir(self.path(cache))
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().to_string(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect()
    }
}

pub(crate) fn computed(out: &Output) -> usize {
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err
        .lines()
        .find(|l| l.contains("] computed "))
        .unwrap_or_else(|| panic!("no summary in {err}"));
    line.split("computed ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

pub(crate) fn all_complete(h: &BTreeMap<String, String>) -> bool {
    !h.is_empty() && h.values().all(|d| d.len() == 64)
}

/// Waits (bounded) until `cond` holds.
pub(crate) fn wait_for(what: &str, limit: Duration, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(start.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

pub(crate) fn count_ending(dir: &Path, suffix: &str) -> usize {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(suffix))
            })
            .count()
        })
        .unwrap_or(0)
}

#[test]
fn second_run_computes_nothing_and_gives_the_same_report() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("First", "[1e-3, 1e-2]", 3.0));
    let first = ws.run(&m, "cache", &["--jobs", "2"]);
    assert_eq!(computed(&first), 4);
    let report = std::fs::read(ws.path("reports/tiny.md")).unwrap();
    let files = ws.cache_files("cache");
    assert_eq!(
        files.len(),
        8,
        "per realization a record and its end state (to extend from), no temp files"
    );
    assert!(files.keys().all(|k| k.ends_with(".json")));
    let records = files.iter().filter(|(k, _)| !k.ends_with(".ckpt.json"));
    for (_, bytes) in records {
        let rec: runner::record::RealizationRecord = serde_json::from_slice(bytes).unwrap();
        assert_eq!(
            rec.outcome,
            runner::record::Outcome::Completed,
            "the tiny scene must integrate"
        );
        // A trajectory holds every sample from t = 0 (the transient is the reader's): 4 per
        // turnover time up to t = 3.
        assert_eq!(rec.series.len(), 13);
        assert_eq!(rec.duration, Some(3.0));
        assert!(!rec.snapshots.is_empty(), "the final conformation is kept");
    }

    let second = ws.run(&m, "cache", &["--jobs", "2"]);
    assert_eq!(computed(&second), 0);
    assert_eq!(
        ws.cache_files("cache"),
        files,
        "cache files must not be rewritten"
    );
    assert_eq!(std::fs::read(ws.path("reports/tiny.md")).unwrap(), report);

    // `runner report` renders the same from the cache alone.
    std::fs::remove_file(ws.path("reports/tiny.md")).unwrap();
    let out = Command::new(BIN)
        .args(["report", "--cache-dir"])
        .arg(ws.path("cache"))
        .arg("--reports-dir")
        .arg(ws.path("reports"))
        .arg("--templates-dir")
        .arg(TEMPLATES)
        .arg(&m)
        .current_dir(ws.dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(std::fs::read(ws.path("reports/tiny.md")).unwrap(), report);
}

#[test]
fn changing_one_sweep_value_recomputes_only_its_realizations() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("First", "[1e-3, 1e-2]", 3.0));
    ws.run(&m, "cache", &[]);
    let before = ws.hashes(&m, "cache");

    let retitled = ws.write("m.yaml", &manifest("A new title", "[1e-3, 1e-2]", 3.0));
    assert_eq!(
        computed(&ws.run(&retitled, "cache", &[])),
        0,
        "the title is not part of any key"
    );

    let changed = ws.write("m.yaml", &manifest("First", "[1e-3, 2e-2]", 3.0));
    assert_eq!(
        computed(&ws.run(&changed, "cache", &[])),
        2,
        "only the two realizations of the new value"
    );
    let after = ws.hashes(&changed, "cache");
    let kept: Vec<_> = after.keys().filter(|k| before.contains_key(*k)).collect();
    assert_eq!(kept.len(), 2, "the Γ = 1e-3 realizations keep their keys");
    for k in kept {
        assert_eq!(before[k], after[k]);
    }
    // Six records, each with its end state.
    assert_eq!(count_ending(&ws.path("cache"), ".ckpt.json"), 6);
    assert_eq!(count_ending(&ws.path("cache"), ".json"), 12);
}

#[test]
fn jobs_1_and_jobs_2_give_identical_results() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2, 1e-1]", 3.0));
    ws.run(&m, "serial", &["--jobs", "1"]);
    // Its own compact results: those of the serial run would count as done (issue 9).
    ws.run(
        &m,
        "parallel",
        &["--jobs", "2", "--results", "parallel.jsonl"],
    );
    assert!(ws.path("parallel.jsonl").is_file());
    let a = ws.hashes(&m, "serial");
    let b = ws.hashes(&m, "parallel");
    assert!(all_complete(&a) && a.len() == 6);
    assert_eq!(a, b);
    // Whole files agree except for the measured wall time and the dates (same commit).
    let strip = |files: BTreeMap<String, Vec<u8>>| -> BTreeMap<String, serde_json::Value> {
        files
            .into_iter()
            .map(|(k, v)| {
                let mut j: serde_json::Value = serde_json::from_slice(&v).unwrap();
                let wall = j["wall_seconds"].as_f64().expect("wall time recorded");
                j["wall_seconds"] = serde_json::Value::Null;
                if k.ends_with(".ckpt.json") {
                    // An end state: its start time is in `started`.
                    j["started"] = serde_json::Value::Null;
                    j["cpu_seconds"] = serde_json::Value::Null;
                    return (k, j);
                }
                let computed = j["computed"].as_object_mut().expect("provenance recorded");
                assert_eq!(computed["commit"], runner::provenance::build_commit());
                // The thread's CPU time: positive, and no more than its elapsed time (one
                // thread; a millisecond for the clocks' granularity).
                let cpu = computed["cpu_seconds"].as_f64().expect("CPU time recorded");
                assert!(cpu > 0.0 && cpu <= wall + 1e-3, "cpu {cpu} wall {wall}");
                computed.remove("started");
                computed.remove("finished");
                computed.remove("cpu_seconds");
                (k, j)
            })
            .collect()
    };
    assert_eq!(
        strip(ws.cache_files("serial")),
        strip(ws.cache_files("parallel"))
    );
}

pub(crate) fn spawn_slow(ws: &Workspace, m: &Path, cache: &str, delay_ms: &str) -> Child {
    ws.command(m, cache, &["--jobs", "2", "--no-report"])
        .env(DELAY_ENV, delay_ms)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn sigkill_mid_run_then_resume_matches_an_uninterrupted_run() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    ws.run(&m, "reference", &["--no-report"]);
    let reference = ws.hashes(&m, "reference");
    assert!(all_complete(&reference));

    // 25 samples per realization at 15 ms each: the kill lands well inside the run.
    let mut child = spawn_slow(&ws, &m, "killed", "15");
    let dir = ws.path("killed");
    wait_for("a checkpoint", Duration::from_secs(60), || {
        count_ending(&dir, ".ckpt.json") > 0
    });
    std::thread::sleep(Duration::from_millis(120));
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let partial = ws.hashes(&m, "killed");
    assert!(!all_complete(&partial), "the kill must interrupt the run");
    assert!(
        count_ending(&dir, ".ckpt.json") > 0,
        "checkpoints survive the kill"
    );

    let resumed = ws.run(&m, "killed", &["--no-report"]);
    assert!(computed(&resumed) > 0);
    let log = String::from_utf8_lossy(&resumed.stderr);
    assert!(
        log.contains("resuming"),
        "the rerun must resume from a checkpoint:\n{log}"
    );
    assert_eq!(ws.hashes(&m, "killed"), reference);
    assert_eq!(
        count_ending(&dir, ".ckpt.json"),
        4,
        "each realization keeps one checkpoint, its end state, for a longer run to extend"
    );
    assert_eq!(count_ending(&dir, ".tmp"), 0);
}

#[test]
fn ctrl_c_stops_cleanly_and_keeps_finished_work() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2, 1e-1]", 6.0));
    let child = spawn_slow(&ws, &m, "cache", "10");
    let dir = ws.path("cache");
    // Wait until at least one realization is finished, then interrupt.
    wait_for("a finished record", Duration::from_secs(60), || {
        count_ending(&dir, ".json") > count_ending(&dir, ".ckpt.json")
    });
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let partial = ws.hashes(&m, "cache");
    let finished = partial.values().filter(|d| d.len() == 64).count();
    assert!((1..6).contains(&finished), "{finished} finished");
    // A clean stop releases its claims: the next runner need not wait for them to go stale.
    assert_eq!(count_ending(&dir, ".lease"), 0);
    let st = Command::new(BIN)
        .args(["status", "--cache-dir"])
        .arg(&dir)
        .arg(&m)
        .output()
        .unwrap();
    let st = String::from_utf8_lossy(&st.stdout);
    assert!(
        st.contains(&format!(
            "total: {finished} completed, 0 failed, 0 running, 0 stale claims"
        )),
        "{st}"
    );

    let resumed = ws.run(&m, "cache", &["--no-report"]);
    assert_eq!(computed(&resumed), 6 - finished);
    ws.run(&m, "reference", &["--no-report"]);
    assert_eq!(ws.hashes(&m, "cache"), ws.hashes(&m, "reference"));
}

#[test]
fn two_concurrent_runners_leave_a_valid_identical_cache() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 4.0));
    ws.run(&m, "serial", &["--jobs", "1", "--no-report"]);
    let a = spawn_slow(&ws, &m, "shared", "2");
    let b = spawn_slow(&ws, &m, "shared", "2");
    let mut total = 0;
    for c in [a, b] {
        let out = c.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        total += computed(&out);
    }
    // Claims: each realization computed by one of them only.
    assert_eq!(total, 4);
    let files = ws.cache_files("shared");
    assert_eq!(
        files.len(),
        8,
        "records and their end states only: {:?}",
        files.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in files.iter().filter(|(k, _)| !k.ends_with(".ckpt.json")) {
        let rec: runner::record::RealizationRecord =
            serde_json::from_slice(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(format!("{}.json", rec.key), *name);
    }
    assert_eq!(ws.hashes(&m, "shared"), ws.hashes(&m, "serial"));
}
