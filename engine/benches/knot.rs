//! Milliseconds per conformation for knot identification, alone and with localisation, on
//! fiber-like chains (seeded worm-like chains in a soft spherical confinement) of N = 256 and
//! N = 1536 points, unknotted and knotted. `cargo bench -p knotflow-engine --bench knot`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use engine::knot::{Closure, KnotAnalyzer, KnotOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// A smooth chain of `n` unit steps: the tangent turns by a small random rotation each step
/// (persistence about 20 steps) and is turned inwards when the chain leaves a sphere whose
/// radius scales like the chain's extent in a flow-compacted fiber.
fn fiber_like(n: usize, seed: u64) -> Vec<[f64; 3]> {
    fiber_in_sphere(n, seed, 1.5 * (n as f64).sqrt())
}

fn fiber_in_sphere(n: usize, seed: u64, radius: f64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = [0.0f64; 3];
    let mut t = [1.0f64, 0.0, 0.0];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(p);
        for tc in t.iter_mut() {
            *tc += 0.3 * rng.gen_range(-1.0..1.0);
        }
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if r > radius {
            for c in 0..3 {
                t[c] -= 0.3 * p[c] / r;
            }
        }
        let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        for c in 0..3 {
            t[c] /= len;
            p[c] += t[c];
        }
    }
    out
}

/// The first seeded fiber-like chain that is unknotted (`want_knot` false) or knotted.
fn pick(n: usize, want_knot: bool) -> (Vec<[f64; 3]>, String) {
    let mut a = KnotAnalyzer::new(KnotOptions {
        closure: Closure::MinimallyInterfering,
        locate: false,
        ..Default::default()
    });
    for seed in 0..10_000 {
        let c = fiber_like(n, seed);
        let r = a.analyze_open(&c).expect("valid chain");
        if r.is_knotted() == want_knot && (!want_knot || r.candidates.len() == 1) {
            return (
                c,
                format!("seed {seed}: {} ({} crossings)", r.knot, r.crossings),
            );
        }
    }
    panic!("no chain of the wanted kind among 10000 seeds");
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("knot");
    group
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1))
        .sample_size(20);
    for n in [256usize, 1536] {
        for knotted in [false, true] {
            let (chain, what) = pick(n, knotted);
            eprintln!(
                "N = {n}, {}: {what}",
                if knotted { "knotted" } else { "unknotted" }
            );
            for locate in [false, true] {
                let mut a = KnotAnalyzer::new(KnotOptions {
                    closure: Closure::MinimallyInterfering,
                    locate,
                    ..Default::default()
                });
                let label = format!(
                    "{}/{}",
                    if knotted { "knotted" } else { "unknotted" },
                    if locate {
                        "identify+locate"
                    } else {
                        "identify"
                    }
                );
                group.bench_with_input(BenchmarkId::new(label, n), &chain, |b, chain| {
                    b.iter(|| a.analyze_open(chain).unwrap())
                });
            }
            if knotted {
                // Localisation without sharing the block reduction, for comparison.
                let mut a = KnotAnalyzer::new(KnotOptions {
                    closure: Closure::MinimallyInterfering,
                    locate: true,
                    ..Default::default()
                });
                a.set_block_reuse(false);
                group.bench_with_input(
                    BenchmarkId::new("knotted/identify+locate-no-reuse", n),
                    &chain,
                    |b, chain| b.iter(|| a.analyze_open(chain).unwrap()),
                );
            }
        }
    }
    // A hard case: tightly confined, unknotted, but KMT stalls and leaves a large diagram.
    let n = 1536;
    let mut a = KnotAnalyzer::new(KnotOptions {
        closure: Closure::MinimallyInterfering,
        locate: true,
        ..Default::default()
    });
    let (chain, what) = (0..10_000)
        .find_map(|seed| {
            let c = fiber_in_sphere(n, seed, 1.2 * (n as f64).powf(0.45));
            let r = a.analyze_open(&c).unwrap();
            (!r.is_knotted() && r.crossings >= 15).then(|| {
                (
                    c,
                    format!("seed {seed}: {} ({} crossings)", r.knot, r.crossings),
                )
            })
        })
        .expect("a stalled unknot among the seeds");
    eprintln!("N = {n}, compact unknotted: {what}");
    group.bench_with_input(
        BenchmarkId::new("compact-unknotted/identify+locate", n),
        &chain,
        |b, chain| b.iter(|| a.analyze_open(chain).unwrap()),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
