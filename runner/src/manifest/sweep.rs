//! Sweeps: lists and log/linear ranges of scene values, combined as a product or zipped.

use super::build::MAX_SWEEP_POINTS;
use super::check::describe;
use super::error::{Ctx, ManifestError};
use super::profiles::Layered;
use super::raw::Combine;
use super::suggest::did_you_mean;
use serde_yaml::{Mapping, Value};

/// Rounds to 12 significant digits so that generated sweep values are clean and identical on
/// every platform whatever its `powf`.
fn tidy(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

pub(super) fn expand_sweep(
    ctx: &Ctx,
    sweep: &Layered,
    scene_keys: &[String],
    explicit: bool,
) -> Result<Vec<(String, Vec<Value>)>, ManifestError> {
    if explicit && sweep.map.is_empty() {
        return Err(ctx.err(
            "sweep",
            "is empty: list at least one scene key with its values, or remove `sweep`",
        ));
    }
    let mut axes = Vec::new();
    for (k, v) in &sweep.map {
        let Some(name) = k.as_str() else {
            return Err(ctx.err("sweep", "keys must be scene key names"));
        };
        let key = sweep.origin_of(name, "sweep");
        if !scene_keys.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, "is not a scene key that can be swept");
            e.hint = did_you_mean(name, scene_keys.iter().map(String::as_str))
                .or_else(|| Some(format!("scene keys: {}", scene_keys.join(", "))));
            return Err(e);
        }
        let values = match v {
            Value::Sequence(s) if s.is_empty() => return Err(ctx.err(&key, "empty list of values: give at least one")),
            Value::Sequence(s) => s.clone(),
            Value::Mapping(m) => range_values(ctx, &key, m)?,
            other => return Err(ctx.err(&key, format!("expected a list of values, {{log: [a, b], points: n}} or {{linear: [a, b], points: n}}, found {}", describe(other)))),
        };
        axes.push((name.to_string(), values));
    }
    Ok(axes)
}

fn range_values(ctx: &Ctx, key: &str, m: &Mapping) -> Result<Vec<Value>, ManifestError> {
    let kind = ["log", "linear"]
        .into_iter()
        .find(|k| m.contains_key(*k))
        .ok_or_else(|| {
            ctx.err(
                key,
                "a range needs `log: [a, b]` or `linear: [a, b]` and `points: n`",
            )
        })?;
    for k in m.keys() {
        let name = k.as_str().unwrap_or("?");
        if name != kind && name != "points" {
            let mut e = ctx.err(&format!("{key}.{name}"), "unknown key in a sweep range");
            e.hint = did_you_mean(name, ["log", "linear", "points"])
                .or_else(|| Some("a range has `log` or `linear`, and `points`".into()));
            return Err(e);
        }
    }
    let bounds = m
        .get(kind)
        .and_then(Value::as_sequence)
        .filter(|s| s.len() == 2)
        .and_then(|s| Some([s[0].as_f64()?, s[1].as_f64()?]))
        .filter(|[a, b]| a.is_finite() && b.is_finite())
        .ok_or_else(|| {
            ctx.err(
                &format!("{key}.{kind}"),
                "expected two finite numbers [a, b]",
            )
        })?;
    let n = m
        .get("points")
        .ok_or_else(|| ctx.err(key, "a range needs `points: n`"))?
        .as_u64()
        .filter(|&n| n >= 1)
        .ok_or_else(|| ctx.err(&format!("{key}.points"), "expected an integer ≥ 1"))?;
    if n > MAX_SWEEP_POINTS as u64 {
        return Err(ctx.err(
            &format!("{key}.points"),
            format!("{n} points is too many for a sweep (limit {MAX_SWEEP_POINTS})"),
        ));
    }
    let [a, b] = bounds;
    if kind == "log" && (a <= 0.0 || b <= 0.0) {
        return Err(ctx.err(
            &format!("{key}.log"),
            format!("bounds of a log range must be > 0, got [{a}, {b}]"),
        ));
    }
    let n = n as usize;
    let values = (0..n)
        .map(|i| {
            let t = if n == 1 {
                0.0
            } else {
                i as f64 / (n - 1) as f64
            };
            let x = if kind == "log" {
                a * (b / a).powf(t)
            } else {
                a + (b - a) * t
            };
            Value::from(tidy(x))
        })
        .collect();
    Ok(values)
}

/// One sweep point: each swept key with its value there.
type Point = Vec<(String, Value)>;

pub(super) fn combine_axes(
    ctx: &Ctx,
    sweep: &Layered,
    axes: &[(String, Vec<Value>)],
    combine: Combine,
) -> Result<Vec<Point>, ManifestError> {
    if axes.is_empty() {
        return Ok(vec![Vec::new()]);
    }
    match combine {
        Combine::Zip => zip_axes(ctx, sweep, axes),
        Combine::Product => product_axes(ctx, sweep, axes),
    }
}

/// `combine: zip`: the i-th point takes every list's i-th value.
fn zip_axes(
    ctx: &Ctx,
    sweep: &Layered,
    axes: &[(String, Vec<Value>)],
) -> Result<Vec<Point>, ManifestError> {
    let n = axes[0].1.len();
    if n > MAX_SWEEP_POINTS {
        return Err(ctx.err(
            "sweep",
            format!("{n} zipped points is too many (limit {MAX_SWEEP_POINTS} points)"),
        ));
    }
    for (k, v) in axes {
        if v.len() != n {
            return Err(ctx.err(
                &sweep.origin_of(k, "sweep"),
                format!(
                    "has {} values but `{}` has {n}: `combine: zip` needs equal lengths",
                    v.len(),
                    axes[0].0
                ),
            ));
        }
    }
    let points: Vec<Point> = (0..n)
        .map(|i| {
            axes.iter()
                .map(|(k, v)| (k.clone(), v[i].clone()))
                .collect()
        })
        .collect();
    // Zipped lists may repeat a value (r0 changes while N per length stays); the
    // points they make may not. Hashed: a quadratic scan of 10⁴ points takes seconds.
    let mut first = std::collections::HashMap::new();
    for (i, p) in points.iter().enumerate() {
        if let Some(j) = first.insert(p, i) {
            return Err(ctx.err(
                "sweep",
                format!(
                    "zipped point {} repeats point {}: `combine: zip` needs distinct tuples",
                    i + 1,
                    j + 1
                ),
            ));
        }
    }
    Ok(points)
}

/// `combine: product`: every combination of the lists' values, the last list varying fastest.
fn product_axes(
    ctx: &Ctx,
    sweep: &Layered,
    axes: &[(String, Vec<Value>)],
) -> Result<Vec<Point>, ManifestError> {
    for (k, values) in axes {
        let mut seen = std::collections::HashSet::new();
        for a in values {
            if !seen.insert(a) {
                return Err(ctx.err(
                    &sweep.origin_of(k, "sweep"),
                    format!("value {} appears twice", describe(a)),
                ));
            }
        }
    }
    let total = axes
        .iter()
        .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()));
    if total.is_none_or(|t| t > MAX_SWEEP_POINTS) {
        return Err(ctx.err(
            "sweep",
            format!(
                "the product of the sweep lists is too large (limit {MAX_SWEEP_POINTS} points)"
            ),
        ));
    }
    let mut combos: Vec<Point> = vec![Vec::new()];
    for (k, values) in axes {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((k.clone(), v.clone()));
                    c
                })
            })
            .collect();
    }
    Ok(combos)
}
