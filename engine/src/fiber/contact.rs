//! Self-contact (Favier eq. 12): F_c^{ij} = F0 (1 − |d|/2r0)² d/|d| for |d| < 2 r0 between grid
//! points that are distant along the fiber. Candidate pairs come from a hashed cell list with a
//! Verlet skin (rebuilt only when some point has moved half the skin), so a step costs O(N) for
//! the displacement check plus the candidates, and a rebuild O(N) plus the candidates.
//!
//! Arc-length exclusion: points closer than π r0 along the fiber never interact. A fiber bent
//! with radius of curvature R ≥ r0 keeps points further than π r0 apart in arc length at a
//! chord 2R sin(Δs/2R) ≥ 2 r0 up to Δs = π r0, so the exclusion removes exactly the pairs that
//! would repel merely because they are neighbours on a smoothly bent fiber. It is also at least
//! one grid spacing (validation keeps spacing ≤ 2 r0), so adjacent points never interact.

/// Pairwise contact forces, their linearisation, and the diagnostics that come with them.
///
/// Units: Favier's F_c^{ij} is a force per unit length acting at grid point i. A pair p = (i, j)
/// therefore carries the integrated force P_p = w_p f(d) n̂ with w_p = ½(q_i + q_j) (q: the
/// trapezoid weights), which is exactly f(d) ds on a uniform grid, and −P_p acts on j.
///
/// Spreading: P_p is spread along the fiber around i (and −P_p around j) with a Gaussian of
/// arc-length width σ = max(r0, c ds_max) (c = `Numerics::contact_spreading`, default 2), normalised against the quadrature weights, so the
/// discrete ∫F_c ds is Σ_p (P_p − P_p) = 0 to rounding. The direction n̂ is the paper's d_ij; the
/// discrete torque Σ_p (X̄_i − X̄_j) × P_p (X̄ the kernel-averaged positions) is then small but
/// not zero on curved strands.
/// Why spread at all: a force on a single grid point is not resolved by the high-order
/// derivatives that the tension equation takes of it (measured: L7, λ = 4, Γ = 1e-3 failed at
/// t ≈ 11 for every dt tried without it).
///
/// Stiffness: k_p = −w_p f'(d) = w_p F0 (1 − d/2r0)/r0 reaches w_p F0/r0 ≈ 1.6e3 per pair at
/// 64 points per unit length, far beyond what an explicit step of 2e-3 can follow (the
/// oscillation ω = √(k/St) of a pressed pair gives ω dt ≈ 5). The integrator therefore treats
/// contact linearly implicitly by default (`Numerics::implicit_contact`), with the normal
/// stiffness of every active pair in `pairs`.
pub struct ContactModel {
    pub f0: f64,
    pub range: f64,
    pub exclusion: f64,
    /// Verlet skin: candidates are kept within range + skin.
    pub skin: f64,
    /// The cell list of the last rebuild: each point's half-cell and its cell's key, and the
    /// points grouped by the hash bucket of their key (bucket b: `bucket_points[bucket_start[b]..
    /// bucket_start[b + 1]]`, in increasing order).
    cell_of: Vec<[i64; 3]>,
    point_key: Vec<u64>,
    bucket_start: Vec<u32>,
    bucket_points: Vec<u32>,
    candidates: Vec<(u32, u32)>,
    reference: Vec<[f64; 3]>,
    /// Number of candidate-list rebuilds (for the benchmark's breakdown).
    pub rebuilds: u64,
    /// Active pairs of the last evaluation, in candidate order.
    pub pairs: Vec<ContactPair>,
    pub min_distance: f64,
    /// Spreading kernel of source point i: density weights over points
    /// `kernel_start[i]..` with Σ_l q_l K_li = 1.
    kernel_start: Vec<usize>,
    kernel: Vec<Vec<f64>>,
    /// The trapezoid weights q of the grid.
    quad: Vec<f64>,
    /// [`super::Physics::contact_normalised_to`]: pair weight q_i q_j n instead of
    /// ½(q_i + q_j).
    normalised_to: Option<f64>,
    /// Integrated pair forces summed per source point (before spreading).
    pub(crate) raw: Vec<[f64; 3]>,
}

/// One pair within range: the unit normal n̂ (from j towards i) and its linearised stiffness
/// k_p = −w_p f'(d) (force per unit displacement along n̂, integrated over the pair's arc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPair {
    pub i: u32,
    pub j: u32,
    pub normal: [f64; 3],
    pub stiffness: f64,
}

/// Verlet skin in radii. Candidates within range + skin = 6 r0. Results do not depend on it
/// (the in-range pairs are summed in sorted order); measured at λ = 12, N = 1536, 20 turnover
/// times: 2 r0 rebuilt the list every 4.9 steps (search 69 ms per turnover time), 4 r0 every
/// 9.4 steps (36 ms, with 7 ms instead of 4 for the larger candidate list).
const SKIN_RADII: f64 = 4.0;

const CELL_BITS: u64 = 21;
const CELL_OFFSET: i64 = 1 << (CELL_BITS - 1);

fn cell_key(c: [i64; 3]) -> u64 {
    let m = (1u64 << CELL_BITS) - 1;
    let f = |v: i64| ((v + CELL_OFFSET) as u64) & m;
    (f(c[0]) << (2 * CELL_BITS)) | (f(c[1]) << CELL_BITS) | f(c[2])
}

impl ContactModel {
    /// `s`: grid arc lengths; `quad`: their trapezoid weights.
    pub fn new(f0: f64, radius: f64, spreading: f64, s: &[f64], quad: &[f64]) -> Self {
        let n = s.len();
        let ds_max = s.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        let sigma = radius.max(spreading * ds_max);
        let mut kernel_start = Vec::with_capacity(n);
        let mut kernel = Vec::with_capacity(n);
        for i in 0..n {
            let lo = s.partition_point(|&x| x < s[i] - 3.0 * sigma);
            let hi = s.partition_point(|&x| x <= s[i] + 3.0 * sigma);
            let w: Vec<f64> = (lo..hi)
                .map(|k| (-0.5 * ((s[k] - s[i]) / sigma).powi(2)).exp())
                .collect();
            let total: f64 = w.iter().zip(&quad[lo..hi]).map(|(w, q)| w * q).sum();
            kernel_start.push(lo);
            kernel.push(w.into_iter().map(|x| x / total).collect());
        }
        Self {
            kernel_start,
            kernel,
            quad: quad.to_vec(),
            normalised_to: None,
            raw: vec![[0.0; 3]; n],
            f0,
            range: 2.0 * radius,
            exclusion: std::f64::consts::PI * radius,
            skin: SKIN_RADII * radius,
            cell_of: Vec::new(),
            point_key: Vec::new(),
            bucket_start: Vec::new(),
            bucket_points: Vec::new(),
            candidates: Vec::new(),
            reference: Vec::new(),
            rebuilds: 0,
            pairs: Vec::new(),
            min_distance: f64::INFINITY,
        }
    }

    /// The law per unit length, equal to the paper's at `n` points per unit length
    /// ([`super::Physics::contact_normalised_to`]); `None`: the paper's per-pair law.
    pub fn normalised_to(mut self, n: Option<f64>) -> Self {
        self.normalised_to = n;
        self
    }

    /// Candidate pairs in the current Verlet list.
    pub fn candidates(&self) -> usize {
        self.candidates.len()
    }

    /// Density weights K_li of source point `i` over points `start..start + len`.
    pub fn kernel(&self, i: usize) -> (usize, &[f64]) {
        (self.kernel_start[i], &self.kernel[i])
    }

    /// The neighbour search: rebuilds the candidate list when the Verlet criterion asks for it.
    /// Call before [`ContactModel::forces`] with the same positions.
    pub fn update_candidates(&mut self, x: &[[f64; 3]], s: &[f64]) {
        if self.needs_rebuild(x) {
            self.rebuild(x, s);
        }
    }

    /// Stage 3 of a step, after [`ContactModel::update_candidates`]: F_c and ∂_s F_c (by
    /// `d1`) into `fields`, which records whether any pair is in range.
    pub(super) fn step_forces(
        &mut self,
        x: &[[f64; 3]],
        d1: &super::fd::Stencil,
        fields: &mut super::fields::Fields,
    ) {
        fields.contact = self.forces(x, &mut fields.fc);
        if fields.contact {
            d1.apply3(&fields.fc, &mut fields.fcs);
        }
    }

    /// Contact force density at each point, written to `force` only when some pair is in range
    /// (returns whether one is; otherwise `force` is left untouched and must be read as zero).
    /// The candidates must be current ([`ContactModel::update_candidates`]).
    pub fn forces(&mut self, x: &[[f64; 3]], force: &mut [[f64; 3]]) -> bool {
        for p in &self.pairs {
            self.raw[p.i as usize] = [0.0; 3];
            self.raw[p.j as usize] = [0.0; 3];
        }
        self.pairs.clear();
        self.min_distance = f64::INFINITY;
        let r2 = self.range * self.range;
        // Sorted candidate order fixes the summation order, so results do not depend on when
        // the list was last rebuilt (a restored run rebuilds at a different step).
        for c in 0..self.candidates.len() {
            let (i, j) = self.candidates[c];
            let (i, j) = (i as usize, j as usize);
            let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if d2 >= r2 {
                continue;
            }
            let dist = d2.sqrt();
            self.min_distance = self.min_distance.min(dist);
            if dist == 0.0 {
                continue; // direction undefined; neighbours will push apart
            }
            // The paper's direction d_ij. (The direction of the spread positions X̄_i − X̄_j
            // would make the discrete torque vanish exactly, but with σ ≈ 4 r0 it tilts the
            // force off the normal on curved strands: measured, 7 of 8 stress realizations then
            // ended in strand passages.)
            let normal = [d[0] / dist, d[1] / dist, d[2] / dist];
            let gap = 1.0 - dist / self.range;
            let weight = match self.normalised_to {
                None => 0.5 * (self.quad[i] + self.quad[j]),
                Some(n) => self.quad[i] * self.quad[j] * n,
            };
            let mag = weight * self.f0 * gap * gap;
            for k in 0..3 {
                self.raw[i][k] += mag * normal[k];
                self.raw[j][k] -= mag * normal[k];
            }
            self.pairs.push(ContactPair {
                i: i as u32,
                j: j as u32,
                normal,
                stiffness: weight * self.f0 * gap / (0.5 * self.range),
            });
        }
        if self.pairs.is_empty() {
            return false;
        }
        force.iter_mut().for_each(|f| *f = [0.0; 3]);
        for (i, f) in self.raw.iter().enumerate() {
            if *f == [0.0; 3] {
                continue;
            }
            let lo = self.kernel_start[i];
            for (k, w) in self.kernel[i].iter().enumerate() {
                for c in 0..3 {
                    force[lo + k][c] += w * f[c];
                }
            }
        }
        true
    }

    /// Verlet criterion: pair distances change by at most |δ_i − c| + |δ_j − c| for the
    /// displacements δ since the list was built and any common vector c; with c the mean
    /// displacement, a fiber carried along by the flow keeps its list for longer.
    fn needs_rebuild(&self, x: &[[f64; 3]]) -> bool {
        if self.reference.len() != x.len() {
            return true;
        }
        // Any c keeps the bound valid and the rebuilds only decide when the list is fresh,
        // not the forces: a multiplication by 1/N instead of 3N divisions per step.
        let inv_n = 1.0 / x.len() as f64;
        let mut mean = [0.0; 3];
        for (p, q) in x.iter().zip(&self.reference) {
            for k in 0..3 {
                mean[k] += (p[k] - q[k]) * inv_n;
            }
        }
        let limit = 0.25 * self.skin * self.skin;
        x.iter().zip(&self.reference).any(|(p, q)| {
            let d = map3(|k| p[k] - q[k] - mean[k]);
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > limit
        })
    }

    /// Candidate pairs within range + skin (= a), from a cell list hashed into 2N–4N buckets
    /// by a counting sort. The cells have edge 2a, so that the points within a of a point lie
    /// in 2 × 2 × 2 of them, picked by the half of its cell it is in: 8 buckets to look up
    /// where cells of edge a need 27, and where a sorted list took two binary searches per
    /// neighbouring column of cells. The candidates are every pair within a, however they are
    /// found, sorted.
    fn rebuild(&mut self, x: &[[f64; 3]], s: &[f64]) {
        let n = x.len();
        let size = self.range + self.skin;
        // Half-cells of edge a / (1 − 1e-9): a multiplication instead of three divisions per
        // point, and a margin far above its rounding (1e-14 relative) keeps two points closer
        // than a in neighbouring half-cells.
        let per_half = (1.0 - 1e-9) / size;
        self.cell_of.clear();
        self.cell_of.extend(
            x.iter()
                .map(|p| map3i(|k| (p[k] * per_half).floor() as i64)),
        );
        self.point_key.clear();
        self.point_key.extend(
            self.cell_of
                .iter()
                .map(|&h| cell_key(map3i(|k| h[k].div_euclid(2)))),
        );
        let bits = (2 * n).next_power_of_two().trailing_zeros();
        let bucket = |key: u64| (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize;
        let buckets = 1 << bits;
        // Counting sort: counts, inclusive prefix sums (each bucket's end), then the points
        // placed from the last, which leaves bucket_start[b] at bucket b's start.
        let start = &mut self.bucket_start;
        start.clear();
        start.resize(buckets + 1, 0);
        for &key in &self.point_key {
            start[bucket(key)] += 1;
        }
        for b in 1..buckets {
            start[b] += start[b - 1];
        }
        start[buckets] = n as u32;
        self.bucket_points.resize(n, 0);
        for (i, &key) in self.point_key.iter().enumerate().rev() {
            let b = bucket(key);
            start[b] -= 1;
            self.bucket_points[start[b] as usize] = i as u32;
        }
        self.candidates.clear();
        let r2 = size * size;
        // Consecutive points mostly share a half-cell: reuse the last one's non-empty
        // neighbours (cell key, bucket).
        let mut last_half: Option<[i64; 3]> = None;
        let mut near = [(0u64, 0u32, 0u32); 8];
        let mut occupied = 0;
        for i in 0..n {
            let h = self.cell_of[i];
            if last_half != Some(h) {
                // Half-cells h−1 ..= h+1 lie in cells lo and lo + 1.
                let lo = map3i(|k| (h[k] - 1).div_euclid(2));
                occupied = 0;
                for dx in 0..=1 {
                    for dy in 0..=1 {
                        for dz in 0..=1 {
                            let key = cell_key([lo[0] + dx, lo[1] + dy, lo[2] + dz]);
                            let b = bucket(key);
                            let (from, to) = (start[b], start[b + 1]);
                            if from < to {
                                near[occupied] = (key, from, to);
                                occupied += 1;
                            }
                        }
                    }
                }
                last_half = Some(h);
            }
            let first = self.candidates.len();
            for &(key, from, to) in &near[..occupied] {
                // A bucket's points increase, and so does s: from the last down to the first
                // that is not past i by the exclusion.
                for &j in self.bucket_points[from as usize..to as usize].iter().rev() {
                    let j = j as usize;
                    if j <= i || s[j] - s[i] < self.exclusion {
                        break;
                    }
                    if self.point_key[j] != key {
                        continue;
                    }
                    let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
                    if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < r2 {
                        self.candidates.push((i as u32, j as u32));
                    }
                }
            }
            // Pairs come in increasing i: sorting each point's own is sorting the list.
            self.candidates[first..].sort_unstable();
        }
        self.reference.clear();
        self.reference.extend_from_slice(x);
        self.rebuilds += 1;
    }
}

/// `[f(0), f(1), f(2)]` for cell coordinates.
#[inline(always)]
fn map3i(f: impl Fn(usize) -> i64) -> [i64; 3] {
    [f(0), f(1), f(2)]
}

/// `[f(0), f(1), f(2)]`, always inlined (`[0, 1, 2].map` was not, in the step's hot loops).
#[inline(always)]
fn map3(f: impl Fn(usize) -> f64) -> [f64; 3] {
    [f(0), f(1), f(2)]
}

/// Signed volume of the tetrahedron (p1, p2, q1, q2).
fn orientation(p1: [f64; 3], p2: [f64; 3], q1: [f64; 3], q2: [f64; 3]) -> f64 {
    let a = sub(p2, p1);
    let b = sub(q1, p1);
    let c = sub(q2, p1);
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// Parameters (u, v) of the closest points of segments p(u) = p1 + u(p2−p1), q(v) likewise.
pub(crate) fn closest_parameters(
    p1: [f64; 3],
    p2: [f64; 3],
    q1: [f64; 3],
    q2: [f64; 3],
) -> (f64, f64, f64) {
    let d1 = sub(p2, p1);
    let d2 = sub(q2, q1);
    let r = sub(p1, q1);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    let (b, c) = (dot(d1, d2), dot(d1, r));
    let denom = a * e - b * b;
    let mut u = if denom > 1e-300 {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut v = (b * u + f) / e;
    if v < 0.0 {
        v = 0.0;
        u = (-c / a).clamp(0.0, 1.0);
    } else if v > 1.0 {
        v = 1.0;
        u = ((b - c) / a).clamp(0.0, 1.0);
    }
    let pu = lerp(p1, p2, u);
    let qv = lerp(q1, q2, v);
    let g = sub(pu, qv);
    (u, v, dot(g, g).sqrt())
}

/// Detects a strand passage between two states of the polyline, for the segments next to the
/// given point pairs (a crossing needs endpoints within 2 r0 when segments are ≤ 2 r0 long).
/// Returns the first crossing segment pair (lowest indices first).
pub fn find_crossing(
    before: &[[f64; 3]],
    after: &[[f64; 3]],
    candidate_pairs: impl IntoIterator<Item = (u32, u32)>,
) -> Option<(usize, usize)> {
    let n = before.len();
    let mut found: Option<(usize, usize)> = None;
    for (pi, pj) in candidate_pairs {
        let (pi, pj) = (pi as usize, pj as usize);
        for a in pi.saturating_sub(1)..=pi.min(n - 2) {
            for b in pj.saturating_sub(1)..=pj.min(n - 2) {
                if b < a + 2 {
                    continue;
                }
                let v0 = orientation(before[a], before[a + 1], before[b], before[b + 1]);
                let v1 = orientation(after[a], after[a + 1], after[b], after[b + 1]);
                if v0 == 0.0 || v0 * v1 >= 0.0 {
                    continue;
                }
                // At the coplanar instant the segments either intersect or pass beside.
                let tau = v0 / (v0 - v1);
                let at = |k: usize| lerp(before[k], after[k], tau);
                let (u, v, dist) = closest_parameters(at(a), at(a + 1), at(b), at(b + 1));
                let moved = [a, a + 1, b, b + 1]
                    .iter()
                    .map(|&k| {
                        let d = sub(after[k], before[k]);
                        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
                    })
                    .fold(0.0, f64::max);
                if u > 0.0 && u < 1.0 && v > 0.0 && v < 1.0 && dist <= 2.0 * moved {
                    let pair = (a, b);
                    if found.is_none_or(|f| pair < f) {
                        found = Some(pair);
                    }
                }
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_follows_the_quadratic_law_and_excludes_neighbours() {
        // Two points 0.01 apart in space but far apart along the fiber. The pair force is
        // checked before smoothing (on this coarse grid the kernel spans every point).
        let s = [0.0, 0.5, 1.0];
        let q = [0.25, 0.5, 0.25];
        let mut c = ContactModel::new(1e3, 0.01, 2.0, &s, &q);
        let x = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.01, 0.0, 0.0]];
        let mut f = [[0.0; 3]; 3];
        c.update_candidates(&x, &s);
        assert!(c.forces(&x, &mut f));
        // Integrated over the pair's arc w = ½(q_0 + q_2) = 0.25.
        let expected = 0.25 * 1e3 * (1.0 - 0.01 / 0.02_f64).powi(2);
        let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!(
            (norm(c.raw[0]) - expected).abs() < 1e-9 && (norm(c.raw[2]) - expected).abs() < 1e-9
        );
        assert_eq!(c.raw[0].map(|v| -v), c.raw[2]);
        assert_eq!(c.pairs.len(), 1);
        // Smoothing along the fiber keeps the integrated force (zero: action = reaction).
        let total: f64 = f.iter().zip(&q).map(|(v, w)| v[0] * w).sum();
        assert!(total.abs() < 1e-9, "{total}");
        // Within the exclusion length: no force.
        let s = [0.0, 0.5, 0.02];
        let mut c = ContactModel::new(1e3, 0.01, 2.0, &s, &q);
        c.update_candidates(&x, &s);
        assert!(!c.forces(&x, &mut f));
        assert!(c.pairs.is_empty());
    }

    /// Contact is an internal force: on the clustered grid, ∫F_c ds vanishes to rounding
    /// (relative to the total pair force) in a dense, arc-close configuration; the torque
    /// ∫X × F_c ds is small against the force times the kernel width.
    #[test]
    fn contact_conserves_momentum_on_a_clustered_grid() {
        let length = 2.0;
        let s = crate::fiber::grid_points(length, 192, 0.25);
        let n = s.len();
        let mut quad = vec![0.0; n];
        for i in 0..n - 1 {
            let h = s[i + 1] - s[i];
            quad[i] += 0.5 * h;
            quad[i + 1] += 0.5 * h;
        }
        // A tight helix (pitch ~ 1.6 r0) folds the fiber onto itself: many arc-close pairs.
        let (radius, pitch) = (0.03, 0.016);
        let turn = 2.0 * std::f64::consts::PI * radius;
        let x: Vec<[f64; 3]> = s
            .iter()
            .map(|&si| {
                let a = si / turn * 2.0 * std::f64::consts::PI;
                [radius * a.cos(), radius * a.sin(), pitch * si / turn]
            })
            .collect();
        let mut c = ContactModel::new(1e3, 0.01, 2.0, &s, &quad);
        let mut f = vec![[0.0; 3]; n];
        c.update_candidates(&x, &s);
        assert!(c.forces(&x, &mut f));
        assert!(c.pairs.len() > 50, "{} pairs", c.pairs.len());
        let scale: f64 = c
            .raw
            .iter()
            .map(|r| (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt())
            .sum();
        let (mut net, mut torque) = ([0.0; 3], [0.0; 3]);
        for l in 0..n {
            let (p, q) = (x[l], f[l]);
            let t = [
                p[1] * q[2] - p[2] * q[1],
                p[2] * q[0] - p[0] * q[2],
                p[0] * q[1] - p[1] * q[0],
            ];
            for k in 0..3 {
                net[k] += quad[l] * q[k];
                torque[k] += quad[l] * t[k];
            }
        }
        for k in 0..3 {
            assert!(net[k].abs() < 1e-12 * scale, "net force {net:?} vs {scale}");
            assert!(
                torque[k].abs() < 0.05 * scale * 0.04,
                "torque {torque:?} vs {scale}"
            );
        }
    }

    /// Two antiparallel straight strands a distance `HAIRPIN_GAP` apart (a hairpin without
    /// its bend, on a uniform grid of `per_length` points per unit length): the spread contact
    /// force density on the node at x = 0.25, far from the cut and the ends, and the paper's
    /// nodal sum Σ_j f(d_ij) there.
    const HAIRPIN_GAP: f64 = 0.01;
    const HAIRPIN_F0: f64 = 1e3;
    const HAIRPIN_R0: f64 = 0.01;

    /// Normal component of the pair force at offset u along the strands.
    fn hairpin_normal_force(u: f64) -> f64 {
        let (f0, r0, d) = (HAIRPIN_F0, HAIRPIN_R0, HAIRPIN_GAP);
        let dist = (d * d + u * u).sqrt();
        if dist < 2.0 * r0 {
            f0 * (1.0 - dist / (2.0 * r0)).powi(2) * d / dist
        } else {
            0.0
        }
    }

    /// ∫ f du across the range (Simpson, 2000 intervals).
    fn hairpin_integral() -> f64 {
        let (r0, d) = (HAIRPIN_R0, HAIRPIN_GAP);
        let half_width = (4.0 * r0 * r0 - d * d).sqrt();
        let m = 2000;
        let h = 2.0 * half_width / m as f64;
        (0..=m)
            .map(|k| {
                let w = if k == 0 || k == m {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * hairpin_normal_force(-half_width + k as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0
    }

    /// (spread density, nodal sum) at the node x = 0.25.
    fn hairpin_density(per_length: usize, normalised_to: Option<f64>) -> (f64, f64) {
        let n = per_length + 1;
        let ds = 1.0 / per_length as f64;
        let s: Vec<f64> = (0..n).map(|k| k as f64 * ds).collect();
        let mut quad = vec![ds; n];
        quad[0] = 0.5 * ds;
        quad[n - 1] = 0.5 * ds;
        let x: Vec<[f64; 3]> = s
            .iter()
            .map(|&si| {
                if si < 0.5 {
                    [si, 0.0, 0.0]
                } else {
                    [1.0 - si, HAIRPIN_GAP, 0.0]
                }
            })
            .collect();
        let mut c =
            ContactModel::new(HAIRPIN_F0, HAIRPIN_R0, 1.0, &s, &quad).normalised_to(normalised_to);
        let mut f = vec![[0.0; 3]; n];
        c.update_candidates(&x, &s);
        assert!(c.forces(&x, &mut f));
        // The node at x = 0.25 is pushed towards −y.
        let i = per_length / 4;
        let nodal: f64 = (-10..=10)
            .map(|k| hairpin_normal_force(k as f64 * ds))
            .sum();
        (-f[i][1], nodal)
    }

    /// The paper's law is per pair of grid points, so the force density on a strand pressed
    /// against another is Σ_j f(d_ij) ≈ (1/ds) ∫ f(d(u)) du: it grows in proportion to the
    /// resolution and has no continuum limit (nor has the stiffness that the implicit step
    /// carries). Two antiparallel straight strands a distance d = r0 apart: the spread density
    /// equals the paper's nodal sum, and ds times it approaches the integral (Simpson) once a
    /// few points lie within 2 r0 (at 64 per unit length only three do: 9 % above).
    #[test]
    fn nodal_law_stiffens_in_proportion_to_the_resolution() {
        let integral = hairpin_integral();
        let mut densities = Vec::new();
        for (per_length, tolerance) in [(64usize, 0.12), (128, 0.01), (192, 0.01)] {
            let (density, nodal) = hairpin_density(per_length, None);
            let ds = 1.0 / per_length as f64;
            assert!((density / nodal - 1.0).abs() < 1e-9, "{density} vs {nodal}");
            assert!(
                (density * ds / integral - 1.0).abs() < tolerance,
                "{per_length} per unit length: {density} ds against {integral}"
            );
            densities.push(density);
        }
        assert!(
            (densities[2] / densities[1] - 1.5).abs() < 0.015,
            "{densities:?}"
        );
    }

    /// The law per unit length (`contact_normalised_to: n`) has the continuum limit
    /// n ∫ f du: the same density at 128 and 192 points per unit length (where the nodal law
    /// differs by 1.5×), within the quadrature's error of 64 points per unit length, and
    /// exactly the paper's at n points per unit length.
    #[test]
    fn law_per_unit_length_has_a_continuum_limit() {
        let n = 128.0;
        let limit = n * hairpin_integral();
        for (per_length, tolerance) in [(64usize, 0.12), (128, 0.01), (192, 0.01), (256, 0.01)] {
            let (density, _) = hairpin_density(per_length, Some(n));
            assert!(
                (density / limit - 1.0).abs() < tolerance,
                "{per_length} per unit length: {density} against the limit {limit}"
            );
        }
        let (normalised, _) = hairpin_density(128, Some(n));
        let (paper, _) = hairpin_density(128, None);
        assert_eq!(normalised.to_bits(), paper.to_bits());
        let (at_192, _) = hairpin_density(192, Some(n));
        assert!(
            (at_192 / normalised - 1.0).abs() < 0.015,
            "{at_192} vs {normalised}"
        );
    }

    #[test]
    fn detects_a_strand_passage_and_not_a_near_miss() {
        // Segment 0–1 along x at z = +h before and z = −h after; segment 2–3 along y at z = 0.
        let h = 0.004;
        let before = [
            [-0.01, 0.0, h],
            [0.01, 0.0, h],
            [0.0, -0.01, 0.0],
            [0.0, 0.01, 0.0],
        ];
        let mut after = before;
        after[0][2] = -h;
        after[1][2] = -h;
        assert_eq!(find_crossing(&before, &after, [(0, 3)]), Some((0, 2)));
        // Same motion but shifted sideways so the segments pass beside each other.
        let mut b2 = before;
        let mut a2 = after;
        for p in [0, 1] {
            b2[p][1] += 0.05;
            a2[p][1] += 0.05;
        }
        assert_eq!(find_crossing(&b2, &a2, [(0, 3)]), None);
    }
}
