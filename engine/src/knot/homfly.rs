//! The HOMFLY-PT polynomial, used to break ties left by Alexander, Jones and the signature.
//! Convention (KnotInfo's): v⁻¹ P(L₊) − v P(L₋) = z P(L₀), P(unknot) = 1.
//!
//! Skein recursion towards descending diagrams: walk the components from fixed base points;
//! the first crossing met from below is switched (P₊ = v² P₋ + v z P₀, P₋ = v⁻² P₊ − v⁻¹ z P₀)
//! and its oriented smoothing recursed on; a descending diagram of c components is the unlink,
//! P = ((v⁻¹ − v)/z)^(c−1). Kinks are removed at every step (P is an invariant). Exponential in
//! the worst case, hence a work budget; it only runs when the other invariants tie.

use super::diagram::Diagram;
use std::collections::BTreeMap;

/// Sparse polynomial in v and z: (v exponent, z exponent) → coefficient.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Homfly(pub BTreeMap<(i32, i32), i64>);

type Poly = BTreeMap<(i32, i32), i128>;

fn add_term(p: &mut Poly, key: (i32, i32), c: i128) {
    let e = p.entry(key).or_insert(0);
    *e += c;
    if *e == 0 {
        p.remove(&key);
    }
}

fn mul(a: &Poly, b: &Poly) -> Option<Poly> {
    let mut out = Poly::new();
    for (&(va, za), &ca) in a {
        for (&(vb, zb), &cb) in b {
            add_term(&mut out, (va + vb, za + zb), ca.checked_mul(cb)?);
        }
    }
    Some(out)
}

fn scaled(p: &Poly, dv: i32, dz: i32, c: i128) -> Poly {
    p.iter()
        .map(|(&(v, z), &x)| ((v + dv, z + dz), x * c))
        .collect()
}

fn sum(a: Poly, b: Poly) -> Poly {
    let mut out = a;
    for (k, c) in b {
        add_term(&mut out, k, c);
    }
    out
}

impl Homfly {
    /// Mirror image: v → −1/v.
    pub fn mirror(&self) -> Self {
        Self(
            self.0
                .iter()
                .map(|(&(v, z), &c)| ((-v, z), if v.rem_euclid(2) == 0 { c } else { -c }))
                .collect(),
        )
    }
    pub fn mul(&self, o: &Self) -> Self {
        let a: Poly = self.0.iter().map(|(&k, &c)| (k, c as i128)).collect();
        let b: Poly = o.0.iter().map(|(&k, &c)| (k, c as i128)).collect();
        let p = mul(&a, &b).expect("table products are small");
        Self(p.into_iter().map(|(k, c)| (k, c as i64)).collect())
    }
    /// Parses KnotInfo's vector `[kmin,kmax,[jmin,jmax,c...],...]` (powers z^(2k), v^(2j)).
    pub fn from_knotinfo_vector(text: &str) -> Option<Self> {
        let inner = text.strip_prefix('[')?.strip_suffix(']')?;
        let (head, rest) = inner.split_once(",[")?;
        let kmin: i32 = head.split(',').next()?.parse().ok()?;
        let mut map = BTreeMap::new();
        for (k, block) in format!("[{rest}").split("],").enumerate() {
            let nums: Vec<i64> = block
                .trim_matches(|c| c == '[' || c == ']')
                .split(',')
                .map(|x| x.parse().ok())
                .collect::<Option<_>>()?;
            let jmin = nums[0] as i32;
            for (j, &c) in nums[2..].iter().enumerate() {
                if c != 0 {
                    map.insert((2 * (jmin + j as i32), 2 * (kmin + k as i32)), c);
                }
            }
        }
        Some(Self(map))
    }
}

#[derive(Clone)]
struct Crossing {
    in_u: u32,
    out_u: u32,
    in_o: u32,
    out_o: u32,
    positive: bool,
}

struct Budget(usize);

fn relabel(xs: &mut [Crossing], from: u32, to: u32) {
    for x in xs.iter_mut() {
        for e in [&mut x.in_u, &mut x.out_u, &mut x.in_o, &mut x.out_o] {
            if *e == from {
                *e = to;
            }
        }
    }
}

/// Removes every kink (a strand leaving a crossing straight back into it); returns how many
/// components vanished with them (a one-crossing figure-eight curl is an unknotted component).
fn remove_kinks(xs: &mut Vec<Crossing>) -> i32 {
    let mut vanished = 0;
    while let Some(k) = xs
        .iter()
        .position(|x| x.out_u == x.in_o || x.out_o == x.in_u)
    {
        let x = xs.swap_remove(k);
        if x.out_u == x.in_o && x.out_o == x.in_u {
            vanished += 1;
        } else if x.out_u == x.in_o {
            // in_u → x → out_u = in_o → x → out_o
            relabel(xs, x.out_o, x.in_u);
        } else {
            relabel(xs, x.out_u, x.in_o);
        }
    }
    vanished
}

fn unlink(components: i32) -> Poly {
    // ((v^-1 - v)/z)^(c-1)
    let mut p = Poly::new();
    p.insert((0, 0), 1);
    let mu: Poly = [((-1, -1), 1i128), ((1, -1), -1)].into_iter().collect();
    for _ in 1..components {
        p = mul(&p, &mu).unwrap();
    }
    p
}

fn homfly_rec(mut xs: Vec<Crossing>, free_loops: i32, budget: &mut Budget) -> Option<Poly> {
    if budget.0 == 0 {
        return None;
    }
    budget.0 -= 1;
    let free_loops = free_loops + remove_kinks(&mut xs);
    // Head of each edge: (crossing, entered from below?).
    let mut head: BTreeMap<u32, (usize, bool)> = BTreeMap::new();
    for (k, x) in xs.iter().enumerate() {
        head.insert(x.in_u, (k, true));
        head.insert(x.in_o, (k, false));
    }
    let mut met = vec![false; xs.len()];
    let mut edge_done: BTreeMap<u32, bool> = head.keys().map(|&e| (e, false)).collect();
    let mut components = 0;
    let mut bad = None;
    'walk: for &start in head.keys() {
        if edge_done[&start] {
            continue;
        }
        components += 1;
        let mut e = start;
        loop {
            edge_done.insert(e, true);
            let (k, under) = head[&e];
            if !met[k] {
                met[k] = true;
                if under {
                    bad = Some(k);
                    break 'walk;
                }
            }
            e = if under { xs[k].out_u } else { xs[k].out_o };
            if e == start {
                break;
            }
        }
    }
    let Some(k) = bad else {
        return Some(unlink(components + free_loops));
    };
    let x = xs[k].clone();
    let mut switched = xs.clone();
    switched[k] = Crossing {
        in_u: x.in_o,
        out_u: x.out_o,
        in_o: x.in_u,
        out_o: x.out_u,
        positive: !x.positive,
    };
    // Oriented smoothing: in_u continues as out_o, in_o as out_u.
    let mut smoothed = xs;
    smoothed.swap_remove(k);
    let mut loops = free_loops;
    if x.in_u == x.out_o {
        loops += 1;
    } else {
        relabel(&mut smoothed, x.out_o, x.in_u);
    }
    let (in_o, out_u) = (
        if x.in_o == x.out_o { x.in_u } else { x.in_o },
        if x.out_u == x.out_o { x.in_u } else { x.out_u },
    );
    if in_o == out_u {
        loops += 1;
    } else {
        relabel(&mut smoothed, out_u, in_o);
    }
    let p_switched = homfly_rec(switched, free_loops, budget)?;
    let p_smoothed = homfly_rec(smoothed, loops, budget)?;
    Some(if x.positive {
        sum(scaled(&p_switched, 2, 0, 1), scaled(&p_smoothed, 1, 1, 1))
    } else {
        sum(
            scaled(&p_switched, -2, 0, 1),
            scaled(&p_smoothed, -1, 1, -1),
        )
    })
}

/// HOMFLY-PT polynomial of a knot diagram; `None` beyond `budget` recursion steps or on
/// overflow.
pub(crate) fn homfly(d: &Diagram, budget: usize) -> Option<Homfly> {
    let l = d.seq.len() as u32;
    let xs: Vec<Crossing> = d
        .positions()
        .iter()
        .zip(&d.sign)
        .map(|(&[pu, po], &s)| Crossing {
            in_u: (pu as u32 + l - 1) % l,
            out_u: pu as u32,
            in_o: (po as u32 + l - 1) % l,
            out_o: po as u32,
            positive: s > 0,
        })
        .collect();
    if xs.is_empty() {
        return Some(Homfly([((0, 0), 1)].into_iter().collect()));
    }
    let p = homfly_rec(xs, 0, &mut Budget(budget))?;
    let out: Option<BTreeMap<(i32, i32), i64>> = p
        .into_iter()
        .map(|(k, c)| i64::try_from(c).ok().map(|c| (k, c)))
        .collect();
    Some(Homfly(out?))
}
