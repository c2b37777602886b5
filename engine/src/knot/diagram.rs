//! Knot diagrams as signed Gauss codes, Reidemeister I/II simplification and PD codes.

use super::budget::Meter;
use std::collections::HashMap;

/// Above this many crossings [`Diagram::simplify`] first removes every disjoint move found in
/// one scan per pass; below it, one move per scan as it always has (so the diagrams of the
/// chains a fiber makes are unchanged).
const BATCH_ABOVE: usize = 2000;

/// A knot diagram: the crossings met along the curve (`(crossing, is_over)`, each crossing twice)
/// and each crossing's sign (+1 right-handed, −1 left-handed).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagram {
    /// `(crossing, passes over?)` in order along the knot; every crossing appears twice.
    pub seq: Vec<(u32, bool)>,
    /// Sign of each crossing, indexed by crossing.
    pub sign: Vec<i8>,
}

impl Diagram {
    /// Number of crossings.
    pub fn crossings(&self) -> usize {
        self.sign.len()
    }

    /// Sum of the crossing signs.
    pub fn writhe(&self) -> i32 {
        self.sign.iter().map(|&s| s as i32).sum()
    }

    /// Removes crossings by Reidemeister I (a crossing met twice in a row) and II (two crossings
    /// joined by one edge where both are over and by another where both are under: the bigon they
    /// bound is a face, since nothing can cross its edges) until neither applies.
    pub fn simplify(&mut self) {
        self.simplify_within(&Meter::unlimited());
    }

    /// [`simplify`](Self::simplify), stopping when the meter's clock runs out (every move is
    /// an isotopy, so the diagram is the same knot wherever it stops).
    pub(crate) fn simplify_within(&mut self, meter: &Meter) {
        while self.sign.len() > BATCH_ABOVE {
            let before = self.sign.len();
            if meter.check().is_err() || !self.batch_pass() {
                break;
            }
            // A pass that removes under 1 % leaves a diagram that further passes barely change.
            if (before - self.sign.len()) * 100 < before {
                break;
            }
        }
        if self.sign.len() > BATCH_ABOVE {
            return;
        }
        loop {
            if meter.check().is_err() {
                return;
            }
            let l = self.seq.len();
            if l == 0 {
                return;
            }
            if let Some(i) = (0..l).find(|&i| self.seq[i].0 == self.seq[(i + 1) % l].0) {
                let id = self.seq[i].0;
                self.remove(&[id]);
                continue;
            }
            let mut seen: HashMap<(u32, u32), bool> = HashMap::new();
            let mut found = None;
            for i in 0..l {
                let (x, ox) = self.seq[i];
                let (y, oy) = self.seq[(i + 1) % l];
                if ox != oy {
                    continue;
                }
                let key = (x.min(y), x.max(y));
                match seen.get(&key) {
                    Some(&o) if o != ox => {
                        if self.sign[x as usize] == -self.sign[y as usize] {
                            found = Some((x, y));
                            break;
                        }
                    }
                    Some(_) => {}
                    None => {
                        seen.insert(key, ox);
                    }
                }
            }
            match found {
                Some((x, y)) => self.remove(&[x, y]),
                None => return,
            }
        }
    }

    /// One scan collecting every Reidemeister I move and every R II move whose crossings no
    /// other chosen move uses, all removed at once. Disjoint moves stay valid together: each
    /// bounds a face with no crossing on its edges, and removing other crossings keeps it so.
    /// Returns whether anything was removed.
    fn batch_pass(&mut self) -> bool {
        let l = self.seq.len();
        let mut used = vec![false; self.sign.len()];
        let mut ids = Vec::new();
        for i in 0..l {
            let x = self.seq[i].0;
            if x == self.seq[(i + 1) % l].0 && !used[x as usize] {
                used[x as usize] = true;
                ids.push(x);
            }
        }
        // Same-layer neighbours seen so far, filed under the smaller crossing: each crossing
        // is met twice, so it heads at most four such pairs.
        let mut seen: Vec<[(u32, bool); 4]> = vec![[(u32::MAX, false); 4]; self.sign.len()];
        for i in 0..l {
            let (x, ox) = self.seq[i];
            let (y, oy) = self.seq[(i + 1) % l];
            if ox != oy || x == y {
                continue;
            }
            let (lo, hi) = (x.min(y), x.max(y));
            let slots = &mut seen[lo as usize];
            match slots.iter().find(|s| s.0 == hi) {
                Some(&(_, o)) if o != ox => {
                    let (xi, yi) = (x as usize, y as usize);
                    if self.sign[xi] == -self.sign[yi] && !used[xi] && !used[yi] {
                        used[xi] = true;
                        used[yi] = true;
                        ids.extend([x, y]);
                    }
                }
                Some(_) => {}
                None => {
                    if let Some(free) = slots.iter_mut().find(|s| s.0 == u32::MAX) {
                        *free = (hi, ox);
                    }
                }
            }
        }
        if ids.is_empty() {
            return false;
        }
        self.remove(&ids);
        true
    }

    fn remove(&mut self, ids: &[u32]) {
        let n = self.sign.len();
        let mut gone = vec![false; n];
        for &k in ids {
            gone[k as usize] = true;
        }
        let mut new_id = vec![u32::MAX; n];
        let mut sign = Vec::with_capacity(n);
        for (k, &s) in self.sign.iter().enumerate() {
            if !gone[k] {
                new_id[k] = sign.len() as u32;
                sign.push(s);
            }
        }
        self.seq = self
            .seq
            .iter()
            .filter(|(c, _)| new_id[*c as usize] != u32::MAX)
            .map(|&(c, o)| (new_id[c as usize], o))
            .collect();
        self.sign = sign;
    }

    /// The diagram of the closure of a braid word (generator σ_i as `i`, its inverse as `-i`,
    /// KnotInfo's notation), one crossing per letter: σ_i is a positive crossing where the
    /// strand at position i passes over the strand at i+1. `None` for an empty word or a
    /// closure of several components.
    ///
    /// ```
    /// use engine::knot::{diagram_signature, Diagram};
    /// let trefoil = Diagram::from_braid(&[1, 1, 1]).unwrap();
    /// assert_eq!((trefoil.crossings(), trefoil.writhe()), (3, 3));
    /// assert_eq!(diagram_signature(&trefoil), Some(-2)); // KnotInfo's "+" trefoil
    /// assert!(Diagram::from_braid(&[1, 1]).is_none()); // the Hopf link
    /// ```
    pub fn from_braid(word: &[i32]) -> Option<Self> {
        if word.is_empty() || word.contains(&0) {
            return None;
        }
        let strands = word.iter().map(|g| g.unsigned_abs()).max()? as usize + 1;
        let mut seq = Vec::with_capacity(2 * word.len());
        let mut pos = 0usize;
        for _lap in 0..strands {
            for (k, &g) in word.iter().enumerate() {
                let i = g.unsigned_abs() as usize - 1;
                if pos == i || pos == i + 1 {
                    // The strand moving from i to i+1 is the over strand of σ_i.
                    seq.push((k as u32, (pos == i) == (g > 0)));
                    pos = if pos == i { i + 1 } else { i };
                }
            }
            if pos == 0 {
                break;
            }
        }
        (pos == 0 && seq.len() == 2 * word.len()).then(|| Self {
            seq,
            sign: word.iter().map(|&g| g.signum() as i8).collect(),
        })
    }

    /// For each crossing: `[position where it is passed under, position where passed over]`.
    pub fn positions(&self) -> Vec<[usize; 2]> {
        let mut pos = vec![[0usize; 2]; self.sign.len()];
        for (p, &(c, over)) in self.seq.iter().enumerate() {
            pos[c as usize][over as usize] = p;
        }
        pos
    }

    /// Planar-diagram code: edge `p` runs from position `p` to `p+1`; crossing
    /// `[a, b, c, d]` lists its edges counter-clockwise starting from the incoming under-edge.
    pub fn pd(&self) -> Vec<[u32; 4]> {
        let l = self.seq.len();
        self.positions()
            .iter()
            .zip(&self.sign)
            .map(|(&[pu, po], &s)| {
                let in_u = ((pu + l - 1) % l) as u32;
                let out_u = pu as u32;
                let in_o = ((po + l - 1) % l) as u32;
                let out_o = po as u32;
                if s > 0 {
                    [in_u, out_o, out_u, in_o]
                } else {
                    [in_u, in_o, out_u, out_o]
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reidemeister_moves_remove_kinks_and_bigons() {
        // A kink (crossing 0) then a bigon (1 over 2 over, later 2 under 1 under) on an unknot.
        let mut d = Diagram {
            seq: vec![
                (0, true),
                (0, false),
                (1, true),
                (2, true),
                (2, false),
                (1, false),
            ],
            sign: vec![1, 1, -1],
        };
        d.simplify();
        assert_eq!(d.crossings(), 0);
        // The trefoil's alternating code is irreducible.
        let mut t = Diagram {
            seq: vec![
                (0, true),
                (1, false),
                (2, true),
                (0, false),
                (1, true),
                (2, false),
            ],
            sign: vec![1, 1, 1],
        };
        t.simplify();
        assert_eq!(t.crossings(), 3);
        assert_eq!(t.writhe(), 3);
    }
}
