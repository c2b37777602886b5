//! Typed knot names as the knot table writes them: `0_1`, `3_1`, `+5_2`, `-7_4`, `10_132`,
//! `11a_45`, `12n_25`, composites `+3_1#4_1#-5_2`, and `unknown` beyond the table.
//!
//! [`KnotName`]'s `Display` and `FromStr` round-trip: `name.to_string().parse() == Ok(name)`.
//!
//! ```
//! use engine::knot::{Chirality, KnotName};
//!
//! let k: KnotName = "+3_1#4_1#-5_2".parse().unwrap();
//! let KnotName::Composite(factors) = &k else { panic!() };
//! assert_eq!(factors.len(), 3);
//! assert_eq!(factors[2].chirality, Chirality::Negative);
//! assert_eq!(factors[2].prime.to_string(), "5_2");
//! assert_eq!(k.to_string(), "+3_1#4_1#-5_2");
//! assert!("3_x".parse::<KnotName>().is_err());
//! ```

use std::fmt;
use std::str::FromStr;

/// Which of KnotInfo's tables a prime with 11 or more crossings comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Family {
    /// `a`: alternating (`11a_45`).
    Alternating,
    /// `n`: non-alternating (`12n_25`).
    NonAlternating,
}

/// A prime knot of the table without its chirality, e.g. `5_2`, `11a_45`. Ordered by crossing
/// number, then family, then index (the table's order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PrimeKnot {
    /// Crossing number.
    pub crossings: u32,
    /// Alternating / non-alternating table for 11 crossings and more; `None` for Rolfsen's
    /// names (up to 10 crossings).
    pub family: Option<Family>,
    /// Index within its crossing number (and family), from 1.
    pub index: u32,
}

impl PrimeKnot {
    /// Name without chirality, e.g. `5_2`, `11a_45` (same as `to_string`).
    pub fn name(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for PrimeKnot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let family = match self.family {
            None => "",
            Some(Family::Alternating) => "a",
            Some(Family::NonAlternating) => "n",
        };
        write!(f, "{}{family}_{}", self.crossings, self.index)
    }
}

/// The handedness written in front of a prime factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Chirality {
    /// `+`: the table's (KnotInfo's) chirality.
    Positive,
    /// `−`: its mirror image.
    Negative,
    /// No sign: an amphichiral knot, or a chiral one whose handedness the invariants cannot see.
    Unsigned,
}

impl Chirality {
    /// The mirror image's chirality.
    pub fn mirror(self) -> Self {
        match self {
            Self::Positive => Self::Negative,
            Self::Negative => Self::Positive,
            Self::Unsigned => Self::Unsigned,
        }
    }
}

/// One prime factor with its chirality, e.g. `-5_2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Factor {
    /// The prime knot.
    pub prime: PrimeKnot,
    /// Its handedness as written.
    pub chirality: Chirality,
}

impl fmt::Display for Factor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = match self.chirality {
            Chirality::Positive => "+",
            Chirality::Negative => "-",
            Chirality::Unsigned => "",
        };
        write!(f, "{sign}{}", self.prime)
    }
}

/// What identification calls a knot.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum KnotName {
    /// `0_1`.
    Unknot,
    /// A prime knot of the table, e.g. `+5_2`.
    Prime(Factor),
    /// A connected sum of two or more primes of the table, e.g. `+3_1#+3_1#4_1`.
    Composite(Vec<Factor>),
    /// Knotted, but matching no knot of the table nor any product of its primes.
    Unknown,
}

impl KnotName {
    /// Anything but the unknot (an unknown knot is knotted).
    pub fn is_knotted(&self) -> bool {
        *self != Self::Unknot
    }

    /// The prime factors (one for a prime, none for the unknot or an unknown knot).
    pub fn factors(&self) -> &[Factor] {
        match self {
            Self::Prime(f) => std::slice::from_ref(f),
            Self::Composite(fs) => fs,
            Self::Unknot | Self::Unknown => &[],
        }
    }

    /// The same name with every chirality sign dropped (a knot and its mirror as one type).
    pub fn unsigned(&self) -> Self {
        let strip = |f: &Factor| Factor {
            prime: f.prime,
            chirality: Chirality::Unsigned,
        };
        match self {
            Self::Prime(f) => Self::Prime(strip(f)),
            Self::Composite(fs) => Self::Composite(fs.iter().map(strip).collect()),
            other => other.clone(),
        }
    }
}

impl fmt::Display for KnotName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknot => write!(f, "0_1"),
            Self::Unknown => write!(f, "unknown"),
            Self::Prime(p) => write!(f, "{p}"),
            Self::Composite(fs) => {
                for (k, p) in fs.iter().enumerate() {
                    if k > 0 {
                        write!(f, "#")?;
                    }
                    write!(f, "{p}")?;
                }
                Ok(())
            }
        }
    }
}

/// Compares with a name as written: `report.knot == "+3_1"`.
impl PartialEq<str> for KnotName {
    fn eq(&self, other: &str) -> bool {
        other.parse::<KnotName>().is_ok_and(|k| k == *self)
    }
}

impl PartialEq<&str> for KnotName {
    fn eq(&self, other: &&str) -> bool {
        *self == **other
    }
}

/// A knot name that could not be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "cannot read knot name `{name}`: {reason} (expected e.g. 0_1, 3_1, -5_2, 11a_45, 3_1#4_1, \
     unknown)"
)]
pub struct KnotNameError {
    /// The text given.
    pub name: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

fn parse_factor(part: &str) -> Result<Option<Factor>, &'static str> {
    let (chirality, body) = match part.as_bytes().first() {
        Some(b'+') => (Chirality::Positive, &part[1..]),
        Some(b'-') => (Chirality::Negative, &part[1..]),
        _ => (Chirality::Unsigned, part),
    };
    let (head, index) = body
        .split_once('_')
        .ok_or("no `_` between crossings and index")?;
    let index: u32 = index
        .parse()
        .ok()
        .filter(|_| index.bytes().all(|b| b.is_ascii_digit()))
        .ok_or("index is not a number")?;
    let (digits, family) = match head.as_bytes().last() {
        Some(b'a') => (&head[..head.len() - 1], Some(Family::Alternating)),
        Some(b'n') => (&head[..head.len() - 1], Some(Family::NonAlternating)),
        _ => (head, None),
    };
    let crossings: u32 = digits
        .parse()
        .ok()
        .filter(|_| digits.bytes().all(|b| b.is_ascii_digit()))
        .ok_or("crossing number is not a number")?;
    if crossings == 0 {
        if index != 1 || family.is_some() || chirality != Chirality::Unsigned {
            return Err("0_1 is the only knot with 0 crossings");
        }
        return Ok(None);
    }
    if index == 0 {
        return Err("indices start at 1");
    }
    if crossings < 3 {
        return Err("no prime knot has 1 or 2 crossings");
    }
    Ok(Some(Factor {
        prime: PrimeKnot {
            crossings,
            family,
            index,
        },
        chirality,
    }))
}

impl FromStr for KnotName {
    type Err = KnotNameError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |reason| KnotNameError {
            name: s.to_string(),
            reason,
        };
        if s == "unknown" {
            return Ok(Self::Unknown);
        }
        let parts: Vec<&str> = s.split('#').collect();
        let mut factors = Vec::with_capacity(parts.len());
        for part in &parts {
            match parse_factor(part).map_err(err)? {
                Some(f) => factors.push(f),
                None if parts.len() == 1 => return Ok(Self::Unknot),
                None => return Err(err("0_1 is not a factor of a composite")),
            }
        }
        Ok(match factors.len() {
            1 => Self::Prime(factors[0]),
            _ => Self::Composite(factors),
        })
    }
}

/// Serialised as its name (`"+5_2"`), so that files stay readable.
#[cfg(feature = "serde")]
impl serde::Serialize for KnotName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for KnotName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_names_say_why() {
        for s in [
            "0_1",
            "unknown",
            "3_1",
            "+3_1",
            "-7_4",
            "10_132",
            "+11a_45",
            "12n_25",
            "+3_1#4_1",
            "-3_1#-3_1#+3_1",
            "+3_1#4_1#-5_2",
        ] {
            let k: KnotName = s.parse().unwrap();
            assert_eq!(k.to_string(), s);
        }
        assert_eq!("0_1".parse::<KnotName>(), Ok(KnotName::Unknot));
        let p: KnotName = "-11n_3".parse().unwrap();
        assert_eq!(
            p,
            KnotName::Prime(Factor {
                prime: PrimeKnot {
                    crossings: 11,
                    family: Some(Family::NonAlternating),
                    index: 3
                },
                chirality: Chirality::Negative
            })
        );
        assert_eq!(p.unsigned().to_string(), "11n_3");
        for bad in [
            "", "31", "3_x", "x_1", "0_2", "3_0", "+0_1", "2_1", "3_1#0_1", "3_+1", "?", "Unknown",
        ] {
            let e = bad.parse::<KnotName>().unwrap_err();
            assert!(e.to_string().contains(&format!("`{bad}`")), "{e}");
        }
    }
}
