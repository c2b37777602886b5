//! The paper's classification beside ours. Favier classified knots by the Alexander polynomial
//! alone (KymoKnot's first match); we identify them with Alexander, Jones and HOMFLY-PT and the
//! chirality. Here each of our names is mapped back to what the Alexander polynomial alone would
//! call it, and the paper's open question is answered: of the knots whose Alexander polynomial
//! is 8_20's, (t² − t + 1)², which are the granny knot (3_1#3_1, equal chiralities), the square
//! knot (3_1#−3_1) or 8_20 itself?

use engine::knot::name::{Chirality, KnotName};
use engine::knot::table::table;
use engine::stats::KnotSeries;
use serde::Serialize;

/// What the Alexander polynomial alone calls `name`: the first prime knot of the table (fewest
/// crossings first) with the same polynomial, as a first match does; `None` for the unknot, an
/// unknown knot, or a factor missing from the table.
pub fn alexander_only(name: &KnotName) -> Option<String> {
    let t = table();
    let mut poly: Option<engine::knot::poly::Poly> = None;
    for f in name.factors() {
        let a = &t.get(&f.prime.to_string())?.alexander;
        poly = Some(match poly {
            None => a.clone(),
            Some(p) => p.checked_mul(a)?,
        });
    }
    let matches = t.with_alexander(&poly?);
    let first = matches
        .iter()
        .map(|&k| t.entry(k))
        .find(|e| e.prime.is_some())
        .or_else(|| matches.first().map(|&k| t.entry(k)))?;
    Some(first.name.clone())
}

/// One of our names with what the Alexander polynomial alone calls it.
#[derive(Clone, Debug, Serialize)]
pub struct ClassificationRow {
    pub ours: String,
    pub alexander_only: String,
    pub samples: usize,
}

/// The open question of Favier's Sec. III B, counted in knotted samples.
#[derive(Clone, Debug, Default, Serialize)]
pub struct EightTwenty {
    /// Samples whose knot has 8_20's Alexander polynomial.
    pub samples: usize,
    pub named_8_20: usize,
    /// 3_1#3_1 with equal chiralities.
    pub granny: usize,
    /// 3_1#3_1 with opposite chiralities.
    pub square: usize,
    /// 3_1#3_1 whose chiralities the invariants could not tell.
    pub undetermined: usize,
    /// Other knots with that polynomial.
    pub other: usize,
}

/// Both tables over every sample of `series`.
pub fn classify(series: &[&KnotSeries]) -> (Vec<ClassificationRow>, EightTwenty) {
    let mut rows: Vec<ClassificationRow> = Vec::new();
    let mut q = EightTwenty::default();
    let target = alexander_only(&"8_20".parse().expect("a table name"));
    for s in series {
        for i in 0..s.len() {
            let Some(name) = s.knot_at(i).name() else {
                continue;
            };
            if !name.is_knotted() {
                continue;
            }
            let ours = name.to_string();
            let alex = alexander_only(name).unwrap_or_else(|| "?".into());
            if target.as_deref() == Some(alex.as_str()) {
                q.samples += 1;
                let fs = name.factors();
                let trefoils = fs.len() == 2 && fs.iter().all(|f| f.prime.to_string() == "3_1");
                match (name, trefoils) {
                    (KnotName::Prime(f), _) if f.prime.to_string() == "8_20" => q.named_8_20 += 1,
                    (_, true) => {
                        let (a, b) = (fs[0].chirality, fs[1].chirality);
                        if a == Chirality::Unsigned || b == Chirality::Unsigned {
                            q.undetermined += 1;
                        } else if a == b {
                            q.granny += 1;
                        } else {
                            q.square += 1;
                        }
                    }
                    _ => q.other += 1,
                }
            }
            match rows.iter_mut().find(|r| r.ours == ours) {
                Some(r) => r.samples += 1,
                None => rows.push(ClassificationRow {
                    ours,
                    alexander_only: alex,
                    samples: 1,
                }),
            }
        }
    }
    rows.sort_by(|a, b| b.samples.cmp(&a.samples).then(a.ours.cmp(&b.ours)));
    (rows, q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn granny_square_and_8_20_share_one_alexander_name_and_are_told_apart() {
        let name = |s: &str| -> KnotName { s.parse().unwrap() };
        let eight20 = alexander_only(&name("8_20")).unwrap();
        for k in ["+3_1#+3_1", "+3_1#-3_1", "-3_1#-3_1"] {
            assert_eq!(alexander_only(&name(k)).unwrap(), eight20, "{k}");
        }
        assert_eq!(alexander_only(&name("-3_1")).unwrap(), "3_1");
        let mut s = KnotSeries::new();
        for (t, k) in ["+3_1#+3_1", "+3_1#-3_1", "8_20", "4_1", "0_1"]
            .iter()
            .enumerate()
        {
            s.push(t as f64, &name(k), None);
        }
        let (rows, q) = classify(&[&s]);
        assert_eq!((q.samples, q.named_8_20, q.granny, q.square), (3, 1, 1, 1));
        assert_eq!(rows.len(), 4, "{rows:?}");
    }
}
