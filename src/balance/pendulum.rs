//! Whole-body equivalent pendulum of a multibody (App. C.2, Eqs. C.32–C.36; Ch. 6 Eqs. 6.3,
//! 6.12–6.15).
//!
//! A multibody layer fills a list of [`Segment`]s (world-frame quantities) and gets back the
//! single rigid body the FPE and capture point are computed for.

use super::fpe3d::BodyState;
use super::{BalanceError, M3, Result, V3, check_inertia, check_positive, check_vec};

/// One rigid segment, all quantities in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Mass \[kg\].
    pub mass: f64,
    /// World position of the segment COM \[m\].
    pub com: V3,
    /// Inertia about the segment's own COM, expressed in world axes \[kg m²\]
    /// (`R J_body Rᵀ`, see [`Segment::from_body_frame`]).
    pub inertia: M3,
    /// Linear velocity of the segment COM \[m/s\].
    pub velocity: V3,
    /// Angular velocity \[rad/s\].
    pub angular_velocity: V3,
}

/// A multibody segment from the dynamics module: the whole-body equivalent
/// pendulum of any multibody state is `equivalent_pendulum` of these.
impl From<&crate::dynamics::SegmentState> for Segment {
    fn from(s: &crate::dynamics::SegmentState) -> Segment {
        Segment { mass: s.mass, com: s.com.coords, inertia: s.inertia, velocity: s.velocity, angular_velocity: s.angular_velocity }
    }
}

impl Segment {
    /// Builds a segment from a body-frame inertia and the body-to-world rotation `rotation`
    /// (the `[R_0,i][J_i]` of Eq. C.35 is applied as the tensor rotation `R J Rᵀ`).
    pub fn from_body_frame(mass: f64, com: V3, rotation: &M3, inertia_body: &M3, velocity: V3, angular_velocity: V3) -> Segment {
        Segment { mass, com, inertia: rotation * inertia_body * rotation.transpose(), velocity, angular_velocity }
    }

    fn validate(&self, i: usize) -> Result<()> {
        // Cheap screen first; the named checks (which format field names) only on failure.
        let finite = self.com.iter().chain(self.velocity.iter()).chain(self.angular_velocity.iter()).all(|x| x.is_finite());
        if finite
            && self.mass.is_finite()
            && self.mass >= 0.0
            && nalgebra::Cholesky::new(self.inertia + M3::identity() * 1e-12).is_some()
            && (self.inertia - self.inertia.transpose()).abs().max() <= 1e-9 * self.inertia.abs().max().max(f64::MIN_POSITIVE)
        {
            return Ok(());
        }
        // Massless segments (URDF frames kept as links) contribute nothing; negative mass is an error.
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(BalanceError::Invalid(format!("segments[{i}].mass must be finite and ≥ 0, got {}", self.mass)));
        }
        check_vec(&format!("segments[{i}].com"), &self.com)?;
        check_vec(&format!("segments[{i}].velocity"), &self.velocity)?;
        check_vec(&format!("segments[{i}].angular_velocity"), &self.angular_velocity)?;
        // Thin segments may have a zero principal moment; accept positive semi-definite.
        check_inertia(&format!("segments[{i}].inertia"), &(self.inertia + M3::identity() * 1e-12))
    }
}

/// The single-body equivalent of a list of segments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentPendulum {
    /// Total mass, Eq. C.32.
    pub mass: f64,
    /// Whole-body COM, Eq. C.33.
    pub com: V3,
    /// COM velocity, Eq. C.34.
    pub com_velocity: V3,
    /// Inertia about the whole-body COM, Eq. C.35 (parallel-axis theorem).
    pub inertia_about_com: M3,
    /// Angular momentum about the whole-body COM, Eq. C.36.
    pub angular_momentum_about_com: V3,
    /// Average angular velocity `ω_cm = [J]⁻¹ H_cm` (the equivalent-momentum speed of Eq. 6.3).
    pub average_angular_velocity: V3,
}

impl EquivalentPendulum {
    /// The state the 3DFPE works on.
    pub fn body_state(&self) -> BodyState {
        BodyState {
            mass: self.mass,
            com: self.com,
            com_velocity: self.com_velocity,
            inertia_about_com: self.inertia_about_com,
            angular_momentum_about_com: self.angular_momentum_about_com,
        }
    }
}

/// Equivalent pendulum of `segments` (Eqs. C.32–C.36).
///
/// Eq. C.35 as printed omits the `−m d dᵀ` half of the parallel-axis theorem; the full
/// tensor form `J_i + m_i(|d|² I − d dᵀ)` is used here.
pub fn equivalent_pendulum(segments: &[Segment]) -> Result<EquivalentPendulum> {
    if segments.is_empty() {
        return Err(BalanceError::Empty { name: "segments".into() });
    }
    for (i, s) in segments.iter().enumerate() {
        s.validate(i)?;
    }
    let mass: f64 = segments.iter().map(|s| s.mass).sum();
    let com = segments.iter().map(|s| s.com * s.mass).sum::<V3>() / mass;
    let com_velocity = segments.iter().map(|s| s.velocity * s.mass).sum::<V3>() / mass;
    let mut inertia = M3::zeros();
    let mut h = V3::zeros();
    for s in segments {
        let d = s.com - com;
        inertia += s.inertia + (M3::identity() * d.norm_squared() - d * d.transpose()) * s.mass;
        h += s.inertia * s.angular_velocity + d.cross(&((s.velocity - com_velocity) * s.mass));
    }
    let average_angular_velocity = inertia
        .try_inverse()
        .map(|inv| inv * h)
        .ok_or_else(|| BalanceError::BadInertia { name: "whole-body inertia".into(), detail: "singular".into() })?;
    Ok(EquivalentPendulum { mass, com, com_velocity, inertia_about_com: inertia, angular_momentum_about_com: h, average_angular_velocity })
}

/// Whole-body angular momentum about a fixed point `point`, Eq. 6.12 (in 3D):
/// `Σ J_i ω_i + (r_i − r_ref) × m_i v_i`.
pub fn angular_momentum_about(segments: &[Segment], point: &V3) -> V3 {
    segments.iter().map(|s| s.inertia * s.angular_velocity + (s.com - point).cross(&(s.velocity * s.mass))).sum()
}

/// System energy `T + V`, Eq. 6.15 (3D rotational term `½ ωᵀ J ω`). Heights are measured
/// along the unit `up` from the plane through `datum`.
pub fn system_energy(segments: &[Segment], gravity: f64, up: &V3, datum: &V3) -> f64 {
    segments
        .iter()
        .map(|s| {
            0.5 * s.mass * s.velocity.norm_squared()
                + 0.5 * s.angular_velocity.dot(&(s.inertia * s.angular_velocity))
                + s.mass * gravity * (s.com - datum).dot(up)
        })
        .sum()
}

/// Leg length, Eq. 6.13: distance from the whole-body COM to a foot reference point.
pub fn leg_length(com: &V3, foot: &V3) -> f64 {
    (com - foot).norm()
}

/// Planar whole-body average angular speed, Eq. 6.3: `Σ J_i θ̇_i / Σ J_i` over
/// `(J_i, θ̇_i)` pairs.
pub fn planar_average_angular_speed(segments: &[(f64, f64)]) -> Result<f64> {
    if segments.is_empty() {
        return Err(BalanceError::Empty { name: "segments".into() });
    }
    let mut num = 0.0;
    let mut den = 0.0;
    for (i, (j, w)) in segments.iter().enumerate() {
        check_positive(&format!("segments[{i}].inertia"), *j)?;
        super::check_finite(&format!("segments[{i}].angular_speed"), *w)?;
        num += j * w;
        den += j;
    }
    Ok(num / den)
}

/// Planar inertia about the whole-body COM, Eq. 6.14: `Σ J_i + m_i |r_i − r_com|²` over
/// `(m_i, J_i, r_i)` with `r_i` 2-D positions `[x, y]`.
pub fn planar_inertia_about_com(segments: &[(f64, f64, [f64; 2])]) -> Result<f64> {
    if segments.is_empty() {
        return Err(BalanceError::Empty { name: "segments".into() });
    }
    let m: f64 = segments.iter().map(|s| s.0).sum();
    check_positive("total mass", m)?;
    let cx = segments.iter().map(|s| s.0 * s.2[0]).sum::<f64>() / m;
    let cy = segments.iter().map(|s| s.0 * s.2[1]).sum::<f64>() / m;
    Ok(segments.iter().map(|(mi, ji, r)| ji + mi * ((r[0] - cx).powi(2) + (r[1] - cy).powi(2))).sum())
}
