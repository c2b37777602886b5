//! Identification of knots built as 3D curves from KnotInfo braid words (issue 5, tests 1, 2, 5).

use engine::knot::table::table;
use engine::knot::{knot_curve, Closure, KnotAnalyzer, KnotOptions, KnotReport};
use rand::seq::SliceRandom;
use rand::SeedableRng;

fn analyzer() -> KnotAnalyzer {
    KnotAnalyzer::new(KnotOptions {
        closure: Closure::MinimallyInterfering,
        locate: false,
        ..Default::default()
    })
}

/// Builds `name` from its braid word (both chiralities) and checks the identification: the
/// knot is among the candidates with the right handedness; when it is the only candidate it is
/// the reported knot, and its chirality is reported exactly when the invariants can see it.
fn check_knot(a: &mut KnotAnalyzer, name: &str, seed: u64) {
    let e = table().get(name).unwrap();
    // Jones or signature tell a chiral knot from its mirror.
    let visible = e.jones != e.jones.mirror() || e.signature != 0;
    for mirrored in [false, true] {
        let n = 40 * e.crossings as usize + (seed % 97) as usize;
        let curve = knot_curve(&e.braid, mirrored, n, 0.03, seed);
        let r = a
            .analyze_ring(&curve)
            .unwrap_or_else(|err| panic!("{name}: {err}"));
        let want = match (e.chiral, visible) {
            (true, true) => format!("{}{name}", if mirrored { "-" } else { "+" }),
            _ => name.to_string(),
        };
        assert!(
            r.candidates.iter().any(|c| *c == *want),
            "{want}: got {} with candidates {:?}",
            r.knot,
            r.candidates
        );
        if r.candidates.len() == 1 {
            assert_eq!(r.knot, want.as_str());
            let chirality = match (e.chiral, visible) {
                (false, _) => Some(0),
                (true, false) => None,
                (true, true) => Some(if mirrored { -1 } else { 1 }),
            };
            assert_eq!(r.chirality, chirality, "{want}");
        }
    }
}

#[test]
fn every_prime_knot_up_to_10_crossings_is_identified_in_both_chiralities() {
    let mut a = analyzer();
    let mut ties = Vec::new();
    for (k, e) in table()
        .entries()
        .filter(|e| e.is_prime() && e.crossings <= 10)
        .enumerate()
    {
        check_knot(&mut a, &e.name, 1000 + k as u64);
        let small = table().lookup(&e.alexander, &e.jones, e.signature);
        if small
            .iter()
            .filter(|m| table().entry(m.index).crossings <= 10)
            .count()
            > 1
        {
            ties.push(e.name.as_str());
        }
    }
    // Within 10 crossings only the documented groups tie (9_12 with the composite 4_1#5_2).
    assert_eq!(
        ties,
        ["8_8", "8_16", "9_12", "10_25", "10_40", "10_56", "10_103", "10_129", "10_156"]
    );
}

#[test]
fn seeded_sample_of_60_knots_with_11_and_12_crossings() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2011);
    let big: Vec<_> = table()
        .entries()
        .filter(|e| e.is_prime() && e.crossings >= 11)
        .collect();
    let mut a = analyzer();
    for (k, e) in big.choose_multiple(&mut rng, 60).enumerate() {
        check_knot(&mut a, &e.name, 5000 + k as u64);
    }
}

fn identify_braid(word: &[i32], seed: u64) -> KnotReport {
    let c = knot_curve(word, false, 400, 0.03, seed);
    analyzer().analyze_ring(&c).unwrap()
}

#[test]
fn granny_square_and_8_20_are_told_apart() {
    let granny = identify_braid(&[1, 1, 1, 2, 2, 2], 1);
    let square = identify_braid(&[1, 1, 1, -2, -2, -2], 2);
    let k820 = identify_braid(&table().get("8_20").unwrap().braid, 3);
    assert_eq!(granny.candidates, ["+3_1#+3_1"]);
    assert_eq!(granny.chirality, Some(1));
    assert_eq!(square.candidates, ["3_1#-3_1"]);
    assert_eq!(square.chirality, Some(0));
    assert_eq!(k820.candidates, ["+8_20"]);
    // All three share the Alexander polynomial (KymoKnot's table cannot tell them apart).
    assert_eq!(granny.alexander, k820.alexander);
    assert_eq!(square.alexander, k820.alexander);
    let mirror_granny = identify_braid(&[-1, -1, -1, -2, -2, -2], 4);
    assert_eq!(mirror_granny.knot, "-3_1#-3_1");
    let trefoil_figure8 = identify_braid(&[1, 1, 1, -2, 3, -2, 3], 5);
    assert_eq!(trefoil_figure8.knot, "+3_1#4_1");
}

#[test]
fn torus_knot_5_1_and_10_132_are_told_apart() {
    let a = identify_braid(&table().get("5_1").unwrap().braid, 6);
    let b = identify_braid(&table().get("10_132").unwrap().braid, 7);
    // Same Alexander polynomial and, up to mirror, the same Jones polynomial...
    assert_eq!(a.alexander, b.alexander);
    assert_eq!(a.jones, b.jones.mirror());
    // ...but signatures −4 and 0.
    assert_eq!((a.signature, b.signature), (-4, 0));
    assert_eq!(a.candidates, ["+5_1"]);
    assert_eq!(b.candidates, ["+10_132"]);
}

/// A map applied to a whole curve.
type Transform = dyn Fn(&[[f64; 3]]) -> Vec<[f64; 3]>;

fn transform(pts: &[[f64; 3]], rot: [[f64; 3]; 3], scale: f64, shift: [f64; 3]) -> Vec<[f64; 3]> {
    pts.iter()
        .map(|p| {
            std::array::from_fn(|r| {
                scale * (rot[r][0] * p[0] + rot[r][1] * p[1] + rot[r][2] * p[2]) + shift[r]
            })
        })
        .collect()
}

#[test]
fn identification_is_invariant_under_rigid_motions_scaling_and_reversal() {
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let rot = [
        [c, -s, 0.0],
        [s * 0.8, c * 0.8, 0.6],
        [-s * 0.6, -c * 0.6, 0.8],
    ];
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for name in ["3_1", "5_2", "7_4", "8_19", "9_42", "10_132"] {
        let e = table().get(name).unwrap();
        let ring = knot_curve(&e.braid, false, 300, 0.03, 11);
        // The ring read as an open chain: its ends one step apart, well inside the MI threshold
        // (the sum of their hull distances), so every motion closes it the same way.
        let open = &ring[..];
        let base_ring = analyzer().analyze_ring(&ring).unwrap();
        let base_open = analyzer().analyze_open(open).unwrap();
        assert_eq!(base_open.knot, base_ring.knot, "{name}");
        let variants: Vec<(&str, Box<Transform>)> = vec![
            (
                "rotated",
                Box::new(move |p| transform(p, rot, 1.0, [0.0; 3])),
            ),
            (
                "translated",
                Box::new(move |p| transform(p, id, 1.0, [1e3, -2e2, 5.0])),
            ),
            (
                "scaled up",
                Box::new(move |p| transform(p, id, 1e4, [0.0; 3])),
            ),
            (
                "scaled down",
                Box::new(move |p| transform(p, id, 1e-4, [0.0; 3])),
            ),
            ("reversed", Box::new(|p| p.iter().rev().copied().collect())),
        ];
        for (what, f) in &variants {
            let r = analyzer().analyze_ring(&f(&ring)).unwrap();
            assert_eq!(
                (&r.knot, &r.candidates),
                (&base_ring.knot, &base_ring.candidates),
                "{name} {what} ring"
            );
            let o = analyzer().analyze_open(&f(open)).unwrap();
            assert_eq!(
                (&o.knot, &o.candidates),
                (&base_open.knot, &base_open.candidates),
                "{name} {what} open"
            );
        }
    }
}

/// Every knot with 11 and 12 crossings (2728 knots, both chiralities), beyond the seeded sample
/// the issue asks for; about 10 s in release mode.
#[test]
fn every_knot_with_11_and_12_crossings() {
    let mut a = analyzer();
    for (k, e) in table()
        .entries()
        .filter(|e| e.is_prime() && e.crossings >= 11)
        .enumerate()
    {
        check_knot(&mut a, &e.name, 9000 + k as u64);
    }
}

#[test]
fn homfly_of_built_knots_matches_knotinfo_in_both_chiralities() {
    let mut a = analyzer();
    for e in table()
        .entries()
        .filter(|e| e.is_prime() && e.crossings <= 8)
    {
        for mirrored in [false, true] {
            let curve = knot_curve(&e.braid, mirrored, 300, 0.03, 77);
            let d = a.ring_diagram(&curve).unwrap();
            let h = engine::knot::diagram_homfly(&d, 1_000_000).expect("within budget");
            let want = if mirrored {
                e.homfly.mirror()
            } else {
                e.homfly.clone()
            };
            assert_eq!(h, want, "{} mirrored={mirrored}", e.name);
        }
    }
    // The one tie HOMFLY-PT breaks in the table (see knot_table.rs).
    let e = table().get("12a_654").unwrap();
    let r = a
        .analyze_ring(&knot_curve(&e.braid, false, 600, 0.03, 3))
        .unwrap();
    assert_eq!(r.candidates, ["+12a_654"], "{r:?}");
    assert!(r.homfly.is_some());
}

mod random_motions {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 48,
            rng_seed: proptest::test_runner::RngSeed::Fixed(2011),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]
        /// Any rotation, translation, scale (10^-3..10^3) and direction of travel leaves the
        /// identification of a ring, and of the same ring cut open, unchanged.
        #[test]
        fn identification_ignores_rigid_motions(
            pick in 0usize..35,
            angles in (0.0f64..6.3, 0.0f64..3.1, 0.0f64..6.3),
            log_scale in -3.0f64..3.0,
            shift in (-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3),
            reverse in any::<bool>(),
        ) {
            let e = table().entries().filter(|e| e.is_prime() && e.crossings <= 8).nth(pick).unwrap();
            let ring = knot_curve(&e.braid, false, 320, 0.03, 5);
            let (a, b, c) = angles;
            let rz = |t: f64| [[t.cos(), -t.sin(), 0.0], [t.sin(), t.cos(), 0.0], [0.0, 0.0, 1.0]];
            let rx = |t: f64| [[1.0, 0.0, 0.0], [0.0, t.cos(), -t.sin()], [0.0, t.sin(), t.cos()]];
            let mul = |p: [[f64; 3]; 3], q: [[f64; 3]; 3]| {
                std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| p[i][k] * q[k][j]).sum()))
            };
            let rot = mul(mul(rz(a), rx(b)), rz(c));
            let mut moved = transform(&ring, rot, 10f64.powf(log_scale), [shift.0, shift.1, shift.2]);
            if reverse {
                moved.reverse();
            }
            let base = analyzer().analyze_ring(&ring).unwrap();
            let r = analyzer().analyze_ring(&moved).unwrap();
            prop_assert_eq!(&r.candidates, &base.candidates);
            prop_assert_eq!(r.chirality, base.chirality);
            let open_base = analyzer().analyze_open(&ring).unwrap();
            let open = analyzer().analyze_open(&moved).unwrap();
            prop_assert_eq!(&open.knot, &open_base.knot);
        }
    }
}
