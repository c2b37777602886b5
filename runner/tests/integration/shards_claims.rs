//! Shards, claims, status and the Slurm script through the real binary (the real Slurm run is
//! `.ci/slurm-test.sh`).

use crate::run_cache::{all_complete, computed, manifest, spawn_slow, wait_for, Workspace, BIN};
use std::process::Command;
use std::time::Duration;

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).to_string()
}

#[test]
fn shards_together_give_the_single_run_cache_whatever_n() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2, 3e-2]", 2.0));
    ws.run(&m, "single", &["--no-report"]);
    let reference = ws.hashes(&m, "single");
    assert!(all_complete(&reference));
    for n in [2, 4, 7] {
        let cache = format!("sharded{n}");
        let mut total = 0;
        for i in 0..n {
            let out = ws.run(&m, &cache, &["--shard", &format!("{i}/{n}"), "--jobs", "1"]);
            total += computed(&out);
            // A shard never renders the (partial) report.
            assert!(!stdout(&out).contains("report:"), "{}", stdout(&out));
        }
        assert_eq!(total, 6, "each realization in exactly one of {n} shards");
        assert_eq!(ws.hashes(&m, &cache), reference, "{n} shards");
        // Rerunning a shard finds its part cached.
        let again = ws.run(&m, &cache, &["--shard", &format!("1/{n}")]);
        assert_eq!(computed(&again), 0);
    }
}

#[test]
fn status_shows_stale_claims_of_a_killed_runner_and_report_says_how_complete() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 6.0));
    let mut child = spawn_slow(&ws, &m, "cache", "15");
    let dir = ws.path("cache");
    wait_for("two live claims", Duration::from_secs(60), || {
        crate::run_cache::count_ending(&dir, ".lease") == 2
    });
    let live = Command::new(BIN)
        .args(["status", "--cache-dir"])
        .arg(&dir)
        .arg(&m)
        .output()
        .unwrap();
    assert!(
        stdout(&live).contains("total: 0 completed, 0 failed, 2 running"),
        "{}",
        stdout(&live)
    );
    assert!(
        stdout(&live).contains(&format!("pid {}: 2", child.id())),
        "{}",
        stdout(&live)
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let dead = Command::new(BIN)
        .args(["status", "--cache-dir"])
        .arg(&dir)
        .arg(&m)
        .output()
        .unwrap();
    assert!(
        stdout(&dead).contains("0 running, 2 stale claims"),
        "{}",
        stdout(&dead)
    );
    // A partial cache still gives a report, which says how complete it is.
    let out = ws.run(&m, "cache", &["--shard", "0/2", "--jobs", "2"]);
    assert!(computed(&out) >= 1);
    let report = Command::new(BIN)
        .args(["report", "--cache-dir"])
        .arg(&dir)
        .arg("--reports-dir")
        .arg(ws.path("reports"))
        .arg("--templates-dir")
        .arg(crate::run_cache::TEMPLATES)
        .arg(&m)
        .output()
        .unwrap();
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    assert!(
        stdout(&report).contains("partial: 2 of 4 realizations (50%)"),
        "{}",
        stdout(&report)
    );
    let md = std::fs::read_to_string(ws.path("reports/tiny.md")).unwrap();
    assert!(md.contains("2 / 4"), "{md}");
}

#[test]
fn slurm_script_runs_each_shard_with_an_estimated_time_limit() {
    let ws = Workspace::new();
    let m = ws.write("m.yaml", &manifest("T", "[1e-3, 1e-2]", 2.0));
    let script = ws.path("job.sbatch");
    let out = Command::new(BIN)
        .args([
            "slurm",
            "--shards",
            "3",
            "--cpus-per-task",
            "2",
            "--array-limit",
            "2",
        ])
        .args(["--partition", "short", "--out"])
        .arg(&script)
        .arg(&m)
        .current_dir(ws.path(""))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&script).unwrap();
    for want in [
        "#SBATCH --array=0-2%2",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --partition=short",
        "#SBATCH --time=0-00:11:00",
        "--shard \"$SLURM_ARRAY_TASK_ID/3\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\"",
        "#SBATCH --signal=B:INT@120",
        "#SBATCH --requeue",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    // The paths the nodes use are absolute.
    assert!(text.contains(&format!("'{}'", m.display())), "{text}");
    for (args, what) in [
        (vec!["--time", "1h"], "`--time 1h`"),
        (
            vec!["--cpus-per-task", "0"],
            "`--cpus-per-task` must be at least 1",
        ),
        (vec!["--partition", "a b"], "`--partition a b`"),
    ] {
        let bad = Command::new(BIN)
            .arg("slurm")
            .args(&args)
            .arg("--out")
            .arg(ws.path("bad.sbatch"))
            .arg(&m)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&bad.stderr);
        assert_eq!(bad.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
    let bad = Command::new(BIN)
        .args(["run", "--shard", "2/2"])
        .arg(&m)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("0 ≤ I < N"));
}

#[test]
fn a_runner_whose_claim_is_taken_over_stops_and_resumes_after_the_taker_dies() {
    let ws = Workspace::new();
    let m = ws.write(
        "m.yaml",
        &manifest("T", "[1e-3]", 6.0).replace("realizations: 2", "realizations: 1"),
    );
    ws.run(&m, "reference", &["--no-report"]);
    let reference = ws.hashes(&m, "reference");
    // Heartbeats every second; a claim is stale 3 s after its last one (no skew allowance).
    let child = ws
        .command(
            &m,
            "cache",
            &[
                "--jobs",
                "1",
                "--no-report",
                "--lease-timeout",
                "3",
                "--clock-skew",
                "0",
            ],
        )
        .env(crate::run_cache::DELAY_ENV, "200")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let dir = ws.path("cache");
    wait_for(
        "its claim and a checkpoint",
        Duration::from_secs(60),
        || {
            crate::run_cache::count_ending(&dir, ".lease") == 1
                && crate::run_cache::count_ending(&dir, ".ckpt.json") == 1
        },
    );
    // Another host takes the claim over (as after judging it stale), then dies.
    let lease = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with(".lease"))
        .unwrap();
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64();
    let foreign = runner::lease::Lease {
        host: "elsewhere".into(),
        pid: 1,
        token: "taker".into(),
        started: now,
        heartbeat: now,
    };
    let tmp = dir.join(".taker.tmp");
    std::fs::write(&tmp, serde_json::to_vec(&foreign).unwrap()).unwrap();
    std::fs::rename(&tmp, &lease).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("was taken over by another runner"), "{err}");
    assert!(
        err.contains("resuming"),
        "it resumes from its checkpoint: {err}"
    );
    assert_eq!(computed(&out), 1, "{err}");
    assert_eq!(ws.hashes(&m, "cache"), reference);
    assert_eq!(crate::run_cache::count_ending(&dir, ".lease"), 0);
}
