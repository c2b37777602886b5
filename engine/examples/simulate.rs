//! Simulating a fiber in an ABC flow and reading its conformations as they are produced.
//!
//! `cargo run --release -p knotflow-engine --example simulate -- [FLOW] [DURATION]`
//! (default: Table I's L7 for 2 turnover times). A λ = 4 fiber starts straight at a seeded
//! random place; every quarter turnover time the integrator hands over a [`Sample`], here
//! measured (end-to-end distance, length error) and identified as a knot.

use engine::fiber::{Numerics, Physics, Sample, SceneSpec, Simulation};
use engine::flow::FlowSpec;
use engine::knot::{KnotAnalyzer, KnotOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flow = FlowSpec::from_label(args.first().map_or("L7", String::as_str))?;
    let duration: f64 = match args.get(1) {
        Some(d) => d
            .parse()
            .map_err(|_| format!("DURATION `{d}` is not a number"))?,
        None => 2.0,
    };
    let spec = SceneSpec {
        flow,
        physics: Physics {
            length: 4.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 128,
            ..Numerics::default()
        },
        initial: engine::fiber::Initial::RandomStraight,
    };
    let samples_per_time = 4.0;
    let mut sim = Simulation::new(&spec, 1, samples_per_time)?;
    let mut analyzer = KnotAnalyzer::new(KnotOptions::default());
    println!("time  end-to-end  length-error  knot");
    sim.run_sampled(duration, &mut |s: &Sample| {
        let (a, b) = (s.positions[0], s.positions[s.positions.len() - 1]);
        let r = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        let knot = match analyzer.analyze_open(s.positions) {
            Ok(report) => report.knot.to_string(),
            Err(e) => format!("(analysis failed: {e})"),
        };
        println!(
            "{:4.2}  {r:10.4}  {:12.2e}  {knot}",
            s.time, s.diagnostics.length_error
        );
        true // keep going
    })?;
    println!(
        "{} steps of dt = {}",
        (sim.time() / sim.dt()).round(),
        sim.dt()
    );
    Ok(())
}
