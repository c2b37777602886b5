//! Wall seconds per turnover time of one realization (one core), with its length error.
//! `cargo run --release -p knotflow-engine --example fiber_bench -- LENGTH POINTS DT DURATION [STOKES BDF GAMMA F0]`
//! (F0 = 0 turns contact off). Seeded, deterministic; prints where the time goes.
use engine::fiber::*;
use engine::flow::FlowSpec;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let g = |i: usize, d: f64| a.get(i).map_or(d, |v| v.parse().expect("numeric argument"));
    let (length, points, dt, duration) = (g(1, 4.0), g(2, 256.0) as usize, g(3, 2e-3), g(4, 10.0));
    let f0 = g(8, 1e3);
    let spec = SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            stokes: g(5, 1e-2),
            rigidity: g(7, 1e-3),
            length,
            contact_force: (f0 > 0.0).then_some(f0),
            ..Physics::default()
        },
        numerics: Numerics {
            points,
            dt,
            bdf_order: g(6, 2.0) as usize,
            ..Numerics::default()
        },
        initial: Initial::RandomStraight,
    };
    let mut sim = match Simulation::new(&spec, 3, 4.0) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let clock = std::time::Instant::now();
    let result = sim.run_sampled(duration, &mut |_| true);
    let wall = clock.elapsed().as_secs_f64();
    println!(
        "λ={length} N={points} dt={} reached t={:.2}: {:.4} s per turnover time; worst length error {:.2e}; outcome {:?}",
        sim.dt(),
        sim.time(),
        wall / sim.time().max(1e-12),
        sim.worst_diagnostics().length_error,
        result.err().map(|e| e.to_string())
    );
    println!("stages (s): {:?}", sim.timers());
}
