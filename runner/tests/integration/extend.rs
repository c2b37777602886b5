//! Issue 24: a realization is one trajectory whatever its length. A longer run extends the
//! stored one from its end state, a shorter one reads its prefix, and the result is that of one
//! long run bit for bit, through a SIGKILL in the middle of the extension and with two runners
//! extending the same cache at once.

use crate::run_cache::{
    all_complete, computed, count_ending, manifest, spawn_slow, wait_for, Workspace,
};
use runner::record::RealizationRecord;
use std::path::Path;
use std::time::Duration;

/// The records of a cache, by key.
fn records(dir: &Path) -> Vec<RealizationRecord> {
    let mut out: Vec<RealizationRecord> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.to_string_lossy();
            name.ends_with(".json") && !name.ends_with(".ckpt.json")
        })
        .map(|p| serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap())
        .collect();
    out.sort_by(|a, b| a.key.cmp(&b.key));
    out
}

/// The latest simulated time among the cache's checkpoints.
fn checkpoint_time(dir: &Path) -> f64 {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| {
                let p = e.ok()?.path();
                if !p.to_string_lossy().ends_with(".ckpt.json") {
                    return None;
                }
                let v: serde_json::Value = serde_json::from_slice(&std::fs::read(p).ok()?).ok()?;
                v.get("last_time")?.as_f64()
            })
            .fold(0.0, f64::max)
        })
        .unwrap_or(0.0)
}

#[test]
fn extending_a_trajectory_is_bit_identical_to_one_long_run() {
    let ws = Workspace::new();
    let long = ws.write("long.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    let short = ws.write("short.yaml", &manifest("T", "[1e-3, 1e-2]", 3.0));
    ws.run(&long, "reference", &["--no-report"]);
    let reference = ws.hashes(&long, "reference");
    assert!(all_complete(&reference));
    // The same keys at any length; the long trajectories hold the short run.
    let read_short = ws.hashes(&short, "reference");
    assert_eq!(
        read_short.keys().collect::<Vec<_>>(),
        reference.keys().collect::<Vec<_>>()
    );
    assert!(all_complete(&read_short));

    assert_eq!(computed(&ws.run(&short, "extended", &["--no-report"])), 4);
    // The short run's samples are the long run's first ones, bit for bit.
    for (s, l) in records(&ws.path("extended"))
        .iter()
        .zip(records(&ws.path("reference")))
    {
        assert_eq!(s.key, l.key);
        assert_eq!((s.duration, l.duration), (Some(3.0), Some(6.0)));
        let n = s.series.len();
        assert_eq!(n, 13, "samples at 0, 0.25, …, 3");
        assert_eq!(s.series.time[..], l.series.time[..n]);
        assert_eq!(s.series.size[..], l.series.size[..n]);
        assert_eq!(s.series.start[..], l.series.start[..n]);
        let names = |r: &RealizationRecord| {
            (0..n)
                .map(|i| r.series.kinds[r.series.knot[i] as usize].clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(names(s), names(&l));
    }

    // `runner plan` costs only the rest of each trajectory.
    let plan = |cache: &str| {
        let out = std::process::Command::new(crate::run_cache::BIN)
            .args(["plan", "--cache-dir"])
            .arg(ws.path(cache))
            .arg(&long)
            .output()
            .unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let said = plan("extended");
    assert!(
        said.contains("0 cached, 4 to run (4 of them resumed or extended from their checkpoints)"),
        "{said}"
    );
    let fresh = plan("fresh");
    assert!(fresh.contains("0 cached, 4 to run; estimated"), "{fresh}");

    let out = ws.run(&long, "extended", &["--no-report"]);
    assert_eq!(computed(&out), 4);
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        log.matches("from its checkpoint at t = 3").count(),
        4,
        "each realization extends from its end state:\n{log}"
    );
    assert_eq!(ws.hashes(&long, "extended"), reference);
    // Shorter again: the prefix is read, nothing computed.
    assert_eq!(computed(&ws.run(&short, "extended", &["--no-report"])), 0);
}

#[test]
fn a_sigkill_in_the_middle_of_an_extension_resumes_to_the_same_trajectory() {
    let ws = Workspace::new();
    let long = ws.write("long.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    let short = ws.write("short.yaml", &manifest("T", "[1e-3, 1e-2]", 3.0));
    ws.run(&long, "reference", &["--no-report"]);
    let reference = ws.hashes(&long, "reference");
    ws.run(&short, "killed", &["--no-report"]);
    let short_hashes = ws.hashes(&short, "killed");
    assert!(all_complete(&short_hashes));

    // 12 more samples per realization at 50 ms each; killed once a checkpoint past t = 4 is
    // written, well before t = 6.
    let mut child = spawn_slow(&ws, &long, "killed", "50");
    let dir = ws.path("killed");
    wait_for("a checkpoint past t = 4", Duration::from_secs(60), || {
        checkpoint_time(&dir) >= 4.0
    });
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    assert!(
        !all_complete(&ws.hashes(&long, "killed")),
        "the kill must interrupt the extension"
    );
    // The stored trajectories are untouched: the short run still reads them, unchanged.
    assert_eq!(ws.hashes(&short, "killed"), short_hashes);

    let resumed = ws.run(&long, "killed", &["--no-report"]);
    assert_eq!(computed(&resumed), 4);
    assert_eq!(ws.hashes(&long, "killed"), reference);
    assert_eq!(count_ending(&dir, ".tmp"), 0);
}

/// Claims cover extensions: two runners extending one cache compute each realization once and
/// leave the single long run's records.
#[test]
fn two_runners_extending_one_cache_extend_each_realization_once() {
    let ws = Workspace::new();
    let long = ws.write("long.yaml", &manifest("T", "[1e-3, 1e-2]", 5.0));
    let short = ws.write("short.yaml", &manifest("T", "[1e-3, 1e-2]", 2.0));
    ws.run(&long, "reference", &["--no-report"]);
    ws.run(&short, "shared", &["--no-report"]);
    let a = spawn_slow(&ws, &long, "shared", "5");
    let b = spawn_slow(&ws, &long, "shared", "5");
    let mut total = 0;
    for c in [a, b] {
        let out = c.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        total += computed(&out);
    }
    assert_eq!(total, 4);
    assert_eq!(ws.hashes(&long, "shared"), ws.hashes(&long, "reference"));
}

/// Two manifests whose points resolve to the same settings (other names, titles, durations
/// and counts) share realizations: the second extends the first's trajectories and adds its
/// own, and `runner status` counts every turnover time held of the configuration.
#[test]
fn manifests_sharing_a_configuration_pool_their_realizations() {
    let ws = Workspace::new();
    let first = ws.write("a.yaml", &manifest("First", "[1e-3, 1e-2]", 3.0));
    let second = ws.write(
        "b.yaml",
        &manifest("Second", "[1e-2, 1e-3]", 5.0)
            .replace("name: tiny", "name: other")
            .replace("transient: 0.5", "transient: 1")
            .replace("realizations: 2", "realizations: 3"),
    );
    assert_eq!(computed(&ws.run(&first, "cache", &["--no-report"])), 4);
    // With its report: its compact results go to results/other/ (committed results).
    let out = ws.run(&second, "cache", &[]);
    assert_eq!(computed(&out), 6, "4 extended and 2 new");
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        log.matches("from its checkpoint at t = 3").count(),
        4,
        "{log}"
    );
    let (a, b) = (ws.hashes(&first, "cache"), ws.hashes(&second, "cache"));
    assert!(a.keys().all(|k| b.contains_key(k)), "{a:?} {b:?}");

    let status = std::process::Command::new(crate::run_cache::BIN)
        .args(["status", "--cache-dir"])
        .arg(ws.path("cache"))
        .arg(&first)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(status.status.success(), "{text}");
    // Per point: realizations 0, 1 extended to t = 5 and realization 2 of the second manifest,
    // in the cache and in the second manifest's compact results.
    assert_eq!(
        text.matches(
            ": cache 3 realizations, 15 turnover times in all; results/other/base.jsonl 3 realizations, 15 turnover times in all\n"
        )
        .count(),
        2,
        "{text}"
    );
}
