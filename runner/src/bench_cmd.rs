//! `runner bench`: wall seconds per turnover time of the fiber integrator on one core, at the
//! issue's reference configurations (flow L7, Γ = 1e-3, contact on), with the cost of every
//! term of a step. Seeded and sized from its flags; a measurement, never a test.

use engine::fiber::bench::{measure, BenchResult};
use engine::fiber::{packed_helix, ContactGuess, Initial, Numerics, Physics, SceneSpec};
use engine::flow::FlowSpec;
use engine::knot::KnotOptions;

use crate::scene::read_initial_file;

/// The options of `runner bench` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct BenchArgs {
    /// Turnover times simulated per configuration.
    pub duration: f64,
    /// Time step (default: the engine's).
    pub dt: Option<f64>,
    /// BDF order (default: the engine's).
    pub bdf_order: Option<usize>,
    /// Finite-difference order (default: the engine's).
    pub fd_order: Option<usize>,
    /// Stokes number (default 1e-2; 0 is the overdamped model).
    pub stokes: Option<f64>,
    /// `LENGTH:POINTS`, repeatable (default: the two references 4:256 and 12:1536).
    pub config: Vec<String>,
    /// Turn contact off.
    pub no_contact: bool,
    /// Explicit contact instead of the default linearly implicit one.
    pub explicit_contact: bool,
    /// Knot-analyse every sample (4 per turnover time), as a manifest run does by default.
    pub knots: bool,
    /// Start from a packed helix (radius 0.15, pitch 0.017 < 2 r0: every turn presses on the
    /// next) instead of a random straight fiber: the cost in dense contact.
    pub packed: bool,
    /// Start from this `x y z` curve file (read and checked as the manifest's
    /// `initial: {file: path}`; resampled onto the grid), e.g. a crumpled state of a long run
    /// (`experiments/data/crumpled_L7_lambda12_N768.xyz`). Excludes `packed`.
    pub initial: Option<std::path::PathBuf>,
    /// Write the end state's positions here (`x y z` per grid point, full precision), to
    /// compare numerical options on the same start.
    pub final_positions: Option<std::path::PathBuf>,
    /// First guess of the contact GMRES ([`Numerics::contact_guess`]).
    pub contact_guess: ContactGuess,
    /// Where the contact GMRES stops ([`Numerics::contact_tolerance`]).
    pub contact_tolerance: f64,
    /// Seed of the random straight initial state.
    pub seed: u64,
    /// Print one JSON object per configuration instead of the tables.
    pub json: bool,
}

fn parse_config(text: &str) -> Option<(f64, usize)> {
    let (l, n) = text.split_once(':')?;
    let (l, n): (f64, usize) = (l.parse().ok()?, n.parse().ok()?);
    (l.is_finite() && l > 0.0 && n > 0).then_some((l, n))
}

/// The benchmark's scene for one configuration.
fn scene(args: &BenchArgs, length: f64, points: usize, curve: Option<&Initial>) -> SceneSpec {
    let (dp, dn) = (Physics::default(), Numerics::default());
    SceneSpec {
        flow: FlowSpec::from_label("L7").expect("L7 is in Table I"),
        physics: Physics {
            length,
            stokes: args.stokes.unwrap_or(dp.stokes),
            contact_force: if args.no_contact {
                None
            } else {
                dp.contact_force
            },
            ..dp
        },
        numerics: Numerics {
            points,
            dt: args.dt.unwrap_or(dn.dt),
            bdf_order: args.bdf_order.unwrap_or(dn.bdf_order),
            fd_order: args.fd_order.unwrap_or(dn.fd_order),
            implicit_contact: dn.implicit_contact && !args.explicit_contact,
            contact_guess: args.contact_guess,
            contact_tolerance: args.contact_tolerance,
            ..dn
        },
        initial: if let Some(curve) = curve {
            curve.clone()
        } else if args.packed {
            Initial::Curve(packed_helix(length, 0.15, 0.017))
        } else {
            Initial::RandomStraight
        },
    }
}

/// Runs the command; returns the process exit status.
pub fn run(args: &BenchArgs) -> i32 {
    if !(args.duration.is_finite() && args.duration > 0.0) {
        eprintln!(
            "error: --duration must be a number > 0, got {}",
            args.duration
        );
        return 2;
    }
    let texts = if args.config.is_empty() {
        vec!["4:256".to_string(), "12:1536".to_string()]
    } else {
        args.config.clone()
    };
    let mut configs = Vec::new();
    for c in &texts {
        match parse_config(c) {
            Some(c) => configs.push(c),
            None => {
                eprintln!("error: --config expects LENGTH:POINTS with LENGTH > 0 and POINTS > 0, e.g. 4:256, got `{c}`");
                return 2;
            }
        }
    }
    if args.packed && args.initial.is_some() {
        eprintln!("error: --packed and --initial both choose the initial state; give one");
        return 2;
    }
    let initial = match args.initial.as_deref().map(read_initial_file).transpose() {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {}: {}", e.key, e.message);
            return 2;
        }
    };
    let knots = args.knots.then(KnotOptions::default);
    let mut results = Vec::new();
    for (length, points) in configs {
        let spec = scene(args, length, points, initial.as_ref().map(|(c, _)| c));
        if let Some((_, source)) = &initial {
            if let Err(e) = spec.validate_runnable() {
                let e = source.locate(&e);
                eprintln!(
                    "error: λ = {length}, N = {points}: {}: {}",
                    e.key, e.message
                );
                return 2;
            }
        }
        match measure(&spec, args.seed, args.duration, knots.as_ref()) {
            Ok(r) => {
                if let Some(path) = &args.final_positions {
                    let text: String = r
                        .final_positions
                        .iter()
                        .map(|p| format!("{:?} {:?} {:?}\n", p[0], p[1], p[2]))
                        .collect();
                    if let Err(e) = std::fs::write(path, text) {
                        eprintln!("error: cannot write {}: {e}", path.display());
                        return 2;
                    }
                }
                if args.json {
                    println!("{}", serde_json::to_string(&r).unwrap_or_default());
                }
                results.push(r);
            }
            Err(e) => {
                eprintln!("error: λ = {length}, N = {points}: {e}");
                return 2;
            }
        }
    }
    if !args.json {
        print_tables(&results);
    }
    i32::from(results.iter().any(|r| r.error.is_some()))
}

fn print_tables(results: &[BenchResult]) {
    println!("| λ | N | St | dt | BDF | FD | contact | knots | turnover times | s per turnover time | worst length error | min distance | most pairs in range |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let contact = match (r.contact, r.implicit_contact) {
            (false, _) => "off",
            (true, true) => "implicit",
            (true, false) => "explicit",
        };
        let min_distance = if r.contact && r.min_distance.is_finite() {
            format!("{:.4}", r.min_distance)
        } else {
            "–".into()
        };
        println!(
            "| {} | {} | {:e} | {:.3e} | {} | {} | {contact} | {} | {:.1} | {:.4} | {:.2e} | {min_distance} | {} |",
            r.length,
            r.points,
            r.stokes,
            r.dt,
            r.bdf_order,
            r.fd_order,
            if r.knots { "on" } else { "off" },
            r.reached,
            r.seconds_per_turnover,
            r.worst_length_error,
            r.max_active_pairs,
        );
    }
    // Cost per term: rows are the terms of a step, columns the configurations.
    println!("\nCost per term (ms per turnover time; share of the timed total):\n");
    let head: Vec<String> = results
        .iter()
        .map(|r| format!("λ = {}, N = {}", r.length, r.points))
        .collect();
    println!("| term | {} |", head.join(" | "));
    println!("|---|{}", "---|".repeat(results.len()));
    let names = results
        .first()
        .map(|r| r.stages.terms())
        .unwrap_or_default();
    for (t, (name, _)) in names.iter().enumerate() {
        let cells: Vec<String> = results
            .iter()
            .map(|r| {
                let v = r.stages.terms()[t].1;
                let total = r.stages.total().max(f64::MIN_POSITIVE);
                let per = 1e3 * v / r.reached.max(f64::MIN_POSITIVE);
                format!("{per:.1} ({:.0} %)", 100.0 * v / total)
            })
            .collect();
        println!("| {name} | {} |", cells.join(" | "));
    }
    let untimed: Vec<String> = results
        .iter()
        .map(|r| {
            let rest = (r.wall_seconds - r.stages.total()).max(0.0);
            format!("{:.1}", 1e3 * rest / r.reached.max(f64::MIN_POSITIVE))
        })
        .collect();
    println!(
        "| untimed (sampling, bookkeeping) | {} |",
        untimed.join(" | ")
    );
    for r in results {
        if r.contact {
            println!(
                "\nλ = {}: contact list rebuilt {} times in {} steps, {} candidate pairs at the end; {:.2} GMRES iterations per implicit-contact solve ({} solves, {:.1} pairs per solve)",
                r.length, r.contact_rebuilds, r.steps, r.contact_candidates, r.mean_contact_iterations, r.contact_solves, r.mean_contact_pairs
            );
        }
        if let Some(e) = &r.error {
            println!("\nλ = {}: stopped early: {e}", r.length);
        }
    }
}
