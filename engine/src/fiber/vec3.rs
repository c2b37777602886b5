//! The two small vector helpers of the step's hot loops.

/// `[f(0), f(1), f(2)]`, always inlined (`[0, 1, 2].map` was not, in the step's hot loops).
#[inline(always)]
pub(super) fn map3(f: impl Fn(usize) -> f64) -> [f64; 3] {
    [f(0), f(1), f(2)]
}

#[inline(always)]
pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
