//! Exact integer results of any size from arithmetic modulo many word-sized primes (issue 26):
//! Montgomery multiplication modulo primes just below 2^62, Chinese remaindering into a small
//! signed big integer, and the Alexander polynomial and determinant of diagrams too large for
//! the three fixed primes of `alexander.rs`. Cost is polynomial in the crossing count: the
//! Alexander polynomial's is estimated before anything runs ([`alexander_ops`]); the
//! determinant's memory is, and its time is bounded by the clock.

use super::budget::{Exceeded, Meter};
use std::fmt;

/// Arithmetic modulo an odd prime p < 2^62 in Montgomery form (R = 2^64).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Field {
    pub(crate) p: u64,
    /// −p⁻¹ mod 2^64.
    neg_inv: u64,
    /// R² mod p, to enter Montgomery form.
    r2: u64,
}

impl Field {
    pub(crate) fn new(p: u64) -> Self {
        debug_assert!(p % 2 == 1 && p < 1 << 62);
        // Newton iteration for p⁻¹ mod 2^64: each step doubles the correct low bits.
        let mut inv: u64 = 1;
        for _ in 0..6 {
            inv = inv.wrapping_mul(2u64.wrapping_sub(p.wrapping_mul(inv)));
        }
        let r = (u128::from(u64::MAX) + 1) % u128::from(p);
        let r2 = ((r * r) % u128::from(p)) as u64;
        Self {
            p,
            neg_inv: inv.wrapping_neg(),
            r2,
        }
    }
    #[inline]
    fn reduce(&self, t: u128) -> u64 {
        let m = (t as u64).wrapping_mul(self.neg_inv);
        // t + m·p < p² + 2^64·p < 2^128 for p < 2^63.
        let u = ((t + u128::from(m) * u128::from(self.p)) >> 64) as u64;
        if u >= self.p {
            u - self.p
        } else {
            u
        }
    }
    #[inline]
    pub(crate) fn mul(&self, a: u64, b: u64) -> u64 {
        self.reduce(u128::from(a) * u128::from(b))
    }
    #[inline]
    pub(crate) fn add(&self, a: u64, b: u64) -> u64 {
        let s = a + b;
        if s >= self.p {
            s - self.p
        } else {
            s
        }
    }
    #[inline]
    pub(crate) fn sub(&self, a: u64, b: u64) -> u64 {
        if a >= b {
            a - b
        } else {
            a + self.p - b
        }
    }
    /// An integer into Montgomery form.
    pub(crate) fn enter(self, x: i64) -> u64 {
        let r = x.rem_euclid(self.p as i64) as u64;
        self.mul(r, self.r2)
    }
    /// Out of Montgomery form.
    pub(crate) fn leave(self, a: u64) -> u64 {
        self.reduce(u128::from(a))
    }
    fn pow(&self, mut a: u64, mut e: u64) -> u64 {
        let mut r = self.enter(1);
        while e > 0 {
            if e & 1 == 1 {
                r = self.mul(r, a);
            }
            a = self.mul(a, a);
            e >>= 1;
        }
        r
    }
    pub(crate) fn inv(&self, a: u64) -> u64 {
        self.pow(a, self.p - 2)
    }
}

/// Deterministic Miller–Rabin for 64-bit integers (these bases are exact below 3.3·10^24).
fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for q in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        if n.is_multiple_of(q) {
            return n == q;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d.is_multiple_of(2) {
        d /= 2;
        s += 1;
    }
    let mulmod = |a: u64, b: u64| ((u128::from(a) * u128::from(b)) % u128::from(n)) as u64;
    'bases: for a in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        let mut x = 1u64;
        let (mut b, mut e) = (a, d);
        while e > 0 {
            if e & 1 == 1 {
                x = mulmod(x, b);
            }
            b = mulmod(b, b);
            e >>= 1;
        }
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mulmod(x, x);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// Bits per prime of [`primes`]: each is just below 2^62.
pub(crate) const PRIME_BITS: u32 = 61;

/// The `k` largest primes below 2^62, in decreasing order (each > 2^61).
pub(crate) fn primes(k: usize) -> Vec<u64> {
    let mut out = Vec::with_capacity(k);
    let mut n = (1u64 << 62) - 1;
    while out.len() < k {
        if is_prime(n) {
            out.push(n);
        }
        n -= 2;
    }
    out
}

/// A signed integer of any size: magnitude in base 2^32 limbs, least significant first.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BigInt {
    negative: bool,
    limbs: Vec<u32>,
}

impl BigInt {
    fn trim(&mut self) {
        while self.limbs.last() == Some(&0) {
            self.limbs.pop();
        }
        if self.limbs.is_empty() {
            self.negative = false;
        }
    }
    fn mul_add_small(&mut self, m: u64, a: u64) {
        // Limbs are 32-bit so that limb·m + carry fits in u128 with room to spare.
        let mut carry = u128::from(a);
        for l in self.limbs.iter_mut() {
            let v = u128::from(*l) * u128::from(m) + carry;
            *l = v as u32;
            carry = v >> 32;
        }
        while carry > 0 {
            self.limbs.push(carry as u32);
            carry >>= 32;
        }
    }
    fn cmp_mag(&self, o: &Self) -> std::cmp::Ordering {
        self.limbs
            .len()
            .cmp(&o.limbs.len())
            .then_with(|| self.limbs.iter().rev().cmp(o.limbs.iter().rev()))
    }
    /// |self| − |o|, assuming |self| ≥ |o|.
    fn sub_mag(&mut self, o: &Self) {
        let mut borrow = 0i64;
        for (k, l) in self.limbs.iter_mut().enumerate() {
            let v = i64::from(*l) - i64::from(o.limbs.get(k).copied().unwrap_or(0)) - borrow;
            borrow = i64::from(v < 0);
            *l = v.rem_euclid(1 << 32) as u32;
        }
        self.trim();
    }
    /// The magnitude, when it fits in an i128 (with its sign).
    pub fn to_i128(&self) -> Option<i128> {
        if self.limbs.len() > 4 {
            return None;
        }
        let mag = self
            .limbs
            .iter()
            .rev()
            .fold(0u128, |acc, &l| (acc << 32) | u128::from(l));
        let v = i128::try_from(mag).ok()?;
        Some(if self.negative { -v } else { v })
    }
    /// |self|.
    pub fn abs(&self) -> Self {
        Self {
            negative: false,
            limbs: self.limbs.clone(),
        }
    }
    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.limbs.is_empty()
    }
    /// Decimal digits of |self|.
    pub fn digits(&self) -> usize {
        self.abs().to_string().len()
    }
}

impl From<i128> for BigInt {
    fn from(v: i128) -> Self {
        let mut mag = v.unsigned_abs();
        let mut limbs = Vec::new();
        while mag > 0 {
            limbs.push(mag as u32);
            mag >>= 32;
        }
        Self {
            negative: v < 0,
            limbs,
        }
    }
}

impl fmt::Display for BigInt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.limbs.is_empty() {
            return f.write_str("0");
        }
        // Repeated division by 10^9.
        let mut mag = self.limbs.clone();
        let mut chunks = Vec::new();
        while !mag.is_empty() {
            let mut rem = 0u64;
            for l in mag.iter_mut().rev() {
                let cur = (rem << 32) | u64::from(*l);
                *l = (cur / 1_000_000_000) as u32;
                rem = cur % 1_000_000_000;
            }
            while mag.last() == Some(&0) {
                mag.pop();
            }
            chunks.push(rem);
        }
        let mut s = String::new();
        if self.negative {
            s.push('-');
        }
        s.push_str(&chunks.last().unwrap().to_string());
        for c in chunks.iter().rev().skip(1) {
            s.push_str(&format!("{c:09}"));
        }
        f.write_str(&s)
    }
}

/// The integer in (−M/2, M/2] (M the product of `fields`' primes) with these residues
/// (plain, not Montgomery form), by Garner's mixed-radix algorithm.
pub(crate) fn crt(residues: &[u64], fields: &[Field]) -> BigInt {
    let k = residues.len();
    // Mixed-radix digits: x = d0 + d1·p0 + d2·p0·p1 + …
    let mut digits: Vec<u64> = Vec::with_capacity(k);
    for i in 0..k {
        let f = &fields[i];
        let mut x = f.enter((residues[i] % f.p) as i64);
        // x = (r_i − (d0 + d1 p0 + …)) / (p0 … p_{i−1}) mod p_i, one digit at a time.
        for (j, &d) in digits.iter().enumerate() {
            let dj = f.enter((d % f.p) as i64);
            x = f.sub(x, dj);
            x = f.mul(x, f.inv(f.enter((fields[j].p % f.p) as i64)));
        }
        digits.push(f.leave(x));
    }
    // Horner from the top digit; then the symmetric representative.
    let mut v = BigInt::default();
    let mut modulus = BigInt::from(1);
    for i in (0..k).rev() {
        v.mul_add_small(fields[i].p, digits[i]);
    }
    for f in fields.iter().take(k) {
        modulus.mul_add_small(f.p, 0);
    }
    // v > M/2 ⇔ 2v > M: then v − M, negative.
    let mut twice = v.clone();
    twice.mul_add_small(2, 0);
    if twice.cmp_mag(&modulus) == std::cmp::Ordering::Greater {
        let mut neg = modulus;
        neg.sub_mag(&v);
        neg.negative = true;
        neg.trim();
        return neg;
    }
    v.trim();
    v
}

/// Determinant modulo `f.p` of a flat n×n matrix in Montgomery form, by Gaussian elimination
/// in place; the meter is checked once per pivot.
pub(crate) fn det(m: &mut [u64], n: usize, f: &Field, meter: &Meter) -> Result<u64, Exceeded> {
    let mut det = f.enter(1);
    for k in 0..n {
        meter.check()?;
        let Some(r) = (k..n).find(|&r| m[r * n + k] != 0) else {
            return Ok(0);
        };
        if r != k {
            for j in 0..n {
                m.swap(k * n + j, r * n + j);
            }
            det = f.sub(0, det);
        }
        let pivot = m[k * n + k];
        det = f.mul(det, pivot);
        let inv = f.inv(pivot);
        let (top, rest) = m.split_at_mut((k + 1) * n);
        let row_k = &top[k * n..];
        for row in rest.chunks_exact_mut(n) {
            let a = row[k];
            if a == 0 {
                continue;
            }
            let g = f.mul(a, inv);
            for j in k + 1..n {
                let b = row_k[j];
                if b != 0 {
                    row[j] = f.sub(row[j], f.mul(g, b));
                }
            }
        }
    }
    Ok(f.leave(det))
}

/// Primes needed so that their product exceeds twice a bound of `bits` bits.
pub(crate) fn primes_for_bits(bits: u64) -> usize {
    (bits + 1).div_ceil(u64::from(PRIME_BITS)) as usize
}

/// Hadamard bound (bits) on |det| of the (n−1)-minor of the Alexander matrix at t = −1: each
/// row is (2, −1, −1) at most, of norm √6.
pub(crate) fn determinant_bits(n: usize) -> u64 {
    ((n.saturating_sub(1)) as f64 * 6f64.sqrt().log2()).ceil() as u64 + 1
}

/// Bits bounding each coefficient of Δ(t) (every row's coefficients sum to at most 4 in
/// absolute value, so each coefficient of the minor's determinant is at most 4^(n−1)).
pub(crate) fn alexander_bits(n: usize) -> u64 {
    2 * n.saturating_sub(1) as u64 + 1
}

/// Modular multiplications to get Δ(t) of an n-crossing diagram (n evaluations per prime).
pub(crate) fn alexander_ops(n: usize) -> f64 {
    let m = n.saturating_sub(1) as f64;
    primes_for_bits(alexander_bits(n)) as f64 * (m + 1.0) * m * m * m / 3.0
}

/// Bytes of the work matrix for either.
pub(crate) fn matrix_bytes(n: usize) -> f64 {
    let m = n.saturating_sub(1) as f64;
    // The flat modular matrix plus the integer Alexander matrix it is filled from.
    m * m * 8.0 + (n as f64) * (n as f64) * 16.0
}

/// |Δ(−1)| of the (n−1)-minor `minor` (entries `[c0, c1]` meaning c0 + c1·t), exactly.
pub(crate) fn determinant_exact(
    minor: &[Vec<[i64; 2]>],
    meter: &Meter,
) -> Result<BigInt, Exceeded> {
    let n = minor.len();
    let k = primes_for_bits(determinant_bits(n + 1));
    let fields: Vec<Field> = primes(k).into_iter().map(Field::new).collect();
    let mut flat = vec![0u64; n * n];
    let mut residues = Vec::with_capacity(k);
    for f in &fields {
        for (i, row) in minor.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                flat[i * n + j] = f.enter(e[0] - e[1]);
            }
        }
        residues.push(det(&mut flat, n, f, meter)?);
    }
    Ok(crt(&residues, &fields).abs())
}

/// Coefficients (constant first) of det(minor(t)) exactly, by evaluation at t = 1..=n+1
/// modulo enough primes, Newton interpolation and Chinese remaindering.
pub(crate) fn alexander_exact(
    minor: &[Vec<[i64; 2]>],
    meter: &Meter,
) -> Result<Vec<BigInt>, Exceeded> {
    let n = minor.len();
    let k = primes_for_bits(alexander_bits(n + 1));
    let fields: Vec<Field> = primes(k).into_iter().map(Field::new).collect();
    let points = n + 1; // degree ≤ n
    let mut flat = vec![0u64; n * n];
    let mut per_prime: Vec<Vec<u64>> = Vec::with_capacity(k);
    for f in &fields {
        let mut ys = Vec::with_capacity(points);
        for t in 1..=points as i64 {
            let tm = f.enter(t);
            for (i, row) in minor.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    flat[i * n + j] = f.add(f.enter(e[0]), f.mul(f.enter(e[1]), tm));
                }
            }
            ys.push(f.enter(det(&mut flat, n, f, meter)? as i64));
        }
        per_prime.push(interpolate(&ys, f));
    }
    Ok((0..points)
        .map(|c| {
            let r: Vec<u64> = per_prime.iter().map(|cs| cs[c]).collect();
            crt(&r, &fields)
        })
        .collect())
}

/// Coefficients (plain form) of the polynomial of degree < len through (k + 1, ys[k])
/// (ys in Montgomery form).
fn interpolate(ys: &[u64], f: &Field) -> Vec<u64> {
    let n = ys.len();
    let xs: Vec<u64> = (1..=n as i64).map(|x| f.enter(x)).collect();
    let mut c = ys.to_vec();
    for j in 1..n {
        for i in (j..n).rev() {
            let num = f.sub(c[i], c[i - 1]);
            c[i] = f.mul(num, f.inv(f.sub(xs[i], xs[i - j])));
        }
    }
    let mut poly = vec![0u64; n];
    for k in (0..n).rev() {
        // poly = poly·(x − xs[k]) + c[k]
        let mut next = vec![0u64; n];
        for i in 0..n {
            if i + 1 < n {
                next[i + 1] = f.add(next[i + 1], poly[i]);
            }
            next[i] = f.sub(next[i], f.mul(poly[i], xs[k]));
        }
        next[0] = f.add(next[0], c[k]);
        poly = next;
    }
    poly.into_iter().map(|v| f.leave(v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_are_prime_and_large() {
        let ps = primes(4);
        assert!(ps.iter().all(|&p| p > 1 << 61 && p < 1 << 62));
        assert!(ps.windows(2).all(|w| w[0] > w[1]));
        assert!(is_prime((1 << 61) - 1) && !is_prime((1 << 61) + 1));
        // A Carmichael number fools Fermat but not Miller–Rabin.
        assert!(!is_prime(561) && !is_prime(3_215_031_751));
    }

    #[test]
    fn montgomery_arithmetic_matches_u128() {
        let f = Field::new(primes(1)[0]);
        for (a, b) in [
            (3i64, 5i64),
            (-7, 11),
            (i64::MAX, i64::MAX - 1),
            (1 << 40, -(1 << 50)),
        ] {
            let want = (i128::from(a) * i128::from(b)).rem_euclid(i128::from(f.p)) as u64;
            assert_eq!(f.leave(f.mul(f.enter(a), f.enter(b))), want, "{a}·{b}");
        }
        let x = f.enter(123_456_789);
        assert_eq!(f.leave(f.mul(x, f.inv(x))), 1);
    }

    #[test]
    fn chinese_remainders_give_signed_big_integers() {
        let fields: Vec<Field> = primes(3).into_iter().map(Field::new).collect();
        let residues = |v: i128| -> Vec<u64> {
            fields
                .iter()
                .map(|f| v.rem_euclid(i128::from(f.p)) as u64)
                .collect()
        };
        for v in [
            0i128,
            1,
            -1,
            10i128.pow(30),
            -(10i128.pow(36)) - 7,
            i128::MAX / 3,
        ] {
            assert_eq!(crt(&residues(v), &fields).to_i128(), Some(v), "{v}");
            assert_eq!(crt(&residues(v), &fields).to_string(), v.to_string());
        }
        // Past i128: 2^150 = (2^75)², checked through its decimal digits.
        let mut big = BigInt::from(1);
        for _ in 0..150 {
            big.mul_add_small(2, 0);
        }
        assert_eq!(
            big.to_string(),
            "1427247692705959881058285969449495136382746624"
        );
        assert_eq!(big.to_i128(), None);
    }

    #[test]
    fn modular_determinant_matches_integer_elimination() {
        // A tridiagonal matrix (2 on the diagonal, −1 beside it) has determinant n + 1.
        let n: usize = 40;
        let meter = Meter::unlimited();
        let m: Vec<Vec<[i64; 2]>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match i.abs_diff(j) {
                        0 => [2, 0],
                        1 => [-1, 0],
                        _ => [0, 0],
                    })
                    .collect()
            })
            .collect();
        assert_eq!(determinant_exact(&m, &meter).unwrap().to_i128(), Some(41));
        // det(diag(1 + t)) = (1 + t)^n: binomial coefficients, C(40, 20) past u32.
        let d: Vec<Vec<[i64; 2]>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if i == j { [1, 1] } else { [0, 0] })
                    .collect()
            })
            .collect();
        let c = alexander_exact(&d, &meter).unwrap();
        assert_eq!(c[20].to_i128(), Some(137_846_528_820));
        assert_eq!(c[40].to_i128(), Some(1));
    }
}
