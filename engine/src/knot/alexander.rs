//! The Alexander polynomial: determinant of a minor of the Alexander matrix, computed exactly.
//! Up to 61 crossings: evaluated at t = 1..n modulo 2^61−1 (and 2^31−1, 2147483629 when
//! needed), interpolated and recombined (CRT, Garner); every coefficient is at most 4^(n−1) in size
//! (Hadamard: each row's coefficients sum to at most 4 in absolute value), below half the
//! modulus, so the result is exact. Larger diagrams: as many primes near 2^62 as the same bound
//! needs, with Chinese remaindering into big integers (`modular.rs`), within the budget's
//! estimate (issue 26; the Bareiss elimination over Z[t] it replaces overflowed i128 past about
//! 100 crossings after tens of seconds).

use super::budget::{Exceeded, Meter};
use super::diagram::Diagram;
use super::modular;
use super::poly::Poly;

/// Rows of the Alexander matrix: one per crossing, one column per arc; entry `[c0, c1]` is
/// `c0 + c1 t`. Fox derivatives of the Wirtinger relation at the crossing.
pub(crate) fn alexander_matrix(d: &Diagram) -> Vec<Vec<[i64; 2]>> {
    let n = d.crossings();
    let l = d.seq.len();
    // Arc of edge p (edge p leaves position p); a new arc starts at each under-passage.
    let mut arc = vec![0usize; l];
    let mut cur = 0usize;
    for (a, &(_, over)) in arc.iter_mut().zip(&d.seq) {
        if !over {
            cur += 1;
        }
        *a = if cur == 0 { n - 1 } else { cur - 1 };
    }
    let mut m = vec![vec![[0i64; 2]; n]; n];
    for (x, &[pu, po]) in d.positions().iter().enumerate() {
        let over = arc[po];
        let in_u = arc[(pu + l - 1) % l];
        let out_u = arc[pu];
        let row = &mut m[x];
        row[over][0] += 1;
        row[over][1] -= 1;
        if d.sign[x] > 0 {
            row[in_u][1] += 1;
            row[out_u][0] -= 1;
        } else {
            row[in_u][0] -= 1;
            row[out_u][1] += 1;
        }
    }
    m
}

/// Determinant over Z[t] by Bareiss elimination; `None` on i128 overflow (the reference the
/// modular routes are tested against).
#[cfg(test)]
fn det_poly(mut m: Vec<Vec<Poly>>) -> Option<Poly> {
    let n = m.len();
    if n == 0 {
        return Some(Poly::one());
    }
    let mut prev = Poly::one();
    let mut negate = false;
    for k in 0..n - 1 {
        if m[k][k].is_zero() {
            let Some(r) = (k + 1..n).find(|&r| !m[r][k].is_zero()) else {
                return Some(Poly::zero());
            };
            m.swap(k, r);
            negate = !negate;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = m[i][j]
                    .checked_mul(&m[k][k])?
                    .checked_sub(&m[i][k].checked_mul(&m[k][j])?)?;
                m[i][j] = num.div_exact(&prev)?;
            }
            m[i][k] = Poly::zero();
        }
        prev = m[k][k].clone();
    }
    let d = m[n - 1][n - 1].clone();
    if negate {
        d.checked_neg()
    } else {
        Some(d)
    }
}

/// Integer determinant by Bareiss elimination; `None` on overflow.
fn det_int(mut m: Vec<Vec<i128>>) -> Option<i128> {
    let n = m.len();
    if n == 0 {
        return Some(1);
    }
    let mut prev = 1i128;
    let mut negate = false;
    for k in 0..n - 1 {
        if m[k][k] == 0 {
            match (k + 1..n).find(|&r| m[r][k] != 0) {
                Some(r) => {
                    m.swap(k, r);
                    negate = !negate;
                }
                None => return Some(0),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = m[i][j]
                    .checked_mul(m[k][k])?
                    .checked_sub(m[i][k].checked_mul(m[k][j])?)?;
                m[i][j] = num / prev;
            }
            m[i][k] = 0;
        }
        prev = m[k][k];
    }
    let d = m[n - 1][n - 1];
    Some(if negate { -d } else { d })
}

/// |Δ(−1)|, the knot determinant; a quick test that needs no polynomial arithmetic.
pub(crate) fn determinant(d: &Diagram) -> Option<u64> {
    let m = alexander_matrix(d);
    let n = m.len();
    if n <= 1 {
        return Some(1);
    }
    let minor: Vec<Vec<i128>> = m[..n - 1]
        .iter()
        .map(|row| row[..n - 1].iter().map(|e| (e[0] - e[1]) as i128).collect())
        .collect();
    det_int(minor).and_then(|v| u64::try_from(v.unsigned_abs()).ok())
}

/// Mersenne primes: reduction by shifts, no division.
const P61: u64 = (1 << 61) - 1;
const P31: u64 = (1 << 31) - 1;
/// A third prime (plain reduction) for diagrams of 31–61 crossings.
const Q31: u64 = 2_147_483_629;
/// Up to this many crossings the modular route is exact (see the module doc).
const MODULAR_MAX_CROSSINGS: usize = 61;

#[inline]
fn mulmod(a: u64, b: u64, p: u64) -> u64 {
    if p == P61 {
        let x = a as u128 * b as u128;
        let r = (x as u64 & P61) + (x >> 61) as u64;
        if r >= P61 {
            r - P61
        } else {
            r
        }
    } else if p == Q31 {
        (a * b) % Q31
    } else {
        let x = a * b; // both < 2^31
        let r = (x & P31) + (x >> 31);
        let r = (r & P31) + (r >> 31);
        if r >= P31 {
            r - P31
        } else {
            r
        }
    }
}

#[inline]
fn submod(a: u64, b: u64, p: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + p - b
    }
}

fn powmod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod(r, a, p);
        }
        a = mulmod(a, a, p);
        e >>= 1;
    }
    r
}

fn invmod(a: u64, p: u64) -> u64 {
    powmod(a, p - 2, p)
}

/// Determinant modulo a prime by Gaussian elimination (in place on a flat n×n matrix).
fn det_mod(m: &mut [u64], n: usize, p: u64) -> u64 {
    let mut det = 1u64;
    for k in 0..n {
        let Some(r) = (k..n).find(|&r| m[r * n + k] != 0) else {
            return 0;
        };
        if r != k {
            for j in 0..n {
                m.swap(k * n + j, r * n + j);
            }
            det = submod(0, det, p);
        }
        let pivot = m[k * n + k];
        det = mulmod(det, pivot, p);
        let inv = invmod(pivot, p);
        for i in k + 1..n {
            let a = m[i * n + k];
            if a == 0 {
                continue;
            }
            let f = mulmod(a, inv, p);
            for j in k + 1..n {
                let b = m[k * n + j];
                if b != 0 {
                    m[i * n + j] = submod(m[i * n + j], mulmod(f, b, p), p);
                }
            }
        }
    }
    det
}

/// Coefficients (mod p) of the polynomial of degree < n through (k + 1, ys[k]).
fn interpolate_mod(ys: &[u64], p: u64) -> Vec<u64> {
    let n = ys.len();
    let xs: Vec<u64> = (1..=n as u64).collect();
    let mut c = ys.to_vec();
    for j in 1..n {
        for i in (j..n).rev() {
            let num = submod(c[i], c[i - 1], p);
            c[i] = mulmod(num, invmod(xs[i] - xs[i - j], p), p);
        }
    }
    let mut poly = vec![0u64; n];
    for k in (0..n).rev() {
        // poly = poly * (x - xs[k]) + c[k]
        let mut next = vec![0u64; n];
        for i in 0..n {
            if poly[i] == 0 {
                continue;
            }
            if i + 1 < n {
                next[i + 1] = (next[i + 1] + poly[i]) % p;
            }
            next[i] = submod(next[i], mulmod(poly[i], xs[k], p), p);
        }
        next[0] = (next[0] + c[k]) % p;
        poly = next;
    }
    poly
}

fn det_poly_mod(m: &[Vec<[i64; 2]>], p: u64) -> Vec<u64> {
    let n = m.len(); // degree of the determinant <= n
    let mut flat = vec![0u64; n * n];
    let ys: Vec<u64> = (1..=n as i128 + 1)
        .map(|t| {
            for (i, row) in m.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    flat[i * n + j] =
                        (e[0] as i128 + e[1] as i128 * t).rem_euclid(p as i128) as u64;
                }
            }
            det_mod(&mut flat, n, p)
        })
        .collect();
    interpolate_mod(&ys, p)
}

/// `e[0] + e[1] t`.
#[cfg(test)]
fn linear(e: &[i64; 2]) -> Poly {
    Poly::new(0, vec![e[0] as i128, e[1] as i128])
}

fn symmetric(x: u128, modulus: u128) -> i128 {
    if x > modulus / 2 {
        -((modulus - x) as i128)
    } else {
        x as i128
    }
}

/// det over Z[t] of an n×n matrix of linear polynomials, n <= MODULAR_MAX_CROSSINGS − 1.
fn modular_det_poly(m: &[Vec<[i64; 2]>]) -> Vec<i128> {
    let c61 = det_poly_mod(m, P61);
    // Hadamard: |coefficients| <= 4^n; one prime is enough while 2·4^n < P61.
    if 2 * m.len() + 1 < 61 {
        return c61
            .iter()
            .map(|&x| symmetric(x as u128, P61 as u128))
            .collect();
    }
    let c31 = det_poly_mod(m, P31);
    let inv = invmod(P61 % P31, P31);
    let m2 = P61 as u128 * P31 as u128;
    // Garner: x = a + P61·k (mod P61·P31), then x + m2·j (mod m2·Q31).
    let two: Vec<u128> = c61
        .iter()
        .zip(&c31)
        .map(|(&a, &b)| a as u128 + P61 as u128 * mulmod(submod(b, a % P31, P31), inv, P31) as u128)
        .collect();
    if 2 * m.len() + 1 < 91 {
        return two.iter().map(|&x| symmetric(x, m2)).collect();
    }
    let cq = det_poly_mod(m, Q31);
    let inv2 = invmod((m2 % Q31 as u128) as u64, Q31);
    let m3 = m2 * Q31 as u128;
    two.iter()
        .zip(&cq)
        .map(|(&x, &c)| {
            let j = mulmod(submod(c, (x % Q31 as u128) as u64, Q31), inv2, Q31);
            symmetric(x + m2 * j as u128, m3)
        })
        .collect()
}

/// Alexander polynomial in normal form (lowest degree 0, lowest coefficient positive);
/// `None` if a coefficient does not fit in i128. Exact at any size, at a cost of about n⁴/3
/// modular multiplications per prime (no budget: for tests and tools).
pub(crate) fn alexander(d: &Diagram) -> Option<Poly> {
    alexander_metered(d, &Meter::unlimited()).unwrap_or(None)
}

/// [`alexander`] within a meter: refused up front when its estimated cost or memory exceeds
/// the budget (the same answer on every machine), stopped by the clock otherwise.
pub(crate) fn alexander_metered(d: &Diagram, meter: &Meter) -> Result<Option<Poly>, Exceeded> {
    let n = d.crossings();
    if n <= 1 {
        return Ok(Some(Poly::one()));
    }
    if n <= MODULAR_MAX_CROSSINGS {
        let m = alexander_matrix(d);
        let minor: Vec<Vec<[i64; 2]>> =
            m[..n - 1].iter().map(|row| row[..n - 1].to_vec()).collect();
        let p = Poly::new(0, modular_det_poly(&minor));
        return Ok((!p.is_zero()).then(|| p.alexander_normal()));
    }
    meter.fits(modular::alexander_ops(n), modular::matrix_bytes(n))?;
    let m = alexander_matrix(d);
    let minor: Vec<Vec<[i64; 2]>> = m[..n - 1].iter().map(|row| row[..n - 1].to_vec()).collect();
    let coeffs = modular::alexander_exact(&minor, meter)?;
    let Some(coeffs) = coeffs
        .iter()
        .map(|c| c.to_i128())
        .collect::<Option<Vec<i128>>>()
    else {
        return Ok(None);
    };
    let p = Poly::new(0, coeffs);
    Ok((!p.is_zero()).then(|| p.alexander_normal()))
}

/// |Δ(−1)| exactly, of any size, within a meter (1.3 n bits, one elimination per prime).
pub(crate) fn determinant_metered(d: &Diagram, meter: &Meter) -> Result<modular::BigInt, Exceeded> {
    let n = d.crossings();
    if n <= 1 {
        return Ok(modular::BigInt::from(1));
    }
    // Memory is bounded before anything is allocated; time by the clock, checked once per
    // pivot. A dense count (n³/3 per prime) overstates the elimination of a diagram's sparse
    // matrix by orders of magnitude: 859 crossings took 0.3 s where it predicted over 10.
    meter.fits(0.0, modular::matrix_bytes(n))?;
    let m = alexander_matrix(d);
    let minor: Vec<Vec<[i64; 2]>> = m[..n - 1].iter().map(|row| row[..n - 1].to_vec()).collect();
    modular::determinant_exact(&minor, meter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modular_and_bareiss_determinants_agree() {
        // A 5×5 matrix of linear polynomials with mixed signs.
        let m: Vec<Vec<[i64; 2]>> = (0..5)
            .map(|i| {
                (0..5)
                    .map(|j| {
                        [
                            ((i * 7 + j * 3) % 5) as i64 - 2,
                            ((i + 2 * j) % 3) as i64 - 1,
                        ]
                    })
                    .collect()
            })
            .collect();
        let poly: Vec<Vec<Poly>> = m.iter().map(|r| r.iter().map(linear).collect()).collect();
        assert_eq!(Some(Poly::new(0, modular_det_poly(&m))), det_poly(poly));
        // Large enough to need both primes: the Bareiss route must agree.
        // Alexander-matrix-shaped minors: under-arcs x → x+1, over-arc 7x+3 (mod size), mixed
        // signs; last row and column dropped. Sizes that need two and three primes.
        for size in [31usize, 47] {
            let mut full = vec![vec![[0i64; 2]; size]; size];
            for (x, row) in full.iter_mut().enumerate() {
                let (k, i, j) = ((7 * x + 3) % size, x, (x + 1) % size);
                let (ti, tj) = if x % 3 == 0 {
                    ([-1, 0], [0, 1])
                } else {
                    ([0, 1], [-1, 0])
                };
                row[k][0] += 1;
                row[k][1] -= 1;
                row[i][0] += ti[0];
                row[i][1] += ti[1];
                row[j][0] += tj[0];
                row[j][1] += tj[1];
            }
            let big: Vec<Vec<[i64; 2]>> = full[..size - 1]
                .iter()
                .map(|r| r[..size - 1].to_vec())
                .collect();
            let poly: Vec<Vec<Poly>> = big.iter().map(|r| r.iter().map(linear).collect()).collect();
            let exact = det_poly(poly).expect("no overflow at this size");
            assert!(exact.coeffs().len() > size / 2, "a non-trivial determinant");
            assert_eq!(Poly::new(0, modular_det_poly(&big)), exact, "size {size}");
        }
    }
}
