//! Integer Laurent polynomials in one variable (exact arithmetic for knot invariants).

use std::fmt;

/// `sum_k coeffs[k] * x^(low + k)`; kept trimmed (no zero first/last coefficient; zero is empty).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Laurent {
    low: i32,
    coeffs: Vec<i64>,
}

impl Laurent {
    pub fn zero() -> Self {
        Self::default()
    }
    pub fn one() -> Self {
        Self::monomial(0, 1)
    }
    pub fn monomial(exp: i32, coeff: i64) -> Self {
        Self::new(exp, vec![coeff])
    }
    /// Builds and trims `sum_k coeffs[k] x^(low+k)`.
    pub fn new(low: i32, coeffs: Vec<i64>) -> Self {
        let mut p = Self { low, coeffs };
        p.trim();
        p
    }
    fn trim(&mut self) {
        while self.coeffs.last() == Some(&0) {
            self.coeffs.pop();
        }
        let lead = self.coeffs.iter().take_while(|&&c| c == 0).count();
        if lead > 0 {
            self.coeffs.drain(..lead);
            self.low += lead as i32;
        }
        if self.coeffs.is_empty() {
            self.low = 0;
        }
    }
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }
    pub fn low(&self) -> i32 {
        self.low
    }
    pub fn high(&self) -> i32 {
        self.low + self.coeffs.len() as i32 - 1
    }
    pub fn coeffs(&self) -> &[i64] {
        &self.coeffs
    }
    /// Non-zero terms as (exponent, coefficient), lowest exponent first.
    pub fn terms(&self) -> Vec<(i32, i64)> {
        self.coeffs
            .iter()
            .enumerate()
            .filter(|(_, &c)| c != 0)
            .map(|(k, &c)| (self.low + k as i32, c))
            .collect()
    }
    pub fn add(&self, other: &Self) -> Self {
        if self.is_zero() {
            return other.clone();
        }
        if other.is_zero() {
            return self.clone();
        }
        let low = self.low.min(other.low);
        let high = self.high().max(other.high());
        let mut c = vec![0i64; (high - low + 1) as usize];
        for (k, &v) in self.coeffs.iter().enumerate() {
            c[(self.low - low) as usize + k] += v;
        }
        for (k, &v) in other.coeffs.iter().enumerate() {
            c[(other.low - low) as usize + k] += v;
        }
        Self::new(low, c)
    }
    /// Adds `other * x^shift * sign` into `self` in place.
    pub fn add_scaled(&mut self, other: &Self, shift: i32, sign: i64) {
        if other.is_zero() {
            return;
        }
        if self.is_zero() {
            self.low = other.low + shift;
            self.coeffs = other.coeffs.iter().map(|c| c * sign).collect();
            return;
        }
        let olow = other.low + shift;
        let low = self.low.min(olow);
        let high = self.high().max(olow + other.coeffs.len() as i32 - 1);
        if low < self.low {
            let pad = (self.low - low) as usize;
            self.coeffs.splice(0..0, std::iter::repeat_n(0, pad));
            self.low = low;
        }
        let len = (high - self.low + 1) as usize;
        if self.coeffs.len() < len {
            self.coeffs.resize(len, 0);
        }
        let off = (olow - self.low) as usize;
        for (k, &v) in other.coeffs.iter().enumerate() {
            self.coeffs[off + k] += v * sign;
        }
        self.trim();
    }
    pub fn mul(&self, other: &Self) -> Self {
        if self.is_zero() || other.is_zero() {
            return Self::zero();
        }
        let mut c = vec![0i64; self.coeffs.len() + other.coeffs.len() - 1];
        for (i, &a) in self.coeffs.iter().enumerate() {
            if a == 0 {
                continue;
            }
            for (j, &b) in other.coeffs.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Self::new(self.low + other.low, c)
    }
    /// `x -> 1/x` (mirror image for the Jones polynomial).
    pub fn mirror(&self) -> Self {
        let mut c = self.coeffs.clone();
        c.reverse();
        Self::new(-self.high(), c)
    }
    /// Multiplies every exponent by `num/den`; `None` if some exponent is not divisible.
    pub fn rescale_exponents(&self, num: i32, den: i32) -> Option<Self> {
        let terms = self.terms();
        if terms.is_empty() {
            return Some(Self::zero());
        }
        let mut scaled = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            if (e * num) % den != 0 {
                return None;
            }
            scaled.push(((e * num) / den, c));
        }
        Some(Self::from_terms(&scaled))
    }
    pub fn from_terms(terms: &[(i32, i64)]) -> Self {
        let mut p = Self::zero();
        for &(e, c) in terms {
            p.add_scaled(&Self::monomial(e, c), 0, 1);
        }
        p
    }
    /// Exact division; `None` if `divisor` does not divide `self` in Z[x, 1/x].
    pub fn div_exact(&self, divisor: &Self) -> Option<Self> {
        if divisor.is_zero() {
            return None;
        }
        if self.is_zero() {
            return Some(Self::zero());
        }
        let mut rem = self.coeffs.clone();
        let dl = divisor.coeffs.len();
        if rem.len() < dl {
            return None;
        }
        let lead = *divisor.coeffs.last().unwrap();
        let qlen = rem.len() - dl + 1;
        let mut q = vec![0i64; qlen];
        for k in (0..qlen).rev() {
            let top = rem[k + dl - 1];
            if top % lead != 0 {
                return None;
            }
            let f = top / lead;
            q[k] = f;
            for (j, &d) in divisor.coeffs.iter().enumerate() {
                rem[k + j] -= f * d;
            }
        }
        if rem.iter().any(|&c| c != 0) {
            return None;
        }
        Some(Self::new(self.low - divisor.low, q))
    }
    /// Sum of coefficients times sign-alternation: value at x = -1.
    pub fn eval_minus_one(&self) -> i64 {
        self.terms()
            .iter()
            .map(|&(e, c)| if e.rem_euclid(2) == 0 { c } else { -c })
            .sum()
    }
    /// The Alexander normal form: lowest exponent 0, lowest coefficient positive.
    pub fn alexander_normal(&self) -> Self {
        if self.is_zero() {
            return Self::zero();
        }
        let sign = if self.coeffs[0] < 0 { -1 } else { 1 };
        Self::new(0, self.coeffs.iter().map(|c| c * sign).collect())
    }
}

impl fmt::Display for Laurent {
    /// Writes e.g. `t^-2 - t^-1 + 1 - t + t^2`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let terms = self.terms();
        if terms.is_empty() {
            return write!(f, "0");
        }
        for (k, &(e, c)) in terms.iter().enumerate() {
            let sign = if c < 0 { "-" } else { "+" };
            if k == 0 {
                if c < 0 {
                    write!(f, "-")?;
                }
            } else {
                write!(f, " {sign} ")?;
            }
            let a = c.abs();
            match (e, a) {
                (0, _) => write!(f, "{a}")?,
                (1, 1) => write!(f, "t")?,
                (1, _) => write!(f, "{a}t")?,
                (_, 1) => write!(f, "t^{e}")?,
                _ => write!(f, "{a}t^{e}")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_exact() {
        let a = Laurent::new(-1, vec![1, 2]); // x^-1 + 2
        let b = Laurent::new(0, vec![-1, 1]); // -1 + x
        let p = a.mul(&b); // -x^-1 - 1 + 2x
        assert_eq!(p, Laurent::new(-1, vec![-1, -1, 2]));
        assert_eq!(p.div_exact(&b).unwrap(), a);
        assert!(p.div_exact(&Laurent::new(0, vec![1, 1, 1])).is_none());
        assert_eq!(p.add(&p.mirror()), Laurent::new(-1, vec![1, -2, 1]));
        assert_eq!(a.mirror(), Laurent::new(0, vec![2, 1]));
        assert_eq!(p.to_string(), "-t^-1 - 1 + 2t");
        let mut c = Laurent::zero();
        c.add_scaled(&a, 3, -1);
        assert_eq!(c, Laurent::new(2, vec![-1, -2]));
    }
}
