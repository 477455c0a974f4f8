//! Balance estimators (thesis Ch. 6, Ch. 7, App. C).
//!
//! Where must a falling biped step to stop? Everything here is a pure function over plain
//! state (`nalgebra` vectors, `f64`), so a multibody layer, a recorder or a CLI can call it.
//!
//! * [`pendulum`] — whole-body equivalent pendulum of a list of segments (Eqs. 6.3, 6.12–6.15,
//!   C.32–C.36).
//! * [`fpe`] — planar foot placement estimator (Eqs. 6.1–6.9) with a bracketing + Newton
//!   solver and a [`fpe::FpeOutcome::NoStep`] result, and its sensitivities (6.17–6.20).
//! * [`fpe3d`] — 3DFPE (Sec. 7.4, Eqs. 7.43–7.49) and capture point (7.50–7.51) on a ground
//!   plane of any point and normal.
//! * [`budget`] — assumption-error budget (7.56–7.60), orbital energy (7.61–7.62), leg
//!   stiffness (7.54–7.55), the change measures of Eq. 6.16.
//! * [`capture_gait`] — walking by capture-point foot placement on the linear inverted
//!   pendulum: a steady gait's offsets and the one-step (deadbeat) placement.
//! * [`support`] — support polygon, inclusion tests and the instability measure of Sec. 8.2.
//! * [`euler`] — the Euler pendulum (Sec. 7.1–7.3, App. C): rolling, rocking impact,
//!   energy, stable regions, validity.
//! * [`portrait`] — Fig. 7.5 phase portraits: classified grid + PNG.
//! * [`state_json`] — the `gaitlab fpe --state STATE.json` input and output.
//!
//! Sign conventions used throughout (the thesis mixes several):
//! * "up" `k` is the ground-plane normal; gravity acts along `-k`.
//! * In a vertical projection plane with horizontal step direction `u`, the plane normal is
//!   `w = k × u` and positive rotation about `w` pitches the body *forward* (toward `u`), the
//!   sense in which Eq. 6.2 counts `θ̇`.

pub mod budget;
pub mod capture_gait;
pub mod euler;
pub mod fpe;
pub mod fpe3d;
pub mod pendulum;
pub mod portrait;
pub mod state_json;
pub mod support;

pub use budget::{AssumptionChanges, ErrorBudget, error_budget, orbital_energy};
pub use euler::{EulerParams, EulerState};
pub use fpe::{FpeOptions, FpeOutcome, NoStepReason, PlanarFpe, PlanarState, PlaneSpin, Sensitivities};
pub use fpe3d::{BodyState, Fpe3d, GroundPlane, capture_point, fpe_3d};
pub use pendulum::{EquivalentPendulum, Segment, equivalent_pendulum};
pub use portrait::{CellClass, PhaseGrid, PortraitSpec, euler_portrait};
pub use state_json::{FpeInput, FpeReport, fpe_report, fpe_report_from_json, parse_fpe_state};
pub use support::{BalanceState, SupportPolygon, balance_state};

/// 3-vector of `f64`.
pub type V3 = nalgebra::Vector3<f64>;
/// 3×3 matrix of `f64`.
pub type M3 = nalgebra::Matrix3<f64>;

/// Everything that can go wrong in this module. Each variant names the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BalanceError {
    /// A quantity that must be finite and strictly positive was not.
    #[error("{name} must be finite and > 0, got {value}")]
    NonPositive { name: String, value: f64 },
    /// A quantity that must be finite was NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite { name: String, value: f64 },
    /// An inertia matrix that is not symmetric positive definite.
    #[error("{name} must be a symmetric positive definite 3x3 matrix: {detail}")]
    BadInertia { name: String, detail: String },
    /// A direction vector of zero (or non-finite) length.
    #[error("{name} must be a non-zero finite vector, got [{x}, {y}, {z}]")]
    ZeroVector { name: String, x: f64, y: f64, z: f64 },
    /// The COM must be strictly above the ground plane for any FPE to exist.
    #[error("COM height above the ground plane must be > 0, got {height}")]
    ComNotAboveGround { height: f64 },
    /// An empty list where at least one element is required.
    #[error("{name} is empty")]
    Empty { name: String },
    /// The STATE.json text could not be read; the message names the field when serde knows it.
    #[error("STATE.json: {0}")]
    Json(String),
    /// A field of STATE.json parsed but holds a bad value.
    #[error("STATE.json field `{field}`: {message}")]
    Field { field: String, message: String },
    /// A quantity whose ratio is taken is zero (e.g. orbital energy at heel strike, Eq. 7.62).
    #[error("{name} is zero; the ratio is undefined")]
    ZeroDenominator { name: String },
    /// Any other invalid argument.
    #[error("{0}")]
    Invalid(String),
    /// Drawing or writing the PNG failed.
    #[error("plot {path}: {message}")]
    Plot { path: String, message: String },
}

/// Result alias of this module.
pub type Result<T> = std::result::Result<T, BalanceError>;

pub(crate) fn check_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(BalanceError::NonPositive { name: name.to_string(), value }) }
}

pub(crate) fn check_finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(BalanceError::NonFinite { name: name.to_string(), value }) }
}

pub(crate) fn check_vec(name: &str, v: &V3) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(BalanceError::NonFinite { name: format!("{name}[{i}]"), value: *x });
        }
    }
    Ok(())
}

pub(crate) fn unit(name: &str, v: &V3) -> Result<V3> {
    let n = v.norm();
    if n.is_finite() && n > 0.0 { Ok(v / n) } else { Err(BalanceError::ZeroVector { name: name.to_string(), x: v.x, y: v.y, z: v.z }) }
}

/// Checks that `j` is finite, symmetric (to a relative 1e-9), physical by the URDF
/// loader's own test (positive semi-definite, principal moments obeying the triangle
/// inequality, [`crate::model::mass::inertia_problem`]) and positive definite.
pub(crate) fn check_inertia(name: &str, j: &M3) -> Result<()> {
    for (i, x) in j.iter().enumerate() {
        if !x.is_finite() {
            return Err(BalanceError::BadInertia { name: name.to_string(), detail: format!("entry {} is {x}", i) });
        }
    }
    let scale = j.abs().max().max(f64::MIN_POSITIVE);
    let asym = (j - j.transpose()).abs().max();
    if asym > 1e-9 * scale {
        return Err(BalanceError::BadInertia { name: name.to_string(), detail: format!("asymmetric by {asym:e}") });
    }
    let sym = (j + j.transpose()) * 0.5;
    if let Some(detail) = crate::model::mass::inertia_problem(&sym, 1e-6) {
        return Err(BalanceError::BadInertia { name: name.to_string(), detail });
    }
    if nalgebra::Cholesky::new(*j).is_none() {
        return Err(BalanceError::BadInertia { name: name.to_string(), detail: "not positive definite".to_string() });
    }
    Ok(())
}
