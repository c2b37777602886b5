//! End to end through the root package: a fiber tied in an open trefoil is simulated, every
//! sample goes through the knot analyser into a `KnotSeries`, and the statistics read it back.

use knotflow::engine::fiber::{Initial, Numerics, Physics, SceneSpec, Simulation};
use knotflow::engine::flow::FlowSpec;
use knotflow::engine::knot::{braid_closure, resample_ring, KnotAnalyzer, KnotOptions};
use knotflow::engine::stats::KnotSeries;

/// A trefoil (closure of the braid σ1³) cut open on its outer strand, with two straight tails
/// leaving it side by side, smoothed along the chain so that it has no kinks; the tails end
/// straight, as the free-end conditions X_ss = X_sss = 0 require.
fn open_trefoil() -> Vec<[f64; 3]> {
    let ring = resample_ring(&braid_closure(&[1, 1, 1], 8), 600);
    let r2 = |p: &[f64; 3]| p[0] * p[0] + p[1] * p[1];
    let cut = (0..ring.len())
        .max_by(|&a, &b| r2(&ring[a]).total_cmp(&r2(&ring[b])))
        .unwrap();
    // Drop 60 points around the cut; the tails leave radially from the knot, so they diverge.
    let open: Vec<[f64; 3]> = (30..ring.len() - 30)
        .map(|k| ring[(cut + k) % ring.len()])
        .collect();
    let (first, last) = (open[0], *open.last().unwrap());
    let radial = |p: [f64; 3]| {
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        [p[0] / r, p[1] / r, 0.0]
    };
    let tail = |from: [f64; 3], k: usize| {
        let d = radial(from);
        std::array::from_fn::<f64, 3, _>(|c| from[c] + d[c] * 0.02 * k as f64)
    };
    let mut chain: Vec<[f64; 3]> = (1..=400).rev().map(|k| tail(first, k)).collect();
    chain.extend(open);
    chain.extend((1..=400).map(|k| tail(last, k)));
    // Laplacian smoothing (Gaussian of about 40 segments) with the two end points held.
    for _ in 0..3000 {
        let prev = chain.clone();
        for i in 1..chain.len() - 1 {
            chain[i] = std::array::from_fn(|c| {
                0.25 * prev[i - 1][c] + 0.5 * prev[i][c] + 0.25 * prev[i + 1][c]
            });
        }
    }
    chain
}

#[test]
fn a_tied_fiber_stays_a_trefoil_and_the_series_says_so() {
    let initial = Initial::Curve(open_trefoil());
    let spec = SceneSpec {
        flow: FlowSpec::None,
        physics: Physics {
            rigidity: 1e-2,
            length: 6.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 400,
            ..Numerics::default()
        },
        initial,
    };
    let mut sim = Simulation::new(&spec, 0, 4.0).expect("valid scene");
    let mut analyzer = KnotAnalyzer::new(KnotOptions::default());
    let mut series = KnotSeries::new();
    sim.run_sampled(2.0, &mut |s| {
        let report = analyzer.analyze_open(s.positions).expect("finite chain");
        let portion = report.portion.as_ref().map(|p| (p.start, p.end, p.length));
        series.push(s.time, &report.knot.unsigned(), portion);
        true
    })
    .expect("the relaxation of a loose knot is stable");
    assert_eq!(series.len(), 9, "samples at t = 0, 0.25, …, 2");
    for i in 0..series.len() {
        assert_eq!(
            series.knot_at(i).to_string(),
            "3_1",
            "sample {i} at t = {}",
            series.time[i]
        );
        assert!(
            series.start[i] >= 0 && series.end[i] > series.start[i],
            "knot located"
        );
        assert!(series.size[i] > 0.0 && series.size[i] < 6.0);
    }
    // Contact keeps the strands apart: the topology cannot change.
    assert!(sim.worst_diagnostics().length_error < 1e-3);
    let p = knotflow::engine::stats::knot_probability(&[&series]);
    assert_eq!(p.p, 1.0);
}

/// Favier Fig. 6b through the runner: with `analysis.transition_interval` a run keeps three
/// frames that far apart, ending at the smallest located knot seen at a frame, and the record
/// carries them with their knot and portion.
#[test]
fn a_tied_fiber_run_keeps_its_tight_knot_transition_frames() {
    use knotflow::runner::cache::Cache;
    use knotflow::runner::execute::{run_tasks, ExecOptions};
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let dir = tempfile::tempdir().unwrap();
    let curve: String = open_trefoil()
        .iter()
        .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
        .collect();
    std::fs::write(dir.path().join("trefoil.xyz"), curve).unwrap();
    let text =
        "name: tied\nscene:\n  flow: none\n  rigidity: 1.0e-2\n  length: 6\n  points: 400\n  \
                initial: {file: trefoil.xyz}\nrun:\n  duration: 2\n  transient: 0\n  \
                realizations: 1\n  checkpoint_every: 0.75\nanalysis:\n  transition_interval: 0.5\n";
    let plan = knotflow::runner::manifest::parse(
        text,
        "tied.yaml",
        dir.path(),
        &knotflow::runner::manifest::LoadOptions::default(),
    )
    .unwrap();
    let cache = Cache::new(dir.path().join("cache"));
    let opts = ExecOptions::new(1, true, Arc::new(AtomicBool::new(false)));
    let summary = run_tasks(&plan, &cache, &[0], &opts);
    assert_eq!(summary.computed, 1, "{:?}", summary.errors);
    let rec = cache.load_record(&plan.tasks[0].key).unwrap().unwrap();
    let s = &rec.series;
    let size_at = |t: f64| s.size[s.time.iter().position(|&x| x == t).unwrap()];
    // Frames at t = 0, 0.5, …, 2: the kept three end at the smallest knot of t = 1, 1.5, 2.
    let end = [1.0, 1.5, 2.0]
        .into_iter()
        .min_by(|a, b| size_at(*a).total_cmp(&size_at(*b)))
        .unwrap();
    let times: Vec<f64> = rec.transition.iter().map(|f| f.time).collect();
    assert_eq!(times, [end - 1.0, end - 0.5, end], "{times:?}");
    for f in &rec.transition {
        assert_eq!(
            f.knot
                .as_ref()
                .unwrap()
                .to_string()
                .trim_start_matches(['+', '-']),
            "3_1"
        );
        let i = s.time.iter().position(|&x| x == f.time).unwrap();
        assert_eq!((f.start, f.end), (s.start[i], s.end[i]));
        assert_eq!(f.positions.len(), 400);
    }
}
