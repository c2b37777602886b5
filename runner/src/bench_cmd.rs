//! `runner bench`: wall seconds per turnover time of the fiber integrator on one core, at the
//! issue's reference configurations (flow L7, Γ = 1e-3, contact on). Seeded and sized from its
//! flags; a measurement, never a test.

use clap::Args;
use engine::fiber::bench::{measure, BenchResult};
use engine::fiber::{Initial, Numerics, Physics, SceneSpec};
use engine::flow::FlowSpec;

#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Turnover times simulated per configuration.
    #[arg(long, default_value_t = 20.0)]
    pub duration: f64,
    /// Time step (default: the engine's).
    #[arg(long)]
    pub dt: Option<f64>,
    /// BDF order (default: the engine's).
    #[arg(long)]
    pub bdf_order: Option<usize>,
    /// Run one configuration `LENGTH:POINTS` instead of the two references (4:256, 12:1536).
    #[arg(long)]
    pub config: Option<String>,
    /// Turn contact off.
    #[arg(long)]
    pub no_contact: bool,
    /// Seed of the random straight initial state.
    #[arg(long, default_value_t = 3)]
    pub seed: u64,
    /// Print one JSON object per configuration instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn parse_config(text: &str) -> Option<(f64, usize)> {
    let (l, n) = text.split_once(':')?;
    Some((l.parse().ok()?, n.parse().ok()?))
}

/// Runs the command; returns the process exit status.
pub fn run(args: &BenchArgs) -> i32 {
    let configs = match &args.config {
        Some(c) => match parse_config(c) {
            Some(c) => vec![c],
            None => {
                eprintln!("error: --config expects LENGTH:POINTS, e.g. 4:256, got `{c}`");
                return 2;
            }
        },
        None => vec![(4.0, 256), (12.0, 1536)],
    };
    let defaults = Numerics::default();
    let mut failed = false;
    if !args.json {
        println!("| λ | N | dt | BDF | contact | turnover times | s per turnover time | worst length error | stages (s): derivatives / flow / contact / tension / implicit / checks |");
        println!("|---|---|---|---|---|---|---|---|---|");
    }
    for (length, points) in configs {
        let spec = SceneSpec {
            flow: FlowSpec::from_label("L7").expect("L7 is in Table I"),
            physics: Physics {
                length,
                contact_force: if args.no_contact {
                    None
                } else {
                    Physics::default().contact_force
                },
                ..Physics::default()
            },
            numerics: Numerics {
                points,
                dt: args.dt.unwrap_or(defaults.dt),
                bdf_order: args.bdf_order.unwrap_or(defaults.bdf_order),
                ..defaults.clone()
            },
            initial: Initial::RandomStraight,
        };
        match measure(&spec, args.seed, args.duration) {
            Ok(r) => {
                failed |= r.error.is_some();
                print_result(&r, args.json);
            }
            Err(e) => {
                eprintln!("error: λ = {length}, N = {points}: {e}");
                return 2;
            }
        }
    }
    i32::from(failed)
}

fn print_result(r: &BenchResult, json: bool) {
    if json {
        println!("{}", serde_json::to_string(r).unwrap_or_default());
        return;
    }
    let s = &r.stages;
    println!(
        "| {} | {} | {:.3e} | {} | {} | {:.1} | {:.4} | {:.2e} | {:.2} / {:.2} / {:.2} / {:.2} / {:.2} / {:.2} |",
        r.length,
        r.points,
        r.dt,
        r.bdf_order,
        if r.contact { "on" } else { "off" },
        r.reached,
        r.seconds_per_turnover,
        r.worst_length_error,
        s.derivatives,
        s.flow,
        s.contact,
        s.tension,
        s.implicit,
        s.checks
    );
    if r.contact {
        println!(
            "\ncontact list: {} rebuilds in {} steps, {} candidate pairs at the end",
            r.contact_rebuilds, r.steps, r.contact_candidates
        );
    }
    if let Some(e) = &r.error {
        println!("\nstopped early: {e}");
    }
}
