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
mod budget;
pub mod diagram;
mod geometry;
pub mod homfly;
#[cfg(feature = "knot-table")]
mod identify;
mod jones;
mod modular;
pub mod name;
pub mod poly;
mod signature;
#[cfg(feature = "knot-table")]
pub mod table;

use budget::{Exceeded, Meter};
use geometry::{
    close_chain, project, random_rotation, sphere_directions, Point, Projection, Reducer,
};
#[cfg(feature = "knot-table")]
use identify::identify;
use poly::Poly;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use braid::{braid_closure, knot_curve, resample_ring};
pub use budget::{BudgetError, Invariant, KnotBudget, LimitReason, Limited};
pub use diagram::Diagram;
pub use homfly::Homfly;
pub use modular::BigInt;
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
    /// Time and memory one chain may take ([`KnotBudget`]; default 10 s, 1024 MB). Left out
    /// of the serialized form (and so of cache keys) when it is the default.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "KnotBudget::is_default")
    )]
    pub budget: KnotBudget,
}

impl Default for KnotOptions {
    fn default() -> Self {
        Self {
            closure: Closure::MinimallyInterfering,
            locate: true,
            budget: KnotBudget::default(),
        }
    }
}

impl KnotOptions {
    /// These options with the default budget.
    pub fn new(closure: Closure, locate: bool) -> Self {
        Self {
            closure,
            locate,
            budget: KnotBudget::default(),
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
    /// Points of the ring after KMT reduction (closure points included), before projection.
    pub reduced_points: usize,
    /// Set when the budget left something out. When an invariant was skipped, `knot` is
    /// [`KnotName::Unknown`], `candidates` are those of the invariants computed (see
    /// [`Limited::alexander_only`]) and a polynomial not computed is zero (which no knot's
    /// Alexander or Jones polynomial is); when only the portion was, the knot is named.
    pub limited: Option<Limited>,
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
    /// An exact invariant overflowed i128 on a diagram of this many crossings. No longer
    /// returned (issue 26): such a chain gets a [`KnotReport`] with [`KnotReport::limited`].
    #[error("invariant computation overflowed on a diagram with {0} crossings")]
    Overflow(usize),
    /// The ring's diagram itself is beyond the budget (from [`KnotAnalyzer::ring_diagram`];
    /// the analysers return a [`KnotReport`] with [`KnotReport::limited`] instead).
    #[error("diagram of the {points}-point reduced ring is too complex: {reason}")]
    TooComplex {
        /// Points left after KMT reduction.
        points: usize,
        /// The limit met.
        reason: LimitReason,
    },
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
    /// The current chain's clock and limits, restarted by each `analyze_*` call.
    meter: Meter,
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

/// Invariants of one ring; `None` where the budget left one out (then `limited` says why).
struct Invariants {
    alexander: Option<Poly>,
    jones: Option<Poly>,
    signature: Option<i32>,
    crossings: usize,
    reduced_points: usize,
    /// The simplified diagram, for HOMFLY-PT when the other invariants tie.
    #[cfg_attr(not(feature = "knot-table"), allow(dead_code))]
    diagram: Diagram,
    limited: Option<Limited>,
}

impl Invariants {
    fn trivial(crossings: usize, reduced_points: usize) -> Self {
        Self {
            alexander: Some(Poly::one()),
            jones: Some(Poly::one()),
            signature: Some(0),
            crossings,
            reduced_points,
            diagram: Diagram::default(),
            limited: None,
        }
    }
    /// Nothing known past the reduction: the budget ran out before any invariant.
    fn none(crossings: usize, reduced_points: usize, reason: LimitReason) -> Self {
        let mut limited = Limited::new(reason);
        for i in [
            Invariant::Alexander,
            Invariant::Determinant,
            Invariant::Jones,
            Invariant::Signature,
        ] {
            limited.skip(i);
        }
        Self {
            alexander: None,
            jones: None,
            signature: None,
            crossings,
            reduced_points,
            diagram: Diagram::default(),
            limited: Some(limited),
        }
    }
}

/// Above this many crossings the Jones polynomial is not tried: a greedy contraction's
/// boundary, and with it the state count, grows at least like √n on such diagrams.
const JONES_MAX_CROSSINGS: usize = 1500;

impl KnotAnalyzer {
    /// An analyser with these options (and empty work buffers).
    pub fn new(options: KnotOptions) -> Self {
        Self {
            meter: Meter::start(options.budget),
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
        self.meter = Meter::start(self.options.budget);
        if self.options.closure == Closure::Stochastic {
            return self.analyze_stochastic(points);
        }
        let mut ring = std::mem::take(&mut self.ring);
        close_chain(points, self.options.closure, &self.dirs, &mut ring);
        let result = self.ring_invariants(&ring);
        self.ring = ring;
        let inv = result?;
        let mut report = identify(&inv);
        if self.options.locate && inv.crossings >= 3 && report.is_knotted() && inv.limited.is_none()
        {
            let alexander = inv.alexander.as_ref().expect("computed when not limited");
            let jones = inv.jones.as_ref().expect("computed when not limited");
            report.portion = self.locate(points, alexander, jones, &mut report.limited);
        }
        Ok(report)
    }

    /// Majority vote over seeded random far-point closures.
    fn analyze_stochastic(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED ^ 0x5354_4f43);
        // (report, its Alexander and Jones polynomials when complete, votes)
        type Vote = (KnotReport, Option<(Poly, Poly)>, usize);
        let mut votes: Vec<Vote> = Vec::new();
        let mut ring = Vec::new();
        for _ in 0..STOCHASTIC_CLOSURES {
            let u = random_rotation(&mut rng)[2];
            geometry::close_through(points, u, &mut ring);
            let inv = self.ring_invariants(&ring)?;
            let report = identify(&inv);
            let polys = match (&inv.alexander, &inv.jones) {
                (Some(a), Some(j)) if inv.limited.is_none() => Some((a.clone(), j.clone())),
                _ => None,
            };
            match votes.iter_mut().find(|v| v.0.knot == report.knot) {
                Some(v) => v.2 += 1,
                None => votes.push((report, polys, 1)),
            }
        }
        // Most votes; among equals the first drawn (deterministic).
        let best = (0..votes.len()).fold(0, |b, k| if votes[k].2 > votes[b].2 { k } else { b });
        let (mut report, polys, count) = votes.swap_remove(best);
        report.agreement = Some(count as f64 / STOCHASTIC_CLOSURES as f64);
        if let (true, true, Some((alexander, jones))) =
            (self.options.locate, report.is_knotted(), polys)
        {
            let saved = self.options.closure;
            self.options.closure = Closure::MinimallyInterfering;
            report.portion = self.locate(points, &alexander, &jones, &mut report.limited);
            self.options.closure = saved;
        }
        Ok(report)
    }

    /// Identify the knot of a closed ring (a repeated first point at the end is dropped).
    pub fn analyze_ring(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        let pts = ring_points(points)?;
        self.meter = Meter::start(self.options.budget);
        let inv = self.ring_invariants(pts)?;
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

    /// KMT-reduced, projected and simplified diagram of a ring. A diagram too large for the
    /// budget to hold is an error here ([`KnotError::TooComplex`]); the analysers report it.
    pub fn ring_diagram(&mut self, ring: &[[f64; 3]]) -> Result<Diagram, KnotError> {
        self.meter = Meter::start(self.options.budget);
        match self.reduced_diagram(ring)? {
            (Ok(d), _) => Ok(d),
            (Err(Exceeded(reason)), m) => Err(KnotError::TooComplex { points: m, reason }),
        }
    }

    /// The diagram of a ring within the meter, and the number of points KMT left.
    fn reduced_diagram(
        &mut self,
        ring: &[[f64; 3]],
    ) -> Result<(Result<Diagram, Exceeded>, usize), KnotError> {
        let mut reduced = std::mem::take(&mut self.reduced);
        self.reducer.reduce(ring, &mut reduced, &self.meter);
        let m = reduced.len();
        let result = diagram_of_reduced(&reduced, &self.meter);
        self.reduced = reduced;
        Ok((result?, m))
    }

    fn ring_invariants(&mut self, ring: &[[f64; 3]]) -> Result<Invariants, KnotError> {
        let (d, m) = self.reduced_diagram(ring)?;
        let d = match d {
            Ok(d) => d,
            Err(Exceeded(reason)) => return Ok(Invariants::none(0, m, reason)),
        };
        let n = d.crossings();
        if n < 3 {
            return Ok(Invariants::trivial(n, m));
        }
        let meter = &self.meter;
        let mut limits = Limits::default();
        let (alexander, determinant) = limits.alexander(&d, meter);
        // The Jones polynomial and the signature only name knots together with Δ.
        let (jones, signature) = if alexander.is_none() {
            limits.note(LimitReason::Cost, &[Invariant::Jones, Invariant::Signature]);
            (None, None)
        } else {
            (limits.jones(&d, meter), limits.signature(&d, meter))
        };
        let limited = limits.finish(determinant, alexander.as_ref());
        Ok(Invariants {
            alexander,
            jones,
            signature,
            crossings: n,
            reduced_points: m,
            diagram: d,
            limited,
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
    ) -> Result<bool, Exceeded> {
        if e < s + 3 {
            return Ok(false);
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
        let d = self.reduced_diagram(&ring);
        self.ring = ring;
        let Ok((d, _)) = d else { return Ok(false) };
        let d = d?;
        let n = d.crossings();
        if n < 3 {
            return Ok(false);
        }
        let meter = &self.meter;
        let m = n as f64;
        meter.fits(m * m * m / 3.0, m * m * 16.0)?;
        if alexander::determinant(&d) != Some(target.0) {
            return Ok(false);
        }
        if alexander::alexander_metered(&d, meter)?.as_ref() != Some(target.1) {
            return Ok(false);
        }
        // A knot the Alexander polynomial cannot see (Δ = 1) is followed by its Jones polynomial.
        Ok(match target.2 {
            Some(j) => jones_within(&d, meter).map_err(Exceeded)? == *j,
            None => true,
        })
    }

    /// Top-down search for the shortest knotted portion: bisect the start with the end fixed,
    /// then the end with the start fixed, twice. Each bisection keeps a verified knotted bound.
    /// Work is shared between the candidate portions through one block-wise KMT reduction of
    /// the whole chain ([`BlockReduction`]); a candidate is rejected early by its determinant.
    /// A budget met on the way leaves the portion out and says so in `limited`.
    fn locate(
        &mut self,
        chain: &[[f64; 3]],
        alex: &Poly,
        jones: &Poly,
        limited: &mut Option<Limited>,
    ) -> Option<Portion> {
        match self.locate_within(chain, alex, jones) {
            Ok(p) => p,
            Err(Exceeded(reason)) => {
                limited
                    .get_or_insert_with(|| Limited::new(reason))
                    .skip(Invariant::Portion);
                None
            }
        }
    }

    fn locate_within(
        &mut self,
        chain: &[[f64; 3]],
        alex: &Poly,
        jones: &Poly,
    ) -> Result<Option<Portion>, Exceeded> {
        let trivial_alexander = *alex == Poly::one();
        let Ok(det) = u64::try_from(alex.eval_minus_one().unsigned_abs()) else {
            return Ok(None);
        };
        let target = (det, alex, trivial_alexander.then_some(jones));
        let blocks = BlockReduction::new(&mut self.reducer, chain, &self.meter);
        let (mut s, mut e) = (0usize, chain.len() - 1);
        for _round in 0..2 {
            let (mut lo, mut hi) = (s, e - 2);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if self.portion_is_knotted(chain, &blocks, mid, e, target)? {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            s = lo;
            let (mut lo, mut hi) = (s + 2, e);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if self.portion_is_knotted(chain, &blocks, s, mid, target)? {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            e = hi;
        }
        Ok(Some(Portion {
            start: s,
            end: e,
            length: arc_length(chain, s, e),
        }))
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
    fn new(reducer: &mut Reducer, chain: &[Point], meter: &Meter) -> Self {
        let survivors = reducer.reduce_blocks(chain, BLOCK, meter);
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

/// The limits met while computing one diagram's invariants: the first reason and every
/// invariant skipped.
#[derive(Default)]
struct Limits(Option<Limited>);

impl Limits {
    fn note(&mut self, reason: LimitReason, skip: &[Invariant]) {
        let l = self.0.get_or_insert_with(|| Limited::new(reason));
        for &i in skip {
            l.skip(i);
        }
    }

    /// The Alexander polynomial, or failing that the determinant; both exact.
    fn alexander(&mut self, d: &Diagram, meter: &Meter) -> (Option<Poly>, Option<String>) {
        let alexander = match alexander::alexander_metered(d, meter) {
            Ok(Some(p)) => Some(p),
            Ok(None) => {
                // Coefficients past i128: only the determinant can be kept.
                self.note(LimitReason::Overflow, &[Invariant::Alexander]);
                None
            }
            Err(Exceeded(reason)) => {
                self.note(reason, &[Invariant::Alexander]);
                None
            }
        };
        let mut determinant = None;
        if alexander.is_none() {
            match alexander::determinant_metered(d, meter) {
                Ok(v) => determinant = Some(v.to_string()),
                Err(Exceeded(reason)) => self.note(reason, &[Invariant::Determinant]),
            }
        }
        (alexander, determinant)
    }

    fn jones(&mut self, d: &Diagram, meter: &Meter) -> Option<Poly> {
        match jones_within(d, meter) {
            Ok(j) => Some(j),
            Err(reason) => {
                self.note(reason, &[Invariant::Jones]);
                None
            }
        }
    }

    fn signature(&mut self, d: &Diagram, meter: &Meter) -> Option<i32> {
        match signature::signature_metered(d, meter) {
            Ok(Some(s)) => Some(s),
            Ok(None) => {
                self.note(LimitReason::Overflow, &[Invariant::Signature]);
                None
            }
            Err(Exceeded(reason)) => {
                self.note(reason, &[Invariant::Signature]);
                None
            }
        }
    }

    /// The limits met, if any, with the determinant: the one computed in Δ's place, else
    /// |Δ(−1)|.
    fn finish(self, determinant: Option<String>, alexander: Option<&Poly>) -> Option<Limited> {
        let mut limited = self.0;
        if let Some(l) = limited.as_mut() {
            l.determinant = determinant
                .or_else(|| alexander.map(|a| a.eval_minus_one().unsigned_abs().to_string()));
        }
        limited
    }
}

/// Jones polynomial within the meter: skipped past [`JONES_MAX_CROSSINGS`] or when the dry run
/// of the contraction order already shows states beyond the memory budget.
fn jones_within(d: &Diagram, meter: &Meter) -> Result<Poly, LimitReason> {
    let n = d.crossings();
    if n > JONES_MAX_CROSSINGS {
        return Err(LimitReason::Cost);
    }
    let pd = d.pd();
    // At most Catalan(w/2) states on a boundary of w edges (~4^(w/2)); a factor 2^10 of
    // room, since actual counts stay far below it, then the running count decides.
    let w = jones::max_boundary(&pd);
    let log2_states = w as f64 - 1.5 * (w as f64 / 2.0).max(1.0).log2();
    let bytes_log2 = log2_states + (96.0 + 16.0 * (2 * n) as f64).log2();
    if bytes_log2 - 10.0 > meter.budget.memory_bytes().log2() {
        return Err(LimitReason::Memory);
    }
    match jones::jones_metered(&pd, d.writhe(), meter) {
        Ok(j) => Ok(j),
        Err(jones::Stop::Overflow) => Err(LimitReason::Overflow),
        Err(jones::Stop::Limit(Exceeded(r))) => Err(r),
    }
}

/// The smallest simplified diagram over a few generic projections. Each projection is
/// estimated first (m²/2 segment pairs on the m reduced points) and bounded in crossings by
/// the memory budget; the clock is checked between projections and simplification passes.
fn diagram_of_reduced(
    reduced: &[Point],
    meter: &Meter,
) -> Result<Result<Diagram, Exceeded>, KnotError> {
    if reduced.len() <= 3 {
        return Ok(Ok(Diagram::default()));
    }
    let m = reduced.len() as f64;
    if let Err(e) = meter.fits(m * m / 2.0, m * 64.0) {
        return Ok(Err(e));
    }
    // A crossing costs about 48 bytes while it is read and simplified.
    let max_crossings = (meter.budget.memory_bytes() / 48.0).min(1e15) as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut best: Option<Diagram> = None;
    let mut valid = 0;
    // Estimated work of the projections so far: segment pairs, and sorting and simplifying
    // the crossings read. Retries stop at a tenth of the budget (fiber chains never get near).
    let mut work = 0.0;
    for _ in 0..MAX_PROJECTIONS {
        if let Err(e) = meter.check() {
            match best {
                Some(b) => return Ok(Ok(b)),
                None => return Ok(Err(e)),
            }
        }
        let frame = random_rotation(&mut rng);
        let mut d = match project(reduced, &frame, max_crossings) {
            Projection::Diagram(d) => d,
            Projection::Degenerate => continue,
            Projection::TooMany => return Ok(Err(Exceeded(LimitReason::Memory))),
        };
        let read = 2.0 * d.crossings() as f64;
        work += m * m / 2.0 + read * read.max(2.0).log2() * 4.0;
        d.simplify_within(meter);
        valid += 1;
        if best.as_ref().is_none_or(|b| d.crossings() < b.crossings()) {
            best = Some(d);
        }
        let n = best.as_ref().unwrap().crossings();
        if n <= RETRY_ABOVE_CROSSINGS
            || valid >= EXTRA_PROJECTIONS
            || work > 0.1 * meter.budget.operations()
        {
            break;
        }
    }
    best.map(Ok).ok_or(KnotError::Degenerate(MAX_PROJECTIONS))
}

/// Largest total crossing number of the connected sums found by factorising the invariants.
pub const MAX_FACTORISED_CROSSINGS: u32 = 16;

/// Without the table only the unknot has a name: trivial Alexander and Jones polynomials
/// and signature (the table's own test for `0_1`); anything else is [`KnotName::Unknown`].
#[cfg(not(feature = "knot-table"))]
fn identify(inv: &Invariants) -> KnotReport {
    let unknot = inv.limited.is_none()
        && inv.alexander == Some(Poly::one())
        && inv.jones == Some(Poly::one())
        && inv.signature == Some(0);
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
        alexander: inv.alexander.clone().unwrap_or_else(Poly::zero),
        jones: inv.jones.clone().unwrap_or_else(Poly::zero),
        portion: None,
        signature: inv.signature.unwrap_or(0),
        agreement: None,
        homfly: None,
        crossings: inv.crossings,
        reduced_points: inv.reduced_points,
        limited: inv.limited.clone(),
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
