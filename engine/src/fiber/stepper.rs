//! Semi-implicit BDF (SBDF / IMEX-BDF, Ascher, Ruuth & Wetton 1995): for y' = F(y) + G(y) with
//! G implicit,  (a0 y^{n+1} − Σ_j a_j y^{n+1−j}) / dt = Σ_j b_j F(y^{n+1−j}) + G(y^{n+1}).
//! The stepper knows only these coefficients and the history; the fiber model supplies F and G.

/// BDF coefficients of order k: (a0, [a_1..a_k], [b_1..b_k]).
pub fn coefficients(order: usize) -> (f64, &'static [f64], &'static [f64]) {
    match order {
        1 => (1.0, &[1.0], &[1.0]),
        2 => (1.5, &[2.0, -0.5], &[2.0, -1.0]),
        3 => (11.0 / 6.0, &[3.0, -1.5, 1.0 / 3.0], &[3.0, -3.0, 1.0]),
        _ => panic!("BDF order {order} is not supported (validated upstream)"),
    }
}

/// History of one field, newest level first.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct History<T> {
    /// Levels, newest first.
    pub levels: Vec<Vec<T>>,
}

impl<T: Copy> History<T> {
    /// An empty history.
    pub fn new() -> Self {
        Self { levels: Vec::new() }
    }

    /// Pushes a new newest level, keeping at most `depth`.
    pub fn push(&mut self, level: Vec<T>, depth: usize) {
        self.levels.insert(0, level);
        self.levels.truncate(depth);
    }

    /// Recycles the oldest level's allocation when full.
    pub fn push_from(&mut self, src: &[T], depth: usize) {
        if self.levels.len() >= depth {
            let mut old = self.levels.pop().expect("depth ≥ 1");
            old.copy_from_slice(src);
            self.levels.insert(0, old);
        } else {
            self.levels.insert(0, src.to_vec());
        }
    }

    /// Pushes `level` as the newest level, keeping at most `depth`; when full, `level` gets
    /// the oldest level's buffer (stale: for a caller that overwrites it before reading), so
    /// that nothing is copied.
    pub fn push_swap(&mut self, level: &mut Vec<T>, depth: usize) {
        if self.levels.len() >= depth {
            let mut old = self.levels.pop().expect("depth ≥ 1");
            std::mem::swap(&mut old, level);
            self.levels.insert(0, old);
        } else {
            self.levels.insert(0, level.clone());
        }
    }

    /// The newest level (panics when empty).
    pub fn newest(&self) -> &[T] {
        &self.levels[0]
    }
}

impl<T: Copy> Default for History<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// Σ_j c_j h_j over the first `c.len()` levels, for vector fields.
pub fn combine3(h: &History<[f64; 3]>, c: &[f64], out: &mut [[f64; 3]]) {
    out.iter_mut().for_each(|o| *o = [0.0; 3]);
    for (cj, level) in c.iter().zip(&h.levels) {
        for (o, v) in out.iter_mut().zip(level) {
            o[0] += cj * v[0];
            o[1] += cj * v[1];
            o[2] += cj * v[2];
        }
    }
}

/// Σ_j c_j h_j over the first `c.len()` levels, for scalar fields.
pub fn combine(h: &History<f64>, c: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for (cj, level) in c.iter().zip(&h.levels) {
        for (o, v) in out.iter_mut().zip(level) {
            *o += cj * v;
        }
    }
}

/// The extrapolated and summed terms of one step (stage 6), from the histories.
pub(super) struct Extrapolation {
    /// E* = Σ b_j E^{n+1−j}.
    pub e: Vec<[f64; 3]>,
    /// T* = Σ b_j T^{n+1−j} and its derivative T*_s.
    pub t_star: Vec<f64>,
    pub t_s: Vec<f64>,
    /// Σ a_j X^{n+1−j} and Σ a_j V^{n+1−j}.
    pub sum_x: Vec<[f64; 3]>,
    pub sum_v: Vec<[f64; 3]>,
}

impl Extrapolation {
    pub fn new(n: usize) -> Self {
        Self {
            e: vec![[0.0; 3]; n],
            t_star: vec![0.0; n],
            t_s: vec![0.0; n],
            sum_x: vec![[0.0; 3]; n],
            sum_v: vec![[0.0; 3]; n],
        }
    }

    /// The sums with BDF coefficients `a` and extrapolation weights `b`; `d1` differentiates T*.
    pub fn compute(
        &mut self,
        (a, b): (&[f64], &[f64]),
        explicit: &History<[f64; 3]>,
        tension: &History<f64>,
        x: &History<[f64; 3]>,
        v: &History<[f64; 3]>,
        d1: &super::fd::Stencil,
    ) {
        combine3(explicit, b, &mut self.e);
        combine(tension, b, &mut self.t_star);
        combine3(x, a, &mut self.sum_x);
        combine3(v, a, &mut self.sum_v);
        d1.apply(&self.t_star, &mut self.t_s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_are_consistent() {
        for k in 1..=3 {
            let (a0, a, b) = coefficients(k);
            // Constants are preserved and extrapolation is exact for constants.
            assert!((a0 - a.iter().sum::<f64>()).abs() < 1e-14);
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            // Derivative of y = t is exact: a0·1 − Σ a_j (1 − j) = 1 (dt = 1, t_{n+1} = 1).
            let d: f64 = a0
                - a.iter()
                    .enumerate()
                    .map(|(j, aj)| aj * (1.0 - (j + 1) as f64))
                    .sum::<f64>();
            assert!((d - 1.0).abs() < 1e-14);
        }
    }
}
