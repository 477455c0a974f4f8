//! Input–output feedback linearisation of the torso (thesis Eqs. 5.44–5.70).
//!
//! # The control model
//! The thesis builds three small control models by hand (Fig. 5.8): stance
//! (4 dof), swing (3 dof) and double stance (9 coordinates, hip constraints).
//! Here the control model is the whole 11-dof tree of [`Dynamics`] with
//! acceleration-level constraints, which contains each of them exactly:
//!
//! - a **stance foot** either rolls or is flat. Rolling (one pad loaded): a
//!   rigid link (midfoot locked, `q̈_mid = 0`) pinned at its measured centre
//!   of pressure (Fig. 5.8E): the foot material point under the COP has zero
//!   acceleration, `J_p q̈ + J̇_p v = 0` (x and z), re-placed at the measured
//!   COP every control step, which is the prismatic COP joint of Fig. 5.8E.
//!   Flat (both pads loaded): pinned at the bottoms of both pads with the
//!   midfoot free, so the COP is free and the arch spring is modelled.
//! - a **swing leg** follows joint accelerations from the computed-torque law
//!   (Eqs. 5.76–5.77). Solving the swing leg together with the stance leg is
//!   Eq. 5.52 with the swing leg's hip reaction `(F_SW, τ_SW)` eliminated
//!   exactly instead of being fed in from a separate swing model.
//! - the **torso** (the HAT body: its COM and its angle) gets the commanded
//!   accelerations of Eqs. 5.44–5.46 with the PD terms of Eqs. 5.47–5.49.
//!
//! With `x = [q̈; τ; λ]` (11 accelerations, 6 joint torques, 3 constraint
//! multipliers per stance foot) the equations are
//! `M q̈ + C = Sᵀ τ + Jcᵀ λ + τ_passive` (Eq. 5.50/5.68), the constraints,
//! the torso task (Eq. 5.51) and the swing task: square in single stance
//! (20 × 20). In **double stance** there are three unknowns too many, as in
//! the thesis; the three extra rows are the load-sharing heuristics
//! (Eqs. 5.65–5.67): the force and torque each leg applies to the torso at the
//! hip are in proportion to the vertical load `fy_i` under its foot (the
//! `load` of [`LegTask::Stance`]; the runner passes planned loads),
//! `fy_2 F_1 − fy_1 F_2 = 0` (x and z) and `fy_2 τ_1 − fy_1 τ_2 = 0`. (Eq. 5.65
//! as printed carries a `+` sign, which with positive loads would make the two
//! horizontal hip forces opposite; we read it as the same proportional split
//! as Eqs. 5.66–5.67.) The hip force of leg i on the torso is obtained from the
//! leg's own Newton equation, `F_i = G_i + m_leg g − Σ_b m_b a_b`, with `G_i`
//! the pin force, so Eq. 5.69's multipliers are never formed. Because a foot
//! with zero load carries nothing, the heuristic hands load over continuously.

use nalgebra::{DMatrix, DVector, Point3, Vector3};

use super::{ControlError, Gains, Result};
use crate::dynamics::{Dynamics, Kinematics};
use crate::model::Model;

/// Joint names of the two legs of `sagittal11` (left = leg 0, right = leg 1).
pub const LEG_JOINTS: [[&str; 4]; 2] = [["hip_l", "knee_l", "ankle_l", "midfoot_l"], ["hip_r", "knee_r", "ankle_r", "midfoot_r"]];

/// Where one leg lives in the model.
#[derive(Clone, Debug)]
pub struct LegMap {
    /// `v` indices of hip, knee, ankle, midfoot.
    pub v: [usize; 4],
    /// `q` indices of hip, knee, ankle, midfoot.
    pub q: [usize; 4],
    /// Bodies of the leg (thigh, shank, hindfoot, forefoot).
    pub bodies: [usize; 4],
    /// Local COM and mass of each leg body.
    pub coms: [(Point3<f64>, f64); 4],
    pub mass: f64,
    /// Hindfoot body (the stance pin is a point fixed in it).
    pub hindfoot: usize,
    pub forefoot: usize,
    /// `(centre, radius)` of the heel pad (hindfoot frame) and of the
    /// forefoot pad (forefoot frame).
    pub heel_pad: (Point3<f64>, f64),
    pub fore_pad: (Point3<f64>, f64),
}

impl LegMap {
    /// The two foot points a flat foot is pinned at: the material points at
    /// the bottom of its heel and forefoot pads, as `(body, local point)`.
    pub fn flat_pins(&self, k: &Kinematics) -> Result<[(usize, Point3<f64>); 2]> {
        let mut out = [(0, Point3::origin()); 2];
        for (i, (body, (c, r))) in [(self.hindfoot, self.heel_pad), (self.forefoot, self.fore_pad)].into_iter().enumerate() {
            let pose = k.body_pose(body)?;
            let bottom = pose * c - Vector3::z() * r;
            out[i] = (body, pose.inverse() * bottom);
        }
        Ok(out)
    }
}

/// Indices of the sagittal11 model in the dynamics layout.
#[derive(Clone, Debug)]
pub struct ModelMap {
    pub nv: usize,
    pub hat: usize,
    pub hat_com: Point3<f64>,
    pub hat_mass: f64,
    pub legs: [LegMap; 2],
    /// Names of the six actuated joints, in the order of [`Solution::tau`].
    pub actuated: [String; 6],
}

impl ModelMap {
    pub fn new(model: &Model, d: &Dynamics) -> Result<Self> {
        let hat = d.body_index("hat")?;
        let leg = |k: usize| -> Result<LegMap> {
            let mut v = [0; 4];
            let mut q = [0; 4];
            let mut bodies = [0; 4];
            for (i, name) in LEG_JOINTS[k].iter().enumerate() {
                let s = d.joint_slot(name)?;
                if s.nv != 1 {
                    return Err(ControlError::Model(format!("joint '{name}' is not one-dof")));
                }
                v[i] = s.v_offset;
                q[i] = s.q_offset;
                bodies[i] = s.body;
            }
            let coms = bodies.map(|b| (model.bodies[b].inertia.com, model.bodies[b].inertia.mass));
            let pad = |b: usize| -> Result<(Point3<f64>, f64)> {
                let p = model.bodies[b]
                    .pads
                    .first()
                    .ok_or_else(|| ControlError::Model(format!("body '{}' has no pad", model.bodies[b].name)))?;
                Ok((p.center, p.radius))
            };
            Ok(LegMap {
                v,
                q,
                bodies,
                coms,
                mass: coms.iter().map(|c| c.1).sum(),
                hindfoot: bodies[2],
                forefoot: bodies[3],
                heel_pad: pad(bodies[2])?,
                fore_pad: pad(bodies[3])?,
            })
        };
        Ok(ModelMap {
            nv: d.nv(),
            hat,
            hat_com: model.bodies[hat].inertia.com,
            hat_mass: model.bodies[hat].inertia.mass,
            legs: [leg(0)?, leg(1)?],
            actuated: [0, 1].map(|k| [0, 1, 2].map(|j| LEG_JOINTS[k][j].to_string())).concat().try_into().expect("six"),
        })
    }
}

/// The torso state `(x, z, θ)` and rates: HAT COM and HAT angle θ, counter-
/// clockwise in the (x, z) plane, zero upright (the ASLIP angle of Eq. 5.10
/// minus π/2).
pub fn torso_state(d: &Dynamics, map: &ModelMap, q: &DVector<f64>, v: &DVector<f64>) -> Result<([f64; 3], [f64; 3])> {
    torso_state_of(&d.kinematics(q, Some(v))?, map)
}

/// [`torso_state`] from a kinematic pass already made at the state.
pub fn torso_state_of(k: &Kinematics, map: &ModelMap) -> Result<([f64; 3], [f64; 3])> {
    let pose = k.body_pose(map.hat)?;
    let p = pose * map.hat_com;
    let fv = k.frame_velocity(map.hat, &map.hat_com)?;
    // A rotation about −y by θ is counter-clockwise in (x, z).
    let theta = -pose.rotation.scaled_axis().y;
    Ok(([p.x, p.z, theta], [fv[0], fv[2], -fv[4]]))
}

/// What a leg does in the control model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LegTask {
    /// Foot pinned at `cop` (world x, z); `load` (N, the measured vertical
    /// load, possibly scaled down to unload the leg) weights the double-stance
    /// sharing.
    ///
    /// With `flat` (both pads loaded), `cop` is not used: the foot is pinned
    /// at the bottoms of both its pads, heel on the hindfoot and forefoot on
    /// the forefoot, with the midfoot free (its spring–damper acting), so the
    /// ground moment and hence the COP are free and the arch's compliance is
    /// in the model. Without it the foot is rigid (midfoot locked) and turns
    /// freely about the pin at `cop` (Fig. 5.8E, heel or toe rocker).
    Stance { cop: [f64; 2], load: f64, flat: bool },
    /// Hip, knee and ankle follow these joint accelerations (computed torque).
    Swing { qdd: [f64; 3] },
    /// A rigid foot pinned at `cop` like a rolling `Stance` foot, but turning
    /// with the prescribed angular acceleration `foot_acc` (rad/s², counter-
    /// clockwise) instead of freely: the heel rocker lowered under control.
    /// Only in double stance, where the foot row replaces the hip-torque (or
    /// ground-moment) sharing row (Eq. 5.67); a free, nearly massless foot on
    /// one pin makes the control model ill-conditioned.
    Rolling { cop: [f64; 2], load: f64, foot_acc: f64 },
}

/// `(cop, load, flat, foot_acc)` of a leg on the ground.
fn on_ground(t: &LegTask) -> Option<([f64; 2], f64, bool, Option<f64>)> {
    match *t {
        LegTask::Stance { cop, load, flat } => Some((cop, load, flat, None)),
        LegTask::Rolling { cop, load, foot_acc } => Some((cop, load, false, Some(foot_acc))),
        LegTask::Swing { .. } => None,
    }
}

/// The commanded torso motion: the reference COM with its velocity and
/// acceleration (the SLIP, Eqs. 5.44–5.45) and the torso angle set point θ₀.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorsoTarget {
    pub com: [f64; 2],
    pub com_vel: [f64; 2],
    pub com_acc: [f64; 2],
    pub theta0: f64,
}

/// Eqs. 5.44–5.49: the commanded torso accelerations `(ẍ_M, ÿ_M, θ̈_M)`.
pub fn commanded_torso_acceleration(g: &Gains, target: &TorsoTarget, pos: &[f64; 3], vel: &[f64; 3]) -> [f64; 3] {
    let nu_x = -g.kx * (pos[0] - target.com[0]) - g.dx * (vel[0] - target.com_vel[0]);
    let nu_y = -g.ky * (pos[1] - target.com[1]) - g.dy * (vel[1] - target.com_vel[1]);
    let nu_t = -g.ktheta * (pos[2] - target.theta0) - g.dtheta * vel[2];
    [target.com_acc[0] + nu_x, target.com_acc[1] + nu_y, nu_t]
}

/// How double stance divides the torso load between the legs (three rows).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Sharing {
    /// Eqs. 5.65–5.67: hip forces and hip torques in proportion to the loads.
    HipWrench,
    /// Ground (pin) forces and hip torques in proportion to the loads: a leg
    /// whose weight goes to zero has no ground force, i.e. it is ready to
    /// swing (used for push-off, where Eqs. 5.65–5.67 would still leave the
    /// leg's own weight on its foot).
    GroundForce,
    /// Ground forces in proportion to the loads as in [`Sharing::GroundForce`],
    /// and the ground moments about each foot's centre (the middle of its two
    /// pad bottoms) too, in place of the hip torques: `w₁ M₀ − w₀ M₁ = 0`, so
    /// both feet have their centre of pressure the same distance from their
    /// centre. Eq. 5.67 says nothing about where each foot's COP goes, so with
    /// the COM between the feet one foot could be driven onto its toe or heel
    /// although a solution with both COPs inside the feet exists; and a foot
    /// whose load share goes to zero keeps no ground couple.
    GroundWrench,
    /// As [`Sharing::GroundWrench`], but each foot's ground force leans like a SLIP leg
    /// instead of parallel to the other's: the vertical forces in proportion to the
    /// loads, and each horizontal force `slope_k` times its vertical force plus a share,
    /// in proportion to the loads, of what the net force needs beyond that:
    /// `w₁ (λ₀ₓ − s₀ λ₀z) − w₀ (λ₁ₓ − s₁ λ₁z) = 0`. With the SLIP legs' slopes (foot point
    /// to mass, horizontal over vertical), a torso that follows the SLIP gets the SLIP's
    /// own leg forces, each pointing at the mass and so passing near its hip. Parallel
    /// forces put the trailing foot's force far behind its hip and knee: the legs then
    /// hold opposite hip torques of about that force times the distance (see
    /// `control::walk`, "Double-stance forces").
    SlipLegs { slope: [f64; 2] },
}

/// Solution of the control model at one instant.
#[derive(Clone, Debug)]
pub struct Solution {
    /// `[hip, knee, ankle]` torque of each leg (N m), joint convention of the URDF.
    pub tau: [[f64; 3]; 2],
    /// Joint accelerations of the control model.
    pub qdd: DVector<f64>,
    /// The torso accelerations that were commanded.
    pub torso_acc: [f64; 3],
    /// Pin force (x, z) under each stance foot.
    pub ground: [Option<[f64; 2]>; 2],
    /// Force (x, z) each leg applies to the torso at the hip.
    pub hip_force: [[f64; 2]; 2],
    /// Centre of pressure (world x) of the pin forces under each stance foot:
    /// where on the ground (z = 0) their resultant has no moment.
    pub cop: [Option<f64>; 2],
}

/// The measured velocity made consistent with the control model's stance
/// constraints: `v_c = v − M⁻¹Jcᵀ (Jc M⁻¹ Jcᵀ)⁻¹ Jc v`, the velocity with
/// `Jc v_c = 0` nearest to `v` in kinetic energy (the velocity projection of
/// an inelastic constraint impulse). The real feet rock on their compliant
/// pads at a few hundred hertz; without this the control model would read that
/// motion as motion of pinned points and feed it back through `J̇v`.
pub fn project_velocity(d: &Dynamics, map: &ModelMap, q: &DVector<f64>, v: &DVector<f64>, legs: &[LegTask; 2]) -> Result<DVector<f64>> {
    let kin = d.kinematics(q, None)?;
    project_velocity_of(&kin, &kin.mass_matrix(), map, v, legs)
}

/// [`project_velocity`] from a kinematic pass at `q` (any velocity: only its poses are
/// read) and the mass matrix there.
pub fn project_velocity_of(
    kin: &Kinematics,
    mass: &DMatrix<f64>,
    map: &ModelMap,
    v: &DVector<f64>,
    legs: &[LegTask; 2],
) -> Result<DVector<f64>> {
    let nv = map.nv;
    let mut rows: Vec<DVector<f64>> = Vec::new();
    for k in 0..2 {
        let Some((cop, _, flat, _)) = on_ground(&legs[k]) else { continue };
        let leg = &map.legs[k];
        let points = if flat {
            leg.flat_pins(kin)?.to_vec()
        } else {
            vec![(leg.hindfoot, local_point(kin, leg.hindfoot, &Point3::new(cop[0], 0.0, cop[1]))?)]
        };
        for (body, lp) in &points {
            let j = kin.point_jacobian(*body, lp)?;
            rows.push(j.row(0).transpose());
            rows.push(j.row(2).transpose());
        }
        if !flat {
            let mut e = DVector::zeros(nv);
            e[leg.v[3]] = 1.0;
            rows.push(e);
        }
    }
    if rows.is_empty() {
        return Ok(v.clone());
    }
    let jc = DMatrix::from_fn(rows.len(), nv, |r, c| rows[r][c]);
    let chol = mass.clone().cholesky().ok_or_else(|| ControlError::Singular("mass matrix".into()))?;
    let minv_jt = chol.solve(&jc.transpose());
    let a = &jc * &minv_jt;
    let lam = a.lu().solve(&(&jc * v)).ok_or_else(|| ControlError::Singular("constraint projection".into()))?;
    Ok(v - minv_jt * lam)
}

/// Contact-mode damping torques `−D (v − v_c)` on each leg's hip, knee and ankle
/// (`[hip, knee, ankle]` per leg, like [`Solution::tau`]): `v` measured, `v_c` projected
/// onto the stance constraints ([`project_velocity`]). The difference is the feet's motion
/// on their compliant pads that the pinned control model leaves out, so the damping acts
/// on that motion alone and vanishes where the model is exact.
pub fn contact_mode_damping(map: &ModelMap, v: &DVector<f64>, vc: &DVector<f64>, damping: [f64; 3]) -> [[f64; 3]; 2] {
    [0, 1].map(|k| {
        [0, 1, 2].map(|j| {
            let i = map.legs[k].v[j];
            -damping[j] * (v[i] - vc[i])
        })
    })
}

/// The local point of `body` at world point `p` (for the pin).
fn local_point(k: &Kinematics, body: usize, p: &Point3<f64>) -> Result<Point3<f64>> {
    Ok(k.body_pose(body)?.inverse() * p)
}

/// Solves the control model for the six joint torques that give the torso the
/// commanded accelerations `torso_acc` (world x, z of the HAT COM and θ̈).
pub fn solve(
    d: &Dynamics,
    map: &ModelMap,
    q: &DVector<f64>,
    v: &DVector<f64>,
    torso_acc: [f64; 3],
    legs: &[LegTask; 2],
    sharing: Sharing,
) -> Result<Solution> {
    let kin = d.kinematics(q, Some(v))?;
    let m = kin.mass_matrix();
    solve_with_mass(&kin, &m, map, torso_acc, legs, sharing)
}

/// [`solve`] from a kinematic pass at `(q, v)` and the mass matrix at `q` (which a
/// controller may already have from [`project_velocity_of`]).
pub fn solve_with_mass(
    kin: &Kinematics,
    m: &DMatrix<f64>,
    map: &ModelMap,
    torso_acc: [f64; 3],
    legs: &[LegTask; 2],
    sharing: Sharing,
) -> Result<Solution> {
    let d = kin.dynamics();
    let nv = map.nv;
    let stance: Vec<usize> = (0..2).filter(|&k| on_ground(&legs[k]).is_some()).collect();
    let rolling: Vec<(usize, f64)> = (0..2).filter_map(|k| on_ground(&legs[k]).and_then(|g| g.3).map(|a| (k, a))).collect();
    if !rolling.is_empty() && (stance.len() != 2 || rolling.len() != 1) {
        return Err(ControlError::Singular("a rolling foot needs double stance with the other foot on the ground".into()));
    }
    if stance.is_empty() {
        return Err(ControlError::Singular("no stance leg: the torso cannot be controlled in flight".into()));
    }
    let ncs: Vec<usize> = stance
        .iter()
        .map(|&k| match on_ground(&legs[k]) {
            Some((_, _, flat, _)) => 3 + flat as usize,
            None => 0,
        })
        .collect();
    let nc: usize = ncs.iter().sum();
    let nx = nv + 6 + nc;
    let mut a = DMatrix::<f64>::zeros(nx, nx);
    let mut b = DVector::<f64>::zeros(nx);
    let h = kin.bias_forces()?;
    let passive = kin.passive_forces()?;
    // Dynamics rows: M q̈ − Sᵀ τ − Jcᵀ λ = τ_passive − C.
    a.view_mut((0, 0), (nv, nv)).copy_from(m);
    for k in 0..2 {
        for j in 0..3 {
            a[(map.legs[k].v[j], nv + 3 * k + j)] = -1.0;
        }
    }
    b.rows_mut(0, nv).copy_from(&(passive - h));
    let mut row = nv;
    let mut pins = Vec::new();
    // World pin points and foot centre (x) of each stance foot.
    let mut pin_points: [(Vec<Point3<f64>>, f64); 2] = [(Vec::new(), 0.0), (Vec::new(), 0.0)];
    let mut col = nv + 6;
    for (c, &k) in stance.iter().enumerate() {
        let Some((cop, _, flat, _)) = on_ground(&legs[k]) else { unreachable!() };
        let leg = &map.legs[k];
        let flat_pins = leg.flat_pins(kin)?;
        let points = if flat {
            flat_pins.to_vec()
        } else {
            vec![(leg.hindfoot, local_point(kin, leg.hindfoot, &Point3::new(cop[0], 0.0, cop[1]))?)]
        };
        pins.push((k, col, points.len()));
        let world: Vec<Point3<f64>> =
            points.iter().map(|(b, lp)| kin.body_pose(*b).map(|pose| pose * lp)).collect::<std::result::Result<_, _>>()?;
        let centre =
            flat_pins.iter().map(|(b, lp)| kin.body_pose(*b).map(|pose| (pose * lp).x)).sum::<std::result::Result<f64, _>>()? / 2.0;
        pin_points[k] = (world, centre);
        // Pin rows (x, z) of each point.
        for (body, lp) in &points {
            let jf = kin.point_jacobian(*body, lp)?;
            let jdv = kin.point_jacobian_dot_times_v(*body, lp)?;
            for axis in [0usize, 2] {
                for i in 0..nv {
                    a[(i, col)] -= jf[(axis, i)];
                    a[(row, i)] = jf[(axis, i)];
                }
                b[row] = -jdv[axis];
                row += 1;
                col += 1;
            }
        }
        let _ = c;
        if !flat {
            // Rigid foot: the midfoot is locked in the control model.
            a[(leg.v[3], col)] -= 1.0;
            a[(row, leg.v[3])] = 1.0;
            b[row] = 0.0;
            row += 1;
            col += 1;
        }
    }
    // Torso task rows (Eq. 5.51).
    let jt = kin.frame_jacobian(map.hat, &map.hat_com)?;
    let jtdv = kin.frame_jacobian_dot_times_v(map.hat, &map.hat_com)?;
    for (r, sign, target) in [(0usize, 1.0, torso_acc[0]), (2, 1.0, torso_acc[1]), (4, -1.0, torso_acc[2])] {
        for i in 0..nv {
            a[(row, i)] = sign * jt[(r, i)];
        }
        b[row] = target - sign * jtdv[r];
        row += 1;
    }
    // Swing rows (Eqs. 5.76–5.77 give q̈*).
    for k in 0..2 {
        if let LegTask::Swing { qdd } = legs[k] {
            for j in 0..3 {
                a[(row, map.legs[k].v[j])] = 1.0;
                b[row] = qdd[j];
                row += 1;
            }
        }
    }
    // Leg masses' accelerations, for the hip forces: Σ m_b a_b = A_k q̈ + c_k.
    let g = d.gravity();
    let mut leg_acc = Vec::with_capacity(2);
    for k in 0..2 {
        let leg = &map.legs[k];
        let mut ak = DMatrix::<f64>::zeros(3, nv);
        let mut ck = Vector3::zeros();
        for (body, (com, mass)) in leg.bodies.iter().zip(leg.coms.iter()) {
            ak += kin.point_jacobian(*body, com)? * *mass;
            ck += kin.point_jacobian_dot_times_v(*body, com)? * *mass;
        }
        leg_acc.push((ak, ck));
    }
    // Double stance: load sharing (Eqs. 5.65–5.67).
    if stance.len() == 2 {
        let load = |k: usize| on_ground(&legs[k]).map(|g| g.1.max(0.0)).unwrap_or(0.0);
        let total = load(0) + load(1);
        let (w0, w1) = if total > 1e-9 { (load(0) / total, load(1) / total) } else { (0.5, 0.5) };
        // HipWrench: F_k = λ_k + m_k g − (A_k q̈ + c_k);  w1 F_0 − w0 F_1 = 0.
        // GroundForce: w1 λ_0 − w0 λ_1 = 0.
        for (r, axis) in [0usize, 2].into_iter().enumerate() {
            for (k, w) in [(0usize, w1), (1, -w0)] {
                let (ak, ck) = &leg_acc[k];
                let &(_, col, n) = pins.iter().find(|p| p.0 == k).expect("stance");
                for p in 0..n {
                    a[(row, col + 2 * p + r)] += w;
                    if let (Sharing::SlipLegs { slope }, 0) = (sharing, r) {
                        a[(row, col + 2 * p + 1)] -= w * slope[k];
                    }
                }
                if sharing == Sharing::HipWrench {
                    for i in 0..nv {
                        a[(row, i)] -= w * ak[(axis, i)];
                    }
                    b[row] -= w * (map.legs[k].mass * g[axis] - ck[axis]);
                }
            }
            row += 1;
        }
        if let Some(&(k, foot_acc)) = rolling.first() {
            // The rolling foot's angular acceleration (θ̈ = −α_y).
            let hf = map.legs[k].hindfoot;
            let jf = kin.frame_jacobian(hf, &Point3::origin())?;
            let jfdv = kin.frame_jacobian_dot_times_v(hf, &Point3::origin())?;
            for i in 0..nv {
                a[(row, i)] = -jf[(4, i)];
            }
            b[row] = foot_acc + jfdv[4];
        } else if matches!(sharing, Sharing::GroundWrench | Sharing::SlipLegs { .. }) {
            // Ground moments about the foot centres: M_k = Σ (x_p − c_k) λ_z − z_p λ_x.
            for (k, w) in [(0usize, w1), (1, -w0)] {
                let &(_, col, _) = pins.iter().find(|p| p.0 == k).expect("stance");
                let (points, c) = &pin_points[k];
                for (p, x) in points.iter().enumerate() {
                    a[(row, col + 2 * p)] -= w * x.z;
                    a[(row, col + 2 * p + 1)] += w * (x.x - c);
                }
            }
        } else {
            // Hip torques (on the torso the reaction −τ_hip; the ratio is the same).
            a[(row, nv)] = w1;
            a[(row, nv + 3)] = -w0;
        }
        row += 1;
    }
    debug_assert_eq!(row, nx);
    let x = a.lu().solve(&b).ok_or_else(|| ControlError::Singular("control model matrix".into()))?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::Singular("non-finite control solution".into()));
    }
    let qdd = x.rows(0, nv).into_owned();
    let tau = [[x[nv], x[nv + 1], x[nv + 2]], [x[nv + 3], x[nv + 4], x[nv + 5]]];
    let mut ground = [None, None];
    let mut hip_force = [[0.0; 2]; 2];
    for k in 0..2 {
        let (ak, ck) = &leg_acc[k];
        let acc = ak * &qdd + ck;
        let lam = pins.iter().find(|p| p.0 == k).map(|&(_, c, n)| {
            let (mut fx, mut fz) = (0.0, 0.0);
            for p in 0..n {
                fx += x[c + 2 * p];
                fz += x[c + 2 * p + 1];
            }
            [fx, fz]
        });
        ground[k] = lam;
        let l = lam.unwrap_or([0.0, 0.0]);
        hip_force[k] = [l[0] + map.legs[k].mass * g[0] - acc[0], l[1] + map.legs[k].mass * g[2] - acc[2]];
    }
    let mut cop = [None, None];
    for &(k, c, n) in &pins {
        let (points, _) = &pin_points[k];
        let (mut m, mut fz) = (0.0, 0.0);
        for p in 0..n {
            m += points[p].x * x[c + 2 * p + 1] - points[p].z * x[c + 2 * p];
            fz += x[c + 2 * p + 1];
        }
        cop[k] = (fz.abs() > 1e-9).then(|| m / fz);
    }
    Ok(Solution { tau, qdd, torso_acc, ground, hip_force, cop })
}
