//! FTLE cost: 64 seeded tracers over 2 turnover times of the L10 ABC flow (Table I), and the
//! mean it gives (printed once, at full precision, to compare implementations).
//! `cargo bench -p knotflow-engine --bench ftle`.

use criterion::{criterion_group, criterion_main, Criterion};
use engine::flow::{finite_time_lyapunov, FlowSpec};
use std::time::Duration;

fn ftle(c: &mut Criterion) {
    let flow = FlowSpec::from_label("L10").unwrap().build().unwrap();
    let e = finite_time_lyapunov(flow.as_ref(), 2.0, 64, 7);
    println!(
        "L10 FTLE over T = 2, 64 tracers: mean {:.17e}, std error {:.17e}",
        e.mean, e.std_error
    );
    let mut g = c.benchmark_group("ftle");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    g.bench_function("L10_T2_64_tracers", |b| {
        b.iter(|| finite_time_lyapunov(flow.as_ref(), 2.0, 64, 7))
    });
    g.finish();
}

criterion_group!(benches, ftle);
criterion_main!(benches);
