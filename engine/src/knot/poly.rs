//! Exact Laurent polynomials, the one polynomial type of the knot invariants.
//!
//! [`Laurent<C>`] is `Σ c_k x^(low+k)` over a coefficient ring `C`: [`Poly`] (`i128`
//! coefficients) holds the Alexander and Jones polynomials and the Bareiss and bracket
//! intermediates; [`Poly2`], a polynomial in v whose coefficients are polynomials in z, holds
//! HOMFLY-PT. The `std::ops` operators panic on overflow, like integer arithmetic in debug
//! builds: they are for the small polynomials of the table and of tests. The invariants' own
//! computations use the `checked_*` methods, which return `None` instead, and report
//! [`KnotError::Overflow`](super::KnotError::Overflow).
//!
//! ```
//! use engine::knot::poly::Poly;
//!
//! let trefoil = Poly::new(0, vec![1, -1, 1]); // 1 − t + t²
//! let figure8 = Poly::new(0, vec![1, -3, 1]);
//! let sum = &trefoil * &figure8; // Alexander polynomials multiply under connected sum
//! assert_eq!(sum.div_exact(&figure8), Some(trefoil.clone()));
//! assert_eq!(sum.eval_minus_one(), 3 * 5);
//! assert_eq!((&trefoil - &trefoil).to_string(), "0");
//! assert_eq!(trefoil.mirror().to_string(), "t^-2 - t^-1 + 1");
//! ```

use std::fmt;
use std::hash::Hash;
use std::ops::{Add, Mul, Neg, Sub};

/// A commutative ring with exact, overflow-checked arithmetic: the coefficients of [`Laurent`].
pub trait Coefficient: Clone + fmt::Debug + PartialEq + Eq + Hash {
    /// The additive identity.
    fn zero() -> Self;
    /// The multiplicative identity.
    fn one() -> Self;
    /// Whether this is zero.
    fn is_zero(&self) -> bool;
    /// `self + o`, `None` on overflow.
    fn checked_add(&self, o: &Self) -> Option<Self>;
    /// `self · o`, `None` on overflow.
    fn checked_mul(&self, o: &Self) -> Option<Self>;
    /// `−self`, `None` on overflow.
    fn checked_neg(&self) -> Option<Self>;
}

impl Coefficient for i128 {
    fn zero() -> Self {
        0
    }
    fn one() -> Self {
        1
    }
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn checked_add(&self, o: &Self) -> Option<Self> {
        i128::checked_add(*self, *o)
    }
    fn checked_mul(&self, o: &Self) -> Option<Self> {
        i128::checked_mul(*self, *o)
    }
    fn checked_neg(&self) -> Option<Self> {
        i128::checked_neg(*self)
    }
}

/// `Σ_k coeffs[k] · x^(low + k)`, kept trimmed: no zero first or last coefficient, and the zero
/// polynomial is empty with `low == 0`, so that `==` is equality of polynomials.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Laurent<C = i128> {
    low: i32,
    coeffs: Vec<C>,
}

/// Integer Laurent polynomial in one variable (Alexander in t, Jones in t, the bracket in A).
pub type Poly = Laurent<i128>;

/// Two-variable Laurent polynomial: in v, with coefficients in z (HOMFLY-PT).
pub type Poly2 = Laurent<Laurent<i128>>;

impl<C: Coefficient> Default for Laurent<C> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<C: Coefficient> Laurent<C> {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Self {
            low: 0,
            coeffs: Vec::new(),
        }
    }
    /// The constant 1.
    pub fn one() -> Self {
        Self::monomial(0, C::one())
    }
    /// `coeff · x^exp`.
    pub fn monomial(exp: i32, coeff: C) -> Self {
        Self::new(exp, vec![coeff])
    }
    /// `Σ_k coeffs[k] · x^(low+k)`, trimmed.
    pub fn new(low: i32, coeffs: Vec<C>) -> Self {
        let mut p = Self { low, coeffs };
        p.trim();
        p
    }
    /// Sum of `(exponent, coefficient)` terms (repeated exponents add up); `None` on overflow.
    pub fn checked_from_terms(terms: impl IntoIterator<Item = (i32, C)>) -> Option<Self> {
        let mut p = Self::zero();
        for (e, c) in terms {
            p.checked_add_shifted(&Self::monomial(0, c), e)?;
        }
        Some(p)
    }
    fn trim(&mut self) {
        while self.coeffs.last().is_some_and(C::is_zero) {
            self.coeffs.pop();
        }
        let lead = self.coeffs.iter().take_while(|c| c.is_zero()).count();
        if lead > 0 {
            self.coeffs.drain(..lead);
            self.low += lead as i32;
        }
        if self.coeffs.is_empty() {
            self.low = 0;
        }
    }
    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }
    /// Lowest exponent (0 for the zero polynomial).
    pub fn low(&self) -> i32 {
        self.low
    }
    /// Highest exponent (`low − 1` for the zero polynomial).
    pub fn high(&self) -> i32 {
        self.low + self.coeffs.len() as i32 - 1
    }
    /// `high − low`, the span (breadth) of the polynomial; 0 for zero and for monomials.
    pub fn span(&self) -> i32 {
        (self.coeffs.len() as i32 - 1).max(0)
    }
    /// Coefficients from `x^low` up, zeros in between included.
    pub fn coeffs(&self) -> &[C] {
        &self.coeffs
    }
    /// Coefficient of `x^exp` (zero outside the span).
    pub fn coeff(&self, exp: i32) -> C {
        usize::try_from(exp - self.low)
            .ok()
            .and_then(|k| self.coeffs.get(k).cloned())
            .unwrap_or_else(C::zero)
    }
    /// Non-zero terms as `(exponent, coefficient)`, lowest exponent first.
    pub fn terms(&self) -> impl Iterator<Item = (i32, &C)> + '_ {
        self.coeffs
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.is_zero())
            .map(|(k, c)| (self.low + k as i32, c))
    }
    /// `self += other · x^shift` in place; `None` on overflow (`self` is then unspecified).
    pub fn checked_add_shifted(&mut self, other: &Self, shift: i32) -> Option<()> {
        if other.is_zero() {
            return Some(());
        }
        let olow = other.low + shift;
        if self.is_zero() {
            self.low = olow;
            self.coeffs.clone_from(&other.coeffs);
            return Some(());
        }
        if olow < self.low {
            let pad = (self.low - olow) as usize;
            self.coeffs
                .splice(0..0, std::iter::repeat_n(C::zero(), pad));
            self.low = olow;
        }
        let off = (olow - self.low) as usize;
        if self.coeffs.len() < off + other.coeffs.len() {
            self.coeffs.resize(off + other.coeffs.len(), C::zero());
        }
        for (k, v) in other.coeffs.iter().enumerate() {
            self.coeffs[off + k] = self.coeffs[off + k].checked_add(v)?;
        }
        self.trim();
        Some(())
    }
    /// `self · c` for a coefficient `c`; `None` on overflow.
    pub fn checked_scale(&self, c: &C) -> Option<Self> {
        let coeffs: Option<Vec<C>> = self.coeffs.iter().map(|a| a.checked_mul(c)).collect();
        Some(Self::new(self.low, coeffs?))
    }
    /// `self · x^shift`.
    pub fn shifted(&self, shift: i32) -> Self {
        if self.is_zero() {
            return Self::zero();
        }
        Self {
            low: self.low + shift,
            coeffs: self.coeffs.clone(),
        }
    }
    /// `self + o`; `None` on overflow.
    pub fn checked_add(&self, o: &Self) -> Option<Self> {
        let mut out = self.clone();
        out.checked_add_shifted(o, 0)?;
        Some(out)
    }
    /// `−self`; `None` on overflow.
    pub fn checked_neg(&self) -> Option<Self> {
        let coeffs: Option<Vec<C>> = self.coeffs.iter().map(C::checked_neg).collect();
        Some(Self {
            low: self.low,
            coeffs: coeffs?,
        })
    }
    /// `self − o`; `None` on overflow.
    pub fn checked_sub(&self, o: &Self) -> Option<Self> {
        self.checked_add(&o.checked_neg()?)
    }
    /// `self · o`; `None` on overflow.
    pub fn checked_mul(&self, o: &Self) -> Option<Self> {
        if self.is_zero() || o.is_zero() {
            return Some(Self::zero());
        }
        let mut c = vec![C::zero(); self.coeffs.len() + o.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in o.coeffs.iter().enumerate() {
                c[i + j] = c[i + j].checked_add(&a.checked_mul(b)?)?;
            }
        }
        Some(Self::new(self.low + o.low, c))
    }
    /// `x → 1/x`.
    pub fn mirror(&self) -> Self {
        let mut c = self.coeffs.clone();
        c.reverse();
        Self::new(-self.high(), c)
    }
    /// Applies `f` to every coefficient, keeping exponents.
    pub fn map_coeffs(&self, mut f: impl FnMut(i32, &C) -> C) -> Self {
        let low = self.low;
        Self::new(
            low,
            self.coeffs
                .iter()
                .enumerate()
                .map(|(k, c)| f(low + k as i32, c))
                .collect(),
        )
    }
}

impl Laurent<i128> {
    /// Multiplies every exponent by `num/den`; `None` if some exponent is not divisible.
    pub fn rescale_exponents(&self, num: i32, den: i32) -> Option<Self> {
        let mut terms = Vec::with_capacity(self.coeffs.len());
        for (e, &c) in self.terms() {
            if (e * num) % den != 0 {
                return None;
            }
            terms.push(((e * num) / den, c));
        }
        Self::checked_from_terms(terms)
    }
    /// Sum of `(exponent, coefficient)` terms; panics on overflow (see the module doc).
    pub fn from_terms(terms: &[(i32, i128)]) -> Self {
        Self::checked_from_terms(terms.iter().copied()).expect("polynomial overflow")
    }
    /// Exact division in Z[x, 1/x]; `None` if `divisor` does not divide `self` or on overflow.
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
        let lead = divisor.coeffs[dl - 1];
        let qlen = rem.len() - dl + 1;
        let mut q = vec![0i128; qlen];
        for k in (0..qlen).rev() {
            let top = rem[k + dl - 1];
            if top % lead != 0 {
                return None;
            }
            let f = top / lead;
            q[k] = f;
            for (j, &d) in divisor.coeffs.iter().enumerate() {
                rem[k + j] = rem[k + j].checked_sub(f.checked_mul(d)?)?;
            }
        }
        if rem.iter().any(|&c| c != 0) {
            return None;
        }
        Some(Self::new(self.low - divisor.low, q))
    }
    /// Value at x = −1 (the determinant of a knot, up to sign, from its Alexander polynomial).
    pub fn eval_minus_one(&self) -> i128 {
        self.terms()
            .map(|(e, &c)| if e.rem_euclid(2) == 0 { c } else { -c })
            .sum()
    }
    /// Value at x = 1.
    pub fn eval_one(&self) -> i128 {
        self.coeffs.iter().sum()
    }
    /// The Alexander normal form: lowest exponent 0, lowest coefficient positive.
    pub fn alexander_normal(&self) -> Self {
        if self.is_zero() {
            return Self::zero();
        }
        let sign = self.coeffs[0].signum();
        Self::new(0, self.coeffs.iter().map(|c| c * sign).collect())
    }
}

impl<C: Coefficient> Coefficient for Laurent<C> {
    fn zero() -> Self {
        Laurent::zero()
    }
    fn one() -> Self {
        Laurent::one()
    }
    fn is_zero(&self) -> bool {
        Laurent::is_zero(self)
    }
    fn checked_add(&self, o: &Self) -> Option<Self> {
        Laurent::checked_add(self, o)
    }
    fn checked_mul(&self, o: &Self) -> Option<Self> {
        Laurent::checked_mul(self, o)
    }
    fn checked_neg(&self) -> Option<Self> {
        Laurent::checked_neg(self)
    }
}

const OVERFLOW: &str = "polynomial overflow (use the checked_* methods for unbounded inputs)";

macro_rules! binary_op {
    ($trait:ident, $method:ident, $checked:ident) => {
        impl<C: Coefficient> $trait<&Laurent<C>> for &Laurent<C> {
            type Output = Laurent<C>;
            fn $method(self, o: &Laurent<C>) -> Laurent<C> {
                self.$checked(o).expect(OVERFLOW)
            }
        }
        impl<C: Coefficient> $trait for Laurent<C> {
            type Output = Laurent<C>;
            fn $method(self, o: Laurent<C>) -> Laurent<C> {
                (&self).$checked(&o).expect(OVERFLOW)
            }
        }
    };
}
binary_op!(Add, add, checked_add);
binary_op!(Sub, sub, checked_sub);
binary_op!(Mul, mul, checked_mul);

impl<C: Coefficient> Neg for &Laurent<C> {
    type Output = Laurent<C>;
    fn neg(self) -> Laurent<C> {
        self.checked_neg().expect(OVERFLOW)
    }
}
impl<C: Coefficient> Neg for Laurent<C> {
    type Output = Laurent<C>;
    fn neg(self) -> Laurent<C> {
        -&self
    }
}

impl fmt::Display for Laurent<i128> {
    /// Writes e.g. `t^-2 - t^-1 + 1 - t + t^2`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        for (k, (e, &c)) in self.terms().enumerate() {
            if k == 0 {
                if c < 0 {
                    write!(f, "-")?;
                }
            } else {
                write!(f, " {} ", if c < 0 { "-" } else { "+" })?;
            }
            let a = c.unsigned_abs();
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
        let a = Poly::new(-1, vec![1, 2]); // x^-1 + 2
        let b = Poly::new(0, vec![-1, 1]); // -1 + x
        let p = &a * &b; // -x^-1 - 1 + 2x
        assert_eq!(p, Poly::new(-1, vec![-1, -1, 2]));
        assert_eq!(p.div_exact(&b).unwrap(), a);
        assert!(p.div_exact(&Poly::new(0, vec![1, 1, 1])).is_none());
        assert_eq!(&p + &p.mirror(), Poly::new(-1, vec![1, -2, 1]));
        assert_eq!(a.mirror(), Poly::new(0, vec![2, 1]));
        assert_eq!(p.to_string(), "-t^-1 - 1 + 2t");
        assert_eq!(&p - &p, Poly::zero());
        assert_eq!((-&a).coeff(0), -2);
        let mut c = Poly::zero();
        c.checked_add_shifted(&-&a, 3).unwrap();
        assert_eq!(c, Poly::new(2, vec![-1, -2]));
        let big = Poly::monomial(0, i128::MAX);
        assert_eq!(big.checked_mul(&Poly::monomial(0, 2)), None);
        assert_eq!(big.checked_add(&big), None);
        // Two variables: (v + z)(v − z) = v² − z².
        let v = Poly2::monomial(1, Poly::one());
        let z = Poly2::monomial(0, Poly::monomial(1, 1));
        let prod = &(&v + &z) * &(&v - &z);
        assert_eq!(prod.coeff(2), Poly::one());
        assert_eq!(prod.coeff(0), Poly::monomial(2, -1));
        assert_eq!(prod.coeff(1), Poly::zero());
    }
}
