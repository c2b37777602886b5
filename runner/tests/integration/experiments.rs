//! Every manifest in `experiments/` is valid under each of its profiles, and the quickstart is
//! sized for a few minutes on a 2-core machine under the runner's cost model.

use runner::manifest::{load, LoadOptions};
use std::path::PathBuf;

fn experiments() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_experiment_is_valid_in_every_profile() {
    let files = experiments();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
        .collect();
    for expected in [
        "quickstart",
        "fig1",
        "fig2a",
        "fig2b",
        "fig3",
        "fig4",
        "fig5",
        "fig6",
        "fig7",
        "fig8",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "experiments/{expected}.yaml is missing"
        );
    }
    for f in &files {
        let base = load(f, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            base.name,
            f.file_stem().unwrap().to_string_lossy(),
            "name matches the file"
        );
        let profiles: &[&str] = if base.name == "quickstart" {
            &["quick", "local"]
        } else if base.name == "stress" {
            // Not a paper figure: the engine's long-run benchmark (issue 8).
            &["full", "local", "quick"]
        } else {
            &["paper", "local", "quick"]
        };
        for p in profiles {
            let plan = load(
                f,
                &LoadOptions {
                    profile: Some(p.to_string()),
                },
            )
            .unwrap_or_else(|e| panic!("{e}"));
            assert!(!plan.tasks.is_empty());
            if *p == "paper" {
                // The paper's protocol: 10^4 turnover times, 4 samples each, 512 realizations.
                assert_eq!(
                    (
                        plan.run.duration,
                        plan.run.samples_per_time,
                        plan.run.realizations
                    ),
                    (1e4, 4.0, 512),
                    "{}",
                    f.display()
                );
            }
        }
    }
}

#[test]
fn quickstart_fits_in_a_few_minutes_on_two_cores() {
    let f = experiments()
        .into_iter()
        .find(|p| p.ends_with("quickstart.yaml"))
        .unwrap();
    let plan = load(&f, &LoadOptions::default()).unwrap();
    let wall = plan.estimate.core_seconds / 2.0;
    assert!(wall > 30.0 && wall < 300.0, "estimated {wall} s");
}

#[test]
fn fig4_sweeps_the_fourteen_flows_of_table_i() {
    let f = experiments()
        .into_iter()
        .find(|p| p.ends_with("fig4.yaml"))
        .unwrap();
    let plan = load(&f, &LoadOptions::default()).unwrap();
    assert_eq!(plan.points.len(), 14);
    let mut specs: Vec<_> = plan
        .points
        .iter()
        .map(|p| format!("{:?}", p.spec.flow))
        .collect();
    specs.dedup();
    assert_eq!(specs.len(), 14);
    assert!(plan
        .points
        .iter()
        .all(|p| p.spec.physics.length == 4.0 && p.spec.physics.rigidity == 2e-3));
}
