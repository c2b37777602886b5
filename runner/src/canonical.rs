//! Canonical serialisation and hashing of the settings that identify a realization.
//!
//! Canonical JSON: object keys sorted (byte order), no whitespace, integers in decimal, every
//! `f64` written with Rust's `{:e}` (the shortest digits that round-trip, e.g. `1e-3`, `4e0`),
//! enum variants with data as `{"variant": value}`. Non-finite floats are rejected rather than
//! silently written as `null`. The value goes through `serde_yaml::Value` because, unlike
//! `serde_json::Value`, it keeps NaN and infinities visible so that they can be refused.

use serde::Serialize;
use serde_yaml::Value;
use sha2::{Digest, Sha256};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CanonicalError {
    #[error("`{0}` is not a finite number: it cannot be part of a cache key")]
    NotFinite(String),
    #[error("`{0}`: map keys must be strings")]
    NonStringKey(String),
    #[error("cannot serialise settings: {0}")]
    Serialize(String),
}

/// Canonical JSON text of any serialisable value.
pub fn canonical_json<T: Serialize>(value: &T) -> Result<String, CanonicalError> {
    let v = serde_yaml::to_value(value).map_err(|e| CanonicalError::Serialize(e.to_string()))?;
    let mut out = String::new();
    write_value(&v, "", &mut out)?;
    Ok(out)
}

/// Lower-case hex SHA-256 of `text`.
pub fn sha256_hex(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// The realization seed: the first 8 bytes of the key's digest, big-endian.
pub fn seed_from_key(key_hex: &str) -> u64 {
    let bytes: Vec<u8> = (0..8)
        .map(|i| u8::from_str_radix(&key_hex[2 * i..2 * i + 2], 16).unwrap_or(0))
        .collect();
    u64::from_be_bytes(bytes.try_into().expect("8 bytes"))
}

fn write_value(v: &Value, path: &str, out: &mut String) -> Result<(), CanonicalError> {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => {
            if let Some(u) = n.as_u64().filter(|_| !n.is_f64()) {
                out.push_str(&u.to_string());
            } else if let Some(i) = n.as_i64().filter(|_| !n.is_f64()) {
                out.push_str(&i.to_string());
            } else {
                let f = n.as_f64().unwrap_or(f64::NAN);
                if !f.is_finite() {
                    return Err(CanonicalError::NotFinite(path.to_string()));
                }
                // -0.0 and 0.0 compare equal and give the same results: write both as 0e0.
                let f = if f == 0.0 { 0.0 } else { f };
                out.push_str(&format!("{f:e}"));
            }
        }
        Value::String(s) => {
            out.push_str(&serde_json::to_string(s).expect("strings serialise"));
        }
        Value::Sequence(seq) => {
            out.push('[');
            for (i, item) in seq.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_value(item, &format!("{path}[{i}]"), out)?;
            }
            out.push(']');
        }
        Value::Mapping(map) => {
            let mut entries = Vec::with_capacity(map.len());
            for (k, item) in map {
                let k = k
                    .as_str()
                    .ok_or_else(|| CanonicalError::NonStringKey(path.to_string()))?;
                entries.push((k, item));
            }
            entries.sort_by(|a, b| a.0.cmp(b.0));
            out.push('{');
            for (i, (k, item)) in entries.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&serde_json::to_string(k).expect("strings serialise"));
                out.push(':');
                let sub = if path.is_empty() {
                    k.to_string()
                } else {
                    format!("{path}.{k}")
                };
                write_value(item, &sub, out)?;
            }
            out.push('}');
        }
        Value::Tagged(tagged) => {
            // serde_yaml writes enum variants with data as `!variant value`.
            let tag = tagged.tag.to_string();
            let tag = tag.trim_start_matches('!');
            out.push('{');
            out.push_str(&serde_json::to_string(tag).expect("strings serialise"));
            out.push(':');
            let sub = if path.is_empty() {
                tag.to_string()
            } else {
                format!("{path}.{tag}")
            };
            write_value(&tagged.value, &sub, out)?;
            out.push('}');
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[derive(Serialize)]
    enum Shape {
        Unit,
        Point([f64; 2]),
    }

    #[derive(Serialize)]
    struct Sample {
        zeta: f64,
        alpha: usize,
        shape: Shape,
        other: Shape,
        none: Option<f64>,
        neg: i64,
    }

    #[test]
    fn keys_are_sorted_and_floats_fixed() {
        let s = Sample {
            zeta: 1e-3,
            alpha: 3,
            shape: Shape::Point([4.0, -0.0]),
            other: Shape::Unit,
            none: None,
            neg: -2,
        };
        assert_eq!(
            canonical_json(&s).unwrap(),
            r#"{"alpha":3,"neg":-2,"none":null,"other":"Unit","shape":{"Point":[4e0,0e0]},"zeta":1e-3}"#
        );
    }

    #[test]
    fn map_order_does_not_matter() {
        let a: HashMap<&str, f64> = [("b", 0.1), ("a", 2.5), ("c", 1e300)].into_iter().collect();
        let b: HashMap<&str, f64> = [("c", 1e300), ("a", 2.5), ("b", 0.1)].into_iter().collect();
        assert_eq!(canonical_json(&a).unwrap(), canonical_json(&b).unwrap());
        assert_eq!(
            canonical_json(&a).unwrap(),
            r#"{"a":2.5e0,"b":1e-1,"c":1e300}"#
        );
    }

    #[test]
    fn floats_round_trip_exactly() {
        for x in [0.1 + 0.2, std::f64::consts::PI, 1.0 / 3.0, 5e-324, f64::MAX] {
            let text = canonical_json(&x).unwrap();
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
        }
    }

    #[test]
    fn non_finite_is_refused_with_its_path() {
        #[derive(Serialize)]
        struct Inner {
            dt: f64,
        }
        #[derive(Serialize)]
        struct Outer {
            numerics: Inner,
        }
        let err = canonical_json(&Outer {
            numerics: Inner { dt: f64::NAN },
        })
        .unwrap_err();
        assert_eq!(err, CanonicalError::NotFinite("numerics.dt".into()));
        assert!(canonical_json(&f64::INFINITY).is_err());
    }

    #[test]
    fn sha256_matches_known_vector() {
        // FIPS 180-2 test vector.
        assert_eq!(
            sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(seed_from_key(&sha256_hex("abc")), 0xba7816bf8f01cfea);
    }
}
