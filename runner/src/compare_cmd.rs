//! `runner compare MANIFEST --profiles A,B`: two profiles of one manifest, point by point —
//! for example the paper's inertial model against the overdamped one, or two accuracy
//! settings. `--profiles P --along KEY`: one profile's two values of a swept KEY instead (the
//! grid resolution, say), each point at the second value against the same point at the first. Each point's knot probability (95 % interval) in both, their standardised
//! difference z, χ² = Σ z² over the points with knots on both sides with its probability
//! under the hypothesis that the two give the same P, and an equivalence test per point with
//! a stated margin (a χ² that fails to reject is not a test of equivalence, issue 21); also
//! failures, recoveries and cost.
//! Realizations are read as `runner report` reads them (committed compact results, then the
//! cache); nothing is computed.

use crate::cache::Cache;
use crate::manifest::{self, LoadOptions};
use crate::plan::Plan;
use crate::record::RealizationRecord;
use crate::report::health::{self, HealthRow};
use crate::scan::records_by_point;
use engine::stats::hypothesis::{
    difference_z, equivalence, pooled_ratio_95, ratio_interval_95, Bracketed, Outcome,
};
use engine::stats::{chi2_survival, knot_probability, ProbabilityEstimate};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The options of `runner compare` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct CompareArgs {
    /// The experiment manifest (YAML).
    pub manifest: PathBuf,
    /// The two profiles, `A,B`: B is compared with A; with `along`, the one profile.
    pub profiles: Vec<String>,
    /// A swept key with two values in the profile: the points at its second value compared
    /// with those at its first.
    pub along: Option<String>,
    /// Cache folder.
    pub cache_dir: PathBuf,
    /// Folder of the compact results (`NAME/PROFILE.jsonl`).
    pub results_root: PathBuf,
    /// Write the Markdown table here instead of to standard output.
    pub out: Option<PathBuf>,
}

/// What one profile gives at one point: P and the numerical health, as its report counts them.
struct Side {
    estimate: ProbabilityEstimate,
    realizations: usize,
    health: HealthRow,
}

impl Side {
    fn of(records: &[RealizationRecord], plan: &Plan) -> Self {
        let series: Vec<_> = records.iter().map(|r| &r.series).collect();
        let run = &plan.run;
        Side {
            estimate: knot_probability(&series),
            realizations: records.len(),
            health: health::row(
                String::new(),
                &records.iter().collect::<Vec<_>>(),
                None,
                (run.duration, run.transient, run.samples_per_time),
            ),
        }
    }

    /// CPU seconds of the realizations (their own wall times).
    fn cpu(&self) -> f64 {
        self.health.seconds_per_turnover.unwrap_or(0.0) * self.health.simulated
    }

    /// P [95 % interval], or its 95 % bound without a knotted sample (as the reports give it).
    fn probability(&self) -> String {
        let e = &self.estimate;
        let b = Bracketed::of(e);
        match e.upper_bound_95_correlated() {
            _ if e.samples == 0 => "—".into(),
            Some(bound) => format!("< {bound:.1e}"),
            None => format!("{:.2e} [{:.1e}, {:.1e}]", b.p, b.low, b.high),
        }
    }

    fn knotted(&self) -> usize {
        self.estimate.knotted
    }

    fn recovery_rate(&self) -> String {
        self.health
            .recovery_rate
            .map_or("—".into(), |r| format!("{r:.1}"))
    }

    fn cost(&self) -> String {
        self.health
            .seconds_per_turnover
            .map_or("—".into(), |c| format!("{c:.3}"))
    }
}

/// Dotted leaves of a JSON value (`physics.stokes` → 0.01).
fn leaves(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&key, x, out);
            }
        }
        other => {
            out.insert(prefix.to_string(), other.to_string());
        }
    }
}

/// The scene and run settings that differ between the two plans, at their first point.
fn differences(a: &Plan, b: &Plan) -> Result<Vec<String>, String> {
    let flat = |plan: &Plan| -> Result<BTreeMap<String, String>, String> {
        let mut out = BTreeMap::new();
        let scene = plan.points.first().map(|p| &p.spec);
        leaves(
            "scene",
            &serde_json::to_value(scene).map_err(|e| e.to_string())?,
            &mut out,
        );
        leaves(
            "run",
            &serde_json::to_value(&plan.run).map_err(|e| e.to_string())?,
            &mut out,
        );
        Ok(out)
    };
    let (fa, fb) = (flat(a)?, flat(b)?);
    let keys: std::collections::BTreeSet<&String> = fa.keys().chain(fb.keys()).collect();
    Ok(keys
        .into_iter()
        .filter(|k| fa.get(*k) != fb.get(*k))
        .map(|k| {
            let show = |m: &BTreeMap<String, String>| m.get(k).cloned().unwrap_or("—".into());
            format!("`{k}`: {} → {}", show(&fa), show(&fb))
        })
        .collect())
}

/// The equivalence margin: B equivalent to A where P_B − P_A lies within ±50 % of P_A.
pub const EQUIVALENCE_MARGIN: f64 = 0.5;

/// The two sides of a comparison: their names, the points matched between them and the
/// header's lines, before any statistics.
struct Matched {
    a_name: String,
    b_name: String,
    title: String,
    command: String,
    differences: String,
    /// (label, A's records, B's records) per point of A matched in B.
    pairs: Vec<(String, Vec<RealizationRecord>, Vec<RealizationRecord>)>,
    /// Plans of A and B (the run settings that [`Side::of`] reads).
    plans: (Plan, Plan),
    unmatched: Vec<String>,
}

/// A profile's plan and its records per point. A precision-targeted profile is read at its
/// current round and each point keeps the realizations of its last complete round, the
/// statistics its report gives.
fn load_plan(
    args: &CompareArgs,
    cache: &Cache,
    profile: &str,
) -> Result<(Plan, Vec<Vec<RealizationRecord>>), String> {
    let plan = manifest::load(
        &args.manifest,
        &LoadOptions {
            profile: Some(profile.to_string()),
        },
    )
    .map_err(|e| e.to_string())?;
    let results = crate::results::default_path(&args.results_root, &plan.name, &plan.profile);
    let Some((current, targets)) = crate::target::at_shown_round(&plan, cache, &results) else {
        return records_by_point(&plan, cache, &args.results_root);
    };
    let (current, mut records) = records_by_point(&current, cache, &args.results_root)?;
    for (point, target) in records.iter_mut().zip(&targets) {
        let complete = target.observed.map_or(0, |o| o.size.realizations);
        point.retain(|r| r.realization < complete);
    }
    Ok((current, records))
}

/// A point's coordinates as the table names it (as `runner plan` does a plan of one point).
fn label_of(coords: &serde_json::Map<String, serde_json::Value>) -> String {
    if coords.is_empty() {
        return "(single point)".into();
    }
    serde_json::Value::Object(coords.clone()).to_string()
}

/// Two profiles, point by point.
fn match_profiles(
    args: &CompareArgs,
    cache: &Cache,
    a_name: &str,
    b_name: &str,
) -> Result<Matched, String> {
    let (a, a_records) = load_plan(args, cache, a_name)?;
    let (b, b_records) = load_plan(args, cache, b_name)?;
    let mut pairs = Vec::new();
    let mut unmatched = Vec::new();
    for (pa, ra) in a.points.iter().zip(a_records) {
        let label = label_of(&pa.coords);
        match b.points.iter().position(|p| p.coords == pa.coords) {
            Some(pb) => pairs.push((label, ra, b_records[pb].clone())),
            None => unmatched.push(label),
        }
    }
    Ok(Matched {
        a_name: a_name.into(),
        b_name: b_name.into(),
        title: format!("{}: profile `{b_name}` against `{a_name}`", a.title),
        command: format!(
            "runner compare {} --profiles {a_name},{b_name}",
            args.manifest.display()
        ),
        differences: differences(&a, &b)?.join("; "),
        pairs,
        plans: (a, b),
        unmatched,
    })
}

/// One profile's points at the second value of `key` against the same points at the first.
fn match_along(
    args: &CompareArgs,
    cache: &Cache,
    profile: &str,
    key: &str,
) -> Result<Matched, String> {
    let (plan, records) = load_plan(args, cache, profile)?;
    let mut values: Vec<&serde_json::Value> = Vec::new();
    for p in &plan.points {
        if let Some(v) = p.coords.get(key) {
            if !values.contains(&v) {
                values.push(v);
            }
        }
    }
    let [va, vb] = values.as_slice() else {
        let swept: Vec<&String> = plan
            .points
            .first()
            .map(|p| p.coords.keys().collect())
            .unwrap_or_default();
        return Err(format!(
            "--along {key}: profile `{profile}` must sweep `{key}` over two values, it has {} ({}); its swept keys: {}",
            values.len(),
            values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
            swept.iter().map(|k| k.as_str()).collect::<Vec<_>>().join(", ")
        ));
    };
    let (va, vb) = ((*va).clone(), (*vb).clone());
    let without = |c: &serde_json::Map<String, serde_json::Value>| {
        let mut c = c.clone();
        c.remove(key);
        c
    };
    let mut pairs = Vec::new();
    let mut unmatched = Vec::new();
    for (pa, ra) in plan.points.iter().zip(&records) {
        if pa.coords.get(key) != Some(&va) {
            continue;
        }
        let rest = without(&pa.coords);
        let label = label_of(&rest);
        match plan
            .points
            .iter()
            .position(|p| p.coords.get(key) == Some(&vb) && without(&p.coords) == rest)
        {
            Some(pb) => pairs.push((label, ra.clone(), records[pb].clone())),
            None => unmatched.push(label),
        }
    }
    let (a_name, b_name) = (format!("{key} = {va}"), format!("{key} = {vb}"));
    Ok(Matched {
        title: format!(
            "{}: {b_name} against {a_name} (profile `{profile}`)",
            plan.title
        ),
        command: format!(
            "runner compare {} --profiles {profile} --along {key}",
            args.manifest.display()
        ),
        differences: format!("`{key}`: {va} → {vb}"),
        a_name,
        b_name,
        pairs,
        plans: (plan.clone(), plan),
        unmatched,
    })
}

/// The comparison as Markdown.
pub fn compare(args: &CompareArgs) -> Result<String, String> {
    let cache = Cache::new(&args.cache_dir);
    let matched = match (args.along.as_deref(), args.profiles.as_slice()) {
        (None, [a, b]) => match_profiles(args, &cache, a, b)?,
        (Some(key), [profile]) => match_along(args, &cache, profile, key)?,
        (None, given) => {
            return Err(format!(
                "--profiles: give two profiles, `A,B` (or one with --along KEY), got {}",
                given.len()
            ))
        }
        (Some(key), given) => {
            return Err(format!(
                "--along {key}: give one profile with --profiles, got {}",
                given.len()
            ))
        }
    };
    let Matched {
        a_name,
        b_name,
        title,
        command,
        differences,
        pairs,
        plans,
        unmatched,
    } = matched;
    let margin = 100.0 * EQUIVALENCE_MARGIN;
    let mut md = format!(
        "# {title}\n\n`{command}`. Differences: {differences}. Engine numerics: `{}` and `{}`. P (start-corrected) with its 95 % interval (or the 95 % bound on n_eff without a knotted sample); the ratio P_B / P_A with its 95 % interval on the log scale (each side's σ(ln P) from its interval; — where either interval reaches 0); z = (P_B − P_A)/√(σ_A² + σ_B²), each σ the interval's half-width toward the other value / 1.96; equivalence: two one-sided tests at 5 %, the 90 % interval of P_B − P_A within ±{margin:.0} % of P_A; realizations with failed ones in brackets; recoveries per 1000 turnover times; cost: CPU s per turnover time (each realization's own wall time).\n\n",
        plans.0.engine_version, plans.1.engine_version
    );
    md.push_str(&format!(
        "| point | P ({a_name}) | P ({b_name}) | ratio B / A [95 %] | z | equivalent within ±{margin:.0} %? | realizations (failed) | recoveries per 1000 | cost |\n|---|---|---|---|---|---|---|---|---|\n"
    ));
    let mut tally = Tally {
        unmatched,
        ..Tally::default()
    };
    for (label, ra, rb) in &pairs {
        let (sa, sb) = (Side::of(ra, &plans.0), Side::of(rb, &plans.1));
        md.push_str(&tally.row(label, &sa, &sb));
    }
    md.push('\n');
    md.push_str(&tally.summary(&a_name, &b_name));
    md.push('\n');
    Ok(md)
}

/// What the matched points add up to, for the paragraph under the table.
#[derive(Default)]
struct Tally {
    /// Σ z² over the points with knots in both, and their number.
    chi2: f64,
    dof: usize,
    /// Points with knots in one profile only, and in neither.
    one_sided: usize,
    neither: usize,
    /// Points that one profile has not computed yet (no realization): not compared.
    not_computed: usize,
    /// The equivalence verdicts at the points with knots in A.
    outcomes: Vec<Outcome>,
    /// Both sides' estimates at every point, for the pooled ratio.
    estimates: Vec<(Bracketed, Bracketed)>,
    /// Points of A missing from B.
    unmatched: Vec<String>,
    /// (CPU seconds, turnover times simulated) of A and B.
    cost_a: (f64, f64),
    cost_b: (f64, f64),
}

impl Tally {
    /// The table row of one point (`label`) seen by both profiles, counted in.
    fn row(&mut self, label: &str, sa: &Side, sb: &Side) -> String {
        if sa.realizations == 0 || sb.realizations == 0 {
            // A point without realizations has no P, not a P of zero.
            self.not_computed += 1;
            let side = |s: &Side| {
                if s.realizations == 0 {
                    "not computed".to_string()
                } else {
                    s.probability()
                }
            };
            return format!(
                "| {label} | {} | {} | — | — | — | {} ({}) / {} ({}) | — | — |\n",
                side(sa),
                side(sb),
                sa.realizations,
                sa.health.failed,
                sb.realizations,
                sb.health.failed,
            );
        }
        self.cost_a = (
            self.cost_a.0 + sa.cpu(),
            self.cost_a.1 + sa.health.simulated,
        );
        self.cost_b = (
            self.cost_b.0 + sb.cpu(),
            self.cost_b.1 + sb.health.simulated,
        );
        let (ba, bb) = (Bracketed::of(&sa.estimate), Bracketed::of(&sb.estimate));
        self.estimates.push((ba, bb));
        let ratio = ratio_interval_95(ba, bb).map_or("—".into(), |(r, low, high)| {
            format!("{r:.2} [{low:.2}, {high:.2}]")
        });
        let equivalent = if sa.knotted() > 0 {
            let o = equivalence(ba, bb, EQUIVALENCE_MARGIN * ba.p);
            self.outcomes.push(o);
            match o {
                Outcome::Supported => "yes",
                Outcome::Contradicted => "no: they differ",
                Outcome::NotConstrained => "cannot tell",
            }
        } else {
            "no knot in A: no margin"
        };
        let z = if sa.knotted() > 0 && sb.knotted() > 0 {
            let z = difference_z(bb, ba);
            if let Some(z) = z {
                self.chi2 += z * z;
                self.dof += 1;
            }
            z.map_or("—".into(), |z| format!("{z:+.2}"))
        } else if sa.knotted() + sb.knotted() > 0 {
            self.one_sided += 1;
            "one side without knots".into()
        } else {
            self.neither += 1;
            "no knots in either".into()
        };
        format!(
            "| {label} | {} | {} | {ratio} | {z} | {equivalent} | {} ({}) / {} ({}) | {} / {} | {} / {} |\n",
            sa.probability(),
            sb.probability(),
            sa.realizations,
            sa.health.failed,
            sb.realizations,
            sb.health.failed,
            sa.recovery_rate(),
            sb.recovery_rate(),
            sa.cost(),
            sb.cost()
        )
    }

    /// The paragraph under the table: χ², the equivalence counts, the points left out and
    /// the cost ratio.
    fn summary(&self, a_name: &str, b_name: &str) -> String {
        let (chi2, dof) = (self.chi2, self.dof);
        let margin = 100.0 * EQUIVALENCE_MARGIN;
        let mut md = String::new();
        if dof > 0 {
            let q = chi2_survival(chi2, dof);
            let verdict = if q >= 0.05 {
                "the same P at every point is not rejected (at 5 %); that is a failure to reject, not a test of equivalence"
            } else {
                "the same P at every point is **rejected** (at 5 %)"
            };
            md.push_str(&format!(
                "**χ² = {chi2:.2} over {dof} point(s) with knots in both** (χ²/dof = {:.2}), P(χ² ≥ this | same P) = {q:.3}: {verdict}.",
                chi2 / dof as f64
            ));
        } else {
            md.push_str("No point has knots in both profiles: P is not compared.");
        }
        let outcomes = &self.outcomes;
        let count = |o: Outcome| outcomes.iter().filter(|&&x| x == o).count();
        if !outcomes.is_empty() {
            md.push_str(&format!(
                " **Equivalence within ±{margin:.0} % of P ({a_name})**, at the {} point(s) with knots in `{a_name}`: {} equivalent, {} different, {} cannot tell (their intervals are wider than the margin).",
                outcomes.len(),
                count(Outcome::Supported),
                count(Outcome::Contradicted),
                count(Outcome::NotConstrained)
            ));
        }
        if let Some(pooled) = pooled_ratio_95(&self.estimates) {
            let consistency = if pooled.pairs < 2 {
                String::new()
            } else if pooled.p_value >= 0.05 {
                format!(
                    "; the ratios about it: χ² = {:.2} on {} dof, p = {:.3}, consistent with one ratio (a failure to reject)",
                    pooled.chi2,
                    pooled.pairs - 1,
                    pooled.p_value
                )
            } else {
                format!(
                    "; but the ratios about it: χ² = {:.2} on {} dof, p = {:.3}: **they differ between points**, so this mean describes none of them",
                    pooled.chi2,
                    pooled.pairs - 1,
                    pooled.p_value
                )
            };
            md.push_str(&format!(
                " **Ratio P ({b_name}) / P ({a_name}) pooled over the {} point(s) that bound it** (inverse-variance mean of ln ratio): {:.2} [{:.2}, {:.2}]{consistency}.",
                pooled.pairs, pooled.ratio, pooled.low, pooled.high
            ));
        }
        if self.one_sided > 0 {
            md.push_str(&format!(
                " {} point(s) have knots in one profile only (left out of χ²; compare the bound with the other's P).",
                self.one_sided
            ));
        }
        if self.neither > 0 {
            md.push_str(&format!(
                " {} point(s) have no knot in either.",
                self.neither
            ));
        }
        if self.not_computed > 0 {
            md.push_str(&format!(
                " {} point(s) have no realization yet in one profile (left out of every count above).",
                self.not_computed
            ));
        }
        if !self.unmatched.is_empty() {
            md.push_str(&format!(
                " Points of `{a_name}` missing from `{b_name}`: {}.",
                self.unmatched.join(", ")
            ));
        }
        let (cost_a, cost_b) = (self.cost_a, self.cost_b);
        if cost_a.1 > 0.0 && cost_b.1 > 0.0 {
            let (ca, cb) = (cost_a.0 / cost_a.1, cost_b.0 / cost_b.1);
            md.push_str(&format!(
                " Cost over the matched points: {ca:.3} and {cb:.3} CPU s per turnover time ({:.2}×).",
                cb / ca
            ));
        }
        md
    }
}

/// Runs the command; returns the process exit status.
pub fn run(args: &CompareArgs) -> i32 {
    match compare(args) {
        Ok(md) => match &args.out {
            Some(path) => match std::fs::write(path, md) {
                Ok(()) => {
                    println!("comparison: {}", path.display());
                    0
                }
                Err(e) => {
                    eprintln!("error: {}: {e}", path.display());
                    2
                }
            },
            None => {
                print!("{md}");
                0
            }
        },
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}
