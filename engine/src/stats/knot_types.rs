//! Knot-type statistics (Favier Fig. 4b, 4c): fractions by crossing number, within a crossing
//! number, and by unknotting number. Names follow the knot table: `3_1`, `+5_2`, `-7_4`,
//! `10_132`, `11a_45`, `12n_25`, composites `3_1#4_1`. Chirality signs are ignored (a knot and
//! its mirror image count as one type). Composites are counted in their own class, never under
//! a crossing number.

use super::{KnotSeries, SampleKnot};
use crate::knot::KnotName;
use std::collections::BTreeMap;

pub use crate::knot::PrimeKnot;

/// Counts of knotted samples by type at one parameter point.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnotTypeCounts {
    /// Knotted samples in total (primes + composites + unreadable names).
    pub knotted: usize,
    /// Prime knot name (no chirality) → samples.
    pub primes: BTreeMap<String, usize>,
    /// Crossing number → samples of prime knots with that crossing number.
    pub by_crossing: BTreeMap<u32, usize>,
    /// Samples with composite knots.
    pub composite: usize,
    /// Samples whose name could not be read (e.g. an analyser's `unknown`).
    pub unreadable: usize,
}

impl KnotTypeCounts {
    /// Tallies the knotted samples of all series.
    pub fn from_series(series: &[&KnotSeries]) -> Self {
        let mut out = Self::default();
        for s in series {
            for &k in &s.knot {
                if k == 0 {
                    continue;
                }
                out.knotted += 1;
                match &s.kinds[k as usize] {
                    SampleKnot::Knot(KnotName::Prime(f)) => {
                        *out.primes.entry(f.prime.name()).or_default() += 1;
                        *out.by_crossing.entry(f.prime.crossings).or_default() += 1;
                    }
                    SampleKnot::Knot(KnotName::Composite(_)) => out.composite += 1,
                    _ => out.unreadable += 1,
                }
            }
        }
        out
    }

    /// Fraction of knotted samples with crossing number `c` and its binomial error.
    pub fn crossing_fraction(&self, c: u32) -> (f64, f64) {
        fraction(self.by_crossing.get(&c).copied().unwrap_or(0), self.knotted)
    }

    /// Fraction of composite knots among knotted samples.
    pub fn composite_fraction(&self) -> (f64, f64) {
        fraction(self.composite, self.knotted)
    }

    /// Each prime type's fraction among knots of the same crossing number, with its unknotting
    /// number from `unknotting` (the knot table's lookup, by name without chirality).
    pub fn within_crossing(&self, unknotting: &dyn Fn(&str) -> Option<u32>) -> Vec<TypeFraction> {
        let mut out: Vec<TypeFraction> = self
            .primes
            .iter()
            .map(|(name, &count)| {
                let p = prime_of(name);
                let total = self.by_crossing[&p.crossings];
                let (fraction, error) = fraction(count, total);
                TypeFraction {
                    name: name.clone(),
                    crossings: p.crossings,
                    count,
                    fraction,
                    error,
                    unknotting: unknotting(name),
                    sort_key: p,
                }
            })
            .collect();
        out.sort_by_key(|t| t.sort_key);
        out
    }

    /// Fraction of prime knots (with crossing number ≤ `max_crossings`) by unknotting number.
    /// Types whose unknotting number is unknown are gathered under `None`.
    pub fn by_unknotting(
        &self,
        unknotting: &dyn Fn(&str) -> Option<u32>,
        max_crossings: u32,
    ) -> BTreeMap<Option<u32>, (f64, f64)> {
        let mut counts: BTreeMap<Option<u32>, usize> = BTreeMap::new();
        let mut total = 0;
        for (name, &count) in &self.primes {
            if prime_of(name).crossings <= max_crossings {
                *counts.entry(unknotting(name)).or_default() += count;
                total += count;
            }
        }
        counts
            .into_iter()
            .map(|(u, c)| (u, fraction(c, total)))
            .collect()
    }
}

/// A prime type's share among knots of its crossing number.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TypeFraction {
    /// Prime name without chirality (`5_2`).
    pub name: String,
    /// Its crossing number.
    pub crossings: u32,
    /// Knotted samples of this type.
    pub count: usize,
    /// `count` over the knotted samples with the same crossing number.
    pub fraction: f64,
    /// Binomial error (samples treated as independent; see the report's note).
    pub error: f64,
    /// Unknotting number from the lookup given, when known exactly.
    pub unknotting: Option<u32>,
    #[cfg_attr(feature = "serde", serde(skip))]
    sort_key: PrimeKnot,
}

/// `primes` is keyed by names written from [`PrimeKnot`]s, so they parse back.
fn prime_of(name: &str) -> PrimeKnot {
    match name.parse() {
        Ok(KnotName::Prime(f)) => f.prime,
        _ => unreachable!("primes holds prime names only"),
    }
}

fn fraction(count: usize, total: usize) -> (f64, f64) {
    if total == 0 {
        return (f64::NAN, f64::NAN);
    }
    let p = count as f64 / total as f64;
    (p, (p * (1.0 - p) / total as f64).sqrt())
}
