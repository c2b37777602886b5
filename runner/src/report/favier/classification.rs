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

/// The open question of Favier's Sec. III B, counted in knotted samples and in appearances
/// (runs of consecutive samples with the same name, which are far from independent samples).
#[derive(Clone, Debug, Default, Serialize)]
pub struct EightTwenty {
    /// Samples whose knot has 8_20's Alexander polynomial.
    pub samples: usize,
    pub named_8_20: usize,
    /// 3_1#3_1 with equal chiralities.
    pub granny: usize,
    /// 3_1#3_1 with opposite chiralities.
    pub square: usize,
    /// Other knots with that polynomial.
    pub other: usize,
    /// Appearances of each, in the same order.
    pub appearances: usize,
    pub named_8_20_appearances: usize,
    pub granny_appearances: usize,
    pub square_appearances: usize,
    pub other_appearances: usize,
}

/// Which of 8_20's polynomial's knots `name` is.
enum EightTwentyKind {
    EightTwenty,
    Granny,
    Square,
    Other,
}

fn eight_twenty_kind(name: &KnotName) -> EightTwentyKind {
    if let KnotName::Prime(f) = name {
        if f.prime.to_string() == "8_20" {
            return EightTwentyKind::EightTwenty;
        }
    }
    let fs = name.factors();
    if fs.len() != 2 || fs.iter().any(|f| f.prime.to_string() != "3_1") {
        return EightTwentyKind::Other;
    }
    // Jones tells granny from square, so the table's two-trefoil entries always fix the
    // factors' relative handedness; without an overall handedness the name keeps the table's
    // relative signs, an unsigned factor standing for the table's (+): `3_1#-3_1` is the square
    // knot, as are `+3_1#-3_1` and `-3_1#+3_1` (table.rs, `signed_name`).
    let negative = |c: Chirality| c == Chirality::Negative;
    if negative(fs[0].chirality) == negative(fs[1].chirality) {
        EightTwentyKind::Granny
    } else {
        EightTwentyKind::Square
    }
}

/// Our classification beside the Alexander polynomial's alone, and the 8_20 question.
pub fn classify(series: &[&KnotSeries]) -> (Vec<ClassificationRow>, EightTwenty) {
    let mut rows: Vec<ClassificationRow> = Vec::new();
    let mut q = EightTwenty::default();
    let target = alexander_only(&"8_20".parse().expect("a table name"));
    for s in series {
        let mut previous: Option<&KnotName> = None;
        for i in 0..s.len() {
            let name = s.knot_at(i).name();
            let new_appearance = previous != name;
            previous = name;
            let Some(name) = name else {
                continue;
            };
            if !name.is_knotted() {
                continue;
            }
            let ours = name.to_string();
            let alex = alexander_only(name).unwrap_or_else(|| "?".into());
            if target.as_deref() == Some(alex.as_str()) {
                let (count, appearances) = match eight_twenty_kind(name) {
                    EightTwentyKind::EightTwenty => {
                        (&mut q.named_8_20, &mut q.named_8_20_appearances)
                    }
                    EightTwentyKind::Granny => (&mut q.granny, &mut q.granny_appearances),
                    EightTwentyKind::Square => (&mut q.square, &mut q.square_appearances),
                    EightTwentyKind::Other => (&mut q.other, &mut q.other_appearances),
                };
                *count += 1;
                q.samples += 1;
                if new_appearance {
                    *appearances += 1;
                    q.appearances += 1;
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
        // `3_1#-3_1` is how identification names the square knot (amphichiral, so no overall
        // sign): it was counted as "undetermined" (fig6 at numerics-3: 46 samples).
        let mut s = KnotSeries::new();
        let sequence = [
            "+3_1#+3_1",
            "+3_1#-3_1",
            "3_1#-3_1",
            "3_1#-3_1",
            "0_1",
            "3_1#-3_1",
            "-3_1#-3_1",
            "8_20",
            "4_1",
            "0_1",
        ];
        for (t, k) in sequence.iter().enumerate() {
            s.push(t as f64, &name(k), None);
        }
        let (rows, q) = classify(&[&s]);
        assert_eq!(
            (q.samples, q.named_8_20, q.granny, q.square, q.other),
            (7, 1, 2, 4, 0)
        );
        // Appearances: +3_1#-3_1 and 3_1#-3_1 are written differently, so they count apart.
        assert_eq!(
            (
                q.appearances,
                q.named_8_20_appearances,
                q.granny_appearances,
                q.square_appearances
            ),
            (6, 1, 2, 3)
        );
        assert_eq!(rows.len(), 6, "{rows:?}");
    }
}
