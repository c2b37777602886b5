//! Knot identification and localisation on numpy curves; batches run on all cores (rayon)
//! with the GIL released. Results are the engine's `KnotReport`, as Python objects.

use crate::curves;
use engine::knot::{
    arc_length, diagram_homfly, Closure, Homfly, KnotAnalyzer, KnotError, KnotName, KnotOptions,
    KnotReport,
};
use numpy::PyReadonlyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// An exact polynomial: its terms (exponents → integer coefficient) and its text.
#[pyclass(frozen, module = "knotflow")]
#[derive(Clone)]
pub struct Polynomial {
    /// The variables, in the order of each term's exponents: `("t",)` or `("v", "z")`.
    #[pyo3(get)]
    variables: Vec<&'static str>,
    terms: Vec<(Vec<i32>, i128)>,
    text: String,
}

#[pymethods]
impl Polynomial {
    /// `{exponent: coefficient}` for one variable, `{(v exponent, z exponent): coefficient}`
    /// for HOMFLY-PT; zero coefficients are left out.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (exps, c) in &self.terms {
            if exps.len() == 1 {
                d.set_item(exps[0], *c)?;
            } else {
                d.set_item((exps[0], exps[1]), *c)?;
            }
        }
        Ok(d)
    }
    fn __str__(&self) -> String {
        self.text.clone()
    }
    fn __repr__(&self) -> String {
        format!("Polynomial('{}')", self.text)
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.downcast::<Polynomial>() {
            Ok(o) => {
                let o = o.get();
                o.variables == self.variables && o.terms == self.terms
            }
            // Compares with its text too: `knot.alexander == "1 - t + t^2"`.
            Err(_) => other
                .extract::<String>()
                .is_ok_and(|s| s.trim() == self.text),
        }
    }
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.terms.hash(&mut h);
        h.finish()
    }
}

impl Polynomial {
    fn laurent(p: &engine::knot::poly::Poly) -> Self {
        Self {
            variables: vec!["t"],
            terms: p.terms().map(|(e, &c)| (vec![e], c)).collect(),
            text: p.to_string(),
        }
    }

    fn homfly(h: &Homfly) -> Self {
        let terms: Vec<(Vec<i32>, i128)> = h
            .terms()
            .into_iter()
            .map(|(v, z, c)| (vec![v, z], c))
            .collect();
        Self {
            variables: vec!["v", "z"],
            text: homfly_text(&terms),
            terms,
        }
    }
}

/// `2 v^2 - v^4 + v^2 z^2`: terms by z power, then v power, as KnotInfo lists them.
fn homfly_text(terms: &[(Vec<i32>, i128)]) -> String {
    let mut sorted: Vec<&(Vec<i32>, i128)> = terms.iter().collect();
    sorted.sort_by_key(|(e, _)| (e[1], e[0]));
    let mut out = String::new();
    for (k, (e, c)) in sorted.into_iter().enumerate() {
        let power = |var: &str, p: i32| match p {
            0 => String::new(),
            1 => var.to_string(),
            p => format!("{var}^{p}"),
        };
        let monomial: Vec<String> = [power("v", e[0]), power("z", e[1])]
            .into_iter()
            .filter(|s| !s.is_empty())
            .collect();
        let monomial = monomial.join(" ");
        let magnitude = c.unsigned_abs();
        let body = match (magnitude, monomial.is_empty()) {
            (m, true) => m.to_string(),
            (1, false) => monomial,
            (m, false) => format!("{m} {monomial}"),
        };
        match (k, *c < 0) {
            (0, false) => out.push_str(&body),
            (0, true) => out.push_str(&format!("-{body}")),
            (_, false) => out.push_str(&format!(" + {body}")),
            (_, true) => out.push_str(&format!(" - {body}")),
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

/// The knotted portion of an open chain: points `start..=end` (0-based, inclusive).
#[pyclass(frozen, module = "knotflow")]
#[derive(Clone)]
pub struct Portion {
    /// First point of the portion (0-based).
    #[pyo3(get)]
    start: usize,
    /// Last point of the portion (inclusive).
    #[pyo3(get)]
    end: usize,
    /// Arc length of the portion (the polygon's, from `start` to `end`).
    #[pyo3(get)]
    length: f64,
    /// Arc length from point 0 to `start`.
    #[pyo3(get)]
    start_arclength: f64,
    /// Arc length from point 0 to `end`.
    #[pyo3(get)]
    end_arclength: f64,
}

#[pymethods]
impl Portion {
    /// Points in the portion, `end - start + 1`.
    #[getter]
    fn points(&self) -> usize {
        self.end - self.start + 1
    }
    fn __repr__(&self) -> String {
        format!(
            "Portion(start={}, end={}, length={})",
            self.start, self.end, self.length
        )
    }
}

/// What identification found for one curve.
#[pyclass(frozen, module = "knotflow")]
#[derive(Clone)]
pub struct Knot {
    /// Best name in the project's notation: `0_1` (the unknot), `3_1`, `+5_2`, `3_1#-4_1`,
    /// `unknown`.
    #[pyo3(get)]
    name: String,
    /// Every name consistent with the invariants, simplest first: the ties.
    #[pyo3(get)]
    candidates: Vec<String>,
    /// +1 or −1 for a chiral knot whose handedness was determined, 0 amphichiral, None unknown.
    #[pyo3(get)]
    chirality: Option<i8>,
    /// Prime factors as written (`["+3_1", "4_1"]`); empty for the unknot and `unknown`.
    #[pyo3(get)]
    factors: Vec<String>,
    /// Crossing number of the named knot (sum over factors; 0 for the unknot, None unknown).
    #[pyo3(get)]
    crossings: Option<u32>,
    /// Crossings of the simplified diagram the invariants were computed from.
    #[pyo3(get)]
    diagram_crossings: usize,
    /// Alexander polynomial, normalised (lowest power 0, first coefficient positive).
    #[pyo3(get)]
    alexander: Polynomial,
    /// Jones polynomial.
    #[pyo3(get)]
    jones: Polynomial,
    /// HOMFLY-PT polynomial (KnotInfo's convention) when computed: always with `homfly=True`,
    /// otherwise only where it was needed to break a tie.
    #[pyo3(get)]
    homfly: Option<Polynomial>,
    /// Knot signature (Gordon–Litherland).
    #[pyo3(get)]
    signature: i32,
    /// The knotted portion, when located (open curves with `locate=True`).
    #[pyo3(get)]
    portion: Option<Portion>,
    /// Fraction of the stochastic closures that gave `name` (closure `stochastic` only).
    #[pyo3(get)]
    agreement: Option<f64>,
    /// Why the per-chain budget cut the analysis short (then `name` is `unknown` or the
    /// Alexander-only choice among `candidates`), what it skipped and the exact determinant
    /// |Δ(−1)| where known; None for a complete analysis.
    #[pyo3(get)]
    limited: Option<String>,
}

#[pymethods]
impl Knot {
    /// Anything but the unknot (an `unknown` knot is knotted).
    #[getter]
    fn is_knotted(&self) -> bool {
        self.name != "0_1"
    }
    fn __str__(&self) -> String {
        self.name.clone()
    }
    fn __repr__(&self) -> String {
        let portion = self
            .portion
            .as_ref()
            .map_or("None".into(), |p| p.__repr__());
        format!(
            "Knot(name='{}', crossings={}, chirality={}, portion={portion})",
            self.name,
            self.crossings.map_or("None".into(), |c| c.to_string()),
            self.chirality.map_or("None".into(), |c| c.to_string()),
        )
    }
}

fn knot(points: &[[f64; 3]], r: KnotReport, homfly: Option<Homfly>) -> Knot {
    let crossings = match &r.knot {
        KnotName::Unknot => Some(0),
        KnotName::Unknown => None,
        k => Some(k.factors().iter().map(|f| f.prime.crossings).sum()),
    };
    Knot {
        name: r.knot.to_string(),
        candidates: r.candidates.iter().map(|c| c.to_string()).collect(),
        chirality: r.chirality,
        factors: r.knot.factors().iter().map(|f| f.to_string()).collect(),
        crossings,
        diagram_crossings: r.crossings,
        alexander: Polynomial::laurent(&r.alexander),
        jones: Polynomial::laurent(&r.jones),
        homfly: homfly.or(r.homfly).as_ref().map(Polynomial::homfly),
        signature: r.signature,
        portion: r.portion.map(|p| Portion {
            start: p.start,
            end: p.end,
            length: p.length,
            start_arclength: arc_length(points, 0, p.start),
            end_arclength: arc_length(points, 0, p.end),
        }),
        agreement: r.agreement,
        limited: r.limited.as_ref().map(describe_limit),
    }
}

/// `estimated time over budget; skipped: alexander, jones; |Δ(−1)| = 31407094633138645`.
fn describe_limit(l: &engine::knot::Limited) -> String {
    let mut text = l.reason.to_string();
    if !l.skipped.is_empty() {
        let names: Vec<&str> = l.skipped.iter().map(|i| i.name()).collect();
        text += &format!("; skipped: {}", names.join(", "));
    }
    if let Some(d) = &l.determinant {
        text += &format!("; |Δ(−1)| = {d}");
    }
    if l.alexander_only {
        text += "; candidates by the Alexander polynomial alone";
    }
    text
}

/// Closure from its manifest spelling; the error names the argument.
pub fn closure(name: &str) -> PyResult<Closure> {
    name.parse()
        .map_err(|e: engine::knot::ClosureNameError| PyValueError::new_err(format!("closure: {e}")))
}

/// How the analyses of a batch are done.
#[derive(Clone, Copy)]
pub struct Analysis {
    pub closed: bool,
    pub homfly_budget: Option<usize>,
}

/// One curve through the engine: identification (and localisation, as the analyser's options
/// say), plus HOMFLY-PT of the same diagram when asked.
pub fn analyze_one(
    analyzer: &mut KnotAnalyzer,
    points: &[[f64; 3]],
    how: Analysis,
) -> Result<Knot, KnotError> {
    let report = if how.closed {
        analyzer.analyze_ring(points)?
    } else {
        analyzer.analyze_open(points)?
    };
    let homfly = match how.homfly_budget {
        Some(budget) if report.homfly.is_none() => {
            let d = analyzer.diagram(points, how.closed)?;
            if d.crossings() < 3 {
                Some(Homfly::one())
            } else {
                diagram_homfly(&d, budget)
            }
        }
        _ => None,
    };
    Ok(knot(points, report, homfly))
}

/// The analyses of many curves, in parallel, each with its own analyser (the engine's results
/// do not depend on which thread ran them).
pub fn analyze_all(
    curves: &[Vec<[f64; 3]>],
    options: &KnotOptions,
    how: Analysis,
) -> Vec<Result<Knot, KnotError>> {
    curves
        .par_iter()
        .map_init(
            || KnotAnalyzer::new(options.clone()),
            |a, pts| analyze_one(a, pts, how),
        )
        .collect()
}

/// Identifies (and locates) every curve of `curves`; errors name `name` (`curve` for a single
/// one, `curves[i]` in a batch). With `raise_errors` false a curve that cannot be analysed
/// gives None instead of an exception.
#[pyfunction]
#[pyo3(signature = (curves, name, single, closed, closure_name, locate, homfly_budget, raise_errors))]
#[allow(clippy::too_many_arguments)]
fn analyze(
    py: Python<'_>,
    curves: Vec<PyReadonlyArray2<'_, f64>>,
    name: &str,
    single: bool,
    closed: bool,
    closure_name: &str,
    locate: bool,
    homfly_budget: Option<usize>,
    raise_errors: bool,
) -> PyResult<Vec<Option<Knot>>> {
    let label = |i: usize| {
        if single {
            name.to_string()
        } else {
            format!("{name}[{i}]")
        }
    };
    let options = KnotOptions {
        closure: closure(closure_name)?,
        locate: locate && !closed,
        ..KnotOptions::default()
    };
    let points: Vec<Vec<[f64; 3]>> = curves
        .iter()
        .enumerate()
        .map(|(i, c)| curves::points(c, &label(i)))
        .collect::<PyResult<_>>()?;
    let how = Analysis {
        closed,
        homfly_budget,
    };
    let results = py.allow_threads(|| analyze_all(&points, &options, how));
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| match r {
            Ok(k) => Ok(Some(k)),
            Err(e) if raise_errors => Err(PyValueError::new_err(format!("{}: {e}", label(i)))),
            Err(_) => Ok(None),
        })
        .collect()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Polynomial>()?;
    m.add_class::<Portion>()?;
    m.add_class::<Knot>()?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    Ok(())
}

impl Knot {
    /// The name, for callers in this crate.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// `(start, end, arc length)` of the located portion.
    pub fn portion_span(&self) -> Option<(usize, usize, f64)> {
        self.portion.as_ref().map(|p| (p.start, p.end, p.length))
    }
}
