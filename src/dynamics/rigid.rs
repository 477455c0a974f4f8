//! The [`Dynamics`] wrapper: model validation, the recursive forward pass, the
//! composite-rigid-body algorithm (mass matrix), recursive Newton–Euler (bias forces,
//! inverse dynamics), forward dynamics and passive joint springs/dampers.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Vector3};

use super::kinematics::{ExternalWrench, Kinematics};
use super::layout::{JointModel, JointType, StateLayout, Subspace, joint_kinematics, read_quat};
use super::spatial::{SVec, cross_force, cross_motion, inertia_at_origin, motion_to_world, sv};
use super::{DynamicsError, Result, check_finite};
use crate::model::Model;

/// Standard gravity (m/s²), URDF z up.
pub const STANDARD_GRAVITY: f64 = 9.81;

#[derive(Clone, Debug)]
pub(super) struct DynBody {
    pub name: String,
    pub joint_name: String,
    pub parent: Option<usize>,
    pub origin: Isometry3<f64>,
    pub joint: JointModel,
    pub mass: f64,
    /// COM in the body frame.
    pub com: Vector3<f64>,
    /// Inertia about the COM, body axes.
    pub inertia: Matrix3<f64>,
    pub damping: f64,
    pub stiffness: f64,
}

/// Rigid-body algorithms on one model. Immutable: build once with [`Dynamics::new`],
/// then call its methods with any state `(q, v)` laid out as [`StateLayout`] says.
#[derive(Clone, Debug)]
pub struct Dynamics {
    pub(super) bodies: Vec<DynBody>,
    pub(super) layout: StateLayout,
    pub(super) gravity: Vector3<f64>,
}

/// Result of the forward pass: world poses, world-origin motion subspaces, spatial
/// velocities and velocity-product accelerations of every body.
#[derive(Clone, Debug)]
pub(super) struct Pass {
    pub poses: Vec<Isometry3<f64>>,
    pub s: Vec<Subspace>,
    /// Spatial velocity of each body (zero when no `v` was given).
    pub vel: Vec<SVec>,
    /// Acceleration term of each joint that is quadratic in velocity:
    /// `V_i ×m (S_i v_i) + Ad(X_i) c_J`.
    pub bias: Vec<SVec>,
    /// Spatial inertia of each body at the world origin.
    pub inertia: Vec<Matrix6<f64>>,
}

/// A body's spatial velocity (its parent's plus the joint's, `S v_j`) and its bias term
/// `V ×m (S v_j) + Ad(X) c_J`, at world pose `x` with world-frame subspace `sw`.
fn velocity_terms(x: &Isometry3<f64>, sw: &Subspace, vj: Option<&[f64]>, cj: &SVec, parent_vel: SVec) -> (SVec, SVec) {
    let mut vjw = SVec::zeros();
    if let Some(vj) = vj {
        for k in 0..sw.n {
            vjw += sw.cols[k] * vj[k];
        }
    }
    let vel = parent_vel + vjw;
    (vel, cross_motion(&vel, &vjw) + motion_to_world(x, cj))
}

impl Dynamics {
    /// Validates the model (topology, masses, inertias, joint axes) and prepares it.
    /// Gravity defaults to `(0, 0, −9.81)` m/s².
    pub fn new(model: &Model) -> Result<Self> {
        if model.bodies.is_empty() {
            return Err(DynamicsError::EmptyModel);
        }
        let mut bodies = Vec::with_capacity(model.bodies.len());
        for (i, b) in model.bodies.iter().enumerate() {
            let topo = |reason: &str| DynamicsError::BadTopology { index: i, name: b.name.clone(), reason: reason.to_string() };
            match (i, b.parent) {
                (0, Some(_)) => return Err(topo("the root (body 0) must have no parent")),
                (0, None) => {}
                (_, None) => return Err(topo("only body 0 may be a root")),
                (_, Some(p)) if p >= i => {
                    return Err(topo(&format!("parent index {p} is not smaller than the body's")));
                }
                _ => {}
            }
            let m = b.inertia.mass;
            if !m.is_finite() || m < 0.0 {
                return Err(DynamicsError::InvalidMass { body: b.name.clone(), value: m });
            }
            let bad_inertia = |reason: String| DynamicsError::InvalidInertia { body: b.name.clone(), reason };
            let ic = b.inertia.inertia_com;
            if ic.iter().any(|x| !x.is_finite()) || b.inertia.com.coords.iter().any(|x| !x.is_finite()) {
                return Err(bad_inertia(format!("or COM is not finite: {ic:?}, com {:?}", b.inertia.com)));
            }
            let scale = 1.0 + ic.amax();
            if (ic - ic.transpose()).amax() > 1e-9 * scale {
                return Err(bad_inertia(format!("is not symmetric: {ic:?}")));
            }
            let eig = ic.symmetric_eigenvalues();
            if eig.min() < -1e-9 * scale {
                return Err(bad_inertia(format!("has a negative principal moment {}", eig.min())));
            }
            let j = &b.joint;
            let bad_joint = |reason: String| DynamicsError::InvalidJoint { joint: j.name.clone(), reason };
            let o = &j.origin;
            if o.translation.vector.iter().chain(o.rotation.coords.iter()).any(|x| !x.is_finite()) {
                return Err(bad_joint(format!("origin is not finite: {o:?}")));
            }
            let jm = JointModel::from_kind(&j.kind);
            let axis = match &jm {
                JointModel::Revolute(a) | JointModel::Prismatic(a) => Some(*a),
                JointModel::Planar { n, .. } => Some(*n),
                _ => None,
            };
            if let Some(a) = axis
                && (a.iter().any(|x| !x.is_finite()) || (a.norm() - 1.0).abs() > 1e-6)
            {
                return Err(bad_joint(format!("axis {a:?} is not a finite unit vector")));
            }
            for (what, val) in [("damping", j.damping), ("stiffness", j.stiffness)] {
                if !val.is_finite() || val < 0.0 {
                    return Err(bad_joint(format!("{what} {val} is not finite and non-negative")));
                }
            }
            bodies.push(DynBody {
                name: b.name.clone(),
                joint_name: j.name.clone(),
                parent: b.parent,
                origin: j.origin,
                joint: jm,
                mass: m,
                com: b.inertia.com.coords,
                inertia: ic,
                damping: j.damping,
                stiffness: j.stiffness,
            });
        }
        Ok(Dynamics { bodies, layout: StateLayout::new(model), gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY) })
    }

    /// The same model under another gravity vector (world frame, m/s²).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Result<Self> {
        check_finite("gravity", gravity.as_slice())?;
        self.gravity = gravity;
        Ok(self)
    }

    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    pub fn layout(&self) -> &StateLayout {
        &self.layout
    }

    pub fn nq(&self) -> usize {
        self.layout.nq
    }

    pub fn nv(&self) -> usize {
        self.layout.nv
    }

    /// The `q`/`v` slot of the joint called `name`.
    pub fn joint_slot(&self, name: &str) -> Result<&super::JointSlot> {
        self.layout.joint(name).ok_or_else(|| DynamicsError::UnknownJoint(name.to_string()))
    }

    pub fn num_bodies(&self) -> usize {
        self.bodies.len()
    }

    pub fn body_name(&self, body: usize) -> Result<&str> {
        self.check_body(body)?;
        Ok(&self.bodies[body].name)
    }

    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Result<usize> {
        self.bodies.iter().position(|b| b.name == name).ok_or_else(|| DynamicsError::UnknownBody(name.to_string()))
    }

    /// Total mass (Eq. C.32).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Zero configuration (identity quaternions).
    pub fn neutral_configuration(&self) -> DVector<f64> {
        self.layout.neutral()
    }

    /// `q ⊕ v dt`, see [`StateLayout::integrate`].
    pub fn integrate(&self, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> Result<DVector<f64>> {
        self.layout.integrate(q, v, dt)
    }

    /// `q1 ⊖ q0`, see [`StateLayout::difference`].
    pub fn difference(&self, q0: &DVector<f64>, q1: &DVector<f64>) -> Result<DVector<f64>> {
        self.layout.difference(q0, q1)
    }

    pub(super) fn check_body(&self, body: usize) -> Result<()> {
        if body >= self.bodies.len() {
            return Err(DynamicsError::BodyOutOfRange { index: body, count: self.bodies.len() });
        }
        Ok(())
    }

    /// Forward pass from the root outwards. `v = None` gives zero velocities.
    pub(super) fn pass(&self, q: &DVector<f64>, v: Option<&DVector<f64>>) -> Result<Pass> {
        self.layout.check_q(q)?;
        if let Some(v) = v {
            self.layout.check_v("v", v)?;
        }
        let n = self.bodies.len();
        let mut p = Pass {
            poses: Vec::with_capacity(n),
            s: Vec::with_capacity(n),
            vel: Vec::with_capacity(n),
            bias: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
        };
        for (i, b) in self.bodies.iter().enumerate() {
            let slot = &self.layout.slots[i];
            let qj = &q.as_slice()[slot.q_offset..slot.q_offset + slot.nq];
            let vj = v.map(|v| &v.as_slice()[slot.v_offset..slot.v_offset + slot.nv]);
            let (xj, sb, cj) = joint_kinematics(&b.joint, qj, vj, &b.joint_name)?;
            let (parent_pose, parent_vel) = match b.parent {
                Some(pi) => (p.poses[pi], p.vel[pi]),
                None => (Isometry3::identity(), SVec::zeros()),
            };
            let x = parent_pose * b.origin * xj;
            let mut sw = sb;
            for k in 0..sb.n {
                sw.cols[k] = motion_to_world(&x, &sb.cols[k]);
            }
            let (vel, bias) = velocity_terms(&x, &sw, vj, &cj, parent_vel);
            let r = x.rotation.to_rotation_matrix();
            let ic = r.matrix() * b.inertia * r.matrix().transpose();
            let c = x * nalgebra::Point3::from(b.com);
            p.inertia.push(inertia_at_origin(b.mass, &c.coords, &ic));
            p.poses.push(x);
            p.s.push(sw);
            p.vel.push(vel);
            p.bias.push(bias);
        }
        Ok(p)
    }

    /// `p` (a pass at `q`) at the velocity `v` instead: the world poses, motion subspaces
    /// and inertias kept, the velocities and bias terms redone by the same
    /// [`velocity_terms`] as [`Dynamics::pass`] (so with the same numbers; the joint's
    /// own kinematics are evaluated again for its bias term).
    pub(super) fn repass_velocity(&self, p: &Pass, q: &DVector<f64>, v: &DVector<f64>) -> Result<Pass> {
        self.layout.check_v("v", v)?;
        let n = self.bodies.len();
        let (mut vel, mut bias) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for (i, b) in self.bodies.iter().enumerate() {
            let slot = &self.layout.slots[i];
            let qj = &q.as_slice()[slot.q_offset..slot.q_offset + slot.nq];
            let vj = &v.as_slice()[slot.v_offset..slot.v_offset + slot.nv];
            let (_, _, cj) = joint_kinematics(&b.joint, qj, Some(vj), &b.joint_name)?;
            let parent_vel = b.parent.map_or(SVec::zeros(), |pi: usize| vel[pi]);
            let (v_body, b_body) = velocity_terms(&p.poses[i], &p.s[i], Some(vj), &cj, parent_vel);
            vel.push(v_body);
            bias.push(b_body);
        }
        Ok(Pass { poses: p.poses.clone(), s: p.s.clone(), vel, bias, inertia: p.inertia.clone() })
    }

    /// Joint-space mass matrix `M(q)` (nv × nv) by the composite-rigid-body algorithm.
    pub fn mass_matrix(&self, q: &DVector<f64>) -> Result<DMatrix<f64>> {
        let p = self.pass(q, None)?;
        Ok(self.crba(&p))
    }

    fn crba(&self, p: &Pass) -> DMatrix<f64> {
        let mut ic = p.inertia.clone();
        for i in (0..self.bodies.len()).rev() {
            if let Some(pi) = self.bodies[i].parent {
                let c = ic[i];
                ic[pi] += c;
            }
        }
        let nv = self.layout.nv;
        let mut m = DMatrix::zeros(nv, nv);
        for i in 0..self.bodies.len() {
            let si = &p.s[i];
            let oi = self.layout.slots[i].v_offset;
            for k in 0..si.n {
                let f = ic[i] * si.cols[k];
                for l in 0..si.n {
                    m[(oi + l, oi + k)] = si.cols[l].dot(&f);
                }
                let mut j = i;
                while let Some(pj) = self.bodies[j].parent {
                    j = pj;
                    let sj = &p.s[j];
                    let oj = self.layout.slots[j].v_offset;
                    for l in 0..sj.n {
                        let x = sj.cols[l].dot(&f);
                        m[(oj + l, oi + k)] = x;
                        m[(oi + k, oj + l)] = x;
                    }
                }
            }
        }
        m
    }

    /// Recursive Newton–Euler on a forward pass: generalized forces for acceleration `a`
    /// (None = 0), with or without gravity, with external wrenches.
    fn rnea(&self, p: &Pass, a: Option<&DVector<f64>>, gravity: bool, ext: &[ExternalWrench]) -> Result<DVector<f64>> {
        let n = self.bodies.len();
        let mut f: Vec<SVec> = Vec::with_capacity(n);
        let mut acc: Vec<SVec> = Vec::with_capacity(n);
        // Gravity as an upward acceleration of the world (Featherstone's trick).
        let a0 = if gravity { sv(Vector3::zeros(), -self.gravity) } else { SVec::zeros() };
        for i in 0..n {
            let slot = &self.layout.slots[i];
            let mut ai = match self.bodies[i].parent {
                Some(pi) => acc[pi],
                None => a0,
            } + p.bias[i];
            if let Some(a) = a {
                for k in 0..p.s[i].n {
                    ai += p.s[i].cols[k] * a[slot.v_offset + k];
                }
            }
            let h = p.inertia[i] * p.vel[i];
            f.push(p.inertia[i] * ai + cross_force(&p.vel[i], &h));
            acc.push(ai);
        }
        for w in ext {
            self.check_body(w.body)?;
            check_finite("external force", w.force.as_slice())?;
            check_finite("external torque", w.torque.as_slice())?;
            check_finite("external point", w.point.coords.as_slice())?;
            f[w.body] -= sv(w.torque + w.point.coords.cross(&w.force), w.force);
        }
        let mut tau = DVector::zeros(self.layout.nv);
        for i in (0..n).rev() {
            let o = self.layout.slots[i].v_offset;
            for k in 0..p.s[i].n {
                tau[o + k] = p.s[i].cols[k].dot(&f[i]);
            }
            if let Some(pi) = self.bodies[i].parent {
                let fi = f[i];
                f[pi] += fi;
            }
        }
        Ok(tau)
    }

    /// Bias forces `C(q, v)`: Coriolis, centrifugal and gravity terms, by RNEA with zero
    /// acceleration, so that `M(q) a + C(q, v) = τ`.
    pub fn bias_forces(&self, q: &DVector<f64>, v: &DVector<f64>) -> Result<DVector<f64>> {
        let p = self.pass(q, Some(v))?;
        self.rnea(&p, None, true, &[])
    }

    /// Gravity forces `G(q) = C(q, 0)` (the gradient of the potential energy along `v`).
    pub fn gravity_forces(&self, q: &DVector<f64>) -> Result<DVector<f64>> {
        let p = self.pass(q, None)?;
        self.rnea(&p, None, true, &[])
    }

    /// Inverse dynamics `τ = M(q) a + C(q, v) − Σ Jᵀ w_ext` by recursive Newton–Euler,
    /// with external wrenches acting on the bodies.
    pub fn inverse_dynamics(
        &self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        a: &DVector<f64>,
        external: &[ExternalWrench],
    ) -> Result<DVector<f64>> {
        self.layout.check_v("a", a)?;
        let p = self.pass(q, Some(v))?;
        self.rnea(&p, Some(a), true, external)
    }

    /// Forward dynamics `a = M⁻¹ (τ − C(q, v) + Σ Jᵀ w_ext)` by Cholesky factorisation.
    pub fn forward_dynamics(
        &self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        tau: &DVector<f64>,
        external: &[ExternalWrench],
    ) -> Result<DVector<f64>> {
        self.layout.check_v("tau", tau)?;
        let p = self.pass(q, Some(v))?;
        let c = self.rnea(&p, None, true, external)?;
        let m = self.crba(&p);
        let chol = m.cholesky().ok_or(DynamicsError::MassMatrixNotPositiveDefinite)?;
        Ok(chol.solve(&(tau - c)))
    }

    /// Passive joint forces from each joint's parallel spring (`stiffness`, rest at zero
    /// coordinates) and viscous damper (`damping`): `τ = −k q̃ − d v`, where `q̃` is the
    /// coordinate for revolute, prismatic and planar joints, the rotation vector of the
    /// quaternion for spherical joints, and (position, rotation vector) for a floating
    /// joint. Since the rotation vector θ satisfies `θ · θ̇ = θ · ω`, `−k θ` is the exact
    /// gradient of [`Dynamics::spring_potential_energy`]. Coulomb `friction` is not
    /// included (it is not smooth; apply it in the controller).
    pub fn passive_forces(&self, q: &DVector<f64>, v: &DVector<f64>) -> Result<DVector<f64>> {
        self.layout.check_q(q)?;
        self.layout.check_v("v", v)?;
        let mut tau = DVector::zeros(self.layout.nv);
        for (b, s) in self.bodies.iter().zip(&self.layout.slots) {
            let qt = self.spring_coordinates(q, b, s)?;
            for k in 0..s.nv {
                tau[s.v_offset + k] = -b.stiffness * qt[k] - b.damping * v[s.v_offset + k];
            }
        }
        Ok(tau)
    }

    /// Elastic energy `½ k |q̃|²` stored in the joint springs (see [`Dynamics::passive_forces`]).
    pub fn spring_potential_energy(&self, q: &DVector<f64>) -> Result<f64> {
        self.layout.check_q(q)?;
        let mut e = 0.0;
        for (b, s) in self.bodies.iter().zip(&self.layout.slots) {
            let qt = self.spring_coordinates(q, b, s)?;
            e += 0.5 * b.stiffness * qt.iter().take(s.nv).map(|x| x * x).sum::<f64>();
        }
        Ok(e)
    }

    fn spring_coordinates(&self, q: &DVector<f64>, b: &DynBody, s: &super::JointSlot) -> Result<[f64; 6]> {
        let mut out = [0.0; 6];
        let qs = &q.as_slice()[s.q_offset..s.q_offset + s.nq];
        match s.kind {
            JointType::Fixed => {}
            JointType::Revolute | JointType::Prismatic | JointType::Planar => out[..s.nq].copy_from_slice(qs),
            JointType::Spherical => {
                let r = read_quat(qs, &b.joint_name)?.scaled_axis();
                out[..3].copy_from_slice(r.as_slice());
            }
            JointType::Floating => {
                out[..3].copy_from_slice(&qs[..3]);
                let r = read_quat(&qs[3..7], &b.joint_name)?.scaled_axis();
                out[3..6].copy_from_slice(r.as_slice());
            }
        }
        Ok(out)
    }
}

impl Kinematics<'_> {
    /// Joint-space mass matrix `M(q)`, see [`Dynamics::mass_matrix`].
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        self.dynamics.crba(&self.pass)
    }

    /// Bias forces `C(q, v)`, see [`Dynamics::bias_forces`] (gravity forces when made
    /// without `v`).
    pub fn bias_forces(&self) -> Result<DVector<f64>> {
        self.dynamics.rnea(&self.pass, None, true, &[])
    }
}
