//! The ABC family (Arnold–Beltrami–Childress), as parametrised in Favier, eq. (9), and Table I.

use super::Flow;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

const TWO_PI: f64 = 2.0 * PI;

/// u = (A sin 2πz + B cos 2πy, C sin 2πx + A cos 2πz, B sin 2πy + C cos 2πx).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbcFlow {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl AbcFlow {
    pub fn new(a: f64, b: f64, c: f64) -> Self {
        Self { a, b, c }
    }
}

impl Flow for AbcFlow {
    #[inline]
    fn velocity(&self, x: [f64; 3], _: f64) -> [f64; 3] {
        let (sx, cx) = (TWO_PI * x[0]).sin_cos();
        let (sy, cy) = (TWO_PI * x[1]).sin_cos();
        let (sz, cz) = (TWO_PI * x[2]).sin_cos();
        [
            self.a * sz + self.b * cy,
            self.c * sx + self.a * cz,
            self.b * sy + self.c * cx,
        ]
    }

    #[inline]
    fn velocity_and_gradient(&self, x: [f64; 3], _: f64) -> ([f64; 3], [[f64; 3]; 3]) {
        let (sx, cx) = (TWO_PI * x[0]).sin_cos();
        let (sy, cy) = (TWO_PI * x[1]).sin_cos();
        let (sz, cz) = (TWO_PI * x[2]).sin_cos();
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
        let (sx, cx) = (TWO_PI * x[0]).sin_cos();
        let (sy, cy) = (TWO_PI * x[1]).sin_cos();
        let (sz, cz) = (TWO_PI * x[2]).sin_cos();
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
