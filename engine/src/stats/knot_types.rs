//! Knot-type statistics (Favier Fig. 4b, 4c): fractions by crossing number, within a crossing
//! number, and by unknotting number. Names follow the knot table: `3_1`, `+5_2`, `-7_4`,
//! `10_132`, `11a_45`, `12n_25`, composites `3_1#4_1`. Chirality signs are ignored (a knot and
//! its mirror image count as one type). Composites are counted in their own class, never under
//! a crossing number.

use super::KnotSeries;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One prime factor of a knot name.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct PrimeKnot {
    pub crossings: u32,
    /// `Some('a')` / `Some('n')` for the alternating / non-alternating tables (11 crossings on).
    pub family: Option<char>,
    pub index: u32,
}

impl PrimeKnot {
    /// Name without chirality, e.g. `5_2`, `11a_45`.
    pub fn name(&self) -> String {
        match self.family {
            Some(f) => format!("{}{}_{}", self.crossings, f, self.index),
            None => format!("{}_{}", self.crossings, self.index),
        }
    }
}

/// A parsed knot name.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum KnotType {
    Unknot,
    Prime(PrimeKnot),
    Composite(Vec<PrimeKnot>),
}

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cannot read knot name `{name}`: {reason} (expected e.g. 3_1, -5_2, 11a_45, 3_1#4_1)")]
pub struct KnotNameError {
    pub name: String,
    pub reason: String,
}

/// Parses a knot name.
pub fn parse_knot_name(name: &str) -> Result<KnotType, KnotNameError> {
    let err = |reason: &str| KnotNameError {
        name: name.to_string(),
        reason: reason.to_string(),
    };
    let parts: Vec<&str> = name.trim().split('#').collect();
    let mut primes = Vec::with_capacity(parts.len());
    for part in &parts {
        let body = part.trim().trim_start_matches(['+', '-']);
        let (head, index) = body
            .split_once('_')
            .ok_or_else(|| err("no `_` between crossings and index"))?;
        let index: u32 = index.parse().map_err(|_| err("index is not a number"))?;
        let (digits, family) = match head.chars().last() {
            Some(c @ ('a' | 'n')) => (&head[..head.len() - 1], Some(c)),
            _ => (head, None),
        };
        let crossings: u32 = digits
            .parse()
            .map_err(|_| err("crossing number is not a number"))?;
        if crossings == 0 {
            if index != 1 || parts.len() > 1 {
                return Err(err("0_1 is the only knot with 0 crossings"));
            }
            return Ok(KnotType::Unknot);
        }
        if index == 0 {
            return Err(err("indices start at 1"));
        }
        primes.push(PrimeKnot {
            crossings,
            family,
            index,
        });
    }
    Ok(match primes.len() {
        1 => KnotType::Prime(primes.pop().expect("one element")),
        _ => KnotType::Composite(primes),
    })
}

/// Counts of knotted samples by type at one parameter point.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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
            // Parse each distinct name once.
            let parsed: Vec<Result<KnotType, KnotNameError>> =
                s.kinds.iter().map(|k| parse_knot_name(k)).collect();
            for &k in &s.knot {
                if k == 0 {
                    continue;
                }
                out.knotted += 1;
                match &parsed[k as usize] {
                    Ok(KnotType::Prime(p)) => {
                        *out.primes.entry(p.name()).or_default() += 1;
                        *out.by_crossing.entry(p.crossings).or_default() += 1;
                    }
                    Ok(KnotType::Composite(_)) => out.composite += 1,
                    Ok(KnotType::Unknot) | Err(_) => out.unreadable += 1,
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
                let p = match parse_knot_name(name) {
                    Ok(KnotType::Prime(p)) => p,
                    _ => unreachable!("primes holds prime names only"),
                };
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
        out.sort_by(|a, b| a.sort_key.cmp(&b.sort_key));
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
            if let Ok(KnotType::Prime(p)) = parse_knot_name(name) {
                if p.crossings <= max_crossings {
                    *counts.entry(unknotting(name)).or_default() += count;
                    total += count;
                }
            }
        }
        counts
            .into_iter()
            .map(|(u, c)| (u, fraction(c, total)))
            .collect()
    }
}

/// A prime type's share among knots of its crossing number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TypeFraction {
    pub name: String,
    pub crossings: u32,
    pub count: usize,
    pub fraction: f64,
    /// Binomial error (samples treated as independent; see the report's note).
    pub error: f64,
    pub unknotting: Option<u32>,
    #[serde(skip)]
    sort_key: PrimeKnot,
}

fn fraction(count: usize, total: usize) -> (f64, f64) {
    if total == 0 {
        return (f64::NAN, f64::NAN);
    }
    let p = count as f64 / total as f64;
    (p, (p * (1.0 - p) / total as f64).sqrt())
}
