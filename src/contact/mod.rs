//! Foot-ground contact force laws, as pure functions over plain data.
//!
//! Geometry ([`cap`]) is kept apart from force laws ([`volumetric`],
//! [`hunt_crossley`], [`friction`]) so a new force law never touches the
//! collision code in `sim`. Everything here is `f64` and engine-free.

pub mod cap;
pub mod friction;
pub mod hunt_crossley;
pub mod law;
pub mod stiction;
pub mod volumetric;

pub use cap::{SphereCap, sphere_cap};
pub use friction::{Friction, cubic_step};
pub use hunt_crossley::HuntCrossley;
pub use law::{ContactLaw, ContactPoint, PadForce, evaluate};
pub use stiction::{StickState, Stiction};
pub use volumetric::VolumetricPad;

/// Errors from invalid contact parameters.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ContactError {
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive { what: &'static str, value: f64 },
    #[error("{what} must be non-negative and finite, got {value}")]
    Negative { what: &'static str, value: f64 },
    #[error("friction: need 0 < v_static < v_dynamic, got v_static = {v_static}, v_dynamic = {v_dynamic}")]
    FrictionSpeeds { v_static: f64, v_dynamic: f64 },
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
}

pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(ContactError::NotPositive { what, value }) }
}

pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value >= 0.0 { Ok(value) } else { Err(ContactError::Negative { what, value }) }
}
