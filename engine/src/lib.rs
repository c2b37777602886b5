//! knotflow engine: an inextensible elastic fiber advected by steady (ABC) flows, with
//! self-contact; knot identification on open chains; statistics of knotting.
//!
//! The engine has no CLI, YAML or file-format code: the `runner` crate owns those.
//!
//! - [`flow`]: the [`Flow`](flow::Flow) trait, the ABC family and Table I
//!   ([`FlowSpec::from_label`](flow::FlowSpec::from_label)), finite-time Lyapunov exponents.
//! - [`fiber`]: a scene ([`SceneSpec`](fiber::SceneSpec)) and its integrator
//!   ([`Simulation`](fiber::Simulation)), which streams conformations.
//! - [`knot`]: [`KnotAnalyzer`](knot::KnotAnalyzer) identifies (and locates) the knot of an open
//!   chain or a ring; names are typed ([`KnotName`](knot::KnotName)).
//! - [`stats`]: knotting probabilities with error bars, knot types, lifetimes, fits.
//!
//! Cargo features: `knot-table` (default) embeds the KnotInfo table that names knots; without
//! it the invariants are still computed and only the unknot is named. `serde` (default) derives
//! `Serialize` and `Deserialize` for the settings, results and statistics types.
//!
//! Simulating a fiber in an ABC flow and identifying its knot at every sample:
//!
//! ```
//! use engine::fiber::{Initial, Numerics, Physics, SceneSpec, Simulation};
//! use engine::flow::FlowSpec;
//! use engine::knot::{KnotAnalyzer, KnotOptions};
//!
//! let spec = SceneSpec {
//!     flow: FlowSpec::from_label("L7")?,
//!     physics: Physics { length: 2.0, ..Physics::default() },
//!     numerics: Numerics { points: 64, ..Numerics::default() },
//!     initial: Initial::RandomStraight,
//! };
//! let mut sim = Simulation::new(&spec, 42, 4.0)?; // seed 42, 4 samples per turnover time
//! let mut analyzer = KnotAnalyzer::new(KnotOptions::default());
//! let mut names = Vec::new();
//! sim.run_sampled(0.5, &mut |sample| {
//!     names.push(analyzer.analyze_open(sample.positions).map(|r| r.knot));
//!     true // go on
//! })?;
//! assert_eq!(names.len(), 3); // t = 0, 0.25, 0.5
//! assert!(names.iter().all(|k| k.as_ref().is_ok_and(|k| !k.is_knotted())));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `engine/examples/` has runnable versions: `simulate`, `identify_file` (a chain read from a
//! file, identified and located) and `write_vtk`.

// Index loops mirror the stencil and band formulas they implement.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod fiber;
pub mod flow;
pub mod knot;
pub mod linalg;
pub mod platform;
pub mod stats;

/// Version of the engine's numerics. Bump it whenever a change would alter any result for the
/// same settings: it is part of every cache key. 4: BDF3 starts with substeps (third order from
/// t = 0); BDF1 and BDF2 results are bit-identical to 3's. 5: at St = 0 the implicit contact
/// correction applies the pair force through the overdamped mobility (its tangential part was
/// explicit); results at St > 0 are bit-identical to 4's. 6: the banded factorisations pivot
/// by threshold (τ = 0.1) instead of partially: round-off changes in every result. 7: the
/// implicit contact's GMRES starts from the predicted pair separations
/// ([`fiber::ContactGuess::Predicted`]) instead of zero: results with pairs in range change
/// at the solver's tolerance (1e-9 of the length after a turnover time), contact-free ones not.
pub const NUMERICS_VERSION: &str = "knotflow-numerics-7";
