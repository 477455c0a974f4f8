//! Forward kinematics, point and frame Jacobians, and the Jacobian-rate terms `J̇ v`.
//!
//! Frame velocities and Jacobians are world-aligned and ordered `[linear; angular]`:
//! the linear part is the velocity of the chosen point (a frame origin) and the
//! angular part the body's angular velocity, both in world axes.
//!
//! [`Kinematics`] holds one forward pass at a state `(q, v)`; every query on it reads that
//! pass, so a controller that needs poses, several Jacobians, the COM and the bias forces at
//! one state runs the pass once. The `Dynamics` methods of the same names run a pass per
//! call and give the same numbers.

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Vector3, Vector6};

use super::Result;
use super::rigid::{Dynamics, Pass};
use super::spatial::{SVec, ang, lin};

/// A wrench on a body from outside the model (e.g. a contact), world frame: `force`
/// acting at the world point `point`, plus a free `torque`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    pub body: usize,
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
    pub point: Point3<f64>,
}

impl ExternalWrench {
    /// A pure force at a world point.
    pub fn force_at(body: usize, force: Vector3<f64>, point: Point3<f64>) -> Self {
        ExternalWrench { body, force, torque: Vector3::zeros(), point }
    }
}

/// The kinematic state of a model at one `(q, v)`: world poses, motion subspaces, spatial
/// velocities, velocity-product accelerations and spatial inertias of every body, from
/// one forward pass. Made by [`Dynamics::kinematics`]; immutable.
#[derive(Clone, Debug)]
pub struct Kinematics<'a> {
    pub(super) dynamics: &'a Dynamics,
    pub(super) q: DVector<f64>,
    /// The given `v`, or zeros.
    pub(super) v: DVector<f64>,
    pub(super) pass: Pass,
}

impl Dynamics {
    /// The kinematic state at `(q, v)` (`v = None`: at rest), for any number of queries.
    pub fn kinematics(&self, q: &DVector<f64>, v: Option<&DVector<f64>>) -> Result<Kinematics<'_>> {
        let pass = self.pass(q, v)?;
        let v = v.cloned().unwrap_or_else(|| DVector::zeros(self.layout.nv));
        Ok(Kinematics { dynamics: self, q: q.clone(), v, pass })
    }

    /// World pose of every body frame.
    pub fn forward_kinematics(&self, q: &DVector<f64>) -> Result<Vec<Isometry3<f64>>> {
        Ok(self.pass(q, None)?.poses)
    }

    /// World pose of one body frame.
    pub fn body_pose(&self, q: &DVector<f64>, body: usize) -> Result<Isometry3<f64>> {
        self.check_body(body)?;
        Ok(self.pass(q, None)?.poses[body])
    }

    /// World position of a point given in a body's frame.
    pub fn point_position(&self, q: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<Point3<f64>> {
        Ok(self.body_pose(q, body)? * point)
    }

    /// World COM of every body.
    pub fn body_coms(&self, q: &DVector<f64>) -> Result<Vec<Point3<f64>>> {
        Ok(self.kinematics(q, None)?.body_coms())
    }

    /// Point Jacobian (3 × nv): world velocity of a point fixed in `body`
    /// (`point` in body coordinates) is `J v`.
    pub fn point_jacobian(&self, q: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<DMatrix<f64>> {
        let j = self.frame_jacobian(q, body, point)?;
        Ok(j.rows(0, 3).into_owned())
    }

    /// Frame Jacobian (6 × nv), world-aligned, `[linear; angular]`: rows 0..3 map `v`
    /// to the world velocity of the frame origin `point` (body coordinates), rows 3..6
    /// to the body's world angular velocity.
    pub fn frame_jacobian(&self, q: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<DMatrix<f64>> {
        self.check_body(body)?;
        self.kinematics(q, None)?.frame_jacobian(body, point)
    }

    /// World velocity `[linear of the point; angular]` of a frame at `point` on `body`.
    pub fn frame_velocity(&self, q: &DVector<f64>, v: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<Vector6<f64>> {
        self.check_body(body)?;
        self.kinematics(q, Some(v))?.frame_velocity(body, point)
    }

    /// World velocity of a point fixed in `body`.
    pub fn point_velocity(&self, q: &DVector<f64>, v: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<Vector3<f64>> {
        Ok(self.frame_velocity(q, v, body, point)?.fixed_rows::<3>(0).into_owned())
    }

    /// `J̇ v` of [`Dynamics::frame_jacobian`]: the classical acceleration of the frame
    /// origin and the angular acceleration when `a = 0`, so that the frame's
    /// `[a_point; α] = J a + J̇ v` (computed-torque control).
    pub fn frame_jacobian_dot_times_v(&self, q: &DVector<f64>, v: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<Vector6<f64>> {
        self.check_body(body)?;
        self.kinematics(q, Some(v))?.frame_jacobian_dot_times_v(body, point)
    }

    /// `J̇ v` of [`Dynamics::point_jacobian`] (classical point acceleration at `a = 0`).
    pub fn point_jacobian_dot_times_v(&self, q: &DVector<f64>, v: &DVector<f64>, body: usize, point: &Point3<f64>) -> Result<Vector3<f64>> {
        Ok(self.frame_jacobian_dot_times_v(q, v, body, point)?.fixed_rows::<3>(0).into_owned())
    }
}

impl<'a> Kinematics<'a> {
    /// The same configuration at the velocity `v`: [`Dynamics::kinematics`] at `(q, v)`
    /// with the same numbers, without redoing the poses and inertias.
    pub fn with_velocity(&self, v: &DVector<f64>) -> Result<Kinematics<'a>> {
        let pass = self.dynamics.repass_velocity(&self.pass, &self.q, v)?;
        Ok(Kinematics { dynamics: self.dynamics, q: self.q.clone(), v: v.clone(), pass })
    }

    /// The model these kinematics are of.
    pub fn dynamics(&self) -> &Dynamics {
        self.dynamics
    }

    /// The joint coordinates.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// The joint velocities (zeros when none were given).
    pub fn v(&self) -> &DVector<f64> {
        &self.v
    }

    /// World pose of every body frame.
    pub fn poses(&self) -> &[Isometry3<f64>] {
        &self.pass.poses
    }

    /// World pose of one body frame.
    pub fn body_pose(&self, body: usize) -> Result<Isometry3<f64>> {
        self.dynamics.check_body(body)?;
        Ok(self.pass.poses[body])
    }

    /// World COM of every body.
    pub fn body_coms(&self) -> Vec<Point3<f64>> {
        self.pass.poses.iter().zip(&self.dynamics.bodies).map(|(x, b)| x * Point3::from(b.com)).collect()
    }

    /// Nonzero columns `(index in v, world-origin motion vector)` of the spatial Jacobian of
    /// `body`: the joints from `body` to the root, each joint's columns in order.
    pub(super) fn columns(&self, body: usize) -> impl Iterator<Item = (usize, SVec)> + '_ {
        std::iter::successors(Some(body), |&i| self.dynamics.bodies[i].parent).flat_map(move |i| {
            let s = &self.pass.s[i];
            let o = self.dynamics.layout.slots[i].v_offset;
            (0..s.n).map(move |k| (o + k, s.cols[k]))
        })
    }

    /// Point Jacobian (3 × nv), see [`Dynamics::point_jacobian`].
    pub fn point_jacobian(&self, body: usize, point: &Point3<f64>) -> Result<DMatrix<f64>> {
        Ok(self.frame_jacobian(body, point)?.rows(0, 3).into_owned())
    }

    /// Frame Jacobian (6 × nv), see [`Dynamics::frame_jacobian`].
    pub fn frame_jacobian(&self, body: usize, point: &Point3<f64>) -> Result<DMatrix<f64>> {
        self.dynamics.check_body(body)?;
        let pw = (self.pass.poses[body] * point).coords;
        let mut j = DMatrix::zeros(6, self.dynamics.layout.nv);
        for (c, s) in self.columns(body) {
            let (w, vo) = (ang(&s), lin(&s));
            let vp = vo + w.cross(&pw);
            for r in 0..3 {
                j[(r, c)] = vp[r];
                j[(r + 3, c)] = w[r];
            }
        }
        Ok(j)
    }

    /// World velocity `[linear of the point; angular]` of a frame at `point` on `body`.
    pub fn frame_velocity(&self, body: usize, point: &Point3<f64>) -> Result<Vector6<f64>> {
        self.dynamics.check_body(body)?;
        let pw = (self.pass.poses[body] * point).coords;
        let vb = self.pass.vel[body];
        let (w, vo) = (ang(&vb), lin(&vb));
        let vp = vo + w.cross(&pw);
        Ok(Vector6::new(vp.x, vp.y, vp.z, w.x, w.y, w.z))
    }

    /// `J̇ v` of [`Kinematics::point_jacobian`], see [`Dynamics::point_jacobian_dot_times_v`].
    pub fn point_jacobian_dot_times_v(&self, body: usize, point: &Point3<f64>) -> Result<Vector3<f64>> {
        Ok(self.frame_jacobian_dot_times_v(body, point)?.fixed_rows::<3>(0).into_owned())
    }

    /// Passive joint forces at these `(q, v)`, see [`Dynamics::passive_forces`].
    pub fn passive_forces(&self) -> Result<DVector<f64>> {
        self.dynamics.passive_forces(&self.q, &self.v)
    }

    /// `J̇ v` of [`Kinematics::frame_jacobian`], see [`Dynamics::frame_jacobian_dot_times_v`].
    pub fn frame_jacobian_dot_times_v(&self, body: usize, point: &Point3<f64>) -> Result<Vector6<f64>> {
        self.dynamics.check_body(body)?;
        let p = &self.pass;
        let acc = std::iter::successors(Some(body), |&i| self.dynamics.bodies[i].parent).fold(SVec::zeros(), |a, i| a + p.bias[i]);
        let pw = (p.poses[body] * point).coords;
        let vb = p.vel[body];
        let w = ang(&vb);
        let vp = lin(&vb) + w.cross(&pw);
        // d/dt (v_O + ω × p) with ṗ = v_p.
        let ap = lin(&acc) + ang(&acc).cross(&pw) + w.cross(&vp);
        let al = ang(&acc);
        Ok(Vector6::new(ap.x, ap.y, ap.z, al.x, al.y, al.z))
    }
}
