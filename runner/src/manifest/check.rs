//! The one per-key check: every block (top level, scene, run, analysis, report, profiles, and
//! each swept point) goes through [`check_each`], so that an error names the key, its line
//! and, for an unknown key, the nearest valid one.

use super::error::Ctx;
use super::suggest::did_you_mean;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_yaml::{Mapping, Value};

/// The field names of a raw type (all `Option`s serialise as null, so every key appears).
pub(super) fn field_names<T: Serialize + Default>() -> Vec<String> {
    match serde_yaml::to_value(T::default()) {
        Ok(Value::Mapping(m)) => m
            .keys()
            .filter_map(|k| k.as_str().map(String::from))
            .collect(),
        _ => Vec::new(),
    }
}

/// serde messages mention the Rust type names; keep the part that helps a manifest author.
pub(super) fn clean_serde_message(e: &serde_yaml::Error) -> String {
    let msg = e.to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    msg.replace("usize", "a non-negative integer")
        .replace("u64", "a non-negative integer")
        .replace("f64", "a number")
        .replace("enum Combine", "`product` or `zip`")
        .replace("struct ", "")
}

pub(super) fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("`{n}`"),
        Value::String(s) => format!("`{s}`"),
        Value::Sequence(_) => "a list".into(),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(_) => "a tagged value".into(),
    }
}

/// Parses `{key: value}` alone as `T` (whose other fields must all be optional).
pub(super) fn alone<T: DeserializeOwned>(
    key: &Value,
    value: &Value,
) -> Result<(), serde_yaml::Error> {
    let mut single = Mapping::new();
    single.insert(key.clone(), value.clone());
    serde_yaml::from_value::<T>(Value::Mapping(single)).map(|_| ())
}

/// One block to check key by key.
pub(super) struct Block<'a> {
    /// Dotted name of the block, for errors about the block itself (`scene`, `profiles.q.run`).
    pub name: &'a str,
    /// Message for a key not in `known` (`unknown scene key`).
    pub unknown: &'a str,
    pub known: &'a [String],
    /// Where the author wrote `key` (a profile may override the base block).
    pub origin: &'a dyn Fn(&str) -> String,
}

/// Checks every key of `map`: known, and its value parses on its own with `parse_one`.
pub(super) fn check_each(
    ctx: &Ctx,
    block: &Block,
    map: &Mapping,
    parse_one: &dyn Fn(&Value, &Value) -> Result<(), serde_yaml::Error>,
) -> Result<(), super::ManifestError> {
    for (k, v) in map {
        let Some(name) = k.as_str() else {
            return Err(ctx.err(
                block.name,
                format!("keys must be names, found {}", describe(k)),
            ));
        };
        let key = (block.origin)(name);
        if !block.known.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, block.unknown);
            e.hint = did_you_mean(name, block.known.iter().map(String::as_str))
                .or_else(|| Some(format!("valid keys: {}", block.known.join(", "))));
            return Err(e);
        }
        if let Err(e) = parse_one(k, v) {
            return Err(ctx.err(&key, clean_serde_message(&e)));
        }
    }
    Ok(())
}

/// Deserialises a block written at `prefix` into `T`, checking each key on its own first.
pub(super) fn parse_block<T: DeserializeOwned + Serialize + Default>(
    ctx: &Ctx,
    prefix: &str,
    map: &Mapping,
) -> Result<T, super::ManifestError> {
    let known = field_names::<T>();
    let unknown = format!(
        "unknown key in `{}`",
        if prefix.is_empty() {
            "manifest"
        } else {
            prefix
        }
    );
    let origin = |k: &str| super::error::join(prefix, k);
    let block = Block {
        name: prefix,
        unknown: &unknown,
        known: &known,
        origin: &origin,
    };
    check_each(ctx, &block, map, &alone::<T>)?;
    serde_yaml::from_value(Value::Mapping(map.clone()))
        .map_err(|e| ctx.err(prefix, clean_serde_message(&e)))
}
