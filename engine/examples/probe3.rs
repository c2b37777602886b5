use engine::fiber::*;
use engine::flow::FlowSpec;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let g = |i: usize, d: f64| a.get(i).map_or(d, |v| v.parse().unwrap());
    let (len, n, dt, tmax, st, bdf) = (
        g(1, 4.0),
        g(2, 256.0) as usize,
        g(3, 2e-3),
        g(4, 20.0),
        g(5, 0.01),
        g(6, 3.0) as usize,
    );
    let spec = SceneSpec {
        flow: FlowSpec::from_label("L7").unwrap(),
        physics: Physics {
            stokes: st,
            rigidity: g(7, 1e-3),
            length: len,
            contact_force: if g(8, 1e3) > 0.0 {
                Some(g(8, 1e3))
            } else {
                None
            },
            ..Physics::default()
        },
        numerics: Numerics {
            points: n,
            dt,
            bdf_order: bdf,
            grid_clustering: g(9, 0.25),
            ..Numerics::default()
        },
        initial: Initial::RandomStraight,
    };
    let mut sim = Simulation::new(&spec, 3, 4.0).unwrap();
    let t0 = std::time::Instant::now();
    let mut maxc = 0;
    let r = sim.run_sampled(tmax, &mut |s| {
        maxc = maxc.max(s.diagnostics.active_contacts);
        true
    });
    let w = t0.elapsed().as_secs_f64();
    println!("{r:?}\nt={:.1} wall {w:.2}s = {:.4} s/turnover, dt {}, worst {:?}, max contacts at samples {maxc}", sim.time(), w / sim.time(), sim.dt(), sim.worst_diagnostics());
    println!("{:?}", sim.timers());
}
#[allow(dead_code)]
fn unused() {}
