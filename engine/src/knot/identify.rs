//! Naming a ring's knot from its invariants with the embedded table (feature `knot-table`):
//! table lookup, HOMFLY-PT for ties, and factorisation into connected sums.

use super::name::{Chirality, Factor, KnotName};
use super::poly::Poly;
use super::{homfly, table, Diagram, Invariants, KnotReport, MAX_FACTORISED_CROSSINGS};

/// Skein-recursion steps allowed for HOMFLY-PT (up to ~0.2 s; a diagram that needs more keeps
/// its tie as it stands).
const HOMFLY_BUDGET: usize = 20_000;

/// Narrows tied (or handedness-blind) matches with HOMFLY-PT; `None` if it was not computed.
fn refine_with_homfly(d: &Diagram, matches: &mut Vec<table::Match>) -> Option<homfly::Homfly> {
    let t = table::table();
    // Only worth computing when the candidates' HOMFLY-PT polynomials differ (in the table up to
    // 12 crossings that happens for a single pair, 12a_654 and 3_1#-9_39).
    let expected: Vec<homfly::Homfly> = matches
        .iter()
        .flat_map(|m| {
            let e = t.entry(m.index);
            match m.chirality {
                Some(-1) => vec![e.homfly.mirror()],
                None => vec![e.homfly.clone(), e.homfly.mirror()],
                _ => vec![e.homfly.clone()],
            }
        })
        .collect();
    if expected.iter().all(|h| *h == expected[0]) {
        return None;
    }
    let h = homfly::homfly(d, HOMFLY_BUDGET)?;
    let refined: Vec<table::Match> = matches
        .iter()
        .filter_map(|m| {
            let e = t.entry(m.index);
            let plus = e.homfly == h;
            let minus = e.homfly.mirror() == h;
            let chirality = match (m.chirality, plus, minus) {
                (Some(1), true, _) => Some(1),
                (Some(-1), _, true) => Some(-1),
                (Some(0), true, _) => Some(0),
                (None, true, false) => Some(1),
                (None, false, true) => Some(-1),
                (None, true, true) => None,
                _ => return None,
            };
            Some(table::Match {
                index: m.index,
                chirality,
            })
        })
        .collect();
    if !refined.is_empty() {
        *matches = refined;
    }
    Some(h)
}

/// Chirality of a connected sum as [`KnotReport::chirality`] gives it: 0 when it is its own
/// mirror image, `None` when a chiral factor's handedness is unknown, otherwise the sign of its
/// first chiral factor (which is how the table's two-factor composites are signed).
fn composite_chirality(t: &table::KnotTable, factors: &[Factor]) -> Option<i8> {
    let chiral = |f: &Factor| t.get(&f.prime.to_string()).is_some_and(|e| e.chiral);
    if factors
        .iter()
        .any(|f| chiral(f) && f.chirality == Chirality::Unsigned)
    {
        return None;
    }
    let mut sorted = factors.to_vec();
    let mut mirrored: Vec<Factor> = factors
        .iter()
        .map(|f| Factor {
            prime: f.prime,
            chirality: f.chirality.mirror(),
        })
        .collect();
    sorted.sort();
    mirrored.sort();
    if sorted == mirrored {
        return Some(0);
    }
    factors
        .iter()
        .find(|f| chiral(f))
        .map(|f| match f.chirality {
            Chirality::Negative => -1,
            _ => 1,
        })
}

/// The honest answer when the budget left invariants out: `unknown`, with the table entries
/// whose Alexander polynomial (and signature, up to mirroring, when known) match as
/// candidates, marked [`Limited::alexander_only`](super::Limited::alexander_only).
fn identify_limited(inv: &Invariants) -> KnotReport {
    let t = table::table();
    let mut limited = inv.limited.clone().expect("limited");
    let mut found: Vec<(u32, KnotName)> = Vec::new();
    if let Some(alexander) = &inv.alexander {
        limited.alexander_only = inv.jones.is_none();
        for &k in t.with_alexander(alexander) {
            let e = t.entry(k);
            if inv
                .signature
                .is_none_or(|s| e.signature == s || e.signature == -s)
            {
                let m = table::Match {
                    index: k,
                    chirality: None,
                };
                found.push((e.crossings, t.signed_name(&m)));
            }
        }
        found.sort_by_key(|f| f.0);
    }
    KnotReport {
        knot: KnotName::Unknown,
        candidates: found.into_iter().map(|f| f.1).collect(),
        chirality: None,
        alexander: inv.alexander.clone().unwrap_or_else(Poly::zero),
        jones: inv.jones.clone().unwrap_or_else(Poly::zero),
        portion: None,
        signature: inv.signature.unwrap_or(0),
        agreement: None,
        homfly: None,
        crossings: inv.crossings,
        reduced_points: inv.reduced_points,
        limited: Some(limited),
    }
}

pub(super) fn identify(inv: &Invariants) -> KnotReport {
    let (Some(alexander), Some(jones), Some(signature), None) =
        (&inv.alexander, &inv.jones, inv.signature, &inv.limited)
    else {
        return identify_limited(inv);
    };
    let t = table::table();
    let mut matches = t.lookup(alexander, jones, signature);
    let needs_homfly = matches.len() > 1 || matches.first().is_some_and(|m| m.chirality.is_none());
    let homfly = if needs_homfly {
        refine_with_homfly(&inv.diagram, &mut matches)
    } else {
        None
    };
    // (crossing number, name, chirality), simplest first; ties kept.
    let mut found: Vec<(u32, KnotName, Option<i8>)> = matches
        .iter()
        .map(|m| (t.entry(m.index).crossings, t.signed_name(m), m.chirality))
        .collect();
    if inv.crossings >= 9 {
        // Connected sums the table does not list (three trefoils need 9 crossings).
        for factors in t.factorise(alexander, jones, signature, MAX_FACTORISED_CROSSINGS) {
            let crossings = factors.iter().map(|f| f.prime.crossings).sum();
            let chirality = composite_chirality(t, &factors);
            found.push((crossings, KnotName::Composite(factors), chirality));
        }
        found.sort_by_key(|f| f.0);
    }
    let (knot, chirality) = match found.first() {
        Some((_, name, chirality)) => (name.clone(), *chirality),
        None => (KnotName::Unknown, None),
    };
    let candidates: Vec<KnotName> = found.into_iter().map(|f| f.1).collect();
    KnotReport {
        knot,
        candidates,
        chirality,
        alexander: alexander.clone(),
        jones: jones.clone(),
        portion: None,
        signature,
        agreement: None,
        homfly,
        crossings: inv.crossings,
        reduced_points: inv.reduced_points,
        limited: None,
    }
}
