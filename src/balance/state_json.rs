//! Input and output of `gaitlab fpe --state STATE.json [--json]`.
//!
//! STATE.json is one object:
//!
//! ```json
//! { "mass": 75.0, "gravity": 9.81,
//!   "com": [0, 0, 1.0], "com_velocity": [0.6, 0, 0],
//!   "inertia_about_com": [[12, 0, 0], [0, 13, 0], [0, 0, 3]],
//!   "angular_velocity": [0, 0.1, 0],
//!   "ground_point": [0, 0, 0], "ground_normal": [0, 0, 1] }
//! ```
//!
//! `angular_velocity` or `angular_momentum_about_com` (exactly one). `gravity` is the
//! magnitude `g > 0` acting along `−ground_normal`; a 3-vector is also accepted if it points
//! along `−ground_normal`. Every error names the field and the value.

use serde::Deserialize;

use super::fpe::{FpeOptions, PlaneSpin, Sensitivities};
use super::fpe3d::{BodyState, GroundPlane, fpe_3d};
use super::{BalanceError, M3, Result, V3};

/// Parsed and validated STATE.json.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpeInput {
    /// Single-body state.
    pub state: BodyState,
    /// Ground plane.
    pub ground: GroundPlane,
    /// `g` \[m/s²\].
    pub gravity: f64,
}

/// STATE.json as written: unknown and repeated keys are errors.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    mass: f64,
    gravity: Gravity,
    com: [f64; 3],
    com_velocity: [f64; 3],
    inertia_about_com: [[f64; 3]; 3],
    angular_velocity: Option<[f64; 3]>,
    angular_momentum_about_com: Option<[f64; 3]>,
    ground_point: [f64; 3],
    ground_normal: [f64; 3],
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Gravity {
    Magnitude(f64),
    Vector([f64; 3]),
}

/// The documented range of each quantity: wide enough for any body, small enough that
/// the estimator's squares and products stay finite.
pub const RANGES: [(&str, f64, &str); 7] = [
    ("mass", 1e6, "kg"),
    ("position", 1e6, "m"),
    ("velocity", 1e3, "m/s"),
    ("angular", 1e4, "rad/s"),
    ("momentum", 1e13, "kg m²/s"),
    ("inertia", 1e9, "kg m²"),
    ("gravity", 1e3, "m/s²"),
];

/// The weakest gravity taken (m/s²): the capture point's time constant √(h/g) overflows
/// as g goes to zero.
const MIN_GRAVITY: f64 = 1e-3;

fn field_err(field: &str, message: impl Into<String>) -> BalanceError {
    BalanceError::Field { field: field.to_string(), message: message.into() }
}

fn range(kind: &str) -> (f64, &'static str) {
    let (_, max, unit) = RANGES.iter().find(|r| r.0 == kind).copied().unwrap_or(("", 1e6, ""));
    (max, unit)
}

/// A number within `kind`'s range.
fn bounded(field: &str, kind: &str, x: f64) -> Result<f64> {
    let (max, unit) = range(kind);
    if !x.is_finite() || x.abs() > max {
        return Err(field_err(field, format!("{x} is outside ±{max:e} {unit}")));
    }
    Ok(x)
}

fn vec3(field: &str, kind: &str, v: [f64; 3]) -> Result<V3> {
    for (i, x) in v.iter().enumerate() {
        bounded(&format!("{field}[{i}]"), kind, *x)?;
    }
    Ok(V3::from(v))
}

/// Parses and validates STATE.json text.
pub fn parse_fpe_state(text: &str) -> Result<FpeInput> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let f: StateFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if matches!(inner.classify(), serde_json::error::Category::Syntax | serde_json::error::Category::Eof) {
            return BalanceError::Json(inner.to_string());
        }
        let message = inner.to_string();
        // Missing, unknown and repeated keys are told at the object: the key is in the message.
        let named = ["missing field `", "unknown field `", "duplicate field `"]
            .iter()
            .find_map(|p| message.split_once(p).and_then(|(_, rest)| rest.split_once('`')).map(|(k, _)| k.to_string()));
        match (path.as_str(), named) {
            ("" | ".", Some(key)) => field_err(&key, message),
            ("" | ".", None) => BalanceError::Json(message),
            _ => field_err(&path, message),
        }
    })?;
    let mass = bounded("mass", "mass", f.mass)?;
    if mass <= 0.0 {
        return Err(field_err("mass", format!("must be > 0, got {mass}")));
    }
    let com = vec3("com", "position", f.com)?;
    let com_velocity = vec3("com_velocity", "velocity", f.com_velocity)?;
    let mut inertia = M3::zeros();
    for (i, row) in f.inertia_about_com.iter().enumerate() {
        let r = vec3(&format!("inertia_about_com[{i}]"), "inertia", *row)?;
        inertia.row_mut(i).copy_from(&r.transpose());
    }
    super::check_inertia("inertia_about_com", &inertia).map_err(|e| field_err("inertia_about_com", e.to_string()))?;
    let ground_point = vec3("ground_point", "position", f.ground_point)?;
    let n = vec3("ground_normal", "position", f.ground_normal)?;
    if n.norm() == 0.0 {
        return Err(field_err("ground_normal", "must be a non-zero vector, got [0, 0, 0]"));
    }
    let normal = n.normalize();
    let gravity = match f.gravity {
        Gravity::Vector(g) => {
            let g = vec3("gravity", "gravity", g)?;
            let gn = g.norm();
            if gn < MIN_GRAVITY || (g / gn + normal).norm() > 1e-6 {
                return Err(field_err(
                    "gravity",
                    format!("a gravity vector must point along -ground_normal, got [{}, {}, {}]", g.x, g.y, g.z),
                ));
            }
            gn
        }
        Gravity::Magnitude(g) => {
            let g = bounded("gravity", "gravity", g)?;
            if g < MIN_GRAVITY {
                return Err(field_err("gravity", format!("must be at least {MIN_GRAVITY} m/s², got {g}")));
            }
            g
        }
    };
    let h = match (f.angular_velocity, f.angular_momentum_about_com) {
        (Some(w), None) => inertia * vec3("angular_velocity", "angular", w)?,
        (None, Some(h)) => vec3("angular_momentum_about_com", "momentum", h)?,
        (Some(_), Some(_)) => {
            return Err(field_err("angular_velocity", "give either angular_velocity or angular_momentum_about_com, not both"));
        }
        (None, None) => {
            return Err(field_err("angular_velocity", "missing (or give angular_momentum_about_com instead)"));
        }
    };
    let ground = GroundPlane { point: ground_point, normal };
    let height = ground.height(&com);
    if height <= 0.0 {
        return Err(field_err("com", format!("must lie above the ground plane; its height is {height}")));
    }
    let state = BodyState { mass, com, com_velocity, inertia_about_com: inertia, angular_momentum_about_com: h };
    Ok(FpeInput { state, ground, gravity })
}

/// What `gaitlab fpe` prints (exactly these keys). Step-dependent values are `null` when no
/// step stops the body; the reason is then in `no_step` (not serialised; print it).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FpeReport {
    /// Leg angle `φ` \[rad\].
    pub phi: Option<f64>,
    /// FPE point on the ground \[m\].
    pub fpe: Option<[f64; 3]>,
    /// Capture point \[m\].
    pub capture_point: [f64; 3],
    /// Projection error `ε = 1 − cos` (7.44): `H_GP`'s share lost to the plane.
    pub projection_error: f64,
    /// The fraction of `H_GP` out of the plane, `|H_GP × ŵ| / |H_GP|` (the sine).
    pub projection_error_sin: f64,
    /// How the plane's spin was taken: `eq-7-48` (`J ω⊥`, the thesis) or `com-momentum`.
    pub plane_spin: PlaneSpin,
    /// Post-contact energy `T_2 + V_2` \[J\].
    pub energy: Option<f64>,
    /// Horizontal step direction `û`.
    pub u: [f64; 3],
    /// COM height `h` \[m\].
    pub h: f64,
    /// Sensitivities of the step distance (6.17–6.20); `null` when no step exists, and at
    /// rest, where the FPE is a double root and they are unbounded (`no_sensitivities`).
    pub sensitivities: Option<Sensitivities>,
    /// Why `sensitivities` is null when a step exists.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_sensitivities: Option<String>,
    /// Why no step exists, if none does.
    #[serde(skip)]
    pub no_step: Option<String>,
}

fn arr(v: &V3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Runs the 3DFPE on a parsed input.
pub fn fpe_report(input: &FpeInput, opts: &FpeOptions) -> Result<FpeReport> {
    let r = fpe_3d(&input.state, &input.ground, input.gravity, opts)?;
    Ok(FpeReport {
        phi: r.step().map(|s| s.phi),
        fpe: r.fpe.as_ref().map(arr),
        capture_point: arr(&r.capture_point),
        projection_error: r.projection_error,
        projection_error_sin: r.projection_error_sin,
        plane_spin: opts.plane_spin,
        energy: r.energy_after,
        u: arr(&r.u),
        h: r.height,
        sensitivities: r.sensitivities,
        no_sensitivities: (r.step().is_some() && r.sensitivities.is_none())
            .then(|| "the FPE is a double root here (a body at rest): the step distance grows as the square root of a perturbation, so its derivatives are unbounded".to_string()),
        no_step: match r.outcome {
            super::fpe::FpeOutcome::NoStep(reason) => Some(reason.to_string()),
            _ => None,
        },
    })
}

/// Parse STATE.json text and run the 3DFPE with default options (Eq. 7.48's spin).
pub fn fpe_report_from_json(text: &str) -> Result<FpeReport> {
    fpe_report(&parse_fpe_state(text)?, &FpeOptions::default())
}
