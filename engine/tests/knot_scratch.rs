use engine::knot::*;
use rand::{Rng, SeedableRng};
fn fiber_like(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let radius = 1.2 * (n as f64).powf(0.45);
    let mut p = [0.0f64; 3];
    let mut t = [1.0f64, 0.0, 0.0];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(p);
        for c in 0..3 { t[c] += 0.3 * rng.gen_range(-1.0..1.0); }
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if r > radius { for c in 0..3 { t[c] -= 0.3 * p[c] / r; } }
        let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        for c in 0..3 { t[c] /= len; p[c] += t[c]; }
    }
    out
}
#[test]
fn scratch() {
    for (n, seed) in [(256usize, 2u64), (1536, 48), (1536, 1), (1536, 2)] {
        let c = fiber_like(n, seed);
        let mut a = KnotAnalyzer::new(KnotOptions { closure: Closure::MinimallyInterfering, locate: false });
        let t0 = std::time::Instant::now();
        let st = a.debug_stats(&c);
        let t1 = t0.elapsed();
        let t0 = std::time::Instant::now();
        let r = a.analyze_open(&c).unwrap();
        println!("n {n} seed {seed}: {st:?} stats {:?} total {:?} -> {} {}", t1, t0.elapsed(), r.knot, r.crossings);
    }
}
#[test]
fn timing() {
    for (n, seed) in [(1536usize, 48u64), (1536, 1), (1536, 2)] {
        let c = fiber_like(n, seed);
        let mut a = KnotAnalyzer::new(KnotOptions { closure: Closure::MinimallyInterfering, locate: false });
        let _ = a.analyze_open(&c);
        let t0 = std::time::Instant::now();
        let mut ring = Vec::new();
        for _ in 0..10 { ring = c.clone(); let _ = a.debug_stats(&ring); }
        let t1 = t0.elapsed() / 10;
        let d = a.ring_diagram(&ring).unwrap();
        let t0 = std::time::Instant::now();
        let al = diagram_invariants(&d);
        let t2 = t0.elapsed();
        let t0 = std::time::Instant::now();
        let _ = diagram_signature(&d);
        println!("sig {:?}", t0.elapsed());
        let t0 = std::time::Instant::now();
        let _ = diagram_alexander(&d);
        println!("alex {:?}", t0.elapsed());
        println!("n {n} seed {seed}: kmt+proj {t1:?}; alex+jones on {} crossings {t2:?} {:?}", d.crossings(), al.map(|x| x.0.to_string()));
    }
}
