//! Profiles: named overrides of the base blocks. Every profile's structure is checked; only
//! the selected one is merged, and each merged value remembers where it was written.

use super::check::{describe, parse_block};
use super::error::{join, Ctx, ManifestError};
use super::raw::{RawManifest, RawProfile};
use super::suggest::did_you_mean;
use serde_yaml::Mapping;
use std::collections::HashMap;

/// The name of "no profile": the manifest's own values.
pub const BASE_PROFILE: &str = "base";

/// A block after merging, with each key's origin, so that an error found after merging names
/// the key the author wrote (`profiles.paper.run.duration`, not `run.duration`).
#[derive(Clone)]
pub(super) struct Layered {
    pub map: Mapping,
    origin: HashMap<String, String>,
}

impl Layered {
    pub fn new(prefix: &str, map: Option<&Mapping>) -> Self {
        let map = map.cloned().unwrap_or_default();
        let origin = map
            .keys()
            .filter_map(|k| k.as_str())
            .map(|k| (k.to_string(), join(prefix, k)))
            .collect();
        Self { map, origin }
    }
    pub fn overlay(&mut self, prefix: &str, map: Option<&Mapping>) {
        for (k, v) in map.into_iter().flatten() {
            if let Some(name) = k.as_str() {
                self.origin.insert(name.to_string(), join(prefix, name));
            }
            self.map.insert(k.clone(), v.clone());
        }
    }
    pub fn origin_of(&self, key: &str, default_prefix: &str) -> String {
        self.origin
            .get(key)
            .cloned()
            .unwrap_or_else(|| join(default_prefix, key))
    }
}

/// The selected profile, if any.
pub(super) struct Selection {
    /// What was asked for (`--profile`, else `default_profile`); `None`: the base values.
    pub requested: Option<String>,
    /// The profile found under that name (`None` for `base` or nothing requested).
    pub profile: Option<(String, RawProfile)>,
}

impl Selection {
    /// The base block `name` with the selected profile's override of it merged in.
    pub fn layer(
        &self,
        name: &str,
        base: Option<&Mapping>,
        part: fn(&RawProfile) -> Option<&Mapping>,
    ) -> Layered {
        let mut l = Layered::new(name, base);
        if let Some((pname, p)) = &self.profile {
            l.overlay(&format!("profiles.{pname}.{name}"), part(p));
        }
        l
    }
    pub fn part(&self, part: fn(&RawProfile) -> Option<&Mapping>) -> Option<&Mapping> {
        self.profile.as_ref().and_then(|(_, p)| part(p))
    }
}

/// Checks every profile and selects `cli` (`--profile`) or the manifest's `default_profile`.
pub(super) fn select(
    ctx: &Ctx,
    raw: &RawManifest,
    cli: Option<&str>,
) -> Result<Selection, ManifestError> {
    let mut profiles: Vec<(String, RawProfile)> = Vec::new();
    for (k, v) in raw.profiles.iter().flatten() {
        let pname = k
            .as_str()
            .ok_or_else(|| ctx.err("profiles", "profile names must be strings"))?
            .to_string();
        let prefix = format!("profiles.{pname}");
        let map = v.as_mapping().ok_or_else(|| {
            ctx.err(
                &prefix,
                format!(
                    "expected a mapping of scene/run/analysis/sweep overrides, found {}",
                    describe(v)
                ),
            )
        })?;
        let p: RawProfile = parse_block(ctx, &prefix, map)?;
        profiles.push((pname, p));
    }
    let requested = cli.map(String::from).or(raw.default_profile.clone());
    let Some(p) = &requested else {
        return Ok(Selection {
            requested,
            profile: None,
        });
    };
    if let Some(i) = profiles.iter().position(|(n, _)| n == p) {
        let profile = Some(profiles.swap_remove(i));
        return Ok(Selection { requested, profile });
    }
    // `base` (unless a profile has that name) selects the values without overrides.
    if p == BASE_PROFILE {
        return Ok(Selection {
            requested,
            profile: None,
        });
    }
    let key = if cli.is_some() {
        "--profile"
    } else {
        "default_profile"
    };
    let mut e = ctx.err(key, format!("no profile `{p}` in this manifest"));
    let names: Vec<&str> = profiles.iter().map(|(n, _)| n.as_str()).collect();
    e.hint = did_you_mean(p, names.iter().copied()).or_else(|| {
        Some(format!(
            "profiles: {}",
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ))
    });
    Err(e)
}
