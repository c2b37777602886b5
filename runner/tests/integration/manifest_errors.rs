//! Malformed manifests: each one exits with status 2 and a message that names the key (and,
//! where the key is written in block style, its line) — never a panic, never any work.

use std::path::Path;
use std::process::Command;

const GOOD: &str = "name: t\nscene:\n  flow: L7\n  points: 16\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 1\n";

struct Case {
    what: &'static str,
    text: String,
    args: &'static [&'static str],
    /// Substrings the error message must contain.
    expect: &'static [&'static str],
}

fn case(what: &'static str, text: impl Into<String>, expect: &'static [&'static str]) -> Case {
    Case {
        what,
        text: text.into(),
        args: &[],
        expect,
    }
}

fn run_plan(dir: &Path, text: &str, args: &[&str]) -> (i32, String) {
    let path = dir.join("m.yaml");
    std::fs::write(&path, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("plan")
        .arg(&path)
        .arg("--cache-dir")
        .arg(dir.join("cache"))
        .args(args)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn malformed_manifests_exit_2_naming_the_key() {
    let g = |from: &str, to: &str| GOOD.replace(from, to);
    let cases = vec![
        case(
            "broken YAML",
            "name: t\nscene:\n  flow: [L7\n  points: 16\n",
            &["invalid YAML", "m.yaml:"],
        ),
        case(
            "radius not small against the length (issue 8)",
            "name: t\nscene:\n  length: 2\n  radius: 5\n  points: 64\nrun:\n  duration: 2\n  realizations: 1\n",
            &["radius", "not small against the length", "contact_force off"],
        ),
        case(
            "BDF3 inside its unstable window, refused at plan time",
            g("points: 16", "points: 16\n  bdf_order: 3\n  dt: 1.0e-3"),
            &["`scene.dt`", "BDF3", "bdf_order 2"],
        ),
        case(
            "unknown top-level key",
            GOOD.replace("name: t", "nmae: t"),
            &["`nmae`", "m.yaml:1:", "did you mean `name`"],
        ),
        case(
            "unknown scene key",
            g("points: 16", "points: 16\n  rigidty: 1e-3"),
            &["`scene.rigidty`", "m.yaml:5:", "did you mean `rigidity`"],
        ),
        case(
            "wrong type",
            g("points: 16", "points: 16\n  rigidity: soft"),
            &["`scene.rigidity`", "m.yaml:5:"],
        ),
        case(
            "rigidity ≤ 0",
            g("points: 16", "points: 16\n  rigidity: 0"),
            &["`scene.rigidity`", "> 0"],
        ),
        case(
            "length ≤ 0",
            g("points: 16", "points: 16\n  length: -2"),
            &["`scene.length`", "m.yaml:5:"],
        ),
        case(
            "N too small for λ and r0",
            g("  contact_force: off\n", "  length: 8\n"),
            &["`scene.points`", "radius"],
        ),
        case(
            "samples_per_time ≤ 0",
            g("duration: 2", "duration: 2\n  samples_per_time: 0"),
            &["`run.samples_per_time`", "m.yaml:8:"],
        ),
        case(
            "contact force < 0 (the engine's rule, at the key's line)",
            g("contact_force: off", "contact_force: -5"),
            &["`scene.contact_force`", "m.yaml:5:", "got -5", "`off`"],
        ),
        case(
            "unknown contact guess",
            g("contact_force: off", "contact_guess: previous"),
            &["`scene.contact_guess`", "unknown guess `previous`", "zero or predicted"],
        ),
        case(
            "contact tolerance of 1 or more",
            g("contact_force: off", "contact_tolerance: 1.5"),
            &["`scene.contact_tolerance`", "must lie in (0, 1), got 1.5"],
        ),
        case(
            "contact law normalised to a resolution ≤ 0",
            g("contact_force: off", "contact_normalised_to: -128"),
            &["`scene.contact_normalised_to`", "got -128"],
        ),
        case(
            "contact law normalised with contact off",
            g("contact_force: off", "contact_force: off\n  contact_normalised_to: 128"),
            &["`scene.contact_normalised_to`", "contact is off"],
        ),
        case(
            "grid clustering outside [0, 1)",
            g("points: 16", "points: 16\n  grid_clustering: 1.5"),
            &["`scene.grid_clustering`", "m.yaml:5:", "[0, 1)", "1.5"],
        ),
        case(
            "recovery levels beyond use",
            g("points: 16", "points: 16\n  recovery_levels: 100"),
            &["`scene.recovery_levels`", "m.yaml:5:", "limit 30"],
        ),
        case(
            "initial mode 0",
            g("points: 16", "points: 16\n  initial: {mode: 0, amplitude: 0.1}"),
            &["`scene.initial.mode`", "m.yaml:5:", "numbered from 1"],
        ),
        case(
            "initial amplitude too large for its mode",
            g("points: 16", "points: 16\n  initial: {mode: 3, amplitude: 5}"),
            &["`scene.initial.amplitude`", "m.yaml:5:", "too large for mode 3"],
        ),
        case(
            "fd_order outside 2, 4, 6 in a sweep",
            format!("{GOOD}sweep:\n  fd_order: [4, 5]\n"),
            &["`sweep.fd_order`", "m.yaml:10:", "2, 4 or 6, got 5"],
        ),
        case(
            "unknown flow label",
            g("flow: L7", "flow: L13"),
            &["`scene.flow`", "L13"],
        ),
        case(
            "empty sweep",
            format!("{GOOD}sweep: {{}}\n"),
            &["`sweep`", "empty"],
        ),
        case(
            "empty sweep list",
            format!("{GOOD}sweep:\n  rigidity: []\n"),
            &["`sweep.rigidity`", "m.yaml:10:"],
        ),
        case(
            "huge N",
            g("points: 16", "points: 100000000"),
            &["`scene.points`", "m.yaml:4:"],
        ),
        case(
            "absurd plan (realizations)",
            g("realizations: 1", "realizations: 100000000"),
            &["`run.realizations`"],
        ),
        case(
            "absurd plan (memory)",
            g("duration: 2", "duration: 1e12\n  checkpoint_every: 1e11"),
            &["`run.duration`", "memory"],
        ),
        case(
            "transient ≥ duration",
            g("duration: 2", "duration: 2\n  transient: 5"),
            &["`run.transient`"],
        ),
        case(
            "transient law of an unswept key",
            g("duration: 2", "duration: 2\n  transient_law: {by: length, points: [[1, 0.5]]}"),
            &["`run.transient_law.by`", "not swept"],
        ),
        case(
            "transient law with decreasing values",
            g("realizations: 1", "realizations: 1\n  transient_law: {by: length, points: [[2, 0.5], [1, 1]]}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.transient_law.points`", "must increase"],
        ),
        case(
            "transient law reaching the duration",
            g("realizations: 1", "realizations: 1\n  transient_law: {by: length, points: [[1, 0.5], [2, 3]]}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.transient_law.points`", "transient of 3", "run.duration = 2"],
        ),
        case(
            "transient law with a NaN",
            g("realizations: 1", "realizations: 1\n  transient_law: {by: length, points: [[1, .nan]]}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.transient_law.points`", "finite"],
        ),
        case(
            "negative realizations",
            g("realizations: 1", "realizations: -3"),
            &["`run.realizations`", "m.yaml:8:"],
        ),
        case(
            "duration in scene",
            g("points: 16", "points: 16\n  duration: 5"),
            &["`scene.duration`", "run.duration"],
        ),
        case(
            "sweep of a non-scene key",
            format!("{GOOD}sweep:\n  rigid: [1e-3]\n"),
            &["`sweep.rigid`", "did you mean `rigidity`"],
        ),
        case(
            "log range with bound ≤ 0",
            format!("{GOOD}sweep:\n  rigidity: {{log: [0, 1], points: 3}}\n"),
            &["`sweep.rigidity.log`"],
        ),
        case(
            "swept value out of range",
            format!("{GOOD}sweep:\n  rigidity: [1e-3, -1]\n"),
            &["`sweep.rigidity`", "m.yaml:10:"],
        ),
        case(
            "zip of unequal lists",
            format!("{GOOD}combine: zip\nsweep:\n  rigidity: [1e-3, 1e-2]\n  length: [3, 4, 5]\n"),
            &["`sweep.length`"],
        ),
        case(
            "a value repeated in a product sweep",
            format!("{GOOD}sweep:\n  rigidity: [1e-3, 2e-3, 1e-3]\n"),
            &["`sweep.rigidity`", "appears twice"],
        ),
        case(
            "a repeated point of a zipped sweep (a repeated value alone is fine there)",
            format!("{GOOD}combine: zip\nsweep:\n  rigidity: [1e-3, 2e-3, 1e-3]\n  length: [3, 4, 3]\n"),
            &["`sweep`", "zipped point 3 repeats point 1"],
        ),
        case(
            "unknown closure",
            format!("{GOOD}analysis:\n  closure: magic\n"),
            &["`analysis.closure`", "m.yaml:10:"],
        ),
        case(
            "missing name",
            GOOD.replace("name: t\n", ""),
            &["`name`", "required"],
        ),
        case("not a mapping", "- a\n- b\n", &["`manifest`"]),
        case(
            "unknown report key",
            format!("{GOOD}report:\n  templat: x.md\n"),
            &["`report.templat`", "did you mean `template`"],
        ),
        case(
            "bad profile override",
            format!(
                "{GOOD}default_profile: quick\nprofiles:\n  quick:\n    run:\n      duraton: 1\n"
            ),
            &[
                "`profiles.quick.run.duraton`",
                "m.yaml:13:",
                "did you mean `duration`",
            ],
        ),
        case(
            "unknown default profile",
            format!("{GOOD}default_profile: quik\nprofiles:\n  quick: {{}}\n"),
            &["`default_profile`", "did you mean `quick`"],
        ),
        Case {
            what: "unknown --profile",
            text: format!("{GOOD}profiles:\n  paper: {{}}\n"),
            args: &["--profile", "papr"],
            expect: &["`--profile`", "did you mean `paper`"],
        },
        case("empty file", "", &["`manifest`", "empty"]),
        case(
            "transition frames without a located knot",
            format!("{GOOD}analysis:\n  locate: false\n  transition_interval: 10\n"),
            &[
                "`analysis.transition_interval`",
                "m.yaml:11:",
                "analysis.locate: true",
            ],
        ),
        case(
            "transition interval ≤ 0",
            format!("{GOOD}analysis:\n  locate: true\n  transition_interval: 0\n"),
            &["`analysis.transition_interval`", "> 0"],
        ),
        case(
            "transition frames closer than the samples",
            format!("{GOOD}analysis:\n  locate: true\n  transition_interval: 0.1\n"),
            &["`analysis.transition_interval`", "sample interval"],
        ),
        case(
            "fit range on a key that no law is fitted along",
            format!("{GOOD}report:\n  fit_range: {{radius: [0.1, 1]}}\n"),
            &["`report.fit_range.radius`", "no fitted law's abscissa", "rigidity, length"],
        ),
        case(
            "fit range with its ends reversed",
            format!("{GOOD}report:\n  fit_range:\n    rigidity: [1.0e-2, 1.0e-3]\n"),
            &["`report.fit_range.rigidity`", "m.yaml:", "not an interval"],
        ),
        case(
            "fit range with one end",
            format!("{GOOD}report:\n  fit_range: {{rigidity: [1.0e-3]}}\n"),
            &["`report", "2"],
        ),
        case(
            "tight-transition panel without its frames",
            format!("{GOOD}report:\n  panels: [tight_transition]\n"),
            &["`report.panels`", "analysis.transition_interval: 10"],
        ),
        case(
            "target relative error ≥ 1",
            g("realizations: 1", "realizations: 1\n  target:\n    relative_error: 1.5\n    max_turnover_times: 100"),
            &["`run.target.relative_error`", "m.yaml:10:", "(0, 1)", "got 1.5"],
        ),
        case(
            "target relative error 0 (written inline)",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0, max_turnover_times: 100}"),
            &["`run.target.relative_error`", "m.yaml:", "got 0"],
        ),
        case(
            "target budget below the first round",
            g("realizations: 1", "realizations: 3\n  target:\n    relative_error: 0.2\n    max_turnover_times: 5"),
            &["`run.target.max_turnover_times`", "m.yaml:11:", "3 × 2 = 6", "got 5"],
        ),
        case(
            "target whose rounds could exceed the realization limit",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_times: 1.0e+9}"),
            &["`run.target.max_turnover_times`", "beyond 1000000"],
        ),
        case(
            "budget law of an unswept key",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_times: 10, budget_law: {by: length, points: [[1, 20]]}}"),
            &["`run.target.budget_law.by`", "not swept"],
        ),
        case(
            "budget law with decreasing values",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_times: 10, budget_law: {by: length, points: [[2, 20], [1, 30]]}}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.target.budget_law.points`", "must increase"],
        ),
        case(
            "budget law with a NaN",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_times: 10, budget_law: {by: length, points: [[1, .nan]]}}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.target.budget_law.points`", "budget a finite number"],
        ),
        case(
            "budget law whose rounds could exceed the realization limit",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_times: 10, budget_law: {by: length, points: [[2, 1.0e+9]]}}")
                + "sweep:\n  length: [1, 2]\n",
            &["`run.target.budget_law`", "beyond 1000000"],
        ),
        case(
            "target without its budget",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2}"),
            &["`run.target`", "max_turnover_times"],
        ),
        case(
            "unknown key in target",
            g("realizations: 1", "realizations: 1\n  target: {relative_error: 0.2, max_turnover_time: 10}"),
            &["`run.target`", "max_turnover_time"],
        ),
        case(
            "unknown panel",
            format!("{GOOD}report:\n  panels: [composites]\n"),
            &["`report.panels`", "composite_knots"],
        ),
    ];
    assert!(cases.len() >= 15);
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for c in &cases {
        let (code, msg) = run_plan(dir.path(), &c.text, c.args);
        let missing: Vec<_> = c.expect.iter().filter(|e| !msg.contains(*e)).collect();
        if code != 2 || !missing.is_empty() || msg.contains("panicked") {
            failures.push(format!(
                "{}: exit {code}, missing {missing:?}\n{msg}",
                c.what
            ));
        }
    }
    assert!(
        !dir.path().join("cache").exists(),
        "an invalid manifest must not create the cache"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n---\n"));
}

#[test]
fn the_good_manifest_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let (code, msg) = run_plan(dir.path(), GOOD, &[]);
    assert_eq!(code, 0, "{msg}");
    assert!(msg.contains("1 realizations, 0 cached, 1 to run"), "{msg}");
}

/// `runner plan` under an address-space limit of 1 GiB, killed after 60 s: a size that is
/// allocated or looped over before its check shows as a crash or a hang here. Output goes to
/// files: a plan of 10⁴ points prints more than a pipe holds unread.
fn plan_bounded(dir: &Path, text: &str) -> (i32, String) {
    let path = dir.join("m.yaml");
    std::fs::write(&path, text).unwrap();
    let (stdout, stderr) = (dir.join("stdout"), dir.join("stderr"));
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 1048576 && exec \"$0\" plan \"$1\" --cache-dir \"$2\"")
        .arg(env!("CARGO_BIN_EXE_runner"))
        .arg(&path)
        .arg(dir.join("cache"))
        .stdout(std::fs::File::create(&stdout).unwrap())
        .stderr(std::fs::File::create(&stderr).unwrap())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            return (-2, "no answer in 60 s".into());
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let status = child.wait().unwrap();
    let text =
        std::fs::read_to_string(&stderr).unwrap() + &std::fs::read_to_string(&stdout).unwrap();
    (status.code().unwrap_or(-1), text)
}

#[test]
fn every_derived_size_is_refused_at_its_limit_before_it_is_allocated() {
    let contact = "name: t\nscene:\n  flow: L7\n  length: 4\n  radius: 1.0e-2\n  contact_force: 1.0e+3\nrun:\n  duration: 2\n  realizations: 1\n";
    let run = |from: &str, to: &str| GOOD.replace(from, to);
    let cases = vec![
        // Points from the resolution rule: N ≥ λ/(2 r0) for contact.
        case(
            "radius 1e-9: billions of points",
            contact.replace("1.0e-2", "1.0e-9"),
            &["`scene.radius`", "grid points", "limit 200000"],
        ),
        case(
            "radius 1e-300",
            contact.replace("1.0e-2", "1.0e-300"),
            &["`scene.radius`", "grid points", "limit 200000"],
        ),
        // Points from points_per_length × length.
        case(
            "points_per_length × length past the grid limit",
            GOOD.replace("points: 16", "points_per_length: 1.0e+300"),
            &["`scene.points_per_length`", "limit 200000"],
        ),
        case(
            "points past the grid limit",
            GOOD.replace("points: 16", "points: 1000000000"),
            &["`scene.points`", "limit 200000"],
        ),
        // Samples = duration × samples_per_time, held in memory by each realization.
        case(
            "duration × samples_per_time past the memory of a realization",
            run("duration: 2", "duration: 2\n  samples_per_time: 1.0e+12"),
            &["`run.duration`", "in memory (limit 8.0 GiB)"],
        ),
        case(
            "a duration of 1e300",
            run("duration: 2", "duration: 1.0e+300"),
            &["`run.duration`", "in memory (limit"],
        ),
        case(
            "one realization's CPU time",
            run("duration: 2", "duration: 1.0e+12\n  samples_per_time: 1.0e-9"),
            &["`run.duration`", "core-hours"],
        ),
        case(
            "realizations past the task limit",
            run("realizations: 1", "realizations: 100000000"),
            &["`run.realizations`", "beyond 1000000"],
        ),
        case(
            "the whole plan's CPU time",
            run("realizations: 1", "realizations: 900000")
                .replace("duration: 2", "duration: 3.0e+6\n  samples_per_time: 1.0e-3"),
            &["`run.realizations`", "core-hours"],
        ),
        case(
            "the cache's growth",
            run("realizations: 1", "realizations: 100000")
                .replace("duration: 2", "duration: 10000\n  samples_per_time: 1000"),
            &["`run.realizations`", "the cache would grow"],
        ),
        // Sweep points: a range, and the product of ranges each within the limit.
        case(
            "a sweep range past the limit",
            format!("{GOOD}sweep:\n  rigidity: {{log: [1.0e-4, 1], points: 100000}}\n"),
            &["`sweep.rigidity.points`", "limit 10000"],
        ),
        case(
            "a sweep product past the limit",
            format!("{GOOD}sweep:\n  rigidity: {{log: [1.0e-4, 1], points: 10000}}\n  length: {{linear: [1, 2], points: 1000}}\n"),
            &["`sweep`", "too large (limit 10000 points)"],
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for c in &cases {
        let (code, msg) = plan_bounded(dir.path(), &c.text);
        let missing: Vec<_> = c.expect.iter().filter(|e| !msg.contains(*e)).collect();
        if code != 2 || !missing.is_empty() || msg.contains("panicked") {
            failures.push(format!(
                "{}: exit {code}, missing {missing:?}\n{msg}",
                c.what
            ));
        }
    }
    assert!(!dir.path().join("cache").exists());
    assert!(failures.is_empty(), "{}", failures.join("\n---\n"));
    // At the limits themselves the plan is made, within the same bounds: 10⁴ sweep points
    // (their duplicates checked by hashing) and 10⁶ realizations.
    for (what, text, total) in [
        (
            "10⁴ sweep points",
            format!("{GOOD}sweep:\n  rigidity: {{log: [1.0e-4, 1], points: 10000}}\n"),
            "total: 10000 realizations",
        ),
        (
            "10⁶ realizations",
            run("realizations: 1", "realizations: 1000000"),
            "total: 1000000 realizations",
        ),
    ] {
        let (code, msg) = plan_bounded(dir.path(), &text);
        assert_eq!(code, 0, "{what}: {msg}");
        assert!(msg.contains(total), "{what}: {msg}");
    }
}

/// `runner simulate` writes every sample: duration × samples_per_time is bounded by what it
/// would write, before the output folder is made.
#[test]
fn a_simulate_scene_that_would_fill_the_disk_is_refused_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.yaml");
    let out = dir.path().join("out");
    for (text, expect) in [
        (
            "flow: L7\npoints: 1536\nlength: 12\ncontact_force: off\nduration: 1.0e+300\n",
            "limit 16.0 GiB",
        ),
        (
            "flow: L7\npoints: 64\ncontact_force: off\nduration: 2\nsamples_per_time: 1.0e+12\n",
            "limit 16.0 GiB",
        ),
        (
            "flow: L7\npoints: 64\ncontact_force: off\nduration: 1.0e+13\nsamples_per_time: 1.0e-12\n",
            "core-hours",
        ),
    ] {
        std::fs::write(&scene, text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_runner"))
            .arg("simulate")
            .arg(&scene)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains("`duration`") && err.contains("(line "), "{err}");
        assert!(err.contains(expect), "{text}: {err}");
        assert!(!out.exists(), "nothing is written");
    }
}
