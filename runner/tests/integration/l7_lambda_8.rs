//! Issue 21, finding 1: L7, Γ = 1e-3, λ = 8, N = 512, contact on, St = 1e-2 is run by five
//! committed reports (fig2b, fig5, fig3, fig6, stress). Their estimates, recomputed by today's
//! estimator from the committed compact results, with their 95 % intervals and χ² against their
//! common mean: `cargo test --release -p knotflow-runner --test integration
//! l7_lambda_8_estimates -- --nocapture`.

use engine::stats::hypothesis::{common_mean, Bracketed};
use engine::stats::knot_probability;
use std::path::PathBuf;

fn is_the_configuration(r: &runner::record::RealizationRecord) -> bool {
    let Some(scene) = runner::report::analysis::scene_of(r) else {
        return false;
    };
    let p = &scene.physics;
    runner::format::flow_label(&scene.flow) == "L7"
        && (p.length - 8.0).abs() < 1e-9
        && (p.rigidity - 1e-3).abs() < 1e-12
        && (p.stokes - 1e-2).abs() < 1e-12
        && p.contact_force.is_some()
        && scene.numerics.points == 512
}

#[test]
fn l7_lambda_8_estimates_of_five_reports() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut estimates = Vec::new();
    println!("| report | realizations | turnover times per realization | P (plain) | P corrected | 95 % interval | old P ± honest | start flag |");
    println!("|---|---|---|---|---|---|---|---|");
    for name in ["fig2b", "fig5", "fig3", "fig6", "stress"] {
        let file = root.join("results").join(name).join("local.jsonl");
        let results = runner::results::ResultsFile::read(&file).unwrap_or_else(|e| panic!("{e}"));
        let records: Vec<_> = results
            .realizations
            .iter()
            .filter(|r| is_the_configuration(r))
            .collect();
        assert_eq!(
            records.len(),
            4,
            "{name}: the issue's table has 4 realizations"
        );
        let series: Vec<_> = records.iter().map(|r| &r.series).collect();
        let e = knot_probability(&series);
        let b = Bracketed::of(&e);
        let span = series
            .iter()
            .map(|s| s.time[s.len() - 1] - s.time[0])
            .sum::<f64>()
            / 4.0;
        println!(
            "| {name} | {} | {span:.0} | {:.4} | {:.4} | [{:.4}, {:.4}] | {:.4} ± {:.4} | {} |",
            e.realizations,
            e.p,
            b.p,
            b.low,
            b.high,
            e.p,
            e.honest_error(),
            e.interval
                .start_bias
                .map_or("—".to_string(), |f| f.to_string())
        );
        assert!(b.low <= b.p && b.p <= b.high && b.p >= e.p);
        estimates.push(b);
    }
    let c = common_mean(&estimates).expect("five estimates with errors");
    println!(
        "common mean {:.4} ± {:.4}; χ² = {:.2} on {} dof, p = {:.3}",
        c.mean, c.std_error, c.chi2, c.dof, c.p_value
    );
    assert_eq!(c.dof, 4);
    assert!(c.p_value.is_finite() && c.chi2 >= 0.0);
}
