//! Open chains and rings that are unknotted by construction, closures, and localisation of a
//! trefoil tied in a long straight chain (issue 5, tests 3 and 4).

use engine::knot::{braid_closure, resample_ring, Closure, KnotAnalyzer, KnotError, KnotOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn analyzer(closure: Closure, locate: bool) -> KnotAnalyzer {
    KnotAnalyzer::new(KnotOptions::new(closure, locate))
}

/// A rough random walk whose x coordinate only increases: with any closure that leaves from the
/// ends outwards it has one maximum and one minimum in x, so it is unknotted.
fn monotone_walk(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = [0.0f64; 3];
    (0..n)
        .map(|_| {
            p[0] += rng.gen_range(0.02..0.2);
            p[1] += rng.gen_range(-1.0..1.0);
            p[2] += rng.gen_range(-1.0..1.0);
            p
        })
        .collect()
}

/// A random ring that is star-shaped about the z axis: its projection on the xy plane is a
/// simple closed curve, so it is unknotted, however rough its radius and height.
fn star_ring(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut r, mut z) = (10.0f64, 0.0f64);
    (0..n)
        .map(|k| {
            r = (r + rng.gen_range(-0.5..0.5)).clamp(4.0, 16.0);
            z = (z + rng.gen_range(-0.8..0.8)).clamp(-10.0, 10.0);
            let phi = std::f64::consts::TAU * k as f64 / n as f64;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

/// A cubic-lattice walk alternating a +x step with a random transverse step: self-avoiding
/// (one transverse edge per x level), x-monotone hence unknotted, and full of the collinear and
/// coplanar edges that degenerate projections and KMT triangles come from.
fn lattice_walk(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = [0.0f64; 3];
    (0..n)
        .map(|k| {
            let here = p;
            if k % 2 == 0 {
                p[0] += 1.0;
            } else {
                let axis = rng.gen_range(1..3);
                p[axis] += if rng.gen::<bool>() { 1.0 } else { -1.0 };
            }
            here
        })
        .collect()
}

#[test]
fn lattice_walks_give_the_unknot() {
    for (k, &n) in [20usize, 301, 1500].iter().enumerate() {
        let walk = lattice_walk(n, 40 + k as u64);
        for closure in [
            Closure::MinimallyInterfering,
            Closure::Direct,
            Closure::Outside,
        ] {
            let r = analyzer(closure, true).analyze_open(&walk).unwrap();
            assert_eq!(r.knot, "0_1", "lattice walk of {n} points, {closure:?}");
        }
    }
}

#[test]
fn unknotted_random_walks_and_rings_give_the_unknot() {
    for (k, &n) in [4usize, 50, 256, 1000, 2000].iter().enumerate() {
        for closure in [
            Closure::MinimallyInterfering,
            Closure::Direct,
            Closure::Outside,
        ] {
            let walk = monotone_walk(n, 7 + k as u64);
            let r = analyzer(closure, true).analyze_open(&walk).unwrap();
            assert_eq!(r.knot, "0_1", "walk of {n} points, {closure:?}");
            assert_eq!(r.portion, None);
        }
        if n >= 50 {
            let ring = star_ring(n, 70 + k as u64);
            let r = analyzer(Closure::MinimallyInterfering, false)
                .analyze_ring(&ring)
                .unwrap();
            assert_eq!(
                (r.knot.to_string().as_str(), r.alexander.coeffs()),
                ("0_1", &[1][..]),
                "ring of {n} points"
            );
        }
    }
}

/// A trefoil (braid closure of σ1³, resampled to 200 points, lightly perturbed) cut open on its
/// outer strand, with straight tails of 200 points each along ±y. Returns the chain and the
/// index range of the knot.
fn trefoil_in_straight_chain() -> (Vec<[f64; 3]>, usize, usize) {
    knot_in_straight_chain(&[1, 1, 1], 200)
}

/// The closure of `word` resampled to `points` points, cut open on its outer strand, with
/// straight tails of 200 points each along ±y (see `trefoil_in_straight_chain`).
fn knot_in_straight_chain(word: &[i32], points: usize) -> (Vec<[f64; 3]>, usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let knot: Vec<[f64; 3]> = resample_ring(&braid_closure(word, 8), points)
        .into_iter()
        .map(|p| std::array::from_fn(|c| p[c] + rng.gen_range(-0.02..0.02)))
        .collect();
    let r2 = |p: &[f64; 3]| p[0] * p[0] + p[1] * p[1];
    let cut = (0..knot.len())
        .max_by(|&a, &b| r2(&knot[a]).total_cmp(&r2(&knot[b])))
        .unwrap();
    // Rotate about z so that the cut point lies on +x; the curve runs counter-clockwise there.
    let phi = knot[cut][1].atan2(knot[cut][0]);
    let (c, s) = (phi.cos(), phi.sin());
    let open: Vec<[f64; 3]> = (1..knot.len())
        .map(|k| knot[(cut + k) % knot.len()])
        .map(|p| [c * p[0] + s * p[1], -s * p[0] + c * p[1], p[2]])
        .collect();
    let (first, last) = (open[0], *open.last().unwrap());
    let x0 = first[0].max(last[0]) + 3.0;
    let tail_in: Vec<[f64; 3]> = (0..200)
        .map(|k| {
            let f = k as f64 / 200.0;
            [
                x0 + f * (first[0] - x0),
                60.0 + f * (first[1] - 60.0),
                f * first[2],
            ]
        })
        .collect();
    let tail_out: Vec<[f64; 3]> = (1..=200)
        .map(|k| {
            let f = k as f64 / 200.0;
            [
                last[0] + f * (x0 - last[0]),
                last[1] + f * (-60.0 - last[1]),
                last[2] * (1.0 - f),
            ]
        })
        .collect();
    let start = tail_in.len();
    let end = start + open.len() - 1;
    let chain: Vec<[f64; 3]> = tail_in.into_iter().chain(open).chain(tail_out).collect();
    (chain, start, end)
}

#[test]
fn trefoil_in_a_long_straight_chain_is_localised() {
    let (chain, k_start, k_end) = trefoil_in_straight_chain();
    let knot_len = k_end - k_start;
    for closure in [
        Closure::MinimallyInterfering,
        Closure::Direct,
        Closure::Outside,
    ] {
        let r = analyzer(closure, true).analyze_open(&chain).unwrap();
        assert_eq!(r.knot, "+3_1", "{closure:?}");
        let p = r.portion.expect("a knotted chain has a knotted portion");
        // Inside the knot (give or take a few points) and a good part of it.
        assert!(
            p.start + 5 >= k_start && p.end <= k_end + 5,
            "{closure:?}: {p:?} vs knot {k_start}..{k_end}"
        );
        assert!(
            p.end - p.start >= knot_len / 3,
            "{closure:?}: {p:?} is too short to hold a trefoil"
        );
        eprintln!("{closure:?}: portion {p:?}, knot {k_start}..{k_end}");
        let expected_length = engine::knot::arc_length(&chain, p.start, p.end);
        assert!((p.length - expected_length).abs() < 1e-9);
        // The portion found is itself knotted.
        let sub = &chain[p.start..=p.end];
        let again = analyzer(closure, false).analyze_open(sub).unwrap();
        assert_eq!(again.knot, "+3_1");
    }
    let ring = analyzer(Closure::MinimallyInterfering, false)
        .analyze_ring(&chain)
        .unwrap();
    assert_eq!(ring.knot, "+3_1");
}

#[test]
fn malformed_chains_are_errors() {
    let mut a = analyzer(Closure::MinimallyInterfering, true);
    let ok = monotone_walk(10, 1);
    assert_eq!(a.analyze_open(&ok[..3]), Err(KnotError::TooFewPoints(3)));
    let mut nan = ok.clone();
    nan[4][1] = f64::NAN;
    assert_eq!(a.analyze_open(&nan), Err(KnotError::NotFinite(4)));
    let mut dup = ok.clone();
    dup[6] = dup[5];
    assert_eq!(a.analyze_ring(&dup), Err(KnotError::CoincidentPoints(5)));
}

#[test]
fn analysis_is_deterministic_and_history_free() {
    let (chain, _, _) = trefoil_in_straight_chain();
    let walk = monotone_walk(500, 9);
    let mut a = analyzer(Closure::MinimallyInterfering, true);
    let first = a.analyze_open(&chain).unwrap();
    let _ = a.analyze_open(&walk).unwrap();
    let second = a.analyze_open(&chain).unwrap();
    assert_eq!(first, second);
    assert_eq!(
        first,
        analyzer(Closure::MinimallyInterfering, true)
            .analyze_open(&chain)
            .unwrap()
    );
}

#[test]
fn stochastic_closure_votes() {
    let (chain, k_start, k_end) = trefoil_in_straight_chain();
    let r = analyzer(Closure::Stochastic, true)
        .analyze_open(&chain)
        .unwrap();
    assert_eq!(r.knot, "+3_1");
    // Long straight tails: far-point closures rarely thread the knot.
    let agreement = r
        .agreement
        .expect("stochastic closures report their agreement");
    assert!((0.8..=1.0).contains(&agreement), "{agreement}");
    let p = r.portion.unwrap();
    assert!(p.start + 5 >= k_start && p.end <= k_end + 5, "{p:?}");
    let walk = monotone_walk(800, 3);
    let u = analyzer(Closure::Stochastic, false)
        .analyze_open(&walk)
        .unwrap();
    assert_eq!(u.knot, "0_1");
    assert!(u.agreement.unwrap() > 0.5);
    assert_eq!(
        analyzer(Closure::Direct, false)
            .analyze_open(&walk)
            .unwrap()
            .agreement,
        None
    );
}

/// A smooth chain of unit steps turning a little at random each step, softly confined to a
/// sphere (as in the benchmark).
fn fiber_like(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = 1.5 * (n as f64).sqrt();
    let (mut p, mut t) = ([0.0f64; 3], [1.0f64, 0.0, 0.0]);
    (0..n)
        .map(|_| {
            let here = p;
            t.iter_mut()
                .for_each(|c| *c += 0.3 * rng.gen_range(-1.0..1.0));
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            if r > radius {
                (0..3).for_each(|c| t[c] -= 0.3 * p[c] / r);
            }
            let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            (0..3).for_each(|c| {
                t[c] /= len;
                p[c] += t[c];
            });
            here
        })
        .collect()
}

#[test]
fn block_reuse_in_localisation_changes_nothing() {
    let (chain, _, _) = trefoil_in_straight_chain();
    let mut chains = vec![chain];
    let mut knotted = 0;
    for seed in 0..40 {
        let c = fiber_like(600, seed);
        if analyzer(Closure::MinimallyInterfering, false)
            .analyze_open(&c)
            .unwrap()
            .is_knotted()
        {
            chains.push(c);
            knotted += 1;
        }
        if knotted == 4 {
            break;
        }
    }
    assert!(
        knotted >= 2,
        "some knotted fiber-like chains among the seeds"
    );
    let mut located = 0;
    for c in &chains {
        for closure in [Closure::MinimallyInterfering, Closure::Direct] {
            let with = analyzer(closure, true).analyze_open(c).unwrap();
            let mut plain = analyzer(closure, true);
            plain.set_block_reuse(false);
            let without = plain.analyze_open(c).unwrap();
            assert_eq!(with.is_knotted(), with.portion.is_some());
            located += usize::from(with.portion.is_some());
            assert_eq!(with, without, "{closure:?}");
        }
    }
    assert!(located >= 3);
}

/// A braid-closure knot scaled up and traced on the cubic lattice by axis-parallel unit steps.
fn lattice_knot(word: &[i32]) -> Vec<[f64; 3]> {
    let smooth = engine::knot::resample_ring(&braid_closure(word, 8), 400);
    let mut out: Vec<[f64; 3]> = Vec::new();
    let mut cur = smooth[0].map(|c| (8.0 * c).round());
    for p in smooth.iter().skip(1).chain(std::iter::once(&smooth[0])) {
        let target = p.map(|c| (8.0 * c).round());
        for axis in 0..3 {
            while cur[axis] != target[axis] {
                out.push(cur);
                cur[axis] += (target[axis] - cur[axis]).signum();
            }
        }
    }
    out
}

#[test]
fn lattice_knots_are_identified() {
    for (word, name) in [
        (&[1, 1, 1][..], "+3_1"),
        (&[1, -2, 1, -2][..], "4_1"),
        (&[-1, -1, -1, -2, 1, -2][..], "-5_2"),
    ] {
        let ring = lattice_knot(word);
        let r = analyzer(Closure::MinimallyInterfering, false)
            .analyze_ring(&ring)
            .unwrap();
        assert!(ring.len() > 600, "a fine lattice path");
        assert_eq!(r.knot, name);
        assert_eq!(r.candidates.len(), 1);
    }
}

#[test]
fn a_knot_with_trivial_alexander_polynomial_is_localised_by_jones() {
    // The Conway knot 11n_34: Δ = 1, so the Jones polynomial follows it.
    let e = engine::knot::table::table().get("11n_34").unwrap();
    assert_eq!(e.alexander.coeffs(), [1]);
    let (chain, k_start, k_end) = knot_in_straight_chain(&e.braid, 700);
    let r = analyzer(Closure::MinimallyInterfering, true)
        .analyze_open(&chain)
        .unwrap();
    assert!(
        r.candidates
            .iter()
            .any(|c| c.to_string().ends_with("11n_34")),
        "{r:?}"
    );
    let p = r.portion.expect("located");
    assert!(
        p.start + 5 >= k_start && p.end <= k_end + 5,
        "{p:?} vs knot {k_start}..{k_end}"
    );
}

/// Issue 26: a random polygon of 100 points uniform in the cube reduces to some 800 crossings,
/// far past what the state sums afford within the default budget. It is an honest unknown
/// that still carries the exact |Δ(−1)| (a dense cost estimate had refused the determinant
/// too, though its sparse elimination takes a fraction of a second).
#[test]
fn a_random_polygon_past_the_budget_keeps_its_exact_determinant() {
    let mut rng = ChaCha8Rng::seed_from_u64(26_100);
    let chain: Vec<[f64; 3]> = (0..100)
        .map(|_| std::array::from_fn(|_| rng.gen_range(-1.0..1.0)))
        .collect();
    let r = analyzer(Closure::MinimallyInterfering, false)
        .analyze_open(&chain)
        .unwrap();
    let limited = r.limited.as_ref().expect("past the default budget");
    let det = limited.determinant.as_deref().expect("|Δ(−1)| computed");
    assert!(!limited.skipped.is_empty(), "{limited:?}");
    // An odd integer (Δ(−1) of a knot is odd), and > 1 proves the chain knotted.
    assert!(det.bytes().all(|b| b.is_ascii_digit()), "{det}");
    assert!(
        matches!(
            det.as_bytes().last(),
            Some(b'1' | b'3' | b'5' | b'7' | b'9')
        ),
        "{det}"
    );
}
