//! Inputs fuzzed (issue 26): every committed manifest mutated, curve files, compact results and
//! cache records truncated, corrupted or from another version. Each input must give an answer
//! or an error naming the file, line or key: never a panic, never a hang. Seeded; the number of
//! inputs per test is `KNOTFLOW_FUZZ_CASES` times a per-test factor (default 1, for CI).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scale() -> usize {
    std::env::var("KNOTFLOW_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
        .max(1)
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs the binary with a time limit; returns (exit code, stderr + stdout, seconds). A hang is
/// killed and reported as code −2, a signal as −1.
fn run(args: &[&std::ffi::OsStr], limit: Duration) -> (i32, String, f64) {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            let text = String::from_utf8_lossy(&out.stderr).to_string()
                + &String::from_utf8_lossy(&out.stdout);
            return (
                status.code().unwrap_or(-1),
                text,
                started.elapsed().as_secs_f64(),
            );
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return (-2, String::new(), started.elapsed().as_secs_f64());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Values a careless edit puts in place of a scalar.
const WEIRD: &[&str] = &[
    "-1",
    "0",
    "1e-300",
    "1e-9",
    "1e300",
    "-1e300",
    ".nan",
    ".inf",
    "-.inf",
    "abc",
    "[",
    "]",
    "{",
    "{}",
    "[]",
    "~",
    "''",
    "1e-320",
    "18446744073709551616",
    "-0",
    "0x10",
    "yes",
    "3.5",
    "1000000000",
    "\"",
    ": :",
    "&a",
    "*a",
    "!!binary x",
];

/// One seeded mutation of a YAML text: a value replaced, a line dropped, duplicated or
/// re-indented, bytes cut off, or a character inserted.
fn mutate_yaml(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    if lines.is_empty() {
        return String::new();
    }
    let i = rng.gen_range(0..lines.len());
    match rng.gen_range(0..7) {
        0..=2 => {
            // Replace the value after the first `: ` (or a list item) with a weird one.
            let l = &lines[i];
            let w = WEIRD[rng.gen_range(0..WEIRD.len())];
            if let Some(k) = l.find(": ") {
                lines[i] = format!("{}: {w}", &l[..k]);
            } else if let Some(k) = l.find("- ") {
                lines[i] = format!("{}- {w}", &l[..k]);
            } else {
                lines[i] = format!("{l} {w}");
            }
        }
        3 => {
            lines.remove(i);
        }
        4 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        5 => {
            let l = &lines[i];
            lines[i] = if rng.gen_bool(0.5) {
                format!("  {l}")
            } else {
                l.trim_start().to_string()
            };
        }
        _ => {
            let joined = lines.join("\n");
            let cut = rng.gen_range(0..=joined.len());
            let cut = (0..=cut)
                .rev()
                .find(|&c| joined.is_char_boundary(c))
                .unwrap();
            return joined[..cut].to_string();
        }
    }
    lines.join("\n") + "\n"
}

/// The first line where two texts differ, as `line N: "old" → "new"`.
fn first_difference(a: &str, b: &str) -> String {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    let n = la.len().max(lb.len());
    (0..n)
        .find(|&i| la.get(i) != lb.get(i))
        .map_or("no difference".into(), |i| {
            format!(
                "line {}: {:?} → {:?}",
                i + 1,
                la.get(i).unwrap_or(&""),
                lb.get(i).unwrap_or(&"")
            )
        })
}

fn manifests() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["experiments", "experiments/studies"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "yaml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn mutated_committed_manifests_plan_or_name_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let mut rng = ChaCha8Rng::seed_from_u64(26);
    let per_manifest = 6 * scale();
    let mut tried = 0;
    let mut refused = 0;
    let mut slowest = 0.0f64;
    for m in manifests() {
        let text = std::fs::read_to_string(&m).unwrap();
        let name = m.file_name().unwrap().to_string_lossy().to_string();
        for k in 0..per_manifest {
            let mutated = mutate_yaml(&text, &mut rng);
            // Beside the original, so that relative paths (studies) resolve the same way.
            let path = m.with_file_name(format!(".fuzz-{}-{k}-{name}", std::process::id()));
            std::fs::write(&path, &mutated).unwrap();
            let (code, out, secs) = run(
                &[
                    "plan".as_ref(),
                    path.as_os_str(),
                    "--cache-dir".as_ref(),
                    cache.as_os_str(),
                ],
                Duration::from_secs(20),
            );
            let _ = std::fs::remove_file(&path);
            slowest = slowest.max(secs);
            tried += 1;
            let shown = format!(
                "{name} mutation {k} (exit {code}, {secs:.1} s): {}\n---\n{out}",
                first_difference(&text, &mutated)
            );
            assert_ne!(code, -2, "hang: {shown}");
            assert!(secs < 10.0, "slow: {shown}");
            assert!(!out.contains("panicked"), "panic: {shown}");
            assert!(code == 0 || code == 2, "unexpected exit: {shown}");
            if code == 2 {
                refused += 1;
                let fname = path.file_name().unwrap().to_string_lossy().to_string();
                assert!(
                    out.contains(&fname) || out.contains("line") || out.contains('`'),
                    "error names no file, line or key: {shown}"
                );
            }
        }
    }
    eprintln!("manifest fuzz: {tried} mutations, {refused} refused, slowest {slowest:.2} s");
    assert!(
        refused > 0 && refused < tried,
        "mutations both pass and fail"
    );
}

/// A trefoil in KymoKnot's format, then one mutation of it.
fn mutate_curve(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let i = rng.gen_range(0..lines.len());
    let junk = [
        "nan",
        "inf",
        "-inf",
        "1e400",
        "x",
        "",
        "1 2",
        "1 2 3 4",
        "-",
        "0x1p3",
        "#",
        "4",
        "0",
        "99999999999999999999",
        "1e-320 1e-320 1e-320",
    ];
    match rng.gen_range(0..6) {
        0 => {
            let f: Vec<&str> = lines[i].split_whitespace().collect();
            if !f.is_empty() {
                let j = rng.gen_range(0..f.len());
                let mut f: Vec<String> = f.iter().map(|s| s.to_string()).collect();
                f[j] = junk[rng.gen_range(0..junk.len())].to_string();
                lines[i] = f.join(" ");
            }
        }
        1 => lines[i] = junk[rng.gen_range(0..junk.len())].to_string(),
        2 => {
            lines.remove(i);
        }
        3 => {
            let l = lines[i].clone();
            lines.insert(i, l); // a repeated point
        }
        4 => lines.truncate(i),
        _ => {
            // Points scattered far: a large random polygon within the budget.
            for l in lines.iter_mut().skip(1) {
                let p: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
                *l = format!("{} {} {}", p[0], p[1], p[2]);
            }
        }
    }
    lines.join("\n") + "\n"
}

#[test]
fn mutated_curve_files_answer_or_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let ring = engine::knot::knot_curve(&[1, 1, 1], false, 60, 0.02, 5);
    let mut text = format!("{}\n", ring.len());
    for p in &ring {
        text.push_str(&format!("{} {} {}\n", p[0], p[1], p[2]));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(2626);
    let cases = 40 * scale();
    let mut failed_chains = 0;
    for k in 0..cases {
        let mutated = mutate_curve(&text, &mut rng);
        let path = dir.path().join(format!("c{k}.xyz"));
        std::fs::write(&path, &mutated).unwrap();
        let args = runner::knots_cmd::KnotsArgs {
            file: path.clone(),
            ring: k % 3 == 0,
            open: false,
            locate: k % 2 == 0,
            closure: engine::knot::Closure::ALL[k % 4],
            json: k % 5 == 0,
            timing: false,
            budget_seconds: Some(2.0),
            budget_memory_mb: None,
        };
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let started = Instant::now();
        let code = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            runner::knots_cmd::run_to(&args, &mut out, &mut err)
        }))
        .unwrap_or_else(|_| panic!("panic on case {k}:\n{mutated}"));
        let secs = started.elapsed().as_secs_f64();
        let err = String::from_utf8_lossy(&err);
        assert!(secs < 15.0, "case {k} took {secs:.1} s:\n{mutated}");
        assert!(code == 0 || code == 1, "case {k}: exit {code}");
        if code == 1 {
            failed_chains += 1;
            for l in err.lines() {
                assert!(
                    l.contains("line") || l.contains("holds no chain") || l.contains("chain"),
                    "case {k}: error names no line or chain: {l}\n{mutated}"
                );
            }
        }
    }
    eprintln!("curve fuzz: {cases} files, {failed_chains} with a refused chain");
    assert!(failed_chains > 0 && failed_chains < cases);
}

/// A small real run whose compact results and cache records the next tests corrupt.
fn small_run(dir: &Path) -> (PathBuf, PathBuf) {
    let manifest = dir.join("m.yaml");
    std::fs::write(
        &manifest,
        "name: fz\nscene:\n  flow: L7\n  points: 16\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 2\n",
    )
    .unwrap();
    let cache = dir.join("cache");
    let results = dir.join("fz.jsonl");
    for sub in [&["run"][..], &["export-results", "--out"][..]] {
        let mut args: Vec<&std::ffi::OsStr> = vec![sub[0].as_ref(), manifest.as_os_str()];
        args.extend(["--cache-dir".as_ref(), cache.as_os_str()]);
        if sub.len() > 1 {
            args.extend([sub[1].as_ref(), results.as_os_str()]);
        } else {
            args.extend([
                "--no-report".as_ref(),
                "--results".as_ref(),
                results.as_os_str(),
            ]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_runner"))
            .args(&args)
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    (cache, results)
}

/// Truncation, a flipped byte, a replaced span, or another version number.
fn corrupt(bytes: &[u8], rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut b = bytes.to_vec();
    match rng.gen_range(0..4) {
        0 => b.truncate(rng.gen_range(0..b.len())),
        1 => {
            let i = rng.gen_range(0..b.len());
            b[i] = rng.gen();
        }
        2 => {
            let i = rng.gen_range(0..b.len());
            let j = (i + rng.gen_range(1..64)).min(b.len());
            b.splice(i..j, b"\"}],null,9e999".iter().copied());
        }
        _ => {
            let s = String::from_utf8_lossy(&b).to_string();
            let s = s.replacen("\"version\":", "\"version\":9", 1).replacen(
                "knotflow-numerics-",
                "knotflow-numerics-99",
                1,
            );
            b = s.into_bytes();
        }
    }
    b
}

#[test]
fn corrupted_compact_results_and_cache_records_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let (cache, results) = small_run(dir.path());
    let good = std::fs::read(&results).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(262626);
    let cases = 60 * scale();
    let mut refused = 0;
    for k in 0..cases {
        let bad = corrupt(&good, &mut rng);
        let path = dir.path().join(format!("r{k}.jsonl"));
        std::fs::write(&path, &bad).unwrap();
        let text = String::from_utf8_lossy(&bad).to_string();
        let parsed = std::panic::catch_unwind(|| runner::results::ResultsFile::parse(&path, &text))
            .unwrap_or_else(|_| panic!("panic parsing compact results case {k}"));
        if let Err(e) = parsed {
            refused += 1;
            let m = e.to_string();
            assert!(
                m.contains(&format!("r{k}.jsonl")) && m.contains("line"),
                "{m}"
            );
        }
    }
    // Cache records: the same corruptions, read back through the cache.
    let records: Vec<PathBuf> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    assert!(!records.is_empty());
    let c = runner::cache::Cache::new(&cache);
    let mut records_refused = 0;
    for k in 0..cases {
        let rec = &records[k % records.len()];
        let original = std::fs::read(rec).unwrap();
        let key = rec.file_stem().unwrap().to_string_lossy().to_string();
        std::fs::write(rec, corrupt(&original, &mut rng)).unwrap();
        let loaded = std::panic::catch_unwind(|| c.load_record(&key))
            .unwrap_or_else(|_| panic!("panic loading cache record case {k}"));
        if let Err(e) = loaded {
            records_refused += 1;
            let m = e.to_string();
            assert!(
                m.contains(&key) && m.contains("delete it to recompute"),
                "{m}"
            );
        }
        std::fs::write(rec, original).unwrap();
    }
    eprintln!(
        "results fuzz: {cases} compact files ({refused} refused), {cases} cache records ({records_refused} refused)"
    );
    assert!(refused > cases / 2 && records_refused > cases / 2);
}
