//! Whole-body quantities: COM, momentum, composite inertia, average angular velocity
//! and energy (Eqs. 6.3, 6.12, 6.14, 6.15, C.32–C.36).
//!
//! They are computed from a list of plain per-segment states ([`SegmentState`]), so
//! the same functions serve a state read from this module, from Rapier, or from motion
//! capture.

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Unit, Vector3};

use super::kinematics::Kinematics;
use super::rigid::Dynamics;
use super::spatial::{ang, lin};
use super::{DynamicsError, Result, check_finite};

/// The state of one rigid segment, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentState {
    pub mass: f64,
    /// COM position `r_i`.
    pub com: Point3<f64>,
    /// Inertia about the segment COM in world axes, `[R_0,i][J_i][R_0,i]ᵀ`.
    pub inertia: Matrix3<f64>,
    /// COM linear velocity `v_i`.
    pub velocity: Vector3<f64>,
    /// Angular velocity `ω_i`.
    pub angular_velocity: Vector3<f64>,
}

/// The whole body seen as one equivalent rigid body (App. C.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeBody {
    /// Eq. C.32.
    pub mass: f64,
    /// Eq. C.33.
    pub com: Point3<f64>,
    /// Eq. C.34.
    pub com_velocity: Vector3<f64>,
    /// `m v_cm`.
    pub linear_momentum: Vector3<f64>,
    /// Angular momentum about the COM, right side of Eq. C.36.
    pub angular_momentum_com: Vector3<f64>,
    /// Composite inertia about the COM, Eq. C.35 (see [`WholeBody::from_segments`]).
    pub inertia_com: Matrix3<f64>,
    /// Average angular velocity `ω_cm = [J]⁻¹ H_cm` (Eq. C.36); `None` when `[J]` is
    /// singular (e.g. all mass on one line with massless inertias).
    pub average_angular_velocity: Option<Vector3<f64>>,
}

fn check_segments(segs: &[SegmentState]) -> Result<()> {
    for (i, s) in segs.iter().enumerate() {
        if !s.mass.is_finite() || s.mass < 0.0 {
            return Err(DynamicsError::InvalidParameter { what: format!("segment {i} mass"), value: s.mass });
        }
        let what = format!("segment {i} state");
        check_finite(&what, s.com.coords.as_slice())?;
        check_finite(&what, s.inertia.as_slice())?;
        check_finite(&what, s.velocity.as_slice())?;
        check_finite(&what, s.angular_velocity.as_slice())?;
    }
    Ok(())
}

impl WholeBody {
    /// Eqs. C.32–C.36. The composite inertia is the full parallel-axis sum
    /// `[J] = Σ R_i J_i R_iᵀ + m_i (|d_i|² 1 − d_i d_iᵀ)`, `d_i = r_i − r_cm`; Eq. C.35 as
    /// printed omits the `− d_i d_iᵀ` term and the trailing `R_iᵀ`, which holds only
    /// for the inertia about an axis perpendicular to every `d_i` (as in Eq. 6.14).
    pub fn from_segments(segs: &[SegmentState]) -> Result<Self> {
        check_segments(segs)?;
        let m: f64 = segs.iter().map(|s| s.mass).sum();
        if !(m > 0.0) {
            return Err(DynamicsError::ZeroTotalMass(m));
        }
        let com = segs.iter().fold(Vector3::zeros(), |a, s| a + s.com.coords * s.mass) / m;
        let vcm = segs.iter().fold(Vector3::zeros(), |a, s| a + s.velocity * s.mass) / m;
        let mut j = Matrix3::zeros();
        let mut h = Vector3::zeros();
        for s in segs {
            let d = s.com.coords - com;
            j += s.inertia + s.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
            h += s.inertia * s.angular_velocity + d.cross(&(s.mass * (s.velocity - vcm)));
        }
        let scale = j.amax().max(f64::MIN_POSITIVE);
        let average_angular_velocity = match j.cholesky() {
            Some(c) if j.symmetric_eigenvalues().min() > 1e-12 * scale => Some(c.solve(&h)),
            _ => None,
        };
        Ok(WholeBody {
            mass: m,
            com: Point3::from(com),
            com_velocity: vcm,
            linear_momentum: vcm * m,
            angular_momentum_com: h,
            inertia_com: j,
            average_angular_velocity,
        })
    }
}

/// Whole-body angular momentum about a fixed world point, Eq. 6.12:
/// `H = Σ J_i ω_i + (r_i − r_ref) × m_i v_i`.
pub fn angular_momentum_about(segs: &[SegmentState], point: &Point3<f64>) -> Result<Vector3<f64>> {
    check_segments(segs)?;
    check_finite("reference point", point.coords.as_slice())?;
    Ok(segs.iter().fold(Vector3::zeros(), |a, s| a + s.inertia * s.angular_velocity + (s.com - point).cross(&(s.mass * s.velocity))))
}

/// Planar moment of inertia about the axis `axis` through the whole-body COM, Eq. 6.14:
/// `J_com = Σ J_i + m_i |r_i − r_COM|²`, with `J_i = axisᵀ I_i axis` and the distance
/// measured perpendicular to the axis (equal to Eq. 6.14 for motion in the plane).
pub fn planar_inertia_about_com(segs: &[SegmentState], axis: &Unit<Vector3<f64>>) -> Result<f64> {
    let wb = WholeBody::from_segments(segs)?;
    let n = axis.into_inner();
    Ok(segs.iter().fold(0.0, |a, s| {
        let d = s.com - wb.com;
        let dp = d - n * n.dot(&d);
        a + n.dot(&(s.inertia * n)) + s.mass * dp.norm_squared()
    }))
}

/// Whole-body average angular speed about `axis`, Eq. 6.3:
/// `θ̇_avg = Σ J_i θ̇_i / Σ J_i` with `J_i = axisᵀ I_i axis`, `θ̇_i = ω_i · axis`.
pub fn planar_average_angular_speed(segs: &[SegmentState], axis: &Unit<Vector3<f64>>) -> Result<f64> {
    check_segments(segs)?;
    let n = axis.into_inner();
    let (mut num, mut den) = (0.0, 0.0);
    for s in segs {
        let ji = n.dot(&(s.inertia * n));
        num += ji * s.angular_velocity.dot(&n);
        den += ji;
    }
    if !(den > 0.0) {
        return Err(DynamicsError::InvalidParameter { what: "sum of segment inertias about the axis".into(), value: den });
    }
    Ok(num / den)
}

/// Kinetic energy `Σ ½ m_i |v_i|² + ½ ω_iᵀ J_i ω_i` (Eq. 6.15, 3D form).
pub fn kinetic_energy(segs: &[SegmentState]) -> Result<f64> {
    check_segments(segs)?;
    Ok(segs
        .iter()
        .fold(0.0, |a, s| a + 0.5 * s.mass * s.velocity.norm_squared() + 0.5 * s.angular_velocity.dot(&(s.inertia * s.angular_velocity))))
}

/// Gravitational potential energy `−Σ m_i g · r_i` (Eq. 6.15's `Σ m_i g h_i` for any
/// gravity vector; zero at the world origin).
pub fn potential_energy(segs: &[SegmentState], gravity: &Vector3<f64>) -> Result<f64> {
    check_segments(segs)?;
    check_finite("gravity", gravity.as_slice())?;
    Ok(segs.iter().fold(0.0, |a, s| a - s.mass * gravity.dot(&s.com.coords)))
}

impl Dynamics {
    /// Plain per-segment states (one per body, body order) at `(q, v)`.
    pub fn segment_states(&self, q: &DVector<f64>, v: &DVector<f64>) -> Result<Vec<SegmentState>> {
        Ok(self.kinematics(q, Some(v))?.segment_states())
    }

    /// The equivalent single body at `(q, v)` (Eqs. C.32–C.36).
    pub fn whole_body(&self, q: &DVector<f64>, v: &DVector<f64>) -> Result<WholeBody> {
        WholeBody::from_segments(&self.segment_states(q, v)?)
    }

    /// Whole-body COM (Eq. C.33).
    pub fn center_of_mass(&self, q: &DVector<f64>) -> Result<Point3<f64>> {
        self.kinematics(q, None)?.center_of_mass()
    }

    /// COM Jacobian (3 × nv): `v_cm = J_cm v` (Eq. C.34).
    pub fn com_jacobian(&self, q: &DVector<f64>) -> Result<DMatrix<f64>> {
        self.kinematics(q, None)?.com_jacobian()
    }

    /// Linear momentum and angular momentum about a world point, from the spatial
    /// momentum `Σ I_i V_i` (6×6 inertias; independent of the segment sums of Eq. 6.12).
    pub fn momentum_about(&self, q: &DVector<f64>, v: &DVector<f64>, point: &Point3<f64>) -> Result<(Vector3<f64>, Vector3<f64>)> {
        check_finite("reference point", point.coords.as_slice())?;
        let p = self.pass(q, Some(v))?;
        let h = p.inertia.iter().zip(&p.vel).fold(nalgebra::Vector6::zeros(), |a, (i, v)| a + i * v);
        let (l, lin_m) = (ang(&h), lin(&h));
        Ok((lin_m, l - point.coords.cross(&lin_m)))
    }

    /// Kinetic energy `½ Σ V_iᵀ I_i V_i`.
    pub fn kinetic_energy(&self, q: &DVector<f64>, v: &DVector<f64>) -> Result<f64> {
        let p = self.pass(q, Some(v))?;
        Ok(p.inertia.iter().zip(&p.vel).map(|(i, v)| 0.5 * v.dot(&(i * v))).sum())
    }

    /// Gravitational potential energy `−Σ m_i g · r_i`.
    pub fn potential_energy(&self, q: &DVector<f64>) -> Result<f64> {
        let coms = self.body_coms(q)?;
        Ok(coms.iter().zip(&self.bodies).map(|(c, b)| -b.mass * self.gravity.dot(&c.coords)).sum())
    }
}

impl Kinematics<'_> {
    /// Plain per-segment states (one per body, body order).
    pub fn segment_states(&self) -> Vec<SegmentState> {
        let p = &self.pass;
        self.dynamics
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let x = &p.poses[i];
                let r = x.rotation.to_rotation_matrix();
                let c = x * Point3::from(b.com);
                let w = ang(&p.vel[i]);
                SegmentState {
                    mass: b.mass,
                    com: c,
                    inertia: r.matrix() * b.inertia * r.matrix().transpose(),
                    velocity: lin(&p.vel[i]) + w.cross(&c.coords),
                    angular_velocity: w,
                }
            })
            .collect()
    }

    /// Whole-body COM (Eq. C.33).
    pub fn center_of_mass(&self) -> Result<Point3<f64>> {
        let m = self.dynamics.total_mass();
        if !(m > 0.0) {
            return Err(DynamicsError::ZeroTotalMass(m));
        }
        let s = self.body_coms().iter().zip(&self.dynamics.bodies).fold(Vector3::zeros(), |a, (c, b)| a + c.coords * b.mass);
        Ok(Point3::from(s / m))
    }

    /// COM Jacobian (3 × nv): `v_cm = J_cm v` (Eq. C.34), the mass-weighted sum of the
    /// bodies' COM point Jacobians `Σ (m_i / m) J_i`. Each body adds its share to the
    /// columns of the joints between it and the root, read from this pass (bodies in
    /// order, so the sums are those of adding the full point Jacobians one by one).
    pub fn com_jacobian(&self) -> Result<DMatrix<f64>> {
        let m = self.dynamics.total_mass();
        if !(m > 0.0) {
            return Err(DynamicsError::ZeroTotalMass(m));
        }
        let mut j = DMatrix::zeros(3, self.dynamics.nv());
        for (i, b) in self.dynamics.bodies.iter().enumerate() {
            if b.mass > 0.0 {
                let c = (self.pass.poses[i] * Point3::from(b.com)).coords;
                let share = b.mass / m;
                for (col, s) in self.columns(i) {
                    let vc = lin(&s) + ang(&s).cross(&c);
                    for r in 0..3 {
                        j[(r, col)] += vc[r] * share;
                    }
                }
            }
        }
        Ok(j)
    }
}
