//! `runner compare` through the real binary: two profiles of one tiny manifest are run, their
//! compact results are given knot series of known probability, and the comparison must find
//! agreement where the two share P and disagreement where they do not.

use super::run_cache::{Workspace, BIN};
use engine::knot::KnotName;
use engine::stats::KnotSeries;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runner::results::ResultsFile;
use std::process::{Command, Output};

const MANIFEST: &str = "name: pair\ntitle: Pair\nscene:\n  flow: L7\n  length: 1\n  points: 32\n  contact_force: off\n\
run:\n  duration: 2\n  transient: 0.5\n  realizations: 2\n  checkpoint_every: 1\n\
sweep:\n  rigidity: [1.0e-3, 1.0e-2]\n\
profiles:\n  coarse:\n    scene:\n      dt: 4.0e-3\n";

/// Independent samples, each knotted with probability `p` (a trefoil).
fn series(rng: &mut ChaCha8Rng, samples: usize, p: f64) -> KnotSeries {
    let mut s = KnotSeries::new();
    let trefoil: KnotName = "3_1".parse().unwrap();
    for i in 0..samples {
        let knot = if rng.gen::<f64>() < p {
            &trefoil
        } else {
            &KnotName::Unknot
        };
        s.push(0.5 + i as f64 * 0.25, knot, None);
    }
    s
}

/// Replaces the knot series of every realization in `profile`'s compact results, P given per
/// rigidity.
fn give_series(w: &Workspace, profile: &str, seed: u64, p_of: impl Fn(f64) -> f64) {
    let file = w.path(&format!("results/pair/{profile}.jsonl"));
    let mut compact = ResultsFile::read(&file).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for r in &mut compact.realizations {
        let rigidity = r.point["rigidity"].as_f64().unwrap();
        r.series = series(&mut rng, 4000, p_of(rigidity));
        r.duration = Some(1000.25);
    }
    compact.write(&file).unwrap();
}

fn compare(w: &Workspace, profiles: &str) -> Output {
    compare_with(w, &["--profiles", profiles])
}

/// `runner compare m.yaml ARGS…` in the workspace, without a cache.
fn compare_with(w: &Workspace, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(["compare", "m.yaml"])
        .args(args)
        .args(["--cache-dir", "no-cache"])
        .current_dir(w.path(""))
        .output()
        .unwrap()
}

fn table(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn compare_finds_agreement_and_disagreement_of_two_profiles() {
    let w = Workspace::new();
    let m = w.write("m.yaml", MANIFEST);
    w.run(&m, "results/cache", &["--jobs", "2"]);
    w.run(&m, "results/cache", &["--jobs", "2", "--profile", "coarse"]);
    // The comparison reads the compact results; the cache is gone.
    std::fs::remove_dir_all(w.path("results/cache")).unwrap();
    // The series given below run to t = 1000.25: the same realizations (a duration is no
    // part of a key), asked for that long.
    w.write(
        "m.yaml",
        &MANIFEST.replace("duration: 2", "duration: 1000.25"),
    );

    give_series(&w, "base", 1, |g| if g < 5e-3 { 0.05 } else { 0.02 });
    give_series(&w, "coarse", 2, |g| if g < 5e-3 { 0.05 } else { 0.02 });
    let same = table(&compare(&w, "base,coarse"));
    let rows: Vec<&str> = same.lines().filter(|l| l.starts_with("| {")).collect();
    assert_eq!(rows.len(), 2, "{same}");
    assert!(same.contains("`scene.numerics.dt`"), "{same}");
    for row in &rows {
        // Two realizations on each side, none failed, and a z of either sign.
        assert!(row.contains("| 2 (0) / 2 (0) |"), "{row}");
        let z: f64 = row.split(" | ").nth(4).unwrap().parse().unwrap();
        assert!(z.abs() < 4.0, "{row}");
    }
    assert!(
        same.contains("over 2 point(s) with knots in both"),
        "{same}"
    );
    assert!(
        same.contains(
            "the same P at every point is not rejected (at 5 %); that is a failure to reject"
        ),
        "{same}"
    );

    // P ten times higher at one point: χ² must reject, even with two realizations a side
    // (Student's t on one degree of freedom widens the 95 % intervals twelvefold).
    give_series(&w, "coarse", 3, |g| if g < 5e-3 { 0.5 } else { 0.02 });
    let differ = table(&compare(&w, "base,coarse"));
    assert!(
        differ.contains("the same P at every point is **rejected** (at 5 %)"),
        "{differ}"
    );

    // No knots on one side: that point leaves χ² and is named as one-sided.
    give_series(&w, "coarse", 4, |g| if g < 5e-3 { 0.0 } else { 0.02 });
    let one_sided = table(&compare(&w, "base,coarse"));
    // The side without knots gives its 95 % bound on n_eff.
    assert!(one_sided.contains("| < "), "{one_sided}");
    assert!(one_sided.contains("over 1 point(s)"), "{one_sided}");
    assert!(one_sided.contains("1 point(s) have knots in one profile only"));

    // A point not yet computed in one profile has no P there (not a P of zero): named, and
    // left out of every count.
    let file = w.path("results/pair/coarse.jsonl");
    let mut compact = ResultsFile::read(&file).unwrap();
    compact
        .realizations
        .retain(|r| r.point["rigidity"].as_f64().unwrap() > 5e-3);
    compact.write(&file).unwrap();
    let partial = table(&compare(&w, "base,coarse"));
    let row = partial
        .lines()
        .find(|l| l.starts_with("| {") && l.contains("| not computed |"))
        .unwrap_or_else(|| panic!("{partial}"));
    assert!(row.contains("| 2 (0) / 0 (0) |"), "{row}");
    assert!(
        partial.contains("1 point(s) have no realization yet in one profile"),
        "{partial}"
    );
    assert!(!partial.contains("knots in one profile only"), "{partial}");
    assert!(partial.contains("over 1 point(s)"), "{partial}");

    // One profile, or one the manifest lacks, is refused, naming what is wrong.
    let out = compare(&w, "base");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--profiles"));
    let out = compare(&w, "base,fine");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fine"));
}

fn compare_along(w: &Workspace, profiles: &str, key: &str) -> Output {
    compare_with(w, &["--profiles", profiles, "--along", key])
}

#[test]
fn compare_along_a_swept_key_pairs_its_two_values_within_one_profile() {
    let w = Workspace::new();
    let m = w.write("m.yaml", MANIFEST);
    w.run(&m, "results/cache", &["--jobs", "2"]);
    std::fs::remove_dir_all(w.path("results/cache")).unwrap();
    w.write(
        "m.yaml",
        &MANIFEST.replace("duration: 2", "duration: 1000.25"),
    );

    // The same P at both rigidities: one row (no other swept key), not rejected.
    give_series(&w, "base", 5, |_| 0.05);
    let same = table(&compare_along(&w, "base", "rigidity"));
    assert!(
        same.contains("# Pair: rigidity = 0.01 against rigidity = 0.001 (profile `base`)"),
        "{same}"
    );
    assert!(same.contains("`rigidity`: 0.001 → 0.01"), "{same}");
    let rows: Vec<&str> = same
        .lines()
        .filter(|l| l.starts_with("| (single point) |"))
        .collect();
    assert_eq!(rows.len(), 1, "{same}");
    assert!(rows[0].contains("| 2 (0) / 2 (0) |"), "{}", rows[0]);
    assert!(same.contains("not rejected (at 5 %)"), "{same}");
    // The ratio's interval holds 1 at equal P, and excludes it at ten times the P.
    let ratio_of = |table: &str| -> (f64, f64) {
        let row = table
            .lines()
            .find(|l| l.starts_with("| (single point) |"))
            .unwrap();
        let cell = row.split(" | ").nth(3).unwrap();
        let (_, bounds) = cell.split_once(" [").unwrap();
        let (low, high) = bounds.trim_end_matches(']').split_once(", ").unwrap();
        (low.parse().unwrap(), high.parse().unwrap())
    };
    let (low, high) = ratio_of(&same);
    assert!(low < 1.0 && 1.0 < high, "{same}");

    // Ten times higher at the second value: rejected.
    give_series(&w, "base", 6, |g| if g < 5e-3 { 0.05 } else { 0.5 });
    let differ = table(&compare_along(&w, "base", "rigidity"));
    assert!(differ.contains("**rejected** (at 5 %)"), "{differ}");
    assert!(differ.contains("no: they differ"), "{differ}");
    let (low, high) = ratio_of(&differ);
    assert!(1.0 < low && low < 10.0 && 10.0 < high * 1.5, "{differ}");

    // A key not swept over two values, or two profiles with --along, is refused.
    let out = compare_along(&w, "base", "flow");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--along flow") && err.contains("its swept keys: rigidity"),
        "{err}"
    );
    let out = compare_along(&w, "base,coarse", "rigidity");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("give one profile"));
}
