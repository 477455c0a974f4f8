//! Swing trajectory and computed-torque feedback (thesis Sec. 5.5.3).
//!
//! The thesis pre-computes one swing by direct collocation (Eq. 5.71 with the
//! 8 Hz actuators of Eq. 5.72) and then *switches the target off* at the end of
//! swing, a jump in the commanded acceleration that made its stance controller
//! go unstable (Fig. 5.11). Here the swing is instead re-planned at lift-off
//! from the leg's measured state, so the reference starts on the leg:
//!
//! - each joint (hip, knee, ankle) follows the quintic that matches the
//!   measured position, velocity and acceleration at lift-off and the target
//!   posture at heel contact with zero velocity and acceleration: the
//!   minimum-jerk interpolant between those boundary states (the unique
//!   minimiser of `∫ (d³q/dt³)² dt`);
//! - a clearance bump `A·64 s³(1 − s)³` is added to the knee and hip, whose
//!   value, slope and curvature vanish at both ends, so boundary states are
//!   untouched and the trajectory stays C² at lift-off and at contact;
//! - it is indexed by the phase `s = (t − t_off)/T ∈ [0, 1]` and held at the
//!   final posture (zero velocity and acceleration, so no jump) after `s = 1`.
//!
//! The commanded joint accelerations are Eq. 5.77; the torques follow from the
//! whole control model ([`super::feedback::solve`]), which is Eq. 5.76 with the
//! hip acceleration the stance controller actually commands.

use super::Gains;

/// One joint's quintic on the phase `s ∈ [0, 1]` (coefficients of `s^i`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quintic {
    pub c: [f64; 6],
}

impl Quintic {
    /// Boundary states in time units over a duration `t` (s): `(p, v, a)` at
    /// both ends.
    pub fn new(p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64, t: f64) -> Self {
        // In phase units: dq/ds = T dq/dt, d²q/ds² = T² d²q/dt².
        let (v0, a0, v1, a1) = (v0 * t, a0 * t * t, v1 * t, a1 * t * t);
        let c0 = p0;
        let c1 = v0;
        let c2 = 0.5 * a0;
        let d = p1 - c0 - c1 - c2;
        let dv = v1 - c1 - 2.0 * c2;
        let da = a1 - 2.0 * c2;
        // Solve [1 1 1; 3 4 5; 6 12 20] [c3 c4 c5] = [d dv da].
        let c3 = 10.0 * d - 4.0 * dv + 0.5 * da;
        let c4 = -15.0 * d + 7.0 * dv - da;
        let c5 = 6.0 * d - 3.0 * dv + 0.5 * da;
        Quintic { c: [c0, c1, c2, c3, c4, c5] }
    }

    /// `(q, dq/ds, d²q/ds²)` at phase `s` (not clamped).
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        let c = &self.c;
        let p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
        let dp = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
        let ddp = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
        (p, dp, ddp)
    }
}

/// Minimum-jerk blend `10r³ − 15r⁴ + 6r⁵` of `r ∈ [0, 1]` (clamped) with its first two
/// derivatives in `r`.
pub fn min_jerk(r: f64) -> (f64, f64, f64) {
    let r = r.clamp(0.0, 1.0);
    (r * r * r * (10.0 - 15.0 * r + 6.0 * r * r), 30.0 * r * r * (1.0 - r) * (1.0 - r), 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r))
}

/// `64 s³(1 − s)³` and its first two derivatives: peak 1 at s = ½, flat to
/// second order at both ends.
pub fn bump(s: f64) -> (f64, f64, f64) {
    let u = 1.0 - s;
    let b = 64.0 * s.powi(3) * u.powi(3);
    let db = 64.0 * 3.0 * s * s * u * u * (u - s);
    let ddb = 64.0 * 6.0 * s * u * (u * u - 3.0 * s * u + s * s);
    (b, db, ddb)
}

/// A planned swing of hip, knee and ankle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingTrajectory {
    pub t_start: f64,
    pub duration: f64,
    pub joints: [Quintic; 3],
    /// Clearance bump amplitude added to each joint (rad).
    pub clearance: [f64; 3],
}

/// Reference joint state: position, velocity, acceleration of hip, knee, ankle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference {
    pub q: [f64; 3],
    pub qd: [f64; 3],
    pub qdd: [f64; 3],
}

impl SwingTrajectory {
    /// Plans from the measured joint state `(q, qd, qdd)` at `t_start` to the
    /// posture `target` at `t_start + duration`.
    pub fn plan(t_start: f64, duration: f64, q: [f64; 3], qd: [f64; 3], qdd: [f64; 3], target: [f64; 3], clearance: [f64; 3]) -> Self {
        let joints = [0, 1, 2].map(|j| Quintic::new(q[j], qd[j], qdd[j], target[j], 0.0, 0.0, duration));
        SwingTrajectory { t_start, duration, joints, clearance }
    }

    /// Phase `s ∈ [0, 1]` at time `t`.
    pub fn phase(&self, t: f64) -> f64 {
        ((t - self.t_start) / self.duration).clamp(0.0, 1.0)
    }

    /// The reference at time `t` (held at the final posture after the end).
    pub fn sample(&self, t: f64) -> JointReference {
        let raw = (t - self.t_start) / self.duration;
        let s = raw.clamp(0.0, 1.0);
        let held = raw >= 1.0;
        let (ts, ts2) = (1.0 / self.duration, 1.0 / (self.duration * self.duration));
        let mut r = JointReference { q: [0.0; 3], qd: [0.0; 3], qdd: [0.0; 3] };
        let (b, db, ddb) = bump(s);
        for j in 0..3 {
            let (p, dp, ddp) = self.joints[j].eval(s);
            let a = self.clearance[j];
            r.q[j] = p + a * b;
            if !held {
                r.qd[j] = (dp + a * db) * ts;
                r.qdd[j] = (ddp + a * ddb) * ts2;
            }
        }
        r
    }
}

/// Eq. 5.77: commanded joint accelerations from the reference and the
/// measured joint state.
pub fn computed_torque_acceleration(g: &Gains, r: &JointReference, q: &[f64; 3], qd: &[f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|j| r.qdd[j] - g.k_swing * (q[j] - r.q[j]) - g.d_swing * (qd[j] - r.qd[j]))
}

/// Planar leg inverse kinematics: hip, knee and ankle angles (URDF convention:
/// counter-clockwise in (x, z), knee flexion negative) that put the ankle at
/// `(dx, dz)` from the hip with the torso at angle `torso` and the foot at
/// absolute angle `foot` (counter-clockwise, zero flat). `None` when out of
/// reach. `thigh`, `shank` are segment lengths.
pub fn leg_ik(dx: f64, dz: f64, torso: f64, foot: f64, thigh: f64, shank: f64) -> Option<[f64; 3]> {
    let r2 = dx * dx + dz * dz;
    let c = (r2 - thigh * thigh - shank * shank) / (2.0 * thigh * shank);
    if !(-1.0..=1.0).contains(&c) {
        return None;
    }
    let knee = -c.acos();
    let gamma = dx.atan2(-dz);
    let thigh_abs = gamma - (shank * knee.sin()).atan2(thigh + shank * knee.cos());
    let hip = thigh_abs - torso;
    let ankle = foot - thigh_abs - knee;
    Some([hip, knee, ankle])
}

/// A swing of the ankle through world space, from where the foot left the ground to
/// where the SLIP puts the next foot down: minimum-jerk in x and z between rest states
/// (the foot starts and lands with zero velocity relative to the ground) plus a
/// clearance bump in z. The leg's joint reference is then the inverse kinematics from
/// the hip's reference to this path, so the foot lands where it was aimed even though
/// the hip moves at walking speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootSwing {
    pub t_start: f64,
    pub duration: f64,
    pub x: Quintic,
    pub z: Quintic,
    /// Absolute foot angle (rad, counter-clockwise), from the angle at lift-off (a
    /// trailing foot leaves heel-up) to the landing angle.
    pub angle: Quintic,
    /// Peak extra height (m) at mid-swing.
    pub clearance: f64,
}

impl FootSwing {
    /// `from` and `to` are `(x, z, foot angle)`.
    pub fn new(t_start: f64, duration: f64, from: [f64; 3], to: [f64; 3], clearance: f64) -> Self {
        let q = |i: usize| Quintic::new(from[i], 0.0, 0.0, to[i], 0.0, 0.0, duration);
        FootSwing { t_start, duration, x: q(0), z: q(1), angle: q(2), clearance }
    }

    /// Phase `s ∈ [0, 1]` at time `t`.
    pub fn phase(&self, t: f64) -> f64 {
        ((t - self.t_start) / self.duration).clamp(0.0, 1.0)
    }

    /// Ankle position `(x, z)` and foot angle at time `t`, held at the landing after the end.
    pub fn pose(&self, t: f64) -> [f64; 3] {
        let s = self.phase(t);
        [self.x.eval(s).0, self.z.eval(s).0 + self.clearance * bump(s).0, self.angle.eval(s).0]
    }
}
