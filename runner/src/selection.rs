//! Which realizations and conformations a report shows: the example realization (Favier
//! Fig. 1), the tight-knot transition (Fig. 6b), and the snapshots kept of the others. The
//! report draws them and the compact results hold only them, so the selection lives below
//! both (the results layer) and both apply the same one.

use crate::record::RealizationRecord;
use engine::fiber::SceneSpec;

/// The engine scene of a record (always present since settings are typed; kept as an
/// `Option` so that callers need not change).
pub fn scene_of(record: &RealizationRecord) -> Option<SceneSpec> {
    Some(record.settings.scene.clone())
}

/// The example realization (Favier Fig. 1): at the length nearest the paper's λ = 6, the one
/// with the most located knotted samples (the first of equals, in the order given); its
/// kymograph and its conformations go together. `None` when no knotted portion was located.
pub fn example_realization(records: &[RealizationRecord]) -> Option<usize> {
    let located = |r: &RealizationRecord| {
        (0..r.series.len())
            .filter(|&i| r.series.is_knotted(i) && r.series.start[i] >= 0)
            .count()
    };
    let distance_to_6 = |r: &RealizationRecord| {
        let l = scene_of(r).map_or(f64::INFINITY, |s| s.physics.length);
        ((l - 6.0).abs() * 1e6) as u64
    };
    (0..records.len())
        .filter(|&i| located(&records[i]) > 0)
        .min_by_key(|&i| {
            (
                distance_to_6(&records[i]),
                std::cmp::Reverse(located(&records[i])),
            )
        })
}

/// Size of the knot at a transition's last frame (from the series, as Fig. 6a's sizes are);
/// `None` unless the record holds a whole transition ending at a located knot.
pub fn transition_size(record: &RealizationRecord) -> Option<f64> {
    let [.., last] = record.transition.as_slice() else {
        return None;
    };
    if record.transition.len() != crate::record::transition::FRAMES || last.start < 0 {
        return None;
    }
    let s = &record.series;
    let i = s.time.iter().position(|&t| t == last.time)?;
    (s.start[i] >= 0).then_some(s.size[i])
}

/// The tight-knot transition a report draws (Favier Fig. 6b): the record whose transition
/// ends at the tightest knot, in ropelength ℓ/(2r₀), over every point; of equals, the one at
/// the length nearest the paper's λ = 6, then the first in the order given. Tightest rather
/// than at λ = 6: a run whose λ = 6 knots all stay loose would otherwise draw a loose knot
/// under the title of a tight one. `None` when no record holds one.
pub fn transition_example(records: &[RealizationRecord]) -> Option<usize> {
    let distance_to_6 = |r: &RealizationRecord| {
        let l = scene_of(r).map_or(f64::INFINITY, |s| s.physics.length);
        (l - 6.0).abs()
    };
    let ropelength = |r: &RealizationRecord, size: f64| {
        let diameter = scene_of(r).map_or(1.0, |s| 2.0 * s.physics.radius);
        size / diameter
    };
    (0..records.len())
        .filter_map(|i| Some((i, ropelength(&records[i], transition_size(&records[i])?))))
        .min_by(|a, b| {
            a.1.total_cmp(&b.1)
                .then(distance_to_6(&records[a.0]).total_cmp(&distance_to_6(&records[b.0])))
                .then(a.0.cmp(&b.0))
        })
        .map(|(i, _)| i)
}

/// Keeps the conformations that a report may draw: every snapshot of the
/// [`example_realization`] and, over the other records in order, the first snapshot of each
/// knot type not kept yet; and the transition frames of the [`transition_example`] only.
/// Reports apply it to records from the cache and the compact results hold only what it keeps;
/// it is idempotent, so both routes draw the same figures.
pub fn retain_snapshots(records: &mut [RealizationRecord]) {
    let tight = transition_example(records);
    for (i, r) in records.iter_mut().enumerate() {
        if Some(i) != tight {
            r.transition.clear();
        }
    }
    let example = example_realization(records);
    let mut seen: Vec<Option<engine::stats::SampleKnot>> = example
        .map(|i| {
            records[i]
                .snapshots
                .iter()
                .map(|s| s.knot.clone())
                .collect()
        })
        .unwrap_or_default();
    for (i, r) in records.iter_mut().enumerate() {
        if Some(i) == example {
            continue;
        }
        r.snapshots.retain(|s| {
            let new = !seen.contains(&s.knot);
            if new {
                seen.push(s.knot.clone());
            }
            new
        });
    }
}
