//! `runner knots FILE [--ring | --open] [--locate] [--closure NAME] [--json]` (issue 5).

use crate::scene::parse_point;
use engine::knot::{
    Closure, Invariant, KnotAnalyzer, KnotBudget, KnotError, KnotOptions, KnotReport,
};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// The options of `runner knots` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct KnotsArgs {
    /// Chains in KymoKnot's format (N, then N lines `x y z`, repeated) or plain `x y z` lines.
    pub file: PathBuf,
    /// Treat each chain as a closed ring (else as an open chain).
    pub ring: bool,
    /// Locate the shortest knotted portion.
    pub locate: bool,
    /// Closure of open chains.
    pub closure: Closure,
    /// One JSON object per chain per line.
    pub json: bool,
    /// Print to stderr the knot table's start-up time and per chain its time and reduction.
    pub timing: bool,
    /// Seconds one chain may take (default: [`KnotBudget::default`]).
    pub budget_seconds: Option<f64>,
    /// Megabytes of working memory one chain's invariants may take (default: the same).
    pub budget_memory_mb: Option<f64>,
}

impl KnotsArgs {
    /// The budget from the flags over the defaults, checked.
    pub fn budget(&self) -> Result<KnotBudget, String> {
        let d = KnotBudget::default();
        let b = KnotBudget {
            seconds: self.budget_seconds.unwrap_or(d.seconds),
            memory_mb: self.budget_memory_mb.unwrap_or(d.memory_mb),
        };
        b.validate().map_err(|e| {
            let flag = match e.field {
                "seconds" => "--budget-seconds",
                _ => "--budget-memory-mb",
            };
            format!("{flag}: {e}")
        })?;
        Ok(b)
    }
}

/// One chain read from the file: its points and the line each came from, or why it is malformed.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainText {
    /// 1-based position of the chain in the file.
    pub chain: usize,
    /// The line the chain starts on (its header in KymoKnot's format).
    pub start_line: usize,
    pub points: Vec<[f64; 3]>,
    pub lines: Vec<usize>,
    pub error: Option<String>,
}

/// Splits a file into chains. A line holding one integer N starts a chain of the next N lines
/// (KymoKnot's format); otherwise consecutive `x y z` lines form a chain, ended by a blank line
/// or the next header. `#` starts a comment line. A malformed chain keeps its first error and
/// the reader goes on with the next chain.
pub fn parse_chains(text: &str) -> Vec<ChainText> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .collect();
    let mut chains = Vec::new();
    let mut i = 0;
    let new_chain = |n: usize, start_line: usize| ChainText {
        chain: n,
        start_line,
        points: Vec::new(),
        lines: Vec::new(),
        error: None,
    };
    while i < lines.len() {
        let (no, line) = lines[i];
        if line.is_empty() || line.starts_with('#') {
            i += 1;
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        let mut c = new_chain(chains.len() + 1, no);
        if fields.len() == 1 && fields[0].parse::<usize>().is_ok() {
            let n: usize = fields[0].parse().unwrap();
            i += 1;
            let mut got = 0;
            while got < n {
                let Some(&(lno, l)) = lines.get(i) else {
                    c.error.get_or_insert(format!(
                        "line {no}: header announces {n} points, the file ends after {got}"
                    ));
                    break;
                };
                i += 1;
                if l.starts_with('#') {
                    continue;
                }
                got += 1;
                let f: Vec<&str> = l.split_whitespace().collect();
                match parse_point(&f, lno) {
                    Ok(p) => {
                        c.points.push(p);
                        c.lines.push(lno);
                    }
                    Err(e) => {
                        c.error.get_or_insert(e);
                    }
                }
            }
        } else {
            while i < lines.len() {
                let (lno, l) = lines[i];
                if l.is_empty() {
                    break;
                }
                i += 1;
                if l.starts_with('#') {
                    continue;
                }
                let f: Vec<&str> = l.split_whitespace().collect();
                if f.len() == 1 && f[0].parse::<usize>().is_ok() {
                    i -= 1; // the next chain's header
                    break;
                }
                match parse_point(&f, lno) {
                    Ok(p) => {
                        c.points.push(p);
                        c.lines.push(lno);
                    }
                    Err(e) => {
                        c.error.get_or_insert(e);
                    }
                }
            }
        }
        chains.push(c);
    }
    chains
}

/// An engine error with point indices turned into file lines.
fn describe(err: &KnotError, c: &ChainText) -> String {
    let lines = &c.lines;
    let line = |k: usize| lines.get(k).copied().unwrap_or(c.start_line);
    match err {
        KnotError::TooFewPoints(_) => {
            format!(
                "lines {}-{}: {err}",
                c.start_line,
                lines.last().copied().unwrap_or(c.start_line)
            )
        }
        KnotError::NotFinite(k) => format!("line {}: point {} is not finite", line(*k), k + 1),
        KnotError::CoincidentPoints(k) => {
            let next = if k + 1 < lines.len() {
                line(k + 1)
            } else {
                line(0)
            };
            format!(
                "lines {} and {}: consecutive points coincide",
                line(*k),
                next
            )
        }
        other => other.to_string(),
    }
}

/// A coefficient as a JSON number (they fit in i64 for any knot the table can name; a larger
/// one is written as a string rather than rounded).
fn coefficient(c: i128) -> serde_json::Value {
    i64::try_from(c).map_or_else(
        |_| serde_json::json!(c.to_string()),
        |c| serde_json::json!(c),
    )
}

fn json_line(chain: usize, n: usize, r: &KnotReport) -> String {
    let (start, end) = match &r.portion {
        Some(p) => (serde_json::json!(p.start), serde_json::json!(p.end)),
        None => (serde_json::Value::Null, serde_json::Value::Null),
    };
    serde_json::json!({
        "chain": chain,
        "n_points": n,
        "knot": r.knot,
        "candidates": r.candidates,
        "chirality": r.chirality,
        "alexander": r.alexander.coeffs().iter().map(|&c| coefficient(c)).collect::<Vec<_>>(),
        "jones": r.jones.terms().map(|(e, &c)| serde_json::json!([e, coefficient(c)])).collect::<Vec<_>>(),
        "signature": r.signature,
        "start": start,
        "end": end,
        "length": r.portion.as_ref().map(|p| p.length),
        "agreement": r.agreement,
        "crossings": r.crossings,
        "limited": r.limited.as_ref().map(|l| serde_json::json!({
            "reason": l.reason,
            "skipped": l.skipped,
            "determinant": l.determinant,
            "alexander_only": l.alexander_only,
        })),
    })
    .to_string()
}

/// One line saying what the budget left out: `unknown: 721 crossings after reduction,
/// estimated time over budget; determinant 123…; not computed: alexander, jones, signature`.
fn limited_line(r: &KnotReport) -> Option<String> {
    let l = r.limited.as_ref()?;
    let mut s = format!(
        "  limited: {} crossings after reduction ({} points), {}",
        r.crossings, r.reduced_points, l.reason
    );
    if let Some(d) = &l.determinant {
        s.push_str(&format!("; determinant |Δ(−1)| = {d}"));
    }
    if !l.skipped.is_empty() {
        let names: Vec<&str> = l.skipped.iter().map(|i| i.name()).collect();
        s.push_str(&format!("; not computed: {}", names.join(", ")));
    }
    s.push('\n');
    Some(s)
}

/// A polynomial, or "not computed" for the zero that stands for one the budget left out.
fn shown(p: &engine::knot::poly::Poly) -> String {
    if p.is_zero() {
        "not computed".into()
    } else {
        p.to_string()
    }
}

fn text_block(chain: usize, n: usize, r: &KnotReport) -> String {
    let chir = match r.chirality {
        Some(0) => "0 (amphichiral)".into(),
        Some(s) => format!("{s:+}"),
        None => "undetermined".into(),
    };
    let mut s = format!(
        "chain {chain} ({n} points): {}\n  candidates: {}\n  chirality: {chir}\n  alexander: {}\n  jones: {}\n  signature: {}\n",
        r.knot,
        match (&r.limited, r.candidates.is_empty()) {
            (Some(l), true) if !l.skipped.is_empty() => "not determined within the budget".into(),
            (_, true) => "none in the table nor a product of its primes".into(),
            (l, false) => {
                let list = r.candidates.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ");
                if l.as_ref().is_some_and(|l| l.alexander_only) {
                    format!("{list} (by the Alexander polynomial only)")
                } else {
                    list
                }
            }
        },
        shown(&r.alexander),
        shown(&r.jones),
        match &r.limited {
            Some(l) if l.skipped.contains(&Invariant::Signature) => "not computed".into(),
            _ => r.signature.to_string(),
        },
    );
    if let Some(p) = &r.portion {
        s.push_str(&format!(
            "  knotted portion: points {}..={} (0-based), arc length {:.6}\n",
            p.start, p.end, p.length
        ));
    }
    s.extend(limited_line(r));
    s
}

/// Runs the command writing results to `out` and errors to `err`; returns the exit status
/// (0 when every chain was analysed, 1 when some chain failed, 2 for bad arguments).
pub fn run_to(args: &KnotsArgs, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let budget = match args.budget() {
        Ok(b) => b,
        Err(e) => {
            let _ = writeln!(err, "runner knots: {e}");
            return 2;
        }
    };
    let chains = match read_chains(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = writeln!(err, "runner knots: {e}");
            return 1;
        }
    };
    let started = Instant::now();
    let _ = engine::knot::table::table();
    let table_time = started.elapsed();
    let mut analyzer = KnotAnalyzer::new(KnotOptions {
        closure: args.closure,
        locate: args.locate && !args.ring,
        budget,
    });
    let mut failed = 0;
    let chains_started = Instant::now();
    let mut reduction = Vec::new();
    for c in &chains {
        let chain_started = Instant::now();
        let result = analyze(&mut analyzer, args, c);
        if let (true, Ok(r)) = (args.timing, &result) {
            reduction.push(timing_line(c, r, chain_started));
        }
        if !write_result(args, c, result, out, err) {
            failed += 1;
        }
    }
    if args.timing {
        let total = chains_started.elapsed().as_secs_f64() * 1e3;
        let _ = writeln!(
            err,
            "timing: knot table indexed in {:.3} ms; {} chain(s) in {total:.3} ms, {:.3} ms per chain",
            table_time.as_secs_f64() * 1e3,
            chains.len(),
            total / chains.len() as f64
        );
        for line in &reduction {
            let _ = writeln!(err, "{line}");
        }
    }
    i32::from(failed > 0)
}

/// The chains of the input file; an error when it cannot be read or holds none.
fn read_chains(args: &KnotsArgs) -> Result<Vec<ChainText>, String> {
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| format!("cannot read {}: {e}", args.file.display()))?;
    let chains = parse_chains(&text);
    if chains.is_empty() {
        return Err(format!("{} holds no chain", args.file.display()));
    }
    Ok(chains)
}

/// One chain's report, or why it has none (unreadable or not analysable).
fn analyze(
    analyzer: &mut KnotAnalyzer,
    args: &KnotsArgs,
    c: &ChainText,
) -> Result<KnotReport, String> {
    if let Some(e) = &c.error {
        return Err(e.clone());
    }
    let r = if args.ring {
        analyzer.analyze_ring(&c.points)
    } else {
        analyzer.analyze_open(&c.points)
    };
    r.map_err(|e| describe(&e, c))
}

/// The `--timing` line of one chain analysed since `started`.
fn timing_line(c: &ChainText, r: &KnotReport, started: Instant) -> String {
    format!(
        "timing: chain {}: {} points → {} after KMT → {} crossings, {:.3} ms{}",
        c.chain,
        c.points.len(),
        r.reduced_points,
        r.crossings,
        started.elapsed().as_secs_f64() * 1e3,
        r.limited
            .as_ref()
            .map_or(String::new(), |l| format!(" ({})", l.reason)),
    )
}

/// Writes one chain's report to `out`, or its error to `err` (and as JSON to `out` with
/// `--json`); returns whether it was analysed.
fn write_result(
    args: &KnotsArgs,
    c: &ChainText,
    result: Result<KnotReport, String>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> bool {
    match result {
        Ok(r) => {
            let line = if args.json {
                json_line(c.chain, c.points.len(), &r) + "\n"
            } else {
                text_block(c.chain, c.points.len(), &r)
            };
            let _ = out.write_all(line.as_bytes());
            true
        }
        Err(e) => {
            let _ = writeln!(err, "{}: chain {}: {e}", args.file.display(), c.chain);
            if args.json {
                let _ = writeln!(out, "{}", serde_json::json!({"chain": c.chain, "error": e}));
            }
            false
        }
    }
}

/// Runs the command; returns the process exit status.
pub fn run(args: &KnotsArgs) -> i32 {
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    run_to(args, &mut stdout.lock(), &mut stderr.lock())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(file: PathBuf, extra: &[&str]) -> KnotsArgs {
        KnotsArgs {
            file,
            ring: extra.contains(&"ring"),
            locate: extra.contains(&"locate"),
            closure: Closure::MinimallyInterfering,
            json: extra.contains(&"json"),
            timing: extra.contains(&"timing"),
            budget_seconds: None,
            budget_memory_mb: None,
        }
    }

    fn trefoil_text() -> String {
        let ring = engine::knot::knot_curve(&[1, 1, 1], false, 120, 0.02, 5);
        ring.iter()
            .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
            .collect()
    }

    #[test]
    fn kymoknot_file_with_a_bad_chain_reports_the_others() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chains.txt");
        let tre = trefoil_text();
        let square = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
        // chain 1: trefoil; chain 2: NaN on its third point (file line 125); chain 3: a square.
        let text = format!("120\n{tre}4\n0 0 0\n1 0 0\nnan 1 0\n0 1 0\n4\n{square}");
        std::fs::write(&path, text).unwrap();
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = run_to(&args(path.clone(), &["ring", "json"]), &mut out, &mut err);
        assert_eq!(code, 1);
        let out = String::from_utf8(out).unwrap();
        let rows: Vec<serde_json::Value> = out
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0]["knot"], "+3_1");
        assert_eq!(rows[0]["n_points"], 120);
        assert_eq!(rows[0]["alexander"], serde_json::json!([1, -1, 1]));
        assert_eq!(
            rows[0]["jones"],
            serde_json::json!([[1, 1], [3, 1], [4, -1]])
        );
        assert_eq!(rows[0]["chirality"], 1);
        for key in [
            "chain",
            "n_points",
            "knot",
            "candidates",
            "chirality",
            "alexander",
            "jones",
            "start",
            "end",
        ] {
            assert!(rows[0].get(key).is_some(), "missing {key}");
            assert!(rows[2].get(key).is_some(), "missing {key}");
        }
        assert_eq!(rows[1]["chain"], 2);
        assert_eq!(rows[2]["knot"], "0_1");
        let err = String::from_utf8(err).unwrap();
        assert!(
            err.contains("chain 2: line 125: `nan` is not a finite number"),
            "{err}"
        );
    }

    #[test]
    fn plain_file_errors_name_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plain.txt");
        std::fs::write(&path, "0 0 0\n1 0 0\n1 0 0\n0 1 0\n0 1 1\n\n0 0 0\n1 2\n").unwrap();
        let (mut out, mut err) = (Vec::new(), Vec::new());
        assert_eq!(run_to(&args(path, &[]), &mut out, &mut err), 1);
        let err = String::from_utf8(err).unwrap();
        assert!(
            err.contains("chain 1: lines 2 and 3: consecutive points coincide"),
            "{err}"
        );
        assert!(
            err.contains("chain 2: line 8: expected `x y z`, found 2 field(s)"),
            "{err}"
        );
    }

    #[test]
    fn text_output_with_localisation() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("open.txt");
        std::fs::write(&path, trefoil_text()).unwrap();
        let (mut out, mut err) = (Vec::new(), Vec::new());
        assert_eq!(
            run_to(&args(path.clone(), &["locate"]), &mut out, &mut err),
            0,
            "{}",
            String::from_utf8_lossy(&err)
        );
        let out = String::from_utf8(out).unwrap();
        assert!(out.starts_with("chain 1 (120 points): +3_1\n"), "{out}");
        assert!(
            out.contains("alexander: 1 - t + t^2") && out.contains("jones: t + t^3 - t^4"),
            "{out}"
        );
        assert!(out.contains("knotted portion: points"), "{out}");
        let mut err = Vec::new();
        run_to(&args(path, &["timing"]), &mut Vec::new(), &mut err);
        let err = String::from_utf8(err).unwrap();
        assert!(err.starts_with("timing: knot table indexed in "), "{err}");
        assert!(err.contains("1 chain(s) in"), "{err}");
    }

    #[test]
    fn short_chain_error_names_its_lines() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("short.txt");
        std::fs::write(&path, "# three points only\n3\n0 0 0\n1 0 0\n1 1 0\n").unwrap();
        let (mut out, mut err) = (Vec::new(), Vec::new());
        assert_eq!(run_to(&args(path, &["json"]), &mut out, &mut err), 1);
        let err = String::from_utf8(err).unwrap();
        assert!(
            err.contains("chain 1: lines 2-5: chain has 3 points: at least 4 are needed"),
            "{err}"
        );
    }

    #[test]
    fn truncated_kymoknot_chain_is_an_error() {
        let chains = parse_chains("5\n0 0 0\n1 0 0\n");
        assert_eq!(chains.len(), 1);
        assert_eq!(
            chains[0].error.as_deref(),
            Some("line 1: header announces 5 points, the file ends after 2")
        );
    }
}
