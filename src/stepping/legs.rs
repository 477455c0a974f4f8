//! A leg in swing, shared by the stepping and walking controllers: each foot's standing
//! orientation and pad centre, the swing path of its hindfoot (minimum jerk over the
//! ground with a `sin(π s)` clearance bump, ending a little below the standing height so
//! that the pads load, and descending further if the swing runs late) and its tracking by
//! computed torque (Eqs. 5.76–5.77: reference acceleration plus PD of the hindfoot frame,
//! through the leg's damped-least-squares Jacobian inverse and its block of the mass matrix;
//! the pelvis acceleration taken as zero).

use nalgebra::{DMatrix, DVector, Point3, UnitQuaternion, Vector3, Vector6};

use super::swing::StepParams;
use super::{Humanoid, Result};
use crate::control::swing::min_jerk;
use crate::dynamics::Kinematics;

/// Where a swing's hindfoot origin should be now, and how it should be turned.
#[derive(Clone, Copy, Debug)]
pub struct FootReference {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    pub rotation: UnitQuaternion<f64>,
}

/// Where a swing is in its time: `elapsed` of a swing lasting `period` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingClock {
    pub elapsed: f64,
    pub period: f64,
}

/// The feet as they stand, and each leg's joints: what a swing needs.
#[derive(Clone, Debug)]
pub struct Legs {
    /// Standing orientation of each hindfoot.
    pub foot_rotation: [UnitQuaternion<f64>; 2],
    /// Standing height of the hindfoot origins (mean of the two).
    pub foot_height: f64,
    /// Pad centroid minus hindfoot origin, in the hindfoot frame.
    foot_center: [Vector3<f64>; 2],
    /// Each leg's joints (indices into `Humanoid::actuated`): the actuated joints on the
    /// chain from its hindfoot to the root, the lumbar excluded as it is not on it.
    pub joints: [Vec<usize>; 2],
}

/// The centroid of some points.
pub(crate) fn centroid(ps: &[Point3<f64>]) -> Point3<f64> {
    Point3::from(ps.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / ps.len().max(1) as f64)
}

impl Legs {
    /// The legs of `h` standing in the configuration `q`.
    pub fn standing(h: &Humanoid, q: &DVector<f64>) -> Result<Legs> {
        let k = h.dynamics.kinematics(q, None)?;
        let poses = k.poses();
        let mut foot_rotation = [UnitQuaternion::identity(); 2];
        let mut foot_center = [Vector3::zeros(); 2];
        let mut height = 0.0;
        for i in 0..2 {
            let x = poses[h.feet[i].body];
            foot_rotation[i] = x.rotation;
            let c = centroid(&h.pad_centers(&k, i));
            foot_center[i] = x.rotation.inverse() * (c - Point3::from(x.translation.vector));
            height += x.translation.vector.z / 2.0;
        }
        let joints = [0, 1].map(|i| h.leg_joints(i));
        Ok(Legs { foot_rotation, foot_height: height, foot_center, joints })
    }

    /// The swing reference of `foot` `clock.elapsed` seconds into a swing of `clock.period`
    /// from the hindfoot origin `start`, so that its pad centroid lands on `target` (x, y
    /// and the ground's height there) turned by `yaw` (rad, about z) from its standing
    /// orientation.
    pub fn path(&self, foot: usize, start: &Point3<f64>, target: [f64; 3], yaw: f64, clock: SwingClock, p: &StepParams) -> FootReference {
        let SwingClock { elapsed, period } = clock;
        let s = (elapsed / period).clamp(0.0, 1.0);
        let (sm, dsm, ddsm) = min_jerk(s);
        let (dsm, ddsm) = (dsm / period, ddsm / (period * period));
        let rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * self.foot_rotation[foot];
        let off = rotation * self.foot_center[foot];
        let goal = Vector3::new(target[0] - off.x, target[1] - off.y, target[2] + self.foot_height - p.touchdown_depth);
        let late = ((elapsed - period) / period).max(0.0);
        let pi = std::f64::consts::PI;
        let swinging = f64::from(s < 1.0);
        let bump = (
            p.clearance * (pi * s).sin(),
            p.clearance * pi / period * (pi * s).cos() * swinging,
            -p.clearance * (pi / period).powi(2) * (pi * s).sin(),
        );
        let d = goal - start.coords;
        FootReference {
            position: start.coords + d * sm + Vector3::new(0.0, 0.0, bump.0 - p.touchdown_depth * 4.0 * late),
            velocity: d * dsm + Vector3::new(0.0, 0.0, bump.1),
            acceleration: d * ddsm + Vector3::new(0.0, 0.0, bump.2),
            rotation,
        }
    }

    /// The fraction of a swing at which its path brings the foot within
    /// `touchdown_height` of the ground (the bump falling below the descent): a walker
    /// stretches the path by its inverse so that the foot lands when the stance ends.
    pub fn landing_fraction(&self, p: &StepParams) -> f64 {
        let pi = std::f64::consts::PI;
        (500..=1000)
            .map(|i| f64::from(i) / 1000.0)
            .find(|&s| p.clearance * (pi * s).sin() - p.touchdown_depth * min_jerk(s).0 < p.touchdown_height)
            .unwrap_or(1.0)
    }

    /// Adds to `torques` (per `Humanoid::actuated`) the swing leg's share of tracking `r`
    /// by computed torque; the bias forces are already in `torques` (the stance command
    /// holds them), so the leg's torques become its inverse dynamics.
    pub fn track(&self, h: &Humanoid, k: &Kinematics, foot: usize, r: &FootReference, p: &StepParams, torques: &mut [f64]) -> Result<()> {
        let body = h.feet[foot].body;
        let origin = Point3::origin();
        let pose = k.body_pose(body)?;
        let vel = k.frame_velocity(body, &origin)?;
        let x = pose.translation.vector;
        let xd = Vector3::new(vel[0], vel[1], vel[2]);
        let w = Vector3::new(vel[3], vel[4], vel[5]);
        let a_lin = r.acceleration + (r.position - x) * p.foot_kp + (r.velocity - xd) * p.foot_kd;
        let e = (pose.rotation * r.rotation.inverse()).scaled_axis();
        let a_ang = -e * p.foot_kr - w * p.foot_dr;
        let jdv = k.frame_jacobian_dot_times_v(body, &origin)?;
        let task = Vector6::new(a_lin.x, a_lin.y, a_lin.z, a_ang.x, a_ang.y, a_ang.z) - jdv;
        let jac = k.frame_jacobian(body, &origin)?;
        let leg = &self.joints[foot];
        let cols: Vec<usize> = leg.iter().map(|&k| h.actuated[k].v_index).collect();
        let n = cols.len();
        let jl = DMatrix::from_fn(6, n, |r, c| jac[(r, cols[c])]);
        // Damped least squares: bounded joint accelerations near a straight knee.
        let jjt = &jl * jl.transpose() + DMatrix::identity(6, 6) * p.ik_damping;
        let qdd = match jjt.cholesky() {
            Some(ch) => jl.transpose() * ch.solve(&DVector::from_column_slice(task.as_slice())),
            None => DVector::zeros(n),
        };
        let mass = k.mass_matrix();
        for (i, &j) in leg.iter().enumerate() {
            torques[j] += (0..n).map(|c| mass[(cols[i], cols[c])] * qdd[c]).sum::<f64>();
        }
        Ok(())
    }
}
