//! The Jones polynomial from the Kauffman bracket, contracted crossing by crossing.
//!
//! The diagram is absorbed one crossing at a time into a tangle; the tangle's state is a map from
//! the way its boundary edges are paired (a planar matching) to a Laurent polynomial in A. The
//! next crossing is the one sharing most edges with the boundary, which keeps the boundary short,
//! so the cost grows with the number of matchings of the boundary instead of 2^crossings.

use super::budget::{Exceeded, LimitReason, Meter};
use super::poly::Poly;
use std::collections::HashMap;

/// Bytes one tangle state holds besides its key and coefficients (the map slot, two vector
/// headers, allocator rounding).
const STATE_OVERHEAD: usize = 96;

/// Why the bracket stopped: an i128 overflow, or the meter.
pub(crate) enum Stop {
    Overflow,
    Limit(Exceeded),
}

impl From<Exceeded> for Stop {
    fn from(e: Exceeded) -> Self {
        Stop::Limit(e)
    }
}

/// Largest boundary the greedy order meets, found without any state (a dry run, O(n²)).
pub(crate) fn max_boundary(pd: &[[u32; 4]]) -> usize {
    let mut boundary: Vec<u32> = Vec::new();
    let mut done = vec![false; pd.len()];
    let mut widest = 0;
    for _ in 0..pd.len() {
        let next = next_crossing(pd, &done, &boundary);
        done[next] = true;
        for &e in &pd[next] {
            match boundary.iter().position(|&b| b == e) {
                Some(i) => {
                    boundary.swap_remove(i);
                }
                None => boundary.push(e),
            }
        }
        widest = widest.max(boundary.len());
    }
    widest
}

/// Greedy order: the crossing with most edges shared with the current boundary.
fn next_crossing(pd: &[[u32; 4]], done: &[bool], boundary: &[u32]) -> usize {
    (0..pd.len())
        .filter(|&k| !done[k])
        .max_by_key(|&k| {
            (
                pd[k].iter().filter(|e| boundary.contains(e)).count(),
                usize::MAX - k,
            )
        })
        .unwrap()
}

/// Kauffman bracket `<D>` (in A, normalised so that the circle is 1) of a PD code; stops when
/// the states would take more memory than the meter allows, or its clock runs out.
/// Long because it is one state-sum loop whose memory meter and clock are checked inside it.
fn bracket(pd: &[[u32; 4]], meter: &Meter) -> Result<Poly, Stop> {
    // d = −A² − A⁻²; intermediate tangle values can exceed i64 long before the bracket does.
    let loop_value = Poly::new(-2, vec![-1, 0, 0, 0, -1]);
    let mut loop_powers = vec![Poly::one()];
    let mut boundary: Vec<u32> = Vec::new();
    let mut states: HashMap<Vec<u8>, Poly> = HashMap::new();
    states.insert(Vec::new(), Poly::one());
    let mut done = vec![false; pd.len()];
    for _ in 0..pd.len() {
        meter.check()?;
        let next = next_crossing(pd, &done, &boundary);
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
        let mut new_states: HashMap<Vec<u8>, Poly> = HashMap::with_capacity(states.len() * 2);
        let mut link = vec![0usize; nb + 4];
        let mut seen = vec![false; nb + 4];
        let memory = meter.budget.memory_bytes();
        let mut bytes = 0usize;
        for (count, (key, poly)) in states.iter().enumerate() {
            if count % 256 == 255 {
                meter.check()?;
            }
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
                    let p = loop_powers
                        .last()
                        .unwrap()
                        .checked_mul(&loop_value)
                        .ok_or(Stop::Overflow)?;
                    loop_powers.push(p);
                }
                let term = poly
                    .checked_mul(&loop_powers[loops])
                    .ok_or(Stop::Overflow)?;
                let key_len = new_key.len();
                let slot = new_states.entry(new_key).or_insert_with(|| {
                    bytes += STATE_OVERHEAD + key_len + 16 * (term.coeffs().len() + 1);
                    Poly::zero()
                });
                slot.checked_add_shifted(&term, *a_exp)
                    .ok_or(Stop::Overflow)?;
                if bytes as f64 > memory {
                    return Err(Stop::Limit(Exceeded(LimitReason::Memory)));
                }
            }
        }
        new_states.retain(|_, p| !p.is_zero());
        states = new_states;
        boundary = new_boundary.iter().map(|&(l, _)| l).collect();
    }
    let total = states.remove(&Vec::new()).unwrap_or_default();
    // Every state of the closed diagram counted all its loops: divide one d back out.
    total.div_exact(&loop_value).ok_or(Stop::Overflow)
}

/// Jones polynomial in t from a PD code and the diagram's writhe: V = (−A³)^(−w) <D>, t = A^(−4).
pub(crate) fn jones(pd: &[[u32; 4]], writhe: i32) -> Option<Poly> {
    jones_metered(pd, writhe, &Meter::unlimited()).ok()
}

/// [`jones`] within a meter's limits.
pub(crate) fn jones_metered(pd: &[[u32; 4]], writhe: i32, meter: &Meter) -> Result<Poly, Stop> {
    if pd.is_empty() {
        return Ok(Poly::one());
    }
    let b = bracket(pd, meter)?.shifted(-3 * writhe);
    let v = if writhe.rem_euclid(2) == 0 {
        b
    } else {
        b.checked_neg().ok_or(Stop::Overflow)?
    };
    v.rescale_exponents(-1, 4).ok_or(Stop::Overflow)
}
