//! The ABC family (Arnold–Beltrami–Childress), as parametrised in Favier, eq. (9), and Table I.

use super::Flow;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

const TWO_PI: f64 = 2.0 * PI;

/// (sin 2πx, cos 2πx). Reduces x by quarter periods exactly (x − q/4 is exact in binary for
/// |x| < 2^50), then Taylor series on |θ| ≤ π/4 to degree 17/16 (truncation < 2e-17). Pure
/// arithmetic, about three times faster than `f64::sin_cos` in the time step, and the flow's
/// values do not depend on the platform's libm. Whole runs are not promised bit-identical
/// across platforms, though: the set-up (the grid, the initial curves, [`FlowSpec::from_angles`]
/// and the contact kernel) calls the platform's `sin`, `cos` and `exp`. On one platform and
/// toolchain a run is reproducible bit for bit.
///
/// [`FlowSpec::from_angles`]: super::FlowSpec::from_angles
#[inline(always)]
pub fn sin_cos_2pi(x: f64) -> (f64, f64) {
    let q = round_ties_even(4.0 * x);
    let theta = TWO_PI * (x - 0.25 * q);
    let t2 = theta * theta;
    let s = theta
        * (1.0
            + t2 * (-1.0 / 6.0
                + t2 * (1.0 / 120.0
                    + t2 * (-1.0 / 5040.0
                        + t2 * (1.0 / 362_880.0
                            + t2 * (-1.0 / 39_916_800.0
                                + t2 * (1.0 / 6_227_020_800.0
                                    + t2 * (-1.0 / 1_307_674_368_000.0
                                        + t2 * (1.0 / 355_687_428_096_000.0)))))))));
    let c = 1.0
        + t2 * (-0.5
            + t2 * (1.0 / 24.0
                + t2 * (-1.0 / 720.0
                    + t2 * (1.0 / 40_320.0
                        + t2 * (-1.0 / 3_628_800.0
                            + t2 * (1.0 / 479_001_600.0
                                + t2 * (-1.0 / 87_178_291_200.0
                                    + t2 * (1.0 / 20_922_789_888_000.0))))))));
    // The quadrant q mod 4 (two's complement bits, as rem_euclid): odd q swaps the pair,
    // q mod 4 ≥ 2 negates it. Selects and a multiplication by ±1 (exact) instead of a branch
    // per point, so the flow's loop over the points has none.
    let quadrant = q as i64;
    let (s, c) = if quadrant & 1 == 1 { (c, -s) } else { (s, c) };
    let sign = if quadrant & 2 == 2 { -1.0 } else { 1.0 };
    (sign * s, sign * c)
}

/// `y.round_ties_even()` without the libm call it compiles to on baseline x86-64 (no SSE4.1):
/// adding and subtracting 1.5 · 2^52 rounds to the nearest integer, ties to even, for
/// |y| < 2^51 (the sum's spacing is 1 there). Larger |y| take the library path.
#[inline]
fn round_ties_even(y: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    if y.abs() < 2_251_799_813_685_248.0 {
        (y + SHIFT) - SHIFT
    } else {
        y.round_ties_even()
    }
}

/// u = (A sin 2πz + B cos 2πy, C sin 2πx + A cos 2πz, B sin 2πy + C cos 2πx).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbcFlow {
    /// A: amplitude of the sin 2πz / cos 2πz terms.
    pub a: f64,
    /// B: amplitude of the cos 2πy / sin 2πy terms.
    pub b: f64,
    /// C: amplitude of the sin 2πx / cos 2πx terms.
    pub c: f64,
}

impl AbcFlow {
    /// The flow with these coefficients as given (no normalisation; [`FlowSpec::build`]
    /// normalises to A² + B² + C² = 1).
    ///
    /// [`FlowSpec::build`]: super::FlowSpec::build
    pub fn new(a: f64, b: f64, c: f64) -> Self {
        Self { a, b, c }
    }
}

impl Flow for AbcFlow {
    #[inline]
    fn velocity(&self, x: [f64; 3], _: f64) -> [f64; 3] {
        let [(sx, cx), (sy, cy), (sz, cz)] =
            [sin_cos_2pi(x[0]), sin_cos_2pi(x[1]), sin_cos_2pi(x[2])];
        [
            self.a * sz + self.b * cy,
            self.c * sx + self.a * cz,
            self.b * sy + self.c * cx,
        ]
    }

    // Always: the flow stage's loop over the points (`Flow::velocity_along`) is then one
    // body, without a call per point.
    #[inline(always)]
    fn velocity_and_gradient(&self, x: [f64; 3], _: f64) -> ([f64; 3], [[f64; 3]; 3]) {
        let [(sx, cx), (sy, cy), (sz, cz)] =
            [sin_cos_2pi(x[0]), sin_cos_2pi(x[1]), sin_cos_2pi(x[2])];
        let k = TWO_PI;
        (
            [
                self.a * sz + self.b * cy,
                self.c * sx + self.a * cz,
                self.b * sy + self.c * cx,
            ],
            [
                [0.0, -k * self.b * sy, k * self.a * cz],
                [k * self.c * cx, 0.0, -k * self.a * sz],
                [-k * self.c * sx, k * self.b * cy, 0.0],
            ],
        )
    }

    #[inline]
    fn gradient(&self, x: [f64; 3], _: f64) -> [[f64; 3]; 3] {
        let [(sx, cx), (sy, cy), (sz, cz)] =
            [sin_cos_2pi(x[0]), sin_cos_2pi(x[1]), sin_cos_2pi(x[2])];
        let k = TWO_PI;
        [
            [0.0, -k * self.b * sy, k * self.a * cz],
            [k * self.c * cx, 0.0, -k * self.a * sz],
            [-k * self.c * sx, k * self.b * cy, 0.0],
        ]
    }
}

/// One row of Favier's Table I.
#[derive(Clone, Copy, Debug)]
pub struct TableRow {
    pub label: &'static str,
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub phi: f64,
    pub psi: f64,
    /// FTLE quoted from Alexakis (2011) as plotted in Favier Fig. 5, where known; `None` when the
    /// value must be measured (see [`super::finite_time_lyapunov`]).
    pub ftle_reference: Option<f64>,
}

impl TableRow {
    pub fn abc(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }
}

const S3: f64 = 0.577_350_269_189_625_8;

/// Favier, Table I: the 14 ABC flows of the study (coefficients as printed, four decimals).
pub const TABLE_I: &[TableRow] = &[
    row("RF", 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.25, 0.5),
    row("111", S3, S3, S3, 0.25, f64::NAN),
    row("L1", 0.9823, 0.1325, 0.1325, 0.25, 0.06),
    row("L2", 0.7501, 0.4676, 0.4676, 0.25, 0.23),
    row("L3", 0.9354, 0.2499, 0.2499, 0.25, 0.115),
    row("L4", 0.8526, 0.3695, 0.3695, 0.25, 0.175),
    row("L5", 0.2181, 0.6901, 0.6901, 0.25, 0.43),
    row("L6", 0.1253, 0.7015, 0.7015, 0.25, 0.46),
    row("L7", 0.9603, 0.1973, 0.1973, 0.25, 0.09),
    row("L8", 0.5358, 0.5970, 0.5970, 0.25, 0.32),
    row("L9", 0.8090, 0.4156, 0.4156, 0.25, 0.2),
    row("L10", 0.8838, 0.3309, 0.3309, 0.25, 0.155),
    row("L11", 0.8763, 0.4479, 0.1773, 0.12, 0.16),
    row("L12", 0.4540, 0.8800, 0.1394, 0.05, 0.35),
];

/// Angles are given in units of π; ψ = NaN stands for arctan √2 (the 111 flow).
const fn row(label: &'static str, a: f64, b: f64, c: f64, phi_pi: f64, psi_pi: f64) -> TableRow {
    let psi = if psi_pi.is_nan() {
        0.955_316_618_124_509_3 // arctan(√2)
    } else {
        psi_pi * PI
    };
    TableRow {
        label,
        a,
        b,
        c,
        phi: phi_pi * PI,
        psi,
        ftle_reference: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The shifted rounding is the library's, ties and signs included (up to the sign of a
    /// zero result, which `sin_cos_2pi` reads only through x − q/4).
    #[test]
    fn shifted_rounding_matches_round_ties_even() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let ties = (-2000..2000).map(|k| k as f64 + 0.5);
        let spread = (0..20_000).map(|_| rng.gen_range(-1e6..1e6));
        let huge = [2f64.powi(51) - 0.5, 2f64.powi(51) + 1.0, 1e300, -3.5e17];
        for y in ties.chain(spread).chain(huge) {
            let (ours, std) = (round_ties_even(y), y.round_ties_even());
            assert!(ours == std, "{y}: {ours} against {std}");
        }
    }

    #[test]
    fn fast_sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        for k in -200_000..200_000 {
            let x = k as f64 * 1.234_567e-4 + 1e-9 * (k % 7) as f64;
            let (s, c) = sin_cos_2pi(x);
            let (rs, rc) = (TWO_PI * x).sin_cos();
            worst = worst.max((s - rs).abs()).max((c - rc).abs());
        }
        // libm itself carries the rounding of 2πx (≈ |2πx|·eps ≈ 4e-14 at |x| = 25).
        assert!(worst < 1e-13, "max difference {worst:e}");
        let (s, c) = sin_cos_2pi(0.25);
        assert_eq!((s, c.abs() < 1e-16), (1.0, true));
    }
}
