//! The scene keys shared by `runner simulate SCENE.yaml` and a manifest's `scene:` block.
//! Defined once here; [`SceneConfig::resolve`] parses them, builds the engine's [`SceneSpec`]
//! and has the engine validate it ([`SceneSpec::validate`]: every rule on a setting lives
//! there). This file only parses, fills defaults, checks its own keys (`accuracy`,
//! `points_per_length`, `duration`) and maps an engine [`Setting`] to its key.

use engine::fiber::{
    Accuracy, ContactGuess, Initial, Numerics, Physics, SceneSpec, Setting, SettingError,
};
use engine::flow::FlowSpec;
use serde::{Deserialize, Serialize};
use serde_yaml::Value;

/// An invalid key: its name (dotted path) and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct KeyError {
    pub key: String,
    pub message: String,
}

impl KeyError {
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// The scene key of an engine setting (the engine names its fields as the keys do; the match
/// makes a new setting a compile error here until it has its key).
pub fn scene_key(field: Setting) -> &'static str {
    match field {
        Setting::Stokes => "stokes",
        Setting::Rigidity => "rigidity",
        Setting::Length => "length",
        Setting::Radius => "radius",
        Setting::ContactForce => "contact_force",
        Setting::ContactNormalisedTo => "contact_normalised_to",
        Setting::Penalty => "penalty",
        Setting::Points => "points",
        Setting::FdOrder => "fd_order",
        Setting::BdfOrder => "bdf_order",
        Setting::Dt => "dt",
        Setting::GridClustering => "grid_clustering",
        Setting::MaxLengthError => "max_length_error",
        Setting::MaxStretchError => "max_stretch_error",
        Setting::RecoveryLevels => "recovery_levels",
        Setting::ContactSpreading => "contact_spreading",
        Setting::ConstraintCorrections => "constraint_corrections",
        Setting::ContactTolerance => "contact_tolerance",
        Setting::InitialMode => "initial.mode",
        Setting::InitialAmplitude => "initial.amplitude",
        Setting::InitialCurve => "initial.file",
        Setting::SamplesPerTime => "samples_per_time",
    }
}

impl From<SettingError> for KeyError {
    fn from(e: SettingError) -> Self {
        KeyError::new(scene_key(e.field), e.message)
    }
}

/// Raw scene keys as written in YAML. Every key is optional; defaults are the paper's.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// `L7`, `111`, `RF`, `none`, `{abc: [A, B, C]}`, `{angles: [phi, psi]}`,
    /// `{uniform: [ux, uy, uz]}`, `{linear: [[..],[..],[..]]}`. Default L7.
    pub flow: Option<Value>,
    /// Stokes number St ≥ 0 (0 = overdamped). Default 1e-2.
    pub stokes: Option<f64>,
    /// Bending rigidity Γ > 0. Default 1e-3.
    pub rigidity: Option<f64>,
    /// Fiber length λ > 0. Default 4.
    pub length: Option<f64>,
    /// Fiber radius r0 > 0. Default 1e-2.
    pub radius: Option<f64>,
    /// Contact force F0 > 0, or `off` / 0 for a ghost fiber. Default 1e3.
    pub contact_force: Option<Value>,
    /// Length penalty K ≥ 0. Default 1e3.
    pub penalty: Option<f64>,
    /// The contact law per unit length, equal to the paper's per-pair law at this many grid
    /// points per unit length (default: the paper's law, whose force density grows with the
    /// resolution).
    pub contact_normalised_to: Option<f64>,
    /// Accuracy preset `draft`, `standard` (the defaults) or `fine`: points per length, dt,
    /// FD and BDF orders (engine::fiber::Accuracy). Explicit `points`, `points_per_length`,
    /// `dt`, `fd_order` or `bdf_order` override it; only the resolved settings are hashed.
    pub accuracy: Option<String>,
    /// Grid points N (default: `points_per_length` × λ, at least 64).
    pub points: Option<usize>,
    /// Grid points per unit length, used when `points` is absent. Default 64.
    pub points_per_length: Option<f64>,
    /// Finite-difference order 2, 4 or 6. Default 6.
    pub fd_order: Option<usize>,
    /// BDF order 1, 2 or 3. Default 2 (the engine's `Numerics::default()`).
    pub bdf_order: Option<usize>,
    /// Time step (turnover times). Default from the engine.
    pub dt: Option<f64>,
    /// Grid clustering towards the ends, 0 ≤ c < 1.
    pub grid_clustering: Option<f64>,
    /// Relative length error that fails a step (default 1e-3).
    pub max_length_error: Option<f64>,
    /// Local stretch error | |X_s| − 1 | that fails a step (default 5e-2).
    pub max_stretch_error: Option<f64>,
    /// Halvings of dt tried after a failed step before the realization fails (default 3).
    pub recovery_levels: Option<u32>,
    /// Samples at a refined dt before it is doubled again (default 4).
    pub recovery_samples: Option<u32>,
    /// Linearly implicit contact (default true).
    pub implicit_contact: Option<bool>,
    /// Contact kernel width in widest grid spacings (default 1; explicit contact needs 2).
    pub contact_spreading: Option<f64>,
    /// Tension corrections per step onto the length constraint (default 0: none).
    pub constraint_corrections: Option<u32>,
    /// First guess of the implicit contact's GMRES: `predicted` (default since numerics-7: the
    /// pairs' separations predicted from the motion, ~30 % fewer iterations in dense contact,
    /// the same stopping rule) or `zero`.
    pub contact_guess: Option<String>,
    /// Where the implicit contact's GMRES stops, a fraction of its right side in (0, 1)
    /// (default 1e-13).
    pub contact_tolerance: Option<f64>,
    /// `random_straight` (default), `{mode: n, amplitude: a}` or `{file: path}`.
    pub initial: Option<Value>,
    /// Duration in turnover times (`runner simulate` only; manifests use `run.duration`).
    pub duration: Option<f64>,
    /// Samples per turnover time. Default 4.
    pub samples_per_time: Option<f64>,
    /// Seed of the realization (`runner simulate` only; manifests derive seeds from keys).
    pub seed: Option<u64>,
}

/// A scene ready to run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResolvedScene {
    pub spec: SceneSpec,
    pub duration: f64,
    pub samples_per_time: f64,
    pub seed: u64,
}

fn positive(key: &str, v: f64) -> Result<f64, KeyError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(KeyError::new(
            key,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

fn f64_list<const N: usize>(key: &str, v: &Value) -> Result<[f64; N], KeyError> {
    let seq = v
        .as_sequence()
        .filter(|s| s.len() == N)
        .ok_or_else(|| KeyError::new(key, format!("expected a list of {N} numbers")))?;
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(seq) {
        *o = x
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| KeyError::new(key, format!("expected finite numbers, got {x:?}")))?;
    }
    Ok(out)
}

/// Parses the `flow` key.
pub fn parse_flow(v: &Value) -> Result<FlowSpec, KeyError> {
    let key = "flow";
    if let Some(label) = v.as_str() {
        return match label.to_ascii_lowercase().as_str() {
            "none" => Ok(FlowSpec::None),
            _ => FlowSpec::from_label(label).map_err(|e| KeyError::new(key, e.to_string())),
        };
    }
    if let Some(n) = v.as_u64() {
        // YAML reads `flow: 111` as a number.
        return FlowSpec::from_label(&n.to_string()).map_err(|e| KeyError::new(key, e.to_string()));
    }
    let map = v.as_mapping().filter(|m| m.len() == 1).ok_or_else(|| {
        KeyError::new(key, "expected a label (L7, 111, RF, none) or one of {abc: [A,B,C]}, {angles: [phi, psi]}, {uniform: [..]}, {linear: [[..],[..],[..]]}")
    })?;
    let (kind, body) = map.iter().next().unwrap();
    let kind = kind.as_str().unwrap_or("");
    let sub = format!("flow.{kind}");
    let spec = match kind {
        "abc" => FlowSpec::Abc(f64_list::<3>(&sub, body)?),
        "angles" => {
            let [phi, psi] = f64_list::<2>(&sub, body)?;
            FlowSpec::from_angles(phi, psi)
        }
        "uniform" => FlowSpec::Uniform(f64_list::<3>(&sub, body)?),
        "linear" => {
            let rows = body
                .as_sequence()
                .filter(|s| s.len() == 3)
                .ok_or_else(|| KeyError::new(&sub, "expected three rows of three numbers"))?;
            let mut g = [[0.0; 3]; 3];
            for (i, r) in rows.iter().enumerate() {
                g[i] = f64_list::<3>(&sub, r)?;
            }
            FlowSpec::Linear(g)
        }
        other => {
            return Err(KeyError::new(
                key,
                format!("unknown flow kind `{other}`: expected abc, angles, uniform or linear"),
            ))
        }
    };
    spec.normalised()
        .map_err(|e| KeyError::new(key, e.to_string()))
}

/// Parses `contact_force`: a positive number, or `off` / 0.
pub fn parse_contact(v: &Value) -> Result<Option<f64>, KeyError> {
    let key = "contact_force";
    if let Some(s) = v.as_str() {
        return match s {
            "off" => Ok(None),
            _ => Err(KeyError::new(
                key,
                format!("expected a number or `off`, got `{s}`"),
            )),
        };
    }
    if v.as_bool() == Some(false) {
        return Ok(None); // YAML 1.1 readers may turn `off` into false
    }
    match v.as_f64() {
        Some(0.0) => Ok(None),
        Some(f) => Ok(Some(f)), // its range is the engine's rule (Physics::validate)
        None => Err(KeyError::new(key, "expected a number or `off`")),
    }
}

/// Where a curve was read from: its file and the file line of each point, so that the engine's
/// objection to a point ([`Setting::InitialCurve`]) can name its line.
pub struct CurveSource {
    pub path: std::path::PathBuf,
    pub lines: Vec<usize>,
}

impl CurveSource {
    /// The engine's error on the curve, at the file's line of its point.
    pub fn locate(&self, e: &SettingError) -> KeyError {
        let point: usize = e.value.parse().unwrap_or(0);
        let line = self
            .lines
            .get(point.saturating_sub(1))
            .copied()
            .unwrap_or(0);
        KeyError::new(
            "initial.file",
            format!("{}:{line}: {}", self.path.display(), e.message),
        )
    }
}

/// Parses the `initial` key (relative curve paths against `base_dir`). The engine checks the
/// result ([`Initial::validate`]: mode, amplitude, the curve against the fiber).
pub fn parse_initial(
    v: &Value,
    base_dir: &std::path::Path,
) -> Result<(Initial, Option<CurveSource>), KeyError> {
    let key = "initial";
    if let Some(s) = v.as_str() {
        return match s {
            "random_straight" => Ok((Initial::RandomStraight, None)),
            _ => Err(KeyError::new(key, format!("unknown initial state `{s}`: expected random_straight, {{mode: n, amplitude: a}} or {{file: path}}"))),
        };
    }
    let map = v.as_mapping().ok_or_else(|| {
        KeyError::new(key, "expected random_straight, {mode, amplitude} or {file}")
    })?;
    if let Some(file) = map.get("file") {
        let path = file
            .as_str()
            .ok_or_else(|| KeyError::new("initial.file", "expected a path"))?;
        let (initial, source) = read_initial_file(&base_dir.join(path))?;
        return Ok((initial, Some(source)));
    }
    let mode = map
        .get("mode")
        .and_then(Value::as_u64)
        .ok_or_else(|| KeyError::new("initial.mode", "expected a whole number"))?;
    let amplitude = map
        .get("amplitude")
        .and_then(Value::as_f64)
        .ok_or_else(|| KeyError::new("initial.amplitude", "expected a number"))?;
    for k in map.keys() {
        let k = k.as_str().unwrap_or("?");
        if k != "mode" && k != "amplitude" {
            return Err(KeyError::new(
                format!("initial.{k}"),
                "unknown key (expected mode, amplitude or file)",
            ));
        }
    }
    let mode = mode as usize;
    Ok((Initial::Mode { mode, amplitude }, None))
}

/// Reads an `x y z` curve file as the initial state `{file: path}` does (also `runner bench
/// --initial`). The engine checks the curve against the fiber ([`Initial::validate`];
/// [`CurveSource::locate`] names the file line of a refused point).
pub fn read_initial_file(path: &std::path::Path) -> Result<(Initial, CurveSource), KeyError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        KeyError::new(
            "initial.file",
            format!("cannot read {}: {e}", path.display()),
        )
    })?;
    let (curve, lines) = read_curve_lines(&text)
        .map_err(|e| KeyError::new("initial.file", format!("{}: {e}", path.display())))?;
    let path = path.to_path_buf();
    Ok((Initial::Curve(curve), CurveSource { path, lines }))
}

/// Parses the fields of one `x y z` line (line numbers from 1, for the message).
pub fn parse_point(fields: &[&str], line: usize) -> Result<[f64; 3], String> {
    if fields.len() != 3 {
        return Err(format!(
            "line {line}: expected `x y z`, found {} field(s)",
            fields.len()
        ));
    }
    let mut p = [0.0; 3];
    for (k, f) in fields.iter().enumerate() {
        p[k] = f
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("line {line}: `{f}` is not a finite number"))?;
    }
    Ok(p)
}

/// Reads a curve: lines of `x y z` (a leading count line, as in KymoKnot's format, is skipped).
/// Errors name the line.
pub fn read_curve(text: &str) -> Result<Vec<[f64; 3]>, String> {
    read_curve_lines(text).map(|(pts, _)| pts)
}

/// [`read_curve`], with the file line of each point.
pub fn read_curve_lines(text: &str) -> Result<(Vec<[f64; 3]>, Vec<usize>), String> {
    let mut pts = Vec::new();
    let mut lines = Vec::new();
    for (no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() == 1 && pts.is_empty() && fields[0].parse::<usize>().is_ok() {
            continue;
        }
        let p = parse_point(&fields, no + 1)?;
        pts.push(p);
        lines.push(no + 1);
    }
    if pts.len() < 4 {
        return Err(format!(
            "a curve needs at least 4 points, found {}",
            pts.len()
        ));
    }
    Ok((pts, lines))
}

impl SceneConfig {
    /// Parses every key, builds the engine settings and has the engine validate them.
    /// `base_dir` resolves relative paths.
    pub fn resolve(&self, base_dir: &std::path::Path) -> Result<ResolvedScene, KeyError> {
        let flow = match &self.flow {
            Some(v) => parse_flow(v)?,
            None => FlowSpec::from_label("L7").expect("L7 is in Table I"),
        };
        let physics = self.physics()?;
        let numerics = self.numerics(physics.length)?;
        let samples_per_time = self.samples_per_time.unwrap_or(4.0);
        engine::fiber::validate_samples_per_time(samples_per_time)?;
        let duration = self.duration.unwrap_or(10.0);
        if !(duration.is_finite() && duration >= 0.0) {
            let message = format!("must be a finite number ≥ 0, got {duration}");
            return Err(KeyError::new("duration", message));
        }
        let (initial, curve) = match &self.initial {
            Some(v) => parse_initial(v, base_dir)?,
            None => (Initial::RandomStraight, None),
        };
        let spec = SceneSpec {
            flow,
            physics,
            numerics,
            initial,
        };
        // Every rule on the settings, before any computing.
        spec.validate().map_err(|e| match (&curve, e.field) {
            (Some(source), Setting::InitialCurve) => source.locate(&e),
            _ => KeyError::from(e),
        })?;
        Ok(ResolvedScene {
            spec,
            duration,
            samples_per_time,
            seed: self.seed.unwrap_or(0),
        })
    }

    /// The physical keys over the paper's defaults.
    fn physics(&self) -> Result<Physics, KeyError> {
        let d = Physics::default();
        Ok(Physics {
            stokes: self.stokes.unwrap_or(d.stokes),
            rigidity: self.rigidity.unwrap_or(d.rigidity),
            length: self.length.unwrap_or(d.length),
            radius: self.radius.unwrap_or(d.radius),
            contact_force: match &self.contact_force {
                Some(v) => parse_contact(v)?,
                None => d.contact_force,
            },
            penalty: self.penalty.unwrap_or(d.penalty),
            contact_normalised_to: self.contact_normalised_to,
        })
    }

    /// The numerical keys over the accuracy preset and the engine's defaults; N from
    /// `points_per_length` × `length` when `points` is absent.
    fn numerics(&self, length: f64) -> Result<Numerics, KeyError> {
        let dn = Numerics::default();
        let preset = match &self.accuracy {
            None => Accuracy::Standard,
            Some(name) => Accuracy::from_name(name).ok_or_else(|| {
                KeyError::new(
                    "accuracy",
                    format!("unknown preset `{name}`: expected draft, standard or fine"),
                )
            })?,
        }
        .settings();
        let points = match (self.points, self.points_per_length) {
            (Some(n), _) => n,
            (None, ppl) => {
                let ppl = positive("points_per_length", ppl.unwrap_or(preset.points_per_length))?;
                let n = (ppl * length).ceil();
                // Named here: the engine would only see `points`, which the manifest lacks.
                if length.is_finite() && (n.is_nan() || n > engine::fiber::MAX_POINTS as f64) {
                    let message = format!(
                        "{ppl} × length {length} = {n:e} points, beyond the grid limit {}",
                        engine::fiber::MAX_POINTS
                    );
                    return Err(KeyError::new("points_per_length", message));
                }
                (n as usize).max(64)
            }
        };
        Ok(Numerics {
            points,
            fd_order: self.fd_order.unwrap_or(preset.fd_order),
            bdf_order: self.bdf_order.unwrap_or(preset.bdf_order),
            dt: self.dt.unwrap_or(preset.dt),
            grid_clustering: self.grid_clustering.unwrap_or(dn.grid_clustering),
            max_length_error: self.max_length_error.unwrap_or(dn.max_length_error),
            max_stretch_error: self.max_stretch_error.unwrap_or(dn.max_stretch_error),
            recovery_levels: self.recovery_levels.unwrap_or(dn.recovery_levels),
            recovery_samples: self.recovery_samples.unwrap_or(dn.recovery_samples),
            implicit_contact: self.implicit_contact.unwrap_or(dn.implicit_contact),
            contact_spreading: self.contact_spreading.unwrap_or(dn.contact_spreading),
            constraint_corrections: self
                .constraint_corrections
                .unwrap_or(preset.constraint_corrections),
            contact_guess: match &self.contact_guess {
                None => dn.contact_guess,
                Some(name) => ContactGuess::ALL
                    .into_iter()
                    .find(|g| g.name() == name)
                    .ok_or_else(|| {
                        let names: Vec<&str> = ContactGuess::ALL.iter().map(|g| g.name()).collect();
                        KeyError::new(
                            "contact_guess",
                            format!("unknown guess `{name}`: expected {}", names.join(" or ")),
                        )
                    })?,
            },
            contact_tolerance: self.contact_tolerance.unwrap_or(dn.contact_tolerance),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(text: &str) -> Result<ResolvedScene, KeyError> {
        let config: SceneConfig = serde_yaml::from_str(text).unwrap();
        config.resolve(std::path::Path::new("."))
    }

    /// The scene keys that choose among the engine's options reach its settings, and the
    /// defaults stay the paper's law and the predicted GMRES start (numerics-7).
    #[test]
    fn contact_options_reach_the_engine() {
        let base = resolve("flow: L7\nlength: 1\n").unwrap().spec;
        assert_eq!(base.numerics.contact_guess, ContactGuess::Predicted);
        assert_eq!(base.physics.contact_normalised_to, None);
        let chosen =
            resolve("flow: L7\nlength: 1\ncontact_guess: zero\ncontact_normalised_to: 128\n")
                .unwrap()
                .spec;
        assert_eq!(chosen.numerics.contact_guess, ContactGuess::Zero);
        assert_eq!(chosen.physics.contact_normalised_to, Some(128.0));
        let err = resolve("flow: L7\nlength: 1\ncontact_guess: warm\n").unwrap_err();
        assert_eq!(err.key, "contact_guess");
    }
}
