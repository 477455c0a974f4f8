//! Mass-property algebra: rotating an inertia tensor into a new frame, combining
//! rigid parts into one body (parallel-axis theorem), and checking physical validity.

use super::tree::SpatialInertia;
use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Vector3};

/// Express `part` (given in frame B) in frame A, where `a_from_b` maps B coordinates to A.
/// The inertia about the COM rotates as `R I Rᵀ`.
pub fn transform_inertia(a_from_b: &Isometry3<f64>, part: &SpatialInertia) -> SpatialInertia {
    let r = a_from_b.rotation.to_rotation_matrix().into_inner();
    SpatialInertia { mass: part.mass, com: a_from_b * part.com, inertia_com: r * part.inertia_com * r.transpose() }
}

/// Combine parts already expressed in one frame into a single rigid body.
///
/// Mass adds; the COM is the mass-weighted mean; the inertia about the new COM is
/// `Σ [I_i + m_i (|d_i|² E − d_i d_iᵀ)]` with `d_i = c_i − c` (parallel-axis theorem).
/// A massless combination keeps its COM at the frame origin.
pub fn combine(parts: &[SpatialInertia]) -> SpatialInertia {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    let com = if mass > 0.0 {
        let s: Vector3<f64> = parts.iter().map(|p| p.com.coords * p.mass).sum();
        Point3::from(s / mass)
    } else {
        Point3::origin()
    };
    let mut inertia = Matrix3::zeros();
    for p in parts {
        inertia += p.inertia_com + parallel_axis(p.mass, &(p.com - com));
    }
    SpatialInertia { mass, com, inertia_com: inertia }
}

/// Inertia of a point mass `m` at offset `d`: `m (|d|² E − d dᵀ)`.
pub fn parallel_axis(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

/// Inertia of `body` about an arbitrary point `p` (same frame).
pub fn inertia_about(body: &SpatialInertia, p: &Point3<f64>) -> Matrix3<f64> {
    body.inertia_com + parallel_axis(body.mass, &(body.com - p))
}

/// Why an inertia tensor is not physical, if it is not.
///
/// Accepts the zero tensor (a point mass, as in compass_gait.urdf) and positive
/// semi-definite tensors whose principal moments satisfy the triangle inequality
/// `I_a + I_b ≥ I_c`; `rel_tol` is relative to the trace.
pub fn inertia_problem(i: &Matrix3<f64>, rel_tol: f64) -> Option<String> {
    if i.iter().any(|v| !v.is_finite()) {
        return Some("not finite".into());
    }
    if (i - i.transpose()).abs().max() > 0.0 {
        return Some("not symmetric".into());
    }
    let trace = i.trace();
    let tol = rel_tol * trace.abs() + f64::MIN_POSITIVE;
    let mut ev: Vec<f64> = SymmetricEigen::new(*i).eigenvalues.iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    if ev[0] < -tol {
        return Some(format!("not positive definite (principal moments {:.6e}, {:.6e}, {:.6e})", ev[0], ev[1], ev[2]));
    }
    if ev[0] + ev[1] < ev[2] - tol {
        return Some(format!("violates the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e}", ev[0], ev[1], ev[2]));
    }
    None
}

/// Symmetric tensor from the six URDF components.
pub fn tensor(ixx: f64, iyy: f64, izz: f64, ixy: f64, ixz: f64, iyz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}
