//! Knot identification on open chains and closed rings (issue 5).
//!
//! Pipeline for one ring: KMT triangle elimination in 3D (`geometry.rs`), a generic projection
//! (seeded random rotations, retried when degenerate, the smallest of several kept for large
//! diagrams) read as a signed Gauss code, Reidemeister I/II simplification ([`diagram`]), then
//! exact invariants: the Alexander polynomial (modular evaluation/interpolation with CRT, exact
//! by a Hadamard bound; `alexander.rs`), the Jones polynomial from the Kauffman bracket by tangle
//! contraction (`jones.rs`) and the signature by Gordon–Litherland, exactly from the integer
//! Goeritz matrix (`signature.rs`). All three are looked up in the embedded KnotInfo table
//! ([`table`]); every consistent entry is a candidate, simplest first, ties kept. When the
//! candidates' HOMFLY-PT polynomials differ, it is computed ([`homfly`]) to narrow them.
//! Connected sums the table does not list (three or more primes, or two past 12 crossings, up
//! to [`MAX_FACTORISED_CROSSINGS`] in all) are found by factorising the Alexander and Jones
//! polynomials over the table's primes ([`table::KnotTable::factorise`]). Names are typed
//! ([`KnotName`]); polynomials are exact ([`poly`]).
//! Open chains are closed first ([`Closure`]); localisation shrinks the chain from each end by
//! bisection while the closed sub-chain keeps the knot's determinant and Alexander polynomial
//! (and its Jones polynomial when Δ = 1).
//!
//! ```
//! use engine::knot::{knot_curve, KnotAnalyzer, KnotName, KnotOptions};
//!
//! // A trefoil as a closed 3D curve (KnotInfo's braid word σ₁³), identified as a ring...
//! let ring = knot_curve(&[1, 1, 1], false, 120, 0.02, 5);
//! let mut analyzer = KnotAnalyzer::new(KnotOptions::default());
//! let report = analyzer.analyze_ring(&ring).unwrap();
//! assert_eq!(report.knot, "+3_1");
//! assert_eq!(report.alexander.to_string(), "1 - t + t^2");
//!
//! // ...and cut open: the minimally-interfering closure keeps the knot, and localisation
//! // finds the knotted portion.
//! let open = analyzer.analyze_open(&ring).unwrap();
//! assert!(open.is_knotted() && open.portion.is_some());
//! let KnotName::Prime(factor) = &open.knot else { panic!("{}", open.knot) };
//! assert_eq!(factor.prime.crossings, 3);
//! ```

mod alexander;
pub mod braid;
pub mod diagram;
mod geometry;
pub mod homfly;
#[cfg(feature = "knot-table")]
mod identify;
mod jones;
pub mod name;
pub mod poly;
mod signature;
#[cfg(feature = "knot-table")]
pub mod table;

use geometry::{close_chain, project, random_rotation, sphere_directions, Point, Reducer};
#[cfg(feature = "knot-table")]
use identify::identify;
use poly::Poly;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use braid::{braid_closure, knot_curve, resample_ring};
pub use diagram::Diagram;
pub use homfly::Homfly;
pub use name::{Chirality, Factor, Family, KnotName, KnotNameError, PrimeKnot};

/// How an open chain is closed into a ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Closure {
    /// Minimally-Interfering closure (Tubiana, Orlandini, Micheletti 2011): the ends are joined
    /// directly when closer to each other than the sum of their distances to the convex hull,
    /// otherwise each leaves the hull by its shortest way and the two exits are joined by an arc
    /// far outside. The distance to the hull is min over unit d of h(d) − e·d (h the support
    /// function), minimised from 64 starting directions by a pattern search (to about 0.5°).
    #[default]
    MinimallyInterfering,
    /// Straight segment from the last point to the first.
    Direct,
    /// Radially out from each end to three times the chain's radius, joined by an arc there.
    Outside,
    /// Both ends joined to one random point far outside, for `STOCHASTIC_CLOSURES` seeded
    /// directions; the majority knot is reported with its agreement fraction. Localisation then
    /// uses the minimally-interfering closure.
    Stochastic,
}

impl Closure {
    /// Every closure, in declaration order.
    pub const ALL: [Closure; 4] = [
        Closure::MinimallyInterfering,
        Closure::Direct,
        Closure::Outside,
        Closure::Stochastic,
    ];

    /// The one spelling of this closure, shared by manifests (serde) and `runner knots
    /// --closure`: `minimally_interfering`, `direct`, `outside`, `stochastic`.
    pub fn name(self) -> &'static str {
        match self {
            Closure::MinimallyInterfering => "minimally_interfering",
            Closure::Direct => "direct",
            Closure::Outside => "outside",
            Closure::Stochastic => "stochastic",
        }
    }
}

impl std::fmt::Display for Closure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A closure name that is not one of [`Closure::ALL`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown closure `{0}`: use minimally_interfering, direct, outside or stochastic")]
pub struct ClosureNameError(pub String);

impl std::str::FromStr for Closure {
    type Err = ClosureNameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Closure::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| ClosureNameError(s.to_string()))
    }
}

/// Closures drawn by [`Closure::Stochastic`].
pub const STOCHASTIC_CLOSURES: usize = 25;

/// Knot-analysis settings (hashed into cache keys).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnotOptions {
    /// How open chains are closed (rings are analysed as they are).
    pub closure: Closure,
    /// Locate the shortest knotted sub-portion.
    pub locate: bool,
}

impl Default for KnotOptions {
    fn default() -> Self {
        Self {
            closure: Closure::MinimallyInterfering,
            locate: true,
        }
    }
}

/// The knotted sub-portion of an open chain: points `start..=end`, arc length `length`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Portion {
    /// First point of the portion (0-based).
    pub start: usize,
    /// Last point of the portion, inclusive.
    pub end: usize,
    /// Arc length from `start` to `end`, in the chain's units.
    pub length: f64,
}

/// What identification found for one chain.
#[derive(Clone, Debug, PartialEq)]
pub struct KnotReport {
    /// Best name: `0_1`, `3_1`, `+5_2`, `+3_1#4_1` …; [`KnotName::Unknown`] when neither a
    /// table entry nor a product of its primes matches.
    pub knot: KnotName,
    /// All names consistent with the invariants, simplest first (ties kept).
    pub candidates: Vec<KnotName>,
    /// +1 / −1 for a chiral knot whose handedness was determined, 0 for achiral, None if unknown.
    pub chirality: Option<i8>,
    /// Alexander polynomial in t, normalised (lowest exponent 0, first coefficient positive).
    pub alexander: Poly,
    /// Jones polynomial in t (integer exponents for a knot).
    pub jones: Poly,
    /// The shortest knotted portion, when located (open chains with `locate`).
    pub portion: Option<Portion>,
    /// Knot signature (Gordon–Litherland); changes sign under mirroring.
    pub signature: i32,
    /// HOMFLY-PT as (v exponent, z exponent, coefficient), KnotInfo's convention
    /// (v⁻¹P₊ − vP₋ = zP₀); computed only to break ties left by the other invariants.
    pub homfly: Option<Homfly>,
    /// Fraction of the stochastic closures that gave `knot` (`Closure::Stochastic` only).
    pub agreement: Option<f64>,
    /// Crossings of the simplified diagram the invariants were computed from.
    pub crossings: usize,
}

impl KnotReport {
    /// Whether the chain is knotted (an unknown knot is knotted).
    pub fn is_knotted(&self) -> bool {
        self.knot.is_knotted()
    }
}

/// Why a chain could not be analysed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KnotError {
    /// Fewer than 4 points (the number given).
    #[error("chain has {0} points: at least 4 are needed")]
    TooFewPoints(usize),
    /// Point `i` (0-based) has a NaN or infinite coordinate.
    #[error("point {0} is not finite")]
    NotFinite(usize),
    /// Points `i` and `i + 1` are equal.
    #[error("points {0} and {} coincide", .0 + 1)]
    CoincidentPoints(usize),
    /// No projection without degenerate crossings was found in this many tries.
    #[error("no generic projection found in {0} tries (does the curve intersect itself?)")]
    Degenerate(usize),
    /// An exact invariant overflowed i128 on a diagram of this many crossings.
    #[error("invariant computation overflowed on a diagram with {0} crossings")]
    Overflow(usize),
}

const SEED: u64 = 0x6b6e_6f74_666c_6f77;
const MAX_PROJECTIONS: usize = 32;
/// Above this many crossings a few more projections are tried, keeping the smallest diagram.
const RETRY_ABOVE_CROSSINGS: usize = 12;
/// How many generic projections are compared for such diagrams (each costs O(m²) on the m
/// vertices left by KMT, small next to the invariants it saves).
const EXTRA_PROJECTIONS: usize = 10;
const HULL_DIRECTIONS: usize = 64;

/// Streaming analyser: holds reusable work buffers between conformations. Deterministic: the
/// projection directions come from a generator reseeded with a fixed seed for every ring.
pub struct KnotAnalyzer {
    options: KnotOptions,
    reducer: Reducer,
    dirs: Vec<Point>,
    ring: Vec<Point>,
    reduced: Vec<Point>,
    reuse_blocks: bool,
}

fn validate(points: &[[f64; 3]]) -> Result<(), KnotError> {
    if points.len() < 4 {
        return Err(KnotError::TooFewPoints(points.len()));
    }
    if let Some(i) = points.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(KnotError::NotFinite(i));
    }
    if let Some(i) = points.windows(2).position(|w| w[0] == w[1]) {
        return Err(KnotError::CoincidentPoints(i));
    }
    Ok(())
}

/// A ring's points, checked, without a repeated first point at the end.
fn ring_points(points: &[[f64; 3]]) -> Result<&[[f64; 3]], KnotError> {
    validate(points)?;
    let pts = if points.len() > 4 && points.first() == points.last() {
        &points[..points.len() - 1]
    } else {
        points
    };
    if pts.first() == pts.last() {
        return Err(KnotError::CoincidentPoints(pts.len() - 1));
    }
    Ok(pts)
}

/// Arc length of `points[start..=end]`.
pub fn arc_length(points: &[[f64; 3]], start: usize, end: usize) -> f64 {
    points[start..=end]
        .windows(2)
        .map(|w| geometry::norm(geometry::sub(w[1], w[0])))
        .sum()
}

/// Invariants of one ring.
struct Invariants {
    alexander: Poly,
    jones: Poly,
    signature: i32,
    crossings: usize,
    /// The simplified diagram, for HOMFLY-PT when the other invariants tie.
    #[cfg_attr(not(feature = "knot-table"), allow(dead_code))]
    diagram: Diagram,
}

impl KnotAnalyzer {
    /// An analyser with these options (and empty work buffers).
    pub fn new(options: KnotOptions) -> Self {
        Self {
            options,
            reducer: Reducer::default(),
            dirs: sphere_directions(HULL_DIRECTIONS),
            ring: Vec::new(),
            reduced: Vec::new(),
            reuse_blocks: true,
        }
    }
    /// The options it was built with.
    pub fn options(&self) -> &KnotOptions {
        &self.options
    }
    /// Localisation reuses one block-wise reduction of the chain between candidate portions
    /// (default). Turning it off gives the same portions, slower: for tests and benchmarks.
    pub fn set_block_reuse(&mut self, on: bool) {
        self.reuse_blocks = on;
    }

    /// Identify (and, if `locate`, localise) the knot of an open chain.
    pub fn analyze_open(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        validate(points)?;
        if self.options.closure == Closure::Stochastic {
            return self.analyze_stochastic(points);
        }
        let mut ring = std::mem::take(&mut self.ring);
        close_chain(points, self.options.closure, &self.dirs, &mut ring);
        let result = self.ring_invariants(&ring);
        self.ring = ring;
        let inv = result?;
        let mut report = identify(&inv);
        if self.options.locate && inv.crossings >= 3 && report.is_knotted() {
            report.portion = self.locate(points, &inv.alexander, &inv.jones);
        }
        Ok(report)
    }

    /// Majority vote over seeded random far-point closures.
    fn analyze_stochastic(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED ^ 0x5354_4f43);
        let mut votes: Vec<(KnotReport, (Poly, Poly), usize)> = Vec::new();
        let mut ring = Vec::new();
        for _ in 0..STOCHASTIC_CLOSURES {
            let u = random_rotation(&mut rng)[2];
            geometry::close_through(points, u, &mut ring);
            let inv = self.ring_invariants(&ring)?;
            let report = identify(&inv);
            match votes.iter_mut().find(|v| v.0.knot == report.knot) {
                Some(v) => v.2 += 1,
                None => votes.push((report, (inv.alexander, inv.jones), 1)),
            }
        }
        // Most votes; among equals the first drawn (deterministic).
        let best = (0..votes.len()).fold(0, |b, k| if votes[k].2 > votes[b].2 { k } else { b });
        let (mut report, (alexander, jones), count) = votes.swap_remove(best);
        report.agreement = Some(count as f64 / STOCHASTIC_CLOSURES as f64);
        if self.options.locate && report.is_knotted() {
            let saved = self.options.closure;
            self.options.closure = Closure::MinimallyInterfering;
            report.portion = self.locate(points, &alexander, &jones);
            self.options.closure = saved;
        }
        Ok(report)
    }

    /// Identify the knot of a closed ring (a repeated first point at the end is dropped).
    pub fn analyze_ring(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        let inv = self.ring_invariants(ring_points(points)?)?;
        Ok(identify(&inv))
    }

    /// The simplified diagram whose invariants [`Self::analyze_open`] (`closed` false) or
    /// [`Self::analyze_ring`] (`closed` true) read, with the same checks: for invariants the
    /// report leaves out, such as HOMFLY-PT ([`diagram_homfly`]). An open chain is closed by
    /// this analyser's closure (minimally interfering for `Stochastic`, as localisation does).
    pub fn diagram(&mut self, points: &[[f64; 3]], closed: bool) -> Result<Diagram, KnotError> {
        if closed {
            return self.ring_diagram(ring_points(points)?);
        }
        validate(points)?;
        let closure = match self.options.closure {
            Closure::Stochastic => Closure::MinimallyInterfering,
            c => c,
        };
        let mut ring = std::mem::take(&mut self.ring);
        close_chain(points, closure, &self.dirs, &mut ring);
        let d = self.ring_diagram(&ring);
        self.ring = ring;
        d
    }

    /// KMT-reduced, projected and simplified diagram of a ring.
    pub fn ring_diagram(&mut self, ring: &[[f64; 3]]) -> Result<Diagram, KnotError> {
        let mut reduced = std::mem::take(&mut self.reduced);
        self.reducer.reduce(ring, &mut reduced);
        let result = diagram_of_reduced(&reduced);
        self.reduced = reduced;
        result
    }

    fn ring_invariants(&mut self, ring: &[[f64; 3]]) -> Result<Invariants, KnotError> {
        let d = self.ring_diagram(ring)?;
        let n = d.crossings();
        if n < 3 {
            return Ok(Invariants {
                alexander: Poly::one(),
                jones: Poly::one(),
                signature: 0,
                crossings: n,
                diagram: Diagram::default(),
            });
        }
        let alexander = alexander::alexander(&d).ok_or(KnotError::Overflow(n))?;
        let jones = jones::jones(&d.pd(), d.writhe()).ok_or(KnotError::Overflow(n))?;
        let signature = signature::signature(&d).ok_or(KnotError::Overflow(n))?;
        Ok(Invariants {
            alexander,
            jones,
            signature,
            crossings: n,
            diagram: d,
        })
    }

    /// Whether `chain[s..=e]`, closed, has the knot's determinant and Alexander polynomial.
    fn portion_is_knotted(
        &mut self,
        chain: &[[f64; 3]],
        blocks: &BlockReduction,
        s: usize,
        e: usize,
        target: (u64, &Poly, Option<&Poly>),
    ) -> bool {
        if e < s + 3 {
            return false;
        }
        let mut ring = std::mem::take(&mut self.ring);
        close_chain(&chain[s..=e], self.options.closure, &self.dirs, &mut ring);
        let closing = ring.split_off(e - s + 1);
        if self.reuse_blocks {
            if let Some(reused) = blocks.sub_ring(chain, s, e, &closing) {
                ring = reused;
            }
        }
        ring.extend_from_slice(&closing);
        let d = self.ring_diagram(&ring);
        self.ring = ring;
        let Ok(d) = d else { return false };
        if d.crossings() < 3 || alexander::determinant(&d) != Some(target.0) {
            return false;
        }
        if alexander::alexander(&d).as_ref() != Some(target.1) {
            return false;
        }
        // A knot the Alexander polynomial cannot see (Δ = 1) is followed by its Jones polynomial.
        match target.2 {
            Some(j) => jones::jones(&d.pd(), d.writhe()).as_ref() == Some(j),
            None => true,
        }
    }

    /// Top-down search for the shortest knotted portion: bisect the start with the end fixed,
    /// then the end with the start fixed, twice. Each bisection keeps a verified knotted bound.
    /// Work is shared between the candidate portions through one block-wise KMT reduction of
    /// the whole chain ([`BlockReduction`]); a candidate is rejected early by its determinant.
    fn locate(&mut self, chain: &[[f64; 3]], alex: &Poly, jones: &Poly) -> Option<Portion> {
        let trivial_alexander = *alex == Poly::one();
        let target = (
            u64::try_from(alex.eval_minus_one().unsigned_abs()).ok()?,
            alex,
            trivial_alexander.then_some(jones),
        );
        let blocks = BlockReduction::new(&mut self.reducer, chain);
        let (mut s, mut e) = (0usize, chain.len() - 1);
        for _round in 0..2 {
            let (mut lo, mut hi) = (s, e - 2);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if self.portion_is_knotted(chain, &blocks, mid, e, target) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            s = lo;
            let (mut lo, mut hi) = (s + 2, e);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if self.portion_is_knotted(chain, &blocks, s, mid, target) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            e = hi;
        }
        Some(Portion {
            start: s,
            end: e,
            length: arc_length(chain, s, e),
        })
    }
}

/// Points kept every this many by the block reduction used in localisation.
const BLOCK: usize = 16;

/// The open chain KMT-reduced once with every `BLOCK`-th point pinned, and the triangles each
/// block swept. A candidate portion reuses the reduced blocks lying wholly inside it, keeping
/// its partial end blocks and closure as they are. That is an isotopy of the portion's ring when
/// none of those kept-as-is edges meets a swept triangle (the other removals were checked
/// against a superset of the remaining edges); this is tested, and the portion falls back to its
/// original points otherwise.
struct BlockReduction {
    survivors: Vec<u32>,
    swept: Vec<Vec<[Point; 3]>>,
    bounds: Vec<[Point; 2]>,
}

impl BlockReduction {
    fn new(reducer: &mut Reducer, chain: &[Point]) -> Self {
        let survivors = reducer.reduce_blocks(chain, BLOCK);
        let nblocks = chain.len().div_ceil(BLOCK);
        let mut swept = vec![Vec::new(); nblocks];
        for &(v, t) in &reducer.swept {
            swept[v as usize / BLOCK].push(t);
        }
        let bounds = swept
            .iter()
            .map(|ts| {
                let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
                for t in ts {
                    for p in t {
                        for k in 0..3 {
                            b[0][k] = b[0][k].min(p[k]);
                            b[1][k] = b[1][k].max(p[k]);
                        }
                    }
                }
                b
            })
            .collect();
        Self {
            survivors,
            swept,
            bounds,
        }
    }

    /// The portion `s..=e` with its whole blocks reduced, if that is safe with `closing`.
    fn sub_ring(
        &self,
        chain: &[Point],
        s: usize,
        e: usize,
        closing: &[Point],
    ) -> Option<Vec<Point>> {
        let last = chain.len() - 1;
        let ps = s.div_ceil(BLOCK) * BLOCK;
        let pe = if e == last { last } else { e / BLOCK * BLOCK };
        if ps >= pe {
            return None;
        }
        // Edges kept as they are: the partial end blocks and the closure.
        let mut fixed: Vec<(Point, Point)> = Vec::new();
        fixed.extend(chain[s..=ps].windows(2).map(|w| (w[0], w[1])));
        fixed.extend(chain[pe..=e].windows(2).map(|w| (w[0], w[1])));
        let mut prev = chain[e];
        for &q in closing.iter().chain(std::iter::once(&chain[s])) {
            fixed.push((prev, q));
            prev = q;
        }
        let (kb, ke) = (ps / BLOCK, pe.div_ceil(BLOCK));
        for k in kb..ke {
            let b = &self.bounds[k];
            for &(p, q) in &fixed {
                let outside = (0..3).any(|c| p[c].max(q[c]) < b[0][c] || p[c].min(q[c]) > b[1][c]);
                if !outside
                    && self.swept[k]
                        .iter()
                        // An edge hinged at a vertex the move keeps fixed does not block it.
                        .any(|t| {
                            !t.contains(&p)
                                && !t.contains(&q)
                                && geometry::segment_meets_triangle(p, q, t)
                        })
                {
                    return None;
                }
            }
        }
        let from = self.survivors.partition_point(|&v| (v as usize) < ps);
        let to = self.survivors.partition_point(|&v| (v as usize) <= pe);
        let mut ring: Vec<Point> = chain[s..ps].to_vec();
        ring.extend(self.survivors[from..to].iter().map(|&v| chain[v as usize]));
        ring.extend_from_slice(&chain[pe + 1..=e]);
        Some(ring)
    }
}

fn diagram_of_reduced(reduced: &[Point]) -> Result<Diagram, KnotError> {
    if reduced.len() <= 3 {
        return Ok(Diagram::default());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut best: Option<Diagram> = None;
    let mut valid = 0;
    for _ in 0..MAX_PROJECTIONS {
        let frame = random_rotation(&mut rng);
        let Some(mut d) = project(reduced, &frame) else {
            continue;
        };
        d.simplify();
        valid += 1;
        if best.as_ref().is_none_or(|b| d.crossings() < b.crossings()) {
            best = Some(d);
        }
        let n = best.as_ref().unwrap().crossings();
        if n <= RETRY_ABOVE_CROSSINGS || valid >= EXTRA_PROJECTIONS {
            break;
        }
    }
    best.ok_or(KnotError::Degenerate(MAX_PROJECTIONS))
}

/// Largest total crossing number of the connected sums found by factorising the invariants.
pub const MAX_FACTORISED_CROSSINGS: u32 = 16;

/// Without the table only the unknot has a name: trivial Alexander and Jones polynomials
/// and signature (the table's own test for `0_1`); anything else is [`KnotName::Unknown`].
#[cfg(not(feature = "knot-table"))]
fn identify(inv: &Invariants) -> KnotReport {
    let unknot = inv.alexander == Poly::one() && inv.jones == Poly::one() && inv.signature == 0;
    let knot = if unknot {
        KnotName::Unknot
    } else {
        KnotName::Unknown
    };
    KnotReport {
        candidates: if unknot {
            vec![KnotName::Unknot]
        } else {
            Vec::new()
        },
        chirality: unknot.then_some(0),
        knot,
        alexander: inv.alexander.clone(),
        jones: inv.jones.clone(),
        portion: None,
        signature: inv.signature,
        agreement: None,
        homfly: None,
        crossings: inv.crossings,
    }
}

/// Alexander and Jones polynomials of a diagram (exposed for tests and tools).
pub fn diagram_invariants(d: &Diagram) -> Option<(Poly, Poly)> {
    Some((alexander::alexander(d)?, jones::jones(&d.pd(), d.writhe())?))
}

/// Signature of the knot of a diagram (Gordon–Litherland, exact); `None` on i128 overflow.
pub fn diagram_signature(d: &Diagram) -> Option<i32> {
    signature::signature(d)
}

/// Alexander polynomial of a diagram (normalised), `None` on overflow.
pub fn diagram_alexander(d: &Diagram) -> Option<Poly> {
    alexander::alexander(d)
}

/// Jones polynomial of a diagram (exposed for tests and benches).
pub fn diagram_jones(d: &Diagram) -> Option<Poly> {
    jones::jones(&d.pd(), d.writhe())
}

/// HOMFLY-PT polynomial of a diagram within a recursion budget.
pub fn diagram_homfly(d: &Diagram, budget: usize) -> Option<homfly::Homfly> {
    homfly::homfly(d, budget)
}
