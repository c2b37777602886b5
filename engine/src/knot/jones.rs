//! The Jones polynomial from the Kauffman bracket, contracted crossing by crossing.
//!
//! The diagram is absorbed one crossing at a time into a tangle; the tangle's state is a map from
//! the way its boundary edges are paired (a planar matching) to a Laurent polynomial in A. The
//! next crossing is the one sharing most edges with the boundary, which keeps the boundary short,
//! so the cost grows with the number of matchings of the boundary instead of 2^crossings.

use super::poly::Laurent;
use std::collections::HashMap;

/// Laurent polynomial in A with i128 coefficients (intermediate tangle values can exceed i64
/// long before the bracket does); arithmetic is overflow-checked.
#[derive(Clone, Debug, Default)]
struct Lp {
    low: i32,
    c: Vec<i128>,
}

impl Lp {
    fn one() -> Self {
        Self { low: 0, c: vec![1] }
    }
    fn mul(&self, o: &Self) -> Option<Self> {
        if self.c.is_empty() || o.c.is_empty() {
            return Some(Self::default());
        }
        let mut c = vec![0i128; self.c.len() + o.c.len() - 1];
        for (i, &a) in self.c.iter().enumerate() {
            if a == 0 {
                continue;
            }
            for (j, &b) in o.c.iter().enumerate() {
                c[i + j] = c[i + j].checked_add(a.checked_mul(b)?)?;
            }
        }
        Some(Self {
            low: self.low + o.low,
            c,
        })
    }
    /// self += other · A^shift.
    fn add_shifted(&mut self, o: &Self, shift: i32) -> Option<()> {
        if o.c.is_empty() {
            return Some(());
        }
        let olow = o.low + shift;
        if self.c.is_empty() {
            self.low = olow;
            self.c = o.c.clone();
            return Some(());
        }
        if olow < self.low {
            let pad = (self.low - olow) as usize;
            self.c.splice(0..0, std::iter::repeat_n(0, pad));
            self.low = olow;
        }
        let off = (olow - self.low) as usize;
        if self.c.len() < off + o.c.len() {
            self.c.resize(off + o.c.len(), 0);
        }
        for (k, &v) in o.c.iter().enumerate() {
            self.c[off + k] = self.c[off + k].checked_add(v)?;
        }
        Some(())
    }
    fn is_zero(&self) -> bool {
        self.c.iter().all(|&v| v == 0)
    }
    fn to_laurent(&self) -> Option<Laurent> {
        let c: Option<Vec<i64>> = self.c.iter().map(|&v| i64::try_from(v).ok()).collect();
        Some(Laurent::new(self.low, c?))
    }
}

/// Kauffman bracket `<D>` (in A, normalised so that the circle is 1) of a PD code.
fn bracket(pd: &[[u32; 4]]) -> Option<Laurent> {
    let loop_value = Lp {
        low: -2,
        c: vec![-1, 0, 0, 0, -1],
    }; // d = -A^2 - A^-2
    let mut loop_powers = vec![Lp::one()];
    let mut boundary: Vec<u32> = Vec::new();
    let mut states: HashMap<Vec<u8>, Lp> = HashMap::new();
    states.insert(Vec::new(), Lp::one());
    let mut done = vec![false; pd.len()];
    for _ in 0..pd.len() {
        // Greedy order: most edges shared with the current boundary.
        let next = (0..pd.len())
            .filter(|&k| !done[k])
            .max_by_key(|&k| {
                (
                    pd[k].iter().filter(|e| boundary.contains(e)).count(),
                    usize::MAX - k,
                )
            })
            .unwrap();
        done[next] = true;
        let x = pd[next];
        let nb = boundary.len();
        // Nodes: 0..nb the old boundary, nb..nb+4 the crossing's slots.
        let mut glue = vec![usize::MAX; nb + 4];
        for (s, e) in x.iter().enumerate() {
            if let Some(i) = boundary.iter().position(|b| b == e) {
                glue[i] = nb + s;
                glue[nb + s] = i;
            }
        }
        let mut new_boundary: Vec<(u32, usize)> = Vec::new();
        for (i, &g) in glue.iter().enumerate() {
            if g == usize::MAX {
                let label = if i < nb { boundary[i] } else { x[i - nb] };
                new_boundary.push((label, i));
            }
        }
        new_boundary.sort_unstable();
        let mut slot_of_node = vec![usize::MAX; nb + 4];
        for (k, &(_, node)) in new_boundary.iter().enumerate() {
            slot_of_node[node] = k;
        }
        // A-smoothing joins (a,b),(c,d); the A^-1 smoothing joins (a,d),(b,c).
        let smoothings: [([usize; 4], i32); 2] = [([1, 0, 3, 2], 1), ([3, 2, 1, 0], -1)];
        let mut new_states: HashMap<Vec<u8>, Lp> = HashMap::with_capacity(states.len() * 2);
        let mut link = vec![0usize; nb + 4];
        let mut seen = vec![false; nb + 4];
        for (key, poly) in &states {
            for (partner, a_exp) in &smoothings {
                for i in 0..nb {
                    link[i] = key[i] as usize;
                }
                for s in 0..4 {
                    link[nb + s] = nb + partner[s];
                }
                seen.iter_mut().for_each(|v| *v = false);
                let mut new_key = vec![0u8; new_boundary.len()];
                for &(_, start) in &new_boundary {
                    if seen[start] {
                        continue;
                    }
                    let mut cur = start;
                    seen[cur] = true;
                    loop {
                        let nxt = link[cur];
                        seen[nxt] = true;
                        if glue[nxt] == usize::MAX {
                            new_key[slot_of_node[start]] = slot_of_node[nxt] as u8;
                            new_key[slot_of_node[nxt]] = slot_of_node[start] as u8;
                            break;
                        }
                        cur = glue[nxt];
                        seen[cur] = true;
                    }
                }
                let mut loops = 0usize;
                for start in 0..nb + 4 {
                    if seen[start] || glue[start] == usize::MAX {
                        continue;
                    }
                    loops += 1;
                    let mut cur = start;
                    while !seen[cur] {
                        seen[cur] = true;
                        let nxt = link[cur];
                        seen[nxt] = true;
                        cur = glue[nxt];
                    }
                }
                while loop_powers.len() <= loops {
                    let p = loop_powers.last().unwrap().mul(&loop_value)?;
                    loop_powers.push(p);
                }
                let term = poly.mul(&loop_powers[loops])?;
                new_states
                    .entry(new_key)
                    .or_default()
                    .add_shifted(&term, *a_exp)?;
            }
        }
        new_states.retain(|_, p| !p.is_zero());
        states = new_states;
        boundary = new_boundary.iter().map(|&(l, _)| l).collect();
    }
    let total = states
        .remove(&Vec::new())
        .unwrap_or_default()
        .to_laurent()?;
    // Every state of the closed diagram counted all its loops: divide one d back out.
    total.div_exact(&Laurent::new(-2, vec![-1, 0, 0, 0, -1]))
}

/// Jones polynomial in t from a PD code and the diagram's writhe: V = (−A³)^(−w) <D>, t = A^(−4).
pub(crate) fn jones(pd: &[[u32; 4]], writhe: i32) -> Option<Laurent> {
    if pd.is_empty() {
        return Some(Laurent::one());
    }
    let b = bracket(pd)?;
    let sign = if writhe.rem_euclid(2) == 0 { 1 } else { -1 };
    let mut v = Laurent::zero();
    v.add_scaled(&b, -3 * writhe, sign);
    v.rescale_exponents(-1, 4)
}
