//! The identity of a realization, in one place: the canonical serialisation of its settings,
//! the cache key (hex SHA-256 of that text) and the seed taken from the key, the per-point fast
//! path that hashes millions of realizations without re-serialising each, and their tests.
//! Committed results carry these keys: nothing here may change the text that is hashed.
//!
//! Canonical JSON: object keys sorted (byte order), no whitespace, integers in decimal, every
//! `f64` written with Rust's `{:e}` (the shortest digits that round-trip, e.g. `1e-3`, `4e0`),
//! enum variants with data as `{"variant": value}`. Non-finite floats are rejected rather than
//! silently written as `null`. The value goes through `serde_yaml::Value` because, unlike
//! `serde_json::Value`, it keeps NaN and infinities visible so that they can be refused.

use crate::settings::{AnalysisSettings, RunIdentity, TaskSettings};
use engine::fiber::SceneSpec;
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

impl TaskSettings {
    /// The cache key: hex SHA-256 of the canonical JSON. [`PointIdentity`] gives the same key
    /// faster; this is the reference, and the check that a cache file's settings belong to its
    /// name.
    pub fn key(&self) -> Result<String, CanonicalError> {
        Ok(sha256_hex(&canonical_json(self)?))
    }
}

impl TaskSettings {
    /// The configuration these settings are a realization of: the key with the realization
    /// index at a sentinel, the run length and the numerics version left out (issue 24).
    /// Manifests whose points resolve to the same configuration share its realizations at one
    /// numerics version; records keyed with their duration (format 1) or computed at another
    /// version are of the same configuration, each under seeds of its own.
    pub fn configuration(&self) -> Result<String, CanonicalError> {
        let mut c = self.clone();
        c.realization = SENTINEL;
        c.engine = String::new();
        c.run.duration = None;
        c.run.transient = None;
        c.key()
    }
}

/// The identity of every realization of one point, serialised once. Only the realization
/// index differs between them, so the canonical text of [`TaskSettings`] is cut at its
/// `realization` value into a prefix and a suffix. The cut is found in the text that
/// [`canonical_json`] itself writes (for a sentinel index), so the fast path cannot disagree
/// with [`TaskSettings::key`] about field order or spelling.
pub struct PointIdentity {
    prefix: String,
    suffix: String,
}

/// A realization index no plan reaches (plans are bounded far below it), written where the
/// real index goes; its digits cannot occur elsewhere as a whole value next to the key name.
const SENTINEL: usize = usize::MAX;

impl PointIdentity {
    pub fn new(
        spec: &SceneSpec,
        run: &RunIdentity,
        analysis: &AnalysisSettings,
        engine: &str,
    ) -> Result<Self, CanonicalError> {
        let template = TaskSettings {
            analysis: analysis.clone(),
            engine: engine.to_string(),
            realization: SENTINEL,
            run: run.clone(),
            scene: spec.clone(),
        };
        let text = canonical_json(&template)?;
        let field = "\"realization\":";
        let value = SENTINEL.to_string();
        let marker = format!("{field}{value}");
        match (text.find(&marker), text.rfind(&marker)) {
            (Some(first), Some(last)) if first == last => {
                let cut = first + field.len();
                Ok(Self {
                    prefix: text[..cut].to_string(),
                    suffix: text[cut + value.len()..].to_string(),
                })
            }
            _ => Err(CanonicalError::Serialize(
                "the settings' canonical text has no single `realization` field".into(),
            )),
        }
    }

    /// Key and seed of realization `index`.
    pub fn realization(&self, index: usize) -> (String, u64) {
        let key = sha256_hex(&format!("{}{index}{}", self.prefix, self.suffix));
        let seed = seed_from_key(&key);
        (key, seed)
    }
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
    use crate::manifest::test_support::{plan, BASE};
    use crate::settings::{KeyScheme, RunSettings};
    use engine::knot::KnotOptions;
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

    #[test]
    fn keys_ignore_title_and_depend_on_values() {
        let a = plan(BASE).unwrap();
        let b = plan(&format!(
            "{BASE}title: Another title\ndescription: words\nreport:\n  fits: [x]\n"
        ))
        .unwrap();
        assert_eq!(a.tasks, b.tasks);
        assert_ne!(a.tasks[0].key, a.tasks[1].key);
        assert_ne!(a.tasks[0].seed, a.tasks[1].seed);
        // `length: 4` and `length: 4.0` are the same scene.
        let d = plan(&BASE.replace("flow: L7", "flow: L7\n  length: 4")).unwrap();
        let e = plan(&BASE.replace("flow: L7", "flow: L7\n  length: 4.0")).unwrap();
        assert_eq!(d.tasks, e.tasks);
        // Changing checkpoint_every does not change keys.
        let f = plan(&BASE.replace(
            "realizations: 2",
            "realizations: 2\n  checkpoint_every: 0.5",
        ))
        .unwrap();
        assert_eq!(a.tasks, f.tasks);
    }

    /// Issue 24: a realization is one trajectory whatever its length, and manifests whose
    /// scenes resolve to the same settings share it. Duration, transient, the number of
    /// realizations, titles and sweeps do not enter the key; the sampling does.
    #[test]
    fn manifests_sharing_a_configuration_share_keys() {
        let a = plan(BASE).unwrap();
        let other = BASE
            .replace("name: t", "name: other\ntitle: Another figure")
            .replace("duration: 2", "duration: 30\n  transient: 5")
            .replace("realizations: 2", "realizations: 5");
        let b = plan(&other).unwrap();
        assert_eq!(b.tasks.len(), 5);
        for (x, y) in a.tasks.iter().zip(&b.tasks) {
            assert_eq!((&x.key, x.seed), (&y.key, y.seed));
        }
        // A sweep point with the same resolved scene: the same keys as the single point.
        let swept = plan(&BASE.replace(
            "contact_force: off\n",
            "contact_force: off\nsweep:\n  rigidity: [1e-2, 1e-3]\n",
        ))
        .unwrap();
        let single = plan(&BASE.replace("flow: L7", "flow: L7\n  rigidity: 1e-2")).unwrap();
        assert_eq!(swept.tasks[0].key, single.tasks[0].key);
        assert_ne!(swept.tasks[2].key, single.tasks[0].key);
        // What a trajectory depends on still separates keys.
        let sampled = plan(&BASE.replace("duration: 2", "duration: 2\n  samples_per_time: 8"));
        assert_ne!(sampled.unwrap().tasks[0].key, a.tasks[0].key);
        // The duration-keyed scheme (record format 1) keeps duration in the key.
        let old = a.with_key_scheme(KeyScheme::DurationKeyed).unwrap();
        let old_b = b.with_key_scheme(KeyScheme::DurationKeyed).unwrap();
        assert_ne!(old.tasks[0].key, old_b.tasks[0].key);
        assert_ne!(old.tasks[0].key, a.tasks[0].key);
        assert_eq!(old.settings(&old.tasks[0]).key().unwrap(), old.tasks[0].key);
    }

    /// The numerics version is part of every key, through the plan's one field: rekeying
    /// changes every key and seed, each key is that of the task's settings, and rekeying back
    /// gives the manifest's plan.
    #[test]
    fn keys_follow_the_plans_engine_version() {
        let a = plan(BASE).unwrap();
        assert_eq!(a.engine_version, engine::NUMERICS_VERSION);
        assert!(a.is_this_runners_numerics());
        let old = a.with_engine_version("knotflow-numerics-0").unwrap();
        assert!(!old.is_this_runners_numerics());
        assert_eq!(old.tasks.len(), a.tasks.len());
        for (t, o) in a.tasks.iter().zip(&old.tasks) {
            assert_ne!(t.key, o.key);
            assert_ne!(t.seed, o.seed);
            assert_eq!((t.point, t.realization), (o.point, o.realization));
            let s = old.settings(o);
            assert_eq!(s.engine, "knotflow-numerics-0");
            assert_eq!(s.key().unwrap(), o.key);
            assert_eq!(a.settings(t).key().unwrap(), t.key);
        }
        let back = old.with_engine_version(engine::NUMERICS_VERSION).unwrap();
        assert_eq!(back.tasks, a.tasks);
    }

    /// Issue 10: a preset is hashed only through what it resolves to, and `standard` resolves
    /// to the defaults, so existing keys stay put.
    #[test]
    fn accuracy_presets_hash_as_their_settings() {
        let base = BASE.replace("points: 16\n", "length: 2\n");
        let plain = plan(&base).unwrap();
        let standard = plan(&base.replace("flow: L7", "flow: L7\n  accuracy: standard")).unwrap();
        let explicit = plan(&base.replace(
            "flow: L7",
            "flow: L7\n  points_per_length: 64\n  dt: 2.0e-3\n  fd_order: 6\n  bdf_order: 2",
        ))
        .unwrap();
        assert_eq!(plain.tasks, standard.tasks);
        assert_eq!(plain.tasks, explicit.tasks);
        let draft = plan(&base.replace("flow: L7", "flow: L7\n  accuracy: draft")).unwrap();
        assert_ne!(plain.tasks[0].key, draft.tasks[0].key);
        assert_eq!(draft.points[0].spec.numerics.dt, 4e-3);
        assert_eq!(draft.points[0].spec.numerics.fd_order, 4);
        assert_eq!(draft.points[0].spec.numerics.constraint_corrections, 2);
        let draft_plain = plan(&base.replace(
            "flow: L7",
            "flow: L7\n  accuracy: draft\n  constraint_corrections: 0",
        ))
        .unwrap();
        assert_ne!(draft_plain.tasks[0].key, draft.tasks[0].key);
        let fine = plan(&base.replace("flow: L7", "flow: L7\n  accuracy: fine")).unwrap();
        assert_eq!(fine.points[0].spec.numerics.points, 256);
        // An explicit key overrides the preset: fine with dt 2e-3 differs from fine only in dt.
        let fine_dt =
            plan(&base.replace("flow: L7", "flow: L7\n  accuracy: fine\n  dt: 2.0e-3")).unwrap();
        assert_eq!(fine_dt.points[0].spec.numerics.dt, 2e-3);
        assert_eq!(fine_dt.points[0].spec.numerics.points, 256);
        let e = plan(&base.replace("flow: L7", "flow: L7\n  accuracy: rough")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("scene.accuracy", Some(4)));
        assert!(
            e.message.contains("draft, standard or fine"),
            "{}",
            e.message
        );
    }

    /// `analysis: {knots: false}` is a different key; with knots on (the default) the hashed
    /// text is what it was before the option existed.
    #[test]
    fn knot_analysis_can_be_turned_off() {
        let on = plan(BASE).unwrap();
        let off = plan(&format!("{BASE}analysis:\n  knots: false\n")).unwrap();
        assert!(on.analysis.knots && !off.analysis.knots);
        assert_ne!(on.tasks[0].key, off.tasks[0].key);
        let text = canonical_json(&on.analysis).unwrap();
        assert_eq!(
            text,
            r#"{"knot":{"closure":"minimally_interfering","locate":true},"snapshots":6}"#
        );
        // Without analysis the knot options are not part of the key.
        let off_direct = plan(&format!(
            "{BASE}analysis:\n  knots: false\n  closure: direct\n  snapshots: 3\n"
        ))
        .unwrap();
        assert_eq!(off.tasks, off_direct.tasks);
        let e = plan(&format!("{BASE}analysis:\n  knots: maybe\n")).unwrap_err();
        assert_eq!(e.key, "analysis.knots");
    }

    /// Transition frames change what a record holds, so they are part of the key; absent,
    /// the key is what it was before the option existed (checked above).
    #[test]
    fn transition_frames_are_part_of_the_key_only_when_asked_for() {
        let on = plan(&format!("{BASE}analysis:\n  transition_interval: 10\n")).unwrap();
        assert_eq!(on.analysis.transition_interval, Some(10.0));
        assert_ne!(on.tasks[0].key, plan(BASE).unwrap().tasks[0].key);
        let text = canonical_json(&on.analysis).unwrap();
        assert!(text.contains(r#""transition_interval":1e1"#), "{text}");
        let with_panel = format!(
            "{BASE}analysis:\n  transition_interval: 10\nreport:\n  panels: [tight_transition, composite_knots]\n"
        );
        let p = plan(&with_panel).unwrap();
        assert_eq!(
            p.report.panels,
            [
                crate::settings::Panel::TightTransition,
                crate::settings::Panel::CompositeKnots
            ]
        );
    }

    fn settings(analysis: AnalysisSettings, index: usize) -> TaskSettings {
        TaskSettings {
            analysis,
            engine: "knotflow-numerics-test".into(),
            realization: index,
            run: run().identity(KeyScheme::Trajectory),
            scene: spec(),
        }
    }

    fn spec() -> SceneSpec {
        SceneSpec {
            flow: engine::flow::FlowSpec::from_label("L11").unwrap(),
            physics: Default::default(),
            numerics: Default::default(),
            initial: engine::fiber::Initial::Mode {
                mode: 2,
                amplitude: 0.1,
            },
        }
    }

    fn run() -> RunSettings {
        RunSettings {
            duration: 12.5,
            transient: 1.0,
            transient_law: None,
            samples_per_time: 4.0,
            realizations: 3,
            checkpoint_every: 5.0,
            target: None,
        }
    }

    /// The fast path hashes what [`TaskSettings::key`] hashes, for every shape of the
    /// analysis block (the optional fields change where the cut falls).
    #[test]
    fn the_fast_path_is_the_canonical_serialisation() {
        let analyses = [
            AnalysisSettings::default(),
            AnalysisSettings {
                knots: false,
                ..Default::default()
            },
            AnalysisSettings {
                transition_interval: Some(10.0),
                snapshots: 2,
                knot: KnotOptions::default(),
                knots: true,
            },
        ];
        for (analysis, scheme) in analyses.into_iter().flat_map(|a| {
            [
                (a.clone(), KeyScheme::Trajectory),
                (a, KeyScheme::DurationKeyed),
            ]
        }) {
            let identity = run().identity(scheme);
            let point = PointIdentity::new(&spec(), &identity, &analysis, "knotflow-numerics-test")
                .unwrap();
            for index in [0, 7, 511, 1_000_000] {
                let whole = TaskSettings {
                    run: identity.clone(),
                    ..settings(analysis.clone(), index)
                };
                let (key, seed) = point.realization(index);
                assert_eq!(key, whole.key().unwrap());
                assert_eq!(seed, seed_from_key(&key));
                // The typed settings survive a JSON round trip (what a record stores).
                let text = serde_json::to_string(&whole).unwrap();
                let back: TaskSettings = serde_json::from_str(&text).unwrap();
                assert_eq!(back.key().unwrap(), key);
            }
        }
    }

    /// Committed results are stored under their keys: the key of a fixed settings value is
    /// pinned, so a change to the hashed text (a renamed field, a new default written out)
    /// fails here before it orphans every record.
    /// The duration-keyed key (record format 1) is the one committed before issue 24.
    #[test]
    fn keys_are_stable() {
        let legacy = TaskSettings {
            run: run().identity(KeyScheme::DurationKeyed),
            ..settings(AnalysisSettings::default(), 3)
        };
        assert_eq!(
            legacy.key().unwrap(),
            "5c295377eb80a870a38fd20521052d45f94019b025762943acc413b8b03bbc16"
        );
        let key = settings(AnalysisSettings::default(), 3).key().unwrap();
        assert_eq!(
            key,
            "cae68429b4ffe92e12c5365f632d9ae24c59c3a495fe9749868e15f15ae722d1"
        );
        assert_eq!(
            seed_from_key(&key),
            u64::from_str_radix(&key[..16], 16).unwrap()
        );
    }

    /// `constraint_corrections` (issue 22) is written only when it is not 0: the default's
    /// text, and so every key computed before the setting existed, is unchanged
    /// ([`keys_are_stable`] pins it); a record written without the field reads as 0.
    #[test]
    fn constraint_corrections_are_keyed_only_when_on() {
        let base = settings(AnalysisSettings::default(), 3);
        assert_eq!(base.scene.numerics.constraint_corrections, 0);
        let text = canonical_json(&base).unwrap();
        assert!(!text.contains("constraint_corrections"), "{text}");
        let mut on = base.clone();
        on.scene.numerics.constraint_corrections = 1;
        let on_text = canonical_json(&on).unwrap();
        assert!(
            on_text.contains("\"constraint_corrections\":1"),
            "{on_text}"
        );
        assert_ne!(on.key().unwrap(), base.key().unwrap());
        let json = serde_json::to_string(&base).unwrap();
        let back: TaskSettings = serde_json::from_str(&json).unwrap();
        assert_eq!(back, base);
        let json = serde_json::to_string(&on).unwrap();
        let back: TaskSettings = serde_json::from_str(&json).unwrap();
        assert_eq!(back.key().unwrap(), on.key().unwrap());
    }

    /// `contact_normalised_to` (the contact law per unit length) is written only when set: the
    /// paper's law keeps every key it had.
    #[test]
    fn contact_normalised_to_is_keyed_only_when_set() {
        let base = settings(AnalysisSettings::default(), 3);
        assert_eq!(base.scene.physics.contact_normalised_to, None);
        let text = canonical_json(&base).unwrap();
        assert!(!text.contains("contact_normalised_to"), "{text}");
        let mut on = base.clone();
        on.scene.physics.contact_normalised_to = Some(128.0);
        let on_text = canonical_json(&on).unwrap();
        assert!(
            on_text.contains("\"contact_normalised_to\":1.28e2"),
            "{on_text}"
        );
        assert_ne!(on.key().unwrap(), base.key().unwrap());
        let back: TaskSettings =
            serde_json::from_str(&serde_json::to_string(&on).unwrap()).unwrap();
        assert_eq!(back.key().unwrap(), on.key().unwrap());
    }

    /// The contact solver's options (`contact_guess`, `predicted` since numerics-7, and
    /// `contact_tolerance`) are written only away from their defaults, as
    /// `constraint_corrections`: a default scene's text is that of earlier versions but for the
    /// version, so their records are still found; a record without the field reads as the
    /// default.
    #[test]
    fn contact_solver_options_are_keyed_only_off_their_defaults() {
        use engine::fiber::{ContactGuess, Numerics, DEFAULT_CONTACT_TOLERANCE};
        let base = settings(AnalysisSettings::default(), 3);
        assert_eq!(base.scene.numerics.contact_guess, ContactGuess::Predicted);
        assert_eq!(
            base.scene.numerics.contact_tolerance,
            DEFAULT_CONTACT_TOLERANCE
        );
        let text = canonical_json(&base).unwrap();
        for name in ["contact_guess", "contact_tolerance"] {
            assert!(!text.contains(name), "{text}");
        }
        type SetOption = fn(&mut Numerics);
        let options: [(SetOption, &str); 2] = [
            (
                |n| n.contact_guess = ContactGuess::Zero,
                "\"contact_guess\":\"zero\"",
            ),
            (|n| n.contact_tolerance = 1e-8, "\"contact_tolerance\":1e-8"),
        ];
        for (set, written) in options {
            let mut changed = base.clone();
            set(&mut changed.scene.numerics);
            let changed_text = canonical_json(&changed).unwrap();
            assert!(changed_text.contains(written), "{changed_text}");
            assert_ne!(changed.key().unwrap(), base.key().unwrap());
            let back: TaskSettings =
                serde_json::from_str(&serde_json::to_string(&changed).unwrap()).unwrap();
            assert_eq!(back.key().unwrap(), changed.key().unwrap());
        }
        let back: TaskSettings =
            serde_json::from_str(&serde_json::to_string(&base).unwrap()).unwrap();
        assert_eq!(back, base);
    }

    /// A non-finite setting is refused by the fast path as by the reference.
    #[test]
    fn the_fast_path_refuses_what_the_reference_refuses() {
        let mut bad = run();
        bad.duration = f64::INFINITY;
        let legacy = bad.identity(KeyScheme::DurationKeyed);
        let err = PointIdentity::new(&spec(), &legacy, &AnalysisSettings::default(), "v").err();
        assert_eq!(err, Some(CanonicalError::NotFinite("run.duration".into())));
        bad.samples_per_time = f64::NAN;
        let id = bad.identity(KeyScheme::Trajectory);
        let err = PointIdentity::new(&spec(), &id, &AnalysisSettings::default(), "v").err();
        assert_eq!(
            err,
            Some(CanonicalError::NotFinite("run.samples_per_time".into()))
        );
    }
}
