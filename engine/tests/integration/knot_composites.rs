//! Exact signatures against KnotInfo, and connected sums of three or more primes (or of two
//! beyond the table's 12 crossings) identified by factorising the invariants.

use engine::knot::table::table;
use engine::knot::{
    diagram_jones, diagram_signature, knot_curve, Closure, Diagram, KnotAnalyzer, KnotName,
    KnotOptions,
};
use rand::seq::SliceRandom;
use rand::SeedableRng;

/// KnotInfo's braid word of `name`, mirrored on request (every generator inverted).
fn braid(name: &str, mirrored: bool) -> Vec<i32> {
    let w = &table().get(name).unwrap().braid;
    w.iter().map(|&g| if mirrored { -g } else { g }).collect()
}

/// The braid of a connected sum: the second word shifted past the first's strands, so the two
/// closures share one strand.
fn sum(words: &[Vec<i32>]) -> Vec<i32> {
    let mut out = Vec::new();
    let mut shift = 0;
    for w in words {
        out.extend(w.iter().map(|&g| g.signum() * (g.abs() + shift)));
        shift += w.iter().map(|g| g.abs()).max().unwrap();
    }
    out
}

#[test]
fn signature_of_every_knot_up_to_12_crossings_matches_knotinfo() {
    let mut checked = 0;
    for e in table().entries().filter(|e| e.is_prime()) {
        for mirrored in [false, true] {
            let word = braid(&e.name, mirrored);
            let d = Diagram::from_braid(&word).unwrap_or_else(|| panic!("{}: a knot", e.name));
            let want = if mirrored { -e.signature } else { e.signature };
            assert_eq!(
                diagram_signature(&d),
                Some(want),
                "{} mirrored={mirrored}",
                e.name
            );
            checked += 1;
        }
        // The braid diagram is the table's knot, not its mirror: its Jones polynomial says so.
        if e.crossings <= 9 {
            let d = Diagram::from_braid(&e.braid).unwrap();
            assert_eq!(diagram_jones(&d).unwrap(), e.jones, "{}", e.name);
        }
    }
    assert_eq!(checked, 2 * 2977);
}

fn identify(word: &[i32], seed: u64) -> engine::knot::KnotReport {
    let curve = knot_curve(word, false, 60 * word.len(), 0.03, seed);
    KnotAnalyzer::new(KnotOptions {
        closure: Closure::MinimallyInterfering,
        locate: false,
        ..Default::default()
    })
    .analyze_ring(&curve)
    .unwrap()
}

#[test]
fn three_trefoils_and_3_1_4_1_5_2_are_identified_with_their_factors() {
    let t = |m| braid("3_1", m);
    let r = identify(&sum(&[t(false), t(false), t(false)]), 1);
    assert_eq!(r.knot, "+3_1#+3_1#+3_1", "{r:?}");
    assert_eq!(r.candidates.len(), 1, "{:?}", r.candidates);
    assert_eq!(r.chirality, Some(1));
    assert_eq!(r.knot.factors().len(), 3);

    let r = identify(&sum(&[t(true), t(true), t(true)]), 2);
    assert_eq!(r.knot, "-3_1#-3_1#-3_1", "{r:?}");
    assert_eq!(r.chirality, Some(-1));

    // Two right-handed trefoils and a left-handed one; factors listed in table order.
    let r = identify(&sum(&[t(false), t(true), t(false)]), 3);
    assert_eq!(r.knot, "+3_1#+3_1#-3_1", "{r:?}");

    // 4_1#5_2 shares Alexander, Jones, signature and HOMFLY-PT with 9_12 (see knot_table.rs),
    // so 3_1#4_1#5_2 ties with the table's 3_1#9_12, both of 12 crossings: a tie, reported.
    let word = sum(&[
        braid("3_1", false),
        braid("4_1", false),
        braid("5_2", false),
    ]);
    let r = identify(&word, 4);
    let names: Vec<String> = r.candidates.iter().map(|c| c.to_string()).collect();
    assert_eq!(names, ["+3_1#+9_12", "+3_1#4_1#+5_2"], "{r:?}");
    assert_eq!(r.knot, r.candidates[0]);
    let KnotName::Composite(f) = &r.candidates[1] else {
        panic!("{r:?}")
    };
    let f: Vec<String> = f.iter().map(|x| x.to_string()).collect();
    assert_eq!(f, ["+3_1", "4_1", "+5_2"]);
    let r = identify(
        &sum(&[braid("5_2", true), braid("3_1", true), braid("4_1", false)]),
        5,
    );
    assert!(r.candidates.iter().any(|c| *c == "-3_1#4_1#-5_2"), "{r:?}");
    assert_eq!(r.chirality, Some(-1));
}

#[test]
fn square_knot_sum_is_amphichiral_and_two_factors_past_12_crossings_are_found() {
    let t = |m| braid("3_1", m);
    let r = identify(&sum(&[t(false), t(true), braid("4_1", false)]), 6);
    assert_eq!(r.knot, "+3_1#-3_1#4_1", "{r:?}");
    assert_eq!(r.chirality, Some(0));
    // 3_1#10_1 has 13 crossings: not in the table, found as a product.
    let r = identify(&sum(&[t(false), braid("10_1", false)]), 7);
    assert!(r.candidates.iter().any(|c| *c == "+3_1#+10_1"), "{r:?}");
}

#[test]
fn factorisation_finds_seeded_products_of_table_invariants() {
    let tab = table();
    let small: Vec<_> = tab
        .entries()
        .filter(|e| e.is_prime() && e.crossings <= 7)
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    let mut tried = 0;
    while tried < 40 {
        let picks: Vec<_> = (0..3).map(|_| *small.choose(&mut rng).unwrap()).collect();
        if picks.iter().map(|e| e.crossings).sum::<u32>() > 16 {
            continue;
        }
        tried += 1;
        let (mut a, mut j, mut s) = (
            engine::knot::poly::Poly::one(),
            engine::knot::poly::Poly::one(),
            0,
        );
        for e in &picks {
            a = &a * &e.alexander;
            j = &j * &e.jones;
            s += e.signature;
        }
        let sums = tab.factorise(&a, &j, s, 16);
        let mut want: Vec<String> = picks.iter().map(|e| e.name.clone()).collect();
        want.sort();
        let found = sums.iter().any(|f| {
            let mut names: Vec<String> = f.iter().map(|x| x.prime.to_string()).collect();
            names.sort();
            names == want
        });
        assert!(found, "{want:?} not among {sums:?}");
        // Only sums the table does not list: three factors or more, or two past 12 crossings.
        for f in &sums {
            let total: u32 = f.iter().map(|x| x.prime.crossings).sum();
            assert!(total <= 16 && (f.len() >= 3 || total > 12), "{f:?}");
        }
    }
    // Beyond 16 crossings nothing is claimed.
    let e = tab.get("12a_1").unwrap();
    let t = tab.get("3_1").unwrap();
    let a = &(&e.alexander * &t.alexander) * &t.alexander;
    let j = &(&e.jones * &t.jones) * &t.jones;
    assert!(tab
        .factorise(&a, &j, e.signature + 2 * t.signature, 16)
        .is_empty());
}
