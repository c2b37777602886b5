//! Facts about the embedded KnotInfo table and how far each invariant separates its knots.

use engine::knot::poly::Poly;
use engine::knot::table::Unknotting;
use engine::knot::table::{table, TableEntry};
use std::collections::BTreeMap;

/// Groups (of ≥ 2 entries) sharing a key; the key sees a knot in both chiralities when
/// `mirror_aware` (a physical curve may be either).
fn ambiguous_groups(
    max_crossings: u32,
    composites: bool,
    key: impl Fn(&TableEntry, bool) -> String,
    mirror_aware: bool,
) -> Vec<Vec<String>> {
    let mut groups: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for e in table().entries() {
        if e.crossings == 0 || e.crossings > max_crossings || (!composites && !e.is_prime()) {
            continue;
        }
        let k = if mirror_aware {
            key(e, false).min(key(e, true))
        } else {
            key(e, false)
        };
        groups.entry(k).or_default().push(e.name.clone());
    }
    groups.into_values().filter(|g| g.len() > 1).collect()
}

fn alexander_key(e: &TableEntry, _m: bool) -> String {
    format!("{:?}", e.alexander.coeffs())
}
fn jones_of(e: &TableEntry, mirror: bool) -> Poly {
    if mirror {
        e.jones.mirror()
    } else {
        e.jones.clone()
    }
}
fn alexander_jones_key(e: &TableEntry, m: bool) -> String {
    format!(
        "{:?}|{:?}",
        e.alexander.coeffs(),
        jones_of(e, m).terms().collect::<Vec<_>>()
    )
}
fn alexander_jones_signature_key(e: &TableEntry, m: bool) -> String {
    let s = if m { -e.signature } else { e.signature };
    format!("{}|{s}", alexander_jones_key(e, m))
}

fn names(groups: &[Vec<String>]) -> Vec<String> {
    let mut v: Vec<String> = groups.iter().map(|g| g.join("/")).collect();
    v.sort();
    v
}

#[test]
fn table_holds_every_prime_knot_with_3_to_12_crossings() {
    let t = table();
    let primes: Vec<_> = t.entries().filter(|e| e.is_prime()).collect();
    assert_eq!(primes.len(), 2977);
    let count = |c: u32| primes.iter().filter(|e| e.crossings == c).count();
    // Rolfsen/Hoste–Thistlethwaite counts.
    assert_eq!(
        [3, 4, 5, 6, 7, 8, 9, 10, 11, 12].map(count),
        [1, 1, 2, 3, 7, 21, 49, 165, 552, 2176]
    );
    for e in &primes {
        assert_eq!(
            e.alexander.eval_minus_one().unsigned_abs() % 2,
            1,
            "{}: knot determinants are odd",
            e.name
        );
        assert_eq!(e.jones.eval_one(), 1, "{}: V(1) = 1", e.name);
        assert!(!e.braid.is_empty() && e.unknotting.is_some(), "{}", e.name);
    }
    let tref = t.get("3_1").unwrap();
    assert_eq!(tref.alexander, Poly::new(0, vec![1, -1, 1]));
    assert_eq!(tref.jones, Poly::new(1, vec![1, 0, 1, -1]));
    assert_eq!(
        (tref.signature, tref.unknotting),
        (-2, Some(Unknotting::Exact(1)))
    );
    let bounded = t
        .entries()
        .filter(|e| matches!(e.unknotting, Some(Unknotting::Between(..))));
    assert_eq!(
        bounded.count(),
        247 + 37 + 269 + 13 + 57,
        "KnotInfo's ranges [a,b]"
    );
}

#[test]
fn composites_multiply_invariants() {
    let t = table();
    let tref = t.get("3_1").unwrap();
    let granny = t.get("3_1#3_1").unwrap();
    let square = t.get("3_1#-3_1").unwrap();
    assert_eq!(granny.jones, &tref.jones * &tref.jones);
    assert_eq!(square.jones, &tref.jones * &tref.jones.mirror());
    assert_eq!(
        square.jones,
        square.jones.mirror(),
        "the square knot is amphichiral"
    );
    assert_eq!((granny.signature, square.signature), (-4, 0));
    assert!(granny.chiral && !square.chiral);
    assert_eq!(granny.alexander, square.alexander);
    assert!(t.entries().all(|e| e.crossings <= 12));
    assert!(t.get("3_1#9_1").is_some() && t.get("4_1#9_1").is_none());
}

#[test]
fn alexander_alone_leaves_36_ambiguous_groups_up_to_10_crossings() {
    let groups = ambiguous_groups(10, false, alexander_key, false);
    assert_eq!(groups.len(), 36);
    let with_composites = ambiguous_groups(10, true, alexander_key, false);
    let g820 = with_composites
        .iter()
        .find(|g| g.contains(&"8_20".to_string()))
        .unwrap();
    assert!(
        g820.contains(&"10_140".to_string()) && g820.contains(&"3_1#3_1".to_string()),
        "{g820:?}"
    );
}

#[test]
fn alexander_and_jones_ambiguities_up_to_10_crossings() {
    // In KnotInfo's fixed chiralities only three pairs are left, as the issue states...
    let fixed = ambiguous_groups(10, false, alexander_jones_key, false);
    assert_eq!(
        names(&fixed),
        ["10_25/10_56", "10_40/10_103", "8_16/10_156"]
    );
    // ...but a curve of unknown handedness also confuses 5_1 with the mirror of 10_132 and 8_8
    // with the mirror of 10_129.
    let either = ambiguous_groups(10, false, alexander_jones_key, true);
    assert_eq!(
        names(&either),
        [
            "10_25/10_56",
            "10_40/10_103",
            "5_1/10_132",
            "8_16/10_156",
            "8_8/10_129"
        ]
    );
    // The signature separates 5_1 from 10_132; 8_8/10_129 would need HOMFLY-PT.
    let with_sig = ambiguous_groups(10, false, alexander_jones_signature_key, true);
    assert_eq!(
        names(&with_sig),
        ["10_25/10_56", "10_40/10_103", "8_16/10_156", "8_8/10_129"]
    );
    let with_composites = ambiguous_groups(10, true, alexander_jones_signature_key, true);
    assert_eq!(with_composites.len(), 5);
    assert!(with_composites.contains(&vec!["9_12".to_string(), "4_1#5_2".to_string()]));
}

#[test]
fn ambiguities_up_to_12_crossings() {
    let groups = ambiguous_groups(12, true, alexander_jones_signature_key, true);
    assert_eq!(groups.len(), 285);
    // 6_2 and 12n_25 share HOMFLY-PT, Alexander and Jones but not the signature.
    assert!(!groups.iter().any(|g| g.contains(&"6_2".to_string())));
    let aj = ambiguous_groups(12, true, alexander_jones_key, true);
    assert!(aj
        .iter()
        .any(|g| g.contains(&"6_2".to_string()) && g.contains(&"12n_25".to_string())));
}

fn homfly_key(e: &TableEntry, m: bool) -> String {
    let h = if m {
        e.homfly.mirror()
    } else {
        e.homfly.clone()
    };
    format!("{:?}", h.0)
}
fn all_key(e: &TableEntry, m: bool) -> String {
    format!(
        "{}|{}",
        alexander_jones_signature_key(e, m),
        homfly_key(e, m)
    )
}

#[test]
fn homfly_ties_up_to_12_crossings() {
    // The count: 213 groups of prime knots share HOMFLY-PT (KnotInfo's chiralities)...
    let h = ambiguous_groups(12, false, homfly_key, false);
    assert_eq!(h.len(), 213);
    for pair in [["6_2", "12n_25"], ["7_1", "12n_749"]] {
        assert!(
            h.iter()
                .any(|g| pair.iter().all(|k| g.contains(&k.to_string()))),
            "{pair:?}"
        );
    }
    // ...but the other invariants separate 6_2 from 12n_25 (signature) and 7_1 from 12n_749.
    let all = ambiguous_groups(12, true, all_key, true);
    assert!(!all
        .iter()
        .any(|g| g.contains(&"6_2".to_string()) || g.contains(&"7_1".to_string())));
    // With all four invariants and either handedness: 284 groups up to 12 crossings, five
    // up to 10 (8_8 is the mirror of 10_129 in every one of them).
    assert_eq!(all.len(), 284);
    let small = ambiguous_groups(10, true, all_key, true);
    assert_eq!(
        names(&small),
        [
            "10_25/10_56",
            "10_40/10_103",
            "8_16/10_156",
            "8_8/10_129",
            "9_12/4_1#5_2"
        ]
    );
}
#[test]
fn homfly_adds_little_to_alexander_jones_and_signature() {
    // Up to 12 crossings (composites included, either handedness) HOMFLY-PT splits exactly one
    // group that Alexander, Jones and the signature leave: 12a_654 and 3_1#-9_39.
    let without = ambiguous_groups(12, true, alexander_jones_signature_key, true);
    let with = ambiguous_groups(12, true, all_key, true);
    let split: Vec<&Vec<String>> = without.iter().filter(|g| !with.contains(g)).collect();
    assert_eq!(
        split,
        [&vec!["12a_654".to_string(), "3_1#-9_39".to_string()]]
    );
    assert_eq!(without.len(), with.len() + 1);
}
