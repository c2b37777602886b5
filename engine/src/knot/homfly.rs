//! The HOMFLY-PT polynomial, used to break ties left by Alexander, Jones and the signature.
//! Convention (KnotInfo's): v⁻¹ P(L₊) − v P(L₋) = z P(L₀), P(unknot) = 1.
//!
//! Skein recursion towards descending diagrams: walk the components from fixed base points;
//! the first crossing met from below is switched (P₊ = v² P₋ + v z P₀, P₋ = v⁻² P₊ − v⁻¹ z P₀)
//! and its oriented smoothing recursed on; a descending diagram of c components is the unlink,
//! P = ((v⁻¹ − v)/z)^(c−1). Kinks are removed at every step (P is an invariant). Exponential in
//! the worst case, hence a work budget; it only runs when the other invariants tie.

use super::diagram::Diagram;
use super::poly::{Poly, Poly2};
use std::collections::BTreeMap;

/// HOMFLY-PT polynomial in KnotInfo's convention: a polynomial in v whose coefficients are
/// polynomials in z.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Homfly(pub Poly2);

/// `c · v^dv z^dz · p`; `None` on overflow.
fn scaled(p: &Poly2, dv: i32, dz: i32, c: i128) -> Option<Poly2> {
    let mut out = Poly2::zero();
    for (v, zp) in p.terms() {
        let term = zp.shifted(dz).checked_scale(&c)?;
        out.checked_add_shifted(&Poly2::monomial(0, term), v + dv)?;
    }
    Some(out)
}

impl Homfly {
    /// The unknot's polynomial, 1.
    pub fn one() -> Self {
        Self(Poly2::one())
    }
    /// Mirror image: v → −1/v.
    pub fn mirror(&self) -> Self {
        let flipped = self.0.map_coeffs(|v, zp| {
            if v.rem_euclid(2) == 0 {
                zp.clone()
            } else {
                -zp
            }
        });
        Self(flipped.mirror())
    }
    /// Non-zero terms as (v exponent, z exponent, coefficient), v then z ascending.
    pub fn terms(&self) -> Vec<(i32, i32, i128)> {
        self.0
            .terms()
            .flat_map(|(v, zp)| zp.terms().map(move |(z, &c)| (v, z, c)))
            .collect()
    }
    /// Parses KnotInfo's vector `[kmin,kmax,[jmin,jmax,c...],...]` (powers z^(2k), v^(2j)).
    pub fn from_knotinfo_vector(text: &str) -> Option<Self> {
        let inner = text.strip_prefix('[')?.strip_suffix(']')?;
        let (head, rest) = inner.split_once(",[")?;
        let kmin: i32 = head.split(',').next()?.parse().ok()?;
        let mut p = Poly2::zero();
        for (k, block) in format!("[{rest}").split("],").enumerate() {
            let nums: Vec<i128> = block
                .trim_matches(|c| c == '[' || c == ']')
                .split(',')
                .map(|x| x.parse().ok())
                .collect::<Option<_>>()?;
            let jmin = i32::try_from(*nums.first()?).ok()?;
            let z = 2 * (kmin + k as i32);
            for (j, &c) in nums.get(2..)?.iter().enumerate() {
                let term = Poly2::monomial(0, Poly::monomial(z, c));
                p.checked_add_shifted(&term, 2 * (jmin + j as i32))?;
            }
        }
        Some(Self(p))
    }
}

impl std::ops::Mul for &Homfly {
    type Output = Homfly;
    /// HOMFLY-PT of the connected sum.
    fn mul(self, o: &Homfly) -> Homfly {
        Homfly(&self.0 * &o.0)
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

fn unlink(components: i32) -> Option<Poly2> {
    // ((v^-1 - v)/z)^(c-1)
    let mu = Poly2::new(
        -1,
        vec![Poly::monomial(-1, 1), Poly::zero(), Poly::monomial(-1, -1)],
    );
    let mut p = Poly2::one();
    for _ in 1..components {
        p = p.checked_mul(&mu)?;
    }
    Some(p)
}

fn homfly_rec(mut xs: Vec<Crossing>, free_loops: i32, budget: &mut Budget) -> Option<Poly2> {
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
        return unlink(components + free_loops);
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
    if x.positive {
        scaled(&p_switched, 2, 0, 1)?.checked_add(&scaled(&p_smoothed, 1, 1, 1)?)
    } else {
        scaled(&p_switched, -2, 0, 1)?.checked_add(&scaled(&p_smoothed, -1, 1, -1)?)
    }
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
        return Some(Homfly::one());
    }
    homfly_rec(xs, 0, &mut Budget(budget)).map(Homfly)
}
