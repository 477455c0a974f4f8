//! Stance controller: whole-body COM and trunk orientation by ground-wrench shaping, the
//! pelvis held to the torso by the lumbar joints, on top of exact gravity and Coriolis
//! compensation.
//!
//! Each step, with `(q, v)` read from the world:
//! 1. Desired net ground force `F = m (g k + Kp (c* − c) − Kd ċ)` (whole-body COM `c`,
//!    COM Jacobian from `Kinematics::com_jacobian`), with `F_z ≥ 0.3 m g` and the
//!    horizontal part inside a friction cone.
//! 2. Desired moment about the COM `M = −K_R e_R − D_R ω` from the torso orientation
//!    error (rotation vector of `R R*ᵀ`); the lumbar joints hold the pelvis to the torso
//!    by a joint-space PD, so the trunk turns as one.
//! 3. The centre of pressure that realises `(F, M)` with the force through it:
//!    `x_cop = c_x − (M_y + h F_x)/F_z`, `y_cop = c_y + (M_x − h F_y)/F_z`, then clamped
//!    into the support polygon of the feet in contact (each foot's pad polygon shrunk by
//!    [`StanceGains::cop_margin`]): the COP manipulation of Fig. 7.2 b–c. The horizontal
//!    force is then recomputed from the clamped COP so that the moment about the COM is
//!    still `M` (trunk orientation has priority; the COM moves as the COP allows). With both feet
//!    down the vertical load is split by where the COP falls on the segment between the
//!    feet, and the remainder of the offset is taken by each foot's own COP.
//! 4. Joint torques `τ = h(q, v) − Σ J_iᵀ W_i` (RNEA bias forces, frame Jacobians of the
//!    hindfoot at each foot's COP, `W_i = [f_i; m_i]`), restricted to the actuated joints,
//!    plus the lumbar PD, the arms' PD to their targets and a small joint damping. In static equilibrium the floating-base rows of `h − Σ Jᵀ W` vanish,
//!    so the pads then carry exactly `W`.
//!
//! Everything is read from one [`Kinematics`] per control step (one forward pass).
//! Torques are saturated at each joint's effort limit by `World::apply_joint_torque_at`.

use nalgebra::{DVector, Point3, UnitQuaternion, Vector3};

use super::telemetry::{self, BalanceTelemetry};
use super::{Humanoid, Result};
use crate::dynamics::Kinematics;
use crate::sim::GRAVITY;
use crate::sim::dim3::World;

/// Gains of the stance controller (per unit mass for the COM).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StanceGains {
    /// COM stiffness per unit mass (1/s²), per world axis.
    pub com_kp: Vector3<f64>,
    /// COM damping per unit mass (1/s), per world axis.
    pub com_kd: Vector3<f64>,
    /// Torso (trunk) orientation stiffness (N m/rad) and damping (N m s/rad), realised as
    /// a ground moment about the COM through the feet.
    pub trunk_kp: f64,
    pub trunk_kd: f64,
    /// Lumbar joint stiffness and damping holding the pelvis to the torso (joint space,
    /// towards zero lumbar angles).
    pub lumbar_kp: f64,
    pub lumbar_kd: f64,
    /// Stiffness and damping holding each arm joint to its target (joint space, on top of
    /// its gravity and Coriolis torques). Standing, the arms are held all but welded: at
    /// 150–3000 N m/rad up to 3 of push recovery's 48 pushes fell or 2–4 of issue 7's 16
    /// were not caught (docs/experiments/2026-12-25-walk3d-arms.md); a walker swings them
    /// at its own gains.
    pub arm_kp: f64,
    pub arm_kd: f64,
    /// Viscous damping on every actuated joint (N m s/rad).
    pub joint_damping: f64,
    /// Each foot's pad polygon is shrunk about its centroid to this fraction for the COP.
    pub cop_margin: f64,
    /// Friction coefficient used to bound the horizontal ground force.
    pub friction: f64,
    /// In double support each foot carries at least this fraction of the vertical force,
    /// so that neither lifts off unasked.
    pub min_share: f64,
    /// Largest yaw couple asked of a foot, as an effective radius times its normal force
    /// (m): the pads' friction couple about the foot's COP is about μ times the load times
    /// the pads' distance from it.
    pub spin_radius: f64,
    /// Yaw moment asked per unit of the whole-body angular momentum about the vertical
    /// through the COM, beyond the torso's yaw-rate target (1/s; 0 leaves it out): it takes
    /// a swinging leg's momentum out through the feet as it builds, before the trunk turns.
    pub yaw_momentum_damping: f64,
}

impl Default for StanceGains {
    fn default() -> Self {
        StanceGains {
            com_kp: Vector3::new(30.0, 30.0, 150.0),
            com_kd: Vector3::new(11.0, 11.0, 40.0),
            trunk_kp: 600.0,
            trunk_kd: 120.0,
            lumbar_kp: 800.0,
            lumbar_kd: 40.0,
            arm_kp: 5000.0,
            arm_kd: 100.0,
            joint_damping: 1.0,
            cop_margin: 0.8,
            friction: 0.5,
            min_share: 0.05,
            spin_radius: 0.02,
            yaw_momentum_damping: 0.0,
        }
    }
}

/// The stance controller's targets and gains.
#[derive(Clone, Debug)]
pub struct StanceController {
    pub gains: StanceGains,
    /// Whole-body COM target (world).
    pub com_target: Point3<f64>,
    /// Torso orientation target (world).
    pub torso_target: UnitQuaternion<f64>,
    /// The torso's yaw rate target (rad/s), a turning walk's.
    pub yaw_rate_target: f64,
    /// Height of the ground the feet stand on (m): the COP lies on it.
    pub ground_height: f64,
    /// Target angle of each of `Humanoid::arms` (rad; missing ones 0, hanging).
    pub arm_targets: Vec<f64>,
}

/// What one control step computed.
#[derive(Clone, Debug)]
pub struct StanceCommand {
    /// Torque per entry of `Humanoid::actuated`, before saturation.
    pub torques: Vec<f64>,
    /// Desired net ground force.
    pub force: Vector3<f64>,
    /// COP asked for by the task (before clamping) and the one commanded.
    pub cop_wanted: Point3<f64>,
    pub cop: Point3<f64>,
    /// Commanded COP of each foot in contact.
    pub foot_cops: [Option<Point3<f64>>; 2],
}

/// 2D convex hull (counter-clockwise): the support polygon's own.
pub(crate) use crate::balance::support::convex_hull as hull;

fn closest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 { (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    [a[0] + t * d[0], a[1] + t * d[1]]
}

/// The point of the convex polygon `poly` (counter-clockwise) nearest to `p` (`p` itself
/// when inside).
pub(crate) fn clamp_to_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> [f64; 2] {
    match poly.len() {
        0 => return p,
        1 => return poly[0],
        _ => {}
    }
    let n = poly.len();
    let inside = n >= 3
        && (0..n).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        });
    if inside {
        return p;
    }
    let mut best = poly[0];
    let mut dist = f64::INFINITY;
    for i in 0..n {
        let q = closest_on_segment(p, poly[i], poly[(i + 1) % n]);
        let d = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
        if d < dist {
            dist = d;
            best = q;
        }
    }
    best
}

fn centroid(poly: &[[f64; 2]]) -> [f64; 2] {
    let n = poly.len().max(1) as f64;
    let s = poly.iter().fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    [s[0] / n, s[1] / n]
}

impl StanceController {
    /// Targets from the current state: the COM over the midpoint of the two feet's pad
    /// polygons at its present height, the torso upright with its present yaw.
    pub fn new(h: &Humanoid, q: &DVector<f64>) -> Result<StanceController> {
        let k = h.dynamics.kinematics(q, None)?;
        let c = k.center_of_mass()?;
        let mid = {
            let a = centroid(&h.foot_polygon(&k, 0, 1.0));
            let b = centroid(&h.foot_polygon(&k, 1, 1.0));
            [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
        };
        let poses = k.poses();
        let yaw = |r: &UnitQuaternion<f64>| UnitQuaternion::from_euler_angles(0.0, 0.0, r.euler_angles().2);
        Ok(StanceController {
            gains: StanceGains::default(),
            com_target: Point3::new(mid[0], mid[1], c.z),
            torso_target: yaw(&poses[h.torso].rotation),
            yaw_rate_target: 0.0,
            ground_height: 0.0,
            arm_targets: Vec::new(),
        })
    }

    /// Torques for the feet marked in `contact` (left, right) in the state `k` (of
    /// `h.dynamics`, with velocities).
    pub fn command(&self, h: &Humanoid, k: &Kinematics, contact: [bool; 2]) -> Result<StanceCommand> {
        self.command_at(h, k, contact, None)
    }

    /// [`StanceController::command`] with the centre of pressure given (ground x, y) in
    /// place of the one the horizontal COM task asks for: the COM then moves as the
    /// pendulum on that COP does, while height and trunk are still tracked. A walker's
    /// capture-point control sets the COP itself.
    pub fn command_at(&self, h: &Humanoid, k: &Kinematics, contact: [bool; 2], cop: Option<[f64; 2]>) -> Result<StanceCommand> {
        let (q, v) = (k.q(), k.v());
        let g = &self.gains;
        let m = h.dynamics.total_mass();
        let c = k.center_of_mass()?;
        let vc: Vector3<f64> = {
            let x = k.com_jacobian()? * v;
            Vector3::new(x[0], x[1], x[2])
        };
        let e = self.com_target - c;
        let mut f = (Vector3::z() * GRAVITY + g.com_kp.component_mul(&e) - g.com_kd.component_mul(&vc)) * m;
        f.z = f.z.max(0.3 * m * GRAVITY);
        let fh = Vector3::new(f.x, f.y, 0.0);
        if fh.norm() > g.friction * f.z {
            let s = g.friction * f.z / fh.norm();
            f.x *= s;
            f.y *= s;
        }
        let poses = k.poses();
        let origin = Point3::origin();
        let wt = k.frame_velocity(h.torso, &origin)?;
        let et = (poses[h.torso].rotation * self.torso_target.inverse()).scaled_axis();
        let mut moment = -et * g.trunk_kp - (Vector3::new(wt[3], wt[4], wt[5]) - Vector3::z() * self.yaw_rate_target) * g.trunk_kd;
        if g.yaw_momentum_damping > 0.0 {
            let body = crate::dynamics::WholeBody::from_segments(&k.segment_states())?;
            let spin = body.inertia_com[(2, 2)] * self.yaw_rate_target;
            moment.z -= g.yaw_momentum_damping * (body.angular_momentum_com.z - spin);
        }
        let height = (c.z - self.ground_height).max(0.05);
        let wanted = cop.unwrap_or([c.x - (moment.y + height * f.x) / f.z, c.y + (moment.x - height * f.y) / f.z]);

        let mut tau = k.bias_forces()?;
        let mut foot_cops = [None, None];
        let down: Vec<usize> = (0..2).filter(|&i| contact[i]).collect();
        let mut cop = wanted;
        if !down.is_empty() {
            let polys: Vec<Vec<[f64; 2]>> = down.iter().map(|&i| h.foot_polygon(k, i, g.cop_margin)).collect();
            let all: Vec<[f64; 2]> = polys.iter().flatten().copied().collect();
            cop = clamp_to_polygon(wanted, &hull(&all));
            // The COP is the input: the horizontal force that, applied there, still gives
            // the trunk its moment about the COM (the COM then accelerates as the linear
            // inverted pendulum on that COP allows; equal to the task force when unclamped).
            f.x = (-moment.y - (cop[0] - c.x) * f.z) / height;
            f.y = (moment.x - (cop[1] - c.y) * f.z) / height;
            let fh = (f.x * f.x + f.y * f.y).sqrt();
            if fh > g.friction * f.z {
                f.x *= g.friction * f.z / fh;
                f.y *= g.friction * f.z / fh;
            }
            // Share of the load and each foot's COP.
            let mut shares: Vec<(usize, f64, [f64; 2])> = Vec::new();
            if down.len() == 2 {
                let (a, b) = (centroid(&polys[0]), centroid(&polys[1]));
                let ab = [b[0] - a[0], b[1] - a[1]];
                let l2 = (ab[0] * ab[0] + ab[1] * ab[1]).max(1e-12);
                let s = (((cop[0] - a[0]) * ab[0] + (cop[1] - a[1]) * ab[1]) / l2).clamp(g.min_share, 1.0 - g.min_share);
                let on = [a[0] + s * ab[0], a[1] + s * ab[1]];
                let off = [cop[0] - on[0], cop[1] - on[1]];
                shares.push((down[0], 1.0 - s, clamp_to_polygon([a[0] + off[0], a[1] + off[1]], &polys[0])));
                shares.push((down[1], s, clamp_to_polygon([b[0] + off[0], b[1] + off[1]], &polys[1])));
            } else {
                shares.push((down[0], 1.0, clamp_to_polygon(cop, &polys[0])));
            }
            // Yaw moment about the COM left after the forces at the foot COPs.
            let mut mz = moment.z;
            for (_, w, p) in &shares {
                let r = Vector3::new(p[0] - c.x, p[1] - c.y, self.ground_height - c.z);
                mz -= r.cross(&(f * *w)).z;
            }
            for (i, w, p) in shares {
                let fi = f * w;
                let spin = (mz * w).clamp(-g.spin_radius * fi.z, g.spin_radius * fi.z);
                let point = Point3::new(p[0], p[1], self.ground_height);
                let local = poses[h.feet[i].body].inverse() * point;
                let jac = k.frame_jacobian(h.feet[i].body, &local)?;
                let wrench = DVector::from_column_slice(&[fi.x, fi.y, fi.z, 0.0, 0.0, spin]);
                tau -= jac.transpose() * wrench;
                foot_cops[i] = Some(point);
            }
        }
        let torques = h
            .actuated
            .iter()
            .enumerate()
            .map(|(j, a)| {
                let mut t = tau[a.v_index] - g.joint_damping * v[a.v_index];
                if h.lumbar.contains(&j) {
                    t += -g.lumbar_kp * q[a.q_index] - g.lumbar_kd * v[a.v_index];
                }
                if let Some(i) = h.arms.iter().position(|arm| arm.pitch.actuated == j) {
                    let target = self.arm_targets.get(i).copied().unwrap_or(0.0);
                    t += -g.arm_kp * (q[a.q_index] - target) - g.arm_kd * v[a.v_index];
                }
                t
            })
            .collect();
        Ok(StanceCommand {
            torques,
            force: f,
            cop_wanted: Point3::new(wanted[0], wanted[1], self.ground_height),
            cop: Point3::new(cop[0], cop[1], self.ground_height),
            foot_cops,
        })
    }

    /// Applies a command to the world (saturated at the effort limits); returns the applied
    /// torques.
    pub fn apply(world: &mut World, h: &Humanoid, cmd: &StanceCommand) -> Result<Vec<f64>> {
        h.actuated.iter().zip(&cmd.torques).map(|(a, t)| Ok(world.apply_joint_torque_at(a.world_joint, *t)?)).collect()
    }
}

impl Humanoid {
    /// A foot's pad polygon on the ground (x, y) in the state `k`: the hull of its pad
    /// centres, shrunk about its centroid to `scale`.
    pub fn foot_polygon(&self, k: &Kinematics, foot: usize, scale: f64) -> Vec<[f64; 2]> {
        let pts: Vec<[f64; 2]> = self.pad_centers(k, foot).iter().map(|p| [p.x, p.y]).collect();
        let hl = hull(&pts);
        let c = centroid(&hl);
        hl.iter().map(|p| [c[0] + scale * (p[0] - c[0]), c[1] + scale * (p[1] - c[1])]).collect()
    }
}

/// One stance-only step: read the state, command torques for the feet in contact, step the
/// world. Returns the telemetry of the state the torques were computed at and the largest
/// commanded and applied torque ratios. Outside forces go on the world before the call.
pub fn control_step(world: &mut World, h: &Humanoid, ctl: &StanceController) -> Result<(BalanceTelemetry, f64, f64)> {
    let (q, v) = h.state(world)?;
    let k = h.dynamics.kinematics(&q, Some(&v))?;
    let tel = telemetry::measure(world, h, &k)?;
    let contact = if world.steps() == 0 { [true, true] } else { telemetry::feet_on_ground(world, h, &k) };
    let cmd = ctl.command(h, &k, contact)?;
    let applied = StanceController::apply(world, h, &cmd)?;
    world.step()?;
    let ratio = |t: &[f64]| h.actuated.iter().zip(t).map(|(a, t)| t.abs() / a.effort).fold(0.0, f64::max);
    Ok((tel, ratio(&cmd.torques), ratio(&applied)))
}
