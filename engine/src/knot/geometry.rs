//! Curves in space: closures of open chains, KMT triangle elimination, projection to a diagram.

use super::budget::Meter;
use super::diagram::Diagram;
use rand::Rng;

pub type Point = [f64; 3];

#[inline]
pub(crate) fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
pub(crate) fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
pub(crate) fn cross(a: Point, b: Point) -> Point {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
#[inline]
pub(crate) fn norm(a: Point) -> f64 {
    dot(a, a).sqrt()
}
#[inline]
fn axpy(a: Point, s: f64, d: Point) -> Point {
    [a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]]
}
fn unit(a: Point) -> Point {
    let n = norm(a);
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Nearly uniform directions on the sphere (Fibonacci lattice): the facet normals of the
/// polytope that stands in for the convex hull in the minimally-interfering closure.
pub(crate) fn sphere_directions(n: usize) -> Vec<Point> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2 * k + 1) as f64 / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * k as f64;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

fn centroid_radius(pts: &[Point]) -> (Point, f64) {
    let mut c = [0.0; 3];
    for p in pts {
        for k in 0..3 {
            c[k] += p[k];
        }
    }
    let inv = 1.0 / pts.len() as f64;
    c = [c[0] * inv, c[1] * inv, c[2] * inv];
    let r = pts.iter().map(|&p| norm(sub(p, c))).fold(0.0, f64::max);
    (c, r.max(f64::MIN_POSITIVE))
}

/// Appends an arc from `from` to `to` (both at distance `radius` from `c`) on that sphere,
/// in steps of at most 30°, so that every chord stays outside the sphere of radius `radius/2`.
fn push_arc(out: &mut Vec<Point>, c: Point, radius: f64, from: Point, to: Point) {
    let u = unit(sub(from, c));
    let v = unit(sub(to, c));
    let cosang = dot(u, v).clamp(-1.0, 1.0);
    let ang = cosang.acos();
    let mut w = sub(v, [u[0] * cosang, u[1] * cosang, u[2] * cosang]);
    if norm(w) < 1e-9 {
        if cosang > 0.0 {
            // Same direction: the two far points (nearly) coincide.
            out.push(from);
            if norm(sub(to, from)) > 1e-9 * radius {
                out.push(to);
            }
            return;
        }
        // Antipodal ends: go round through any perpendicular direction.
        let helper = if u[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        w = cross(u, helper);
    }
    let w = unit(w);
    let steps = (ang / (std::f64::consts::PI / 6.0)).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let a = ang * k as f64 / steps as f64;
        let d = [
            u[0] * a.cos() + w[0] * a.sin(),
            u[1] * a.cos() + w[1] * a.sin(),
            u[2] * a.cos() + w[2] * a.sin(),
        ];
        out.push(axpy(c, radius, d));
    }
}

/// Closes an open chain into a ring: the chain's points followed by the closing points
/// (the last closing point joins back to the first chain point).
pub(crate) fn close_chain(
    chain: &[Point],
    closure: super::Closure,
    dirs: &[Point],
    out: &mut Vec<Point>,
) {
    out.clear();
    out.extend_from_slice(chain);
    match closure {
        super::Closure::Direct => {}
        super::Closure::Outside => close_outside(chain, out),
        super::Closure::MinimallyInterfering | super::Closure::Stochastic => {
            close_minimally_interfering(chain, dirs, out)
        }
    }
}

/// Joins the ends radially out to the sphere of radius 3r around the centroid and along it.
fn close_outside(chain: &[Point], out: &mut Vec<Point>) {
    let first = chain[0];
    let last = *chain.last().unwrap();
    let (c, r) = centroid_radius(chain);
    let far = 3.0 * r;
    let radial = |p: Point| {
        let d = sub(p, c);
        if norm(d) > 1e-12 * r {
            unit(d)
        } else {
            [0.0, 0.0, 1.0]
        }
    };
    let f_last = axpy(c, far, radial(last));
    let f_first = axpy(c, far, radial(first));
    push_arc(out, c, far, f_last, f_first);
}

/// Tubiana et al. 2011: join the ends directly when they are closer to each other than to the
/// hull; otherwise leave the hull along the shortest way and meet far out.
fn close_minimally_interfering(chain: &[Point], dirs: &[Point], out: &mut Vec<Point>) {
    let first = chain[0];
    let last = *chain.last().unwrap();
    // Support function on the starting directions `dirs`.
    let support: Vec<f64> = dirs.iter().map(|&d| support_at(chain, d)).collect();
    let (d_first, n_first) = hull_exit(chain, dirs, &support, first);
    let (d_last, n_last) = hull_exit(chain, dirs, &support, last);
    if norm(sub(first, last)) <= d_first + d_last {
        return;
    }
    let (c, r) = centroid_radius(chain);
    // Far enough that the exit rays point along their hull normals as seen from the
    // centroid (tilt below r/far), so the closing arc stays in the outer normal cones.
    let far = 50.0 * r;
    // Point on the exit ray at distance `far` from the centroid (the ray starts inside
    // the sphere of radius r, so it meets the sphere of radius `far` once).
    let ray_to_far = |e: Point, n: Point| {
        let ec = sub(e, c);
        let b = dot(ec, n);
        let s = -b + (b * b - dot(ec, ec) + far * far).sqrt();
        axpy(e, s, n)
    };
    let f_last = ray_to_far(last, n_last);
    let f_first = ray_to_far(first, n_first);
    push_arc(out, c, far, f_last, f_first);
}

/// The support function h(d) = max over the chain of p·d.
fn support_at(chain: &[Point], d: Point) -> f64 {
    chain
        .iter()
        .map(|&p| dot(p, d))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The distance from `e` to the chain's hull boundary and the direction of that shortest
/// way out: dist(e, ∂hull) = min over unit d of h(d) − e·d (h the support function), started
/// from the best of `dirs` (whose support values are `support`) and refined by a shrinking
/// pattern search.
fn hull_exit(chain: &[Point], dirs: &[Point], support: &[f64], e: Point) -> (f64, Point) {
    let gap = |d: Point| support_at(chain, d) - dot(e, d);
    let mut best = (f64::INFINITY, dirs[0]);
    for (&d, &h) in dirs.iter().zip(support) {
        let dist = h - dot(e, d);
        if dist < best.0 {
            best = (dist, d);
        }
    }
    let (mut dist, mut d) = best;
    let mut step = 0.2;
    while step > 0.01 {
        let helper = if d[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let u = unit(cross(d, helper));
        let w = cross(d, u);
        let moved = [u, w, [-u[0], -u[1], -u[2]], [-w[0], -w[1], -w[2]]]
            .iter()
            .map(|&t| unit(axpy(d, step, t)))
            .map(|c| (gap(c), c))
            .fold((f64::INFINITY, d), |a, b| if b.0 < a.0 { b } else { a });
        if moved.0 < dist {
            (dist, d) = moved;
        } else {
            step *= 0.5;
        }
    }
    (dist.max(0.0), d)
}

/// Closes a chain through one far point: both ends are joined to `c + 3r·u` (c, r the chain's
/// centroid and radius, u a unit direction).
pub(crate) fn close_through(chain: &[Point], u: Point, out: &mut Vec<Point>) {
    let (c, r) = centroid_radius(chain);
    out.clear();
    out.extend_from_slice(chain);
    out.push(axpy(c, 3.0 * r, u));
}

/// KMT triangle elimination (Koniaris & Muthukumar 1991; Taylor 2000): a vertex is deleted when
/// the triangle it spans with its neighbours meets no other edge, an isotopy of the ring.
/// A uniform grid of edges (lazily invalidated, rebuilt as the ring halves) keeps each test local.
#[derive(Default)]
pub(crate) struct Reducer {
    pts: Vec<Point>,
    next: Vec<u32>,
    prev: Vec<u32>,
    alive: Vec<bool>,
    version: Vec<u32>,
    cells: Vec<Vec<(u32, u32)>>,
    dims: [usize; 3],
    origin: Point,
    inv_h: f64,
    grid_on: bool,
    grid_built_at: usize,
    stamp: Vec<u32>,
    stamp_id: u32,
    /// When non-zero, vertices at multiples of this stride (and the last one) are never removed.
    protect_stride: usize,
    /// Triangles swept by the removals, `(removed vertex, a, b, c)`, when recording.
    record: bool,
    pub(crate) swept: Vec<(u32, [Point; 3])>,
}

const GRID_MIN: usize = 96;
const EPS: f64 = 1e-9;

impl Reducer {
    /// KMT-reduces an open chain (its closing edge counts as an obstacle, which is only
    /// conservative) keeping every `stride`-th vertex and the last; records the swept triangles.
    /// Returns the surviving vertex indices in chain order.
    pub(crate) fn reduce_blocks(
        &mut self,
        chain: &[Point],
        stride: usize,
        meter: &Meter,
    ) -> Vec<u32> {
        self.protect_stride = stride;
        self.record = true;
        self.swept.clear();
        let mut out = Vec::new();
        self.reduce(chain, &mut out, meter);
        self.protect_stride = 0;
        self.record = false;
        let mut survivors = vec![0u32];
        let mut u = self.next[0];
        while u != 0 {
            survivors.push(u);
            u = self.next[u as usize];
        }
        survivors
    }

    /// KMT-reduces a ring into `out`. Every removal is an isotopy, so when the meter's clock
    /// runs out the reduction stops where it is and the ring is still the same knot.
    pub(crate) fn reduce(&mut self, ring: &[Point], out: &mut Vec<Point>, meter: &Meter) {
        let n = ring.len();
        out.clear();
        if n <= 3 {
            out.extend_from_slice(ring);
            return;
        }
        self.start_on(ring);
        let mut alive = n;
        let mut v = 0u32;
        'passes: loop {
            let mut changed = false;
            let pass = alive;
            for k in 0..pass {
                if alive <= 3 {
                    break;
                }
                if k % 64 == 63 && meter.check().is_err() {
                    break 'passes;
                }
                let a = self.prev[v as usize];
                let c = self.next[v as usize];
                let protected = self.protect_stride > 0
                    && ((v as usize).is_multiple_of(self.protect_stride) || v as usize == n - 1);
                if !protected && self.removable(a, v, c) {
                    alive -= 1;
                    self.remove(a, v, c, alive);
                    changed = true;
                    // Skip c: removing every other vertex per pass keeps triangles about as
                    // long as the current edges (no long fans), so grid queries stay local.
                    v = self.next[c as usize];
                    continue;
                }
                v = c;
            }
            if !changed || alive <= 3 {
                break;
            }
        }
        self.read_ring_from(v, out);
    }

    /// Loads `ring` (over three points) as the doubly linked ring to reduce, every vertex
    /// alive, and builds the grid when the ring is long enough to need it.
    fn start_on(&mut self, ring: &[Point]) {
        let n = ring.len();
        self.pts.clear();
        self.pts.extend_from_slice(ring);
        self.next.clear();
        self.next.extend((0..n as u32).map(|i| (i + 1) % n as u32));
        self.prev.clear();
        self.prev
            .extend((0..n as u32).map(|i| (i + n as u32 - 1) % n as u32));
        self.alive.clear();
        self.alive.resize(n, true);
        self.version.clear();
        self.version.resize(n, 0);
        self.stamp.clear();
        self.stamp.resize(n, 0);
        self.stamp_id = 0;
        self.grid_on = false;
        if n > GRID_MIN {
            self.build_grid(n);
        }
    }

    /// Removes vertex v (between a and c) from the ring, `alive` vertices staying, and keeps
    /// the grid in step: dropped when too few remain, rebuilt when half are gone since.
    fn remove(&mut self, a: u32, v: u32, c: u32, alive: usize) {
        if self.record {
            let p = &self.pts;
            self.swept
                .push((v, [p[a as usize], p[v as usize], p[c as usize]]));
        }
        self.alive[v as usize] = false;
        self.next[a as usize] = c;
        self.prev[c as usize] = a;
        self.version[a as usize] += 1;
        if self.grid_on {
            if alive < GRID_MIN {
                self.grid_on = false;
            } else if alive * 2 < self.grid_built_at {
                self.build_grid(alive);
            } else {
                self.insert(a);
            }
        }
    }

    /// The ring's live vertices in order from `start` into `out`.
    fn read_ring_from(&self, start: u32, out: &mut Vec<Point>) {
        let mut u = start;
        loop {
            out.push(self.pts[u as usize]);
            u = self.next[u as usize];
            if u == start {
                break;
            }
        }
    }

    fn build_grid(&mut self, alive: usize) {
        // The grid spans the bulk of the points: far closure points would otherwise stretch it
        // until the chain fits in a few cells. Points outside are clamped to the border cells,
        // consistently for edges and triangles, so nothing is missed.
        let idx: Vec<usize> = (0..self.pts.len()).filter(|&i| self.alive[i]).collect();
        let mut centre = [0.0; 3];
        for &i in &idx {
            for (c, x) in centre.iter_mut().zip(self.pts[i]) {
                *c += x / idx.len() as f64;
            }
        }
        let mut dist: Vec<f64> = idx
            .iter()
            .map(|&i| norm(sub(self.pts[i], centre)))
            .collect();
        let mid = dist.len() / 2;
        let median = *dist.select_nth_unstable_by(mid, f64::total_cmp).1;
        let cutoff = 4.0 * median;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut total = 0.0;
        let mut counted = 0usize;
        for &i in &idx {
            let p = self.pts[i];
            if norm(sub(p, centre)) <= cutoff {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
                let q = self.pts[self.next[i] as usize];
                if norm(sub(q, centre)) <= cutoff {
                    total += norm(sub(q, p));
                    counted += 1;
                }
            }
        }
        let mut h = (total / counted.max(1) as f64).max(1e-300);
        let budget = 4 * alive + 64;
        let dims = loop {
            let d: [usize; 3] = std::array::from_fn(|k| ((hi[k] - lo[k]) / h).floor() as usize + 1);
            if d[0] * d[1] * d[2] <= budget {
                break d;
            }
            h *= 1.3;
        };
        self.dims = dims;
        self.origin = lo;
        self.inv_h = 1.0 / h;
        let ncell = dims[0] * dims[1] * dims[2];
        if self.cells.len() < ncell {
            self.cells.resize_with(ncell, Vec::new);
        }
        for c in self.cells.iter_mut() {
            c.clear();
        }
        self.grid_on = true;
        self.grid_built_at = alive;
        for i in 0..self.pts.len() {
            if self.alive[i] {
                self.insert(i as u32);
            }
        }
    }

    fn cell_range(&self, lo: Point, hi: Point) -> [[usize; 2]; 3] {
        std::array::from_fn(|k| {
            let a = ((lo[k] - self.origin[k]) * self.inv_h).floor().max(0.0) as usize;
            let b = ((hi[k] - self.origin[k]) * self.inv_h).floor().max(0.0) as usize;
            [a.min(self.dims[k] - 1), b.min(self.dims[k] - 1)]
        })
    }

    fn insert(&mut self, s: u32) {
        let p = self.pts[s as usize];
        let q = self.pts[self.next[s as usize] as usize];
        let lo = std::array::from_fn(|k| p[k].min(q[k]));
        let hi = std::array::from_fn(|k| p[k].max(q[k]));
        let r = self.cell_range(lo, hi);
        let ver = self.version[s as usize];
        for z in r[2][0]..=r[2][1] {
            for y in r[1][0]..=r[1][1] {
                for x in r[0][0]..=r[0][1] {
                    let idx = (z * self.dims[1] + y) * self.dims[0] + x;
                    self.cells[idx].push((s, ver));
                }
            }
        }
    }

    fn removable(&mut self, a: u32, b: u32, c: u32) -> bool {
        let (pa, pb, pc) = (
            self.pts[a as usize],
            self.pts[b as usize],
            self.pts[c as usize],
        );
        let ab = sub(pb, pa);
        let bc = sub(pc, pb);
        if norm(cross(ab, bc)) <= 1e-12 * norm(ab) * norm(bc) {
            return true; // b lies on the line through a and c: deleting it moves nothing
        }
        let lo: Point = std::array::from_fn(|k| pa[k].min(pb[k]).min(pc[k]));
        let hi: Point = std::array::from_fn(|k| pa[k].max(pb[k]).max(pc[k]));
        let skip = [self.prev[a as usize], a, b, c];
        if !self.grid_on {
            let stop = self.prev[a as usize];
            let mut s = self.next[c as usize];
            while s != stop {
                let t = self.next[s as usize];
                if self.hits(s, t, lo, hi, pa, pb, pc) {
                    return false;
                }
                s = t;
            }
            return true;
        }
        self.stamp_id = self.stamp_id.wrapping_add(1);
        if self.stamp_id == 0 {
            self.stamp.iter_mut().for_each(|v| *v = 0);
            self.stamp_id = 1;
        }
        let r = self.cell_range(lo, hi);
        for z in r[2][0]..=r[2][1] {
            for y in r[1][0]..=r[1][1] {
                for x in r[0][0]..=r[0][1] {
                    let idx = (z * self.dims[1] + y) * self.dims[0] + x;
                    for k in 0..self.cells[idx].len() {
                        let (s, ver) = self.cells[idx][k];
                        let si = s as usize;
                        if !self.alive[si]
                            || self.version[si] != ver
                            || self.stamp[si] == self.stamp_id
                        {
                            continue;
                        }
                        self.stamp[si] = self.stamp_id;
                        if skip.contains(&s) {
                            continue;
                        }
                        let t = self.next[si];
                        if self.hits(s, t, lo, hi, pa, pb, pc) {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn hits(&self, s: u32, t: u32, lo: Point, hi: Point, a: Point, b: Point, c: Point) -> bool {
        let p = self.pts[s as usize];
        let q = self.pts[t as usize];
        for k in 0..3 {
            if p[k].max(q[k]) < lo[k] || p[k].min(q[k]) > hi[k] {
                return false;
            }
        }
        segment_hits_triangle(p, q, a, b, c)
    }
}

/// Whether segment pq meets triangle abc (bounding boxes first).
pub(crate) fn segment_meets_triangle(p: Point, q: Point, t: &[Point; 3]) -> bool {
    for k in 0..3 {
        let lo = t[0][k].min(t[1][k]).min(t[2][k]);
        let hi = t[0][k].max(t[1][k]).max(t[2][k]);
        if p[k].max(q[k]) < lo || p[k].min(q[k]) > hi {
            return false;
        }
    }
    segment_hits_triangle(p, q, t[0], t[1], t[2])
}

/// Möller–Trumbore test of segment pq against triangle abc, erring towards "hit" (a kept vertex
/// costs time, a wrongly deleted one changes the knot).
fn segment_hits_triangle(p: Point, q: Point, a: Point, b: Point, c: Point) -> bool {
    let e1 = sub(b, a);
    let e2 = sub(c, a);
    let dir = sub(q, p);
    let h = cross(dir, e2);
    let det = dot(e1, h);
    let scale = norm(e1) * norm(e2) * norm(dir);
    if det.abs() <= 1e-12 * scale {
        let nrm = cross(e1, e2);
        let dist = dot(sub(p, a), nrm).abs() / norm(nrm);
        return dist <= 1e-9 * (norm(e1) + norm(e2));
    }
    let inv = 1.0 / det;
    let s = sub(p, a);
    let u = dot(s, h) * inv;
    if !(-EPS..=1.0 + EPS).contains(&u) {
        return false;
    }
    let qv = cross(s, e1);
    let v = dot(dir, qv) * inv;
    if v < -EPS || u + v > 1.0 + EPS {
        return false;
    }
    let t = dot(e2, qv) * inv;
    (-EPS..=1.0 + EPS).contains(&t)
}

/// A uniformly random rotation (Shoemake's quaternion method); rows are the new axes.
pub(crate) fn random_rotation<R: Rng>(rng: &mut R) -> [Point; 3] {
    let (u1, u2, u3): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (w, x, y, z) = (
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    );
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// What projecting a ring gave.
pub(crate) enum Projection {
    Diagram(Diagram),
    /// The direction is not generic (a crossing at a vertex, overlapping edges, equal depths).
    Degenerate,
    /// More than the allowed number of crossings.
    TooMany,
}

/// Projects a ring along the third axis of `frame` and reads its diagram, stopping past
/// `max_crossings`.
pub(crate) fn project(ring: &[Point], frame: &[Point; 3], max_crossings: usize) -> Projection {
    match project_inner(ring, frame, max_crossings) {
        Some(Some(d)) => Projection::Diagram(d),
        Some(None) => Projection::TooMany,
        None => Projection::Degenerate,
    }
}

/// `None` when degenerate, `Some(None)` past `max_crossings`.
fn project_inner(
    ring: &[Point],
    frame: &[Point; 3],
    max_crossings: usize,
) -> Option<Option<Diagram>> {
    let m = ring.len();
    if m < 4 {
        return Some(Some(Diagram::default()));
    }
    let plane = Projected::new(ring, frame);
    if plane.folds_back() {
        return None;
    }
    let boxes: Vec<[f64; 4]> = (0..m).map(|i| plane.bounding_box(i)).collect();
    let mut occ: Vec<(f64, u32, bool)> = Vec::new();
    let mut sign: Vec<i8> = Vec::new();
    for i in 0..m {
        let bi = boxes[i];
        for j in i + 2..m {
            if i == 0 && j == m - 1 {
                continue;
            }
            let bj = boxes[j];
            if bi[1] < bj[0] || bj[1] < bi[0] || bi[3] < bj[2] || bj[3] < bi[2] {
                continue;
            }
            let Some(x) = plane.crossing(i, j)? else {
                continue;
            };
            if sign.len() >= max_crossings {
                return Some(None);
            }
            let id = sign.len() as u32;
            sign.push(x.sign);
            occ.push((i as f64 + x.s, id, x.i_over));
            occ.push((j as f64 + x.t, id, !x.i_over));
        }
    }
    occ.sort_by(|x, y| x.0.total_cmp(&y.0));
    Some(Some(Diagram {
        seq: occ.iter().map(|&(_, c, o)| (c, o)).collect(),
        sign,
    }))
}

/// A ring in the coordinates of a projection frame: the first two the plane, the third the
/// depth.
struct Projected {
    proj: Vec<Point>,
    /// The largest extent along the frame's axes, the scale of the tolerances.
    scale: f64,
}

/// Where edges i < j cross in projection: at fraction s along i and t along j, with the sign
/// of the crossing and whether i passes over.
struct Crossing {
    s: f64,
    t: f64,
    i_over: bool,
    sign: i8,
}

fn cross2(u: [f64; 2], v: [f64; 2]) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

impl Projected {
    fn new(ring: &[Point], frame: &[Point; 3]) -> Self {
        let proj: Vec<Point> = ring
            .iter()
            .map(|&p| [dot(p, frame[0]), dot(p, frame[1]), dot(p, frame[2])])
            .collect();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &proj {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let scale = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        Projected { proj, scale }
    }

    /// Edge i: its start, its end and its direction in the plane.
    fn seg(&self, i: usize) -> (Point, Point, [f64; 2]) {
        let a = self.proj[i];
        let b = self.proj[(i + 1) % self.proj.len()];
        (a, b, [b[0] - a[0], b[1] - a[1]])
    }

    /// Edge i's bounding box in the plane: x min, x max, y min, y max.
    fn bounding_box(&self, i: usize) -> [f64; 4] {
        let (a, b, _) = self.seg(i);
        [
            a[0].min(b[0]),
            a[0].max(b[0]),
            a[1].min(b[1]),
            a[1].max(b[1]),
        ]
    }

    /// Whether an edge vanishes or two consecutive edges fold back onto each other in
    /// projection.
    fn folds_back(&self) -> bool {
        let m = self.proj.len();
        let scale = self.scale;
        (0..m).any(|i| {
            let (_, _, d1) = self.seg(i);
            let (_, _, d2) = self.seg((i + 1) % m);
            let l1 = d1[0].hypot(d1[1]);
            let l2 = d2[0].hypot(d2[1]);
            l1 <= 1e-12 * scale
                || l2 <= 1e-12 * scale
                || (cross2(d1, d2).abs() <= 1e-10 * l1 * l2 && d1[0] * d2[0] + d1[1] * d2[1] < 0.0)
        })
    }

    /// The crossing of edges i < j (not neighbours): `None` when degenerate (collinear
    /// overlap, through a vertex, equal depths), `Some(None)` when they do not cross.
    fn crossing(&self, i: usize, j: usize) -> Option<Option<Crossing>> {
        let m = self.proj.len();
        let scale = self.scale;
        let (a, _, d1) = self.seg(i);
        let (p, _, d2) = self.seg(j);
        let den = cross2(d1, d2);
        let l1 = d1[0].hypot(d1[1]);
        let l2 = d2[0].hypot(d2[1]);
        let ap = [p[0] - a[0], p[1] - a[1]];
        if den.abs() <= 1e-10 * l1 * l2 {
            if cross2(d1, ap).abs() <= 1e-10 * l1 * scale {
                return None; // collinear overlap in projection
            }
            return Some(None);
        }
        let s = cross2(ap, d2) / den;
        let t = cross2(ap, d1) / den;
        let m_eps = 1e-9;
        if s < -m_eps || s > 1.0 + m_eps || t < -m_eps || t > 1.0 + m_eps {
            return Some(None);
        }
        if s < m_eps || s > 1.0 - m_eps || t < m_eps || t > 1.0 - m_eps {
            return None; // through a vertex
        }
        let zi = a[2] + s * (self.proj[(i + 1) % m][2] - a[2]);
        let zj = p[2] + t * (self.proj[(j + 1) % m][2] - p[2]);
        if (zi - zj).abs() <= 1e-12 * scale {
            return None;
        }
        let i_over = zi > zj;
        let (o, u) = if i_over { (d1, d2) } else { (d2, d1) };
        let sign = if cross2(o, u) > 0.0 { 1 } else { -1 };
        Some(Some(Crossing { s, t, i_over, sign }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::knot::Closure;

    #[test]
    fn closures_leave_the_chain_and_never_repeat_a_point() {
        let dirs = sphere_directions(64);
        // A U-shaped chain (ends side by side on the hull), a straight one (ends opposite) and
        // one whose ends are deep inside a coil.
        let u_shape: Vec<Point> = (0..40)
            .map(|k| {
                let t = std::f64::consts::PI * k as f64 / 39.0;
                [t.cos(), t.sin(), 0.01 * k as f64]
            })
            .collect();
        let straight: Vec<Point> = (0..20).map(|k| [k as f64, 0.0, 0.0]).collect();
        let coil: Vec<Point> = (0..200)
            .map(|k| {
                let t = 0.3 * k as f64;
                let r = 1.0 + 2.0 * (1.0 - (2.0 * k as f64 / 199.0 - 1.0).abs());
                [r * t.cos(), r * t.sin(), 0.02 * k as f64]
            })
            .collect();
        for chain in [&u_shape, &straight, &coil] {
            let (c, r) = centroid_radius(chain);
            for closure in [
                Closure::MinimallyInterfering,
                Closure::Outside,
                Closure::Direct,
            ] {
                let mut ring = Vec::new();
                close_chain(chain, closure, &dirs, &mut ring);
                assert_eq!(&ring[..chain.len()], &chain[..]);
                for k in 0..ring.len() {
                    assert_ne!(
                        ring[k],
                        ring[(k + 1) % ring.len()],
                        "{closure:?}: repeated point"
                    );
                }
                for p in &ring[chain.len()..] {
                    assert!(
                        norm(sub(*p, c)) > 2.0 * r,
                        "{closure:?}: closing point inside"
                    );
                }
            }
        }
    }
}
