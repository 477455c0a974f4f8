//! Push recovery telemetry (thesis Sec. 7.4, Eqs. 7.43–7.51) on the `sim_time` timeline.
//!
//! Entity layout (the humanoid's bodies and pads come from [`Recorder::log_snapshot`],
//! which draws collision shapes only — the feet of `humanoid3d` — so [`log_skeleton`] adds
//! the links as lines):
//! - `world/skeleton`: a line from each body's frame origin to its children's (to its
//!   centre of mass for a body without children);
//! - `world/balance/fpe`, `world/balance/capture_point`, `world/balance/com_ground`:
//!   points on the ground (the FPE is cleared while no single step stops the body);
//! - `world/balance/support`: the support polygon as a closed line strip;
//! - `world/steps/targets`, `world/steps/placed`: every chosen step target and placed foot;
//!   a walk ([`log_walk`]) adds `world/steps/next`, the swing's target as it is re-placed,
//!   `world/balance/cop`, and the `walk/…` series (speed, heading, each foot's force, the
//!   legs' pitch torques);
//! - `balance/<quantity>`: scalar series (projection error, instability, distances of the
//!   FPE and capture point outside the polygon, COM speed, `step_needed` and `balanced` as
//!   0/1); non-finite values (no polygon in flight) are skipped;
//! - `balance/decisions`: a text entry per step, at its decision and its touchdown time.

use super::{RecordError, Recorder};
use crate::sim::dim3::World;
use crate::stepping::{BalanceTelemetry, Humanoid, StepEvent};

const FPE_COLOUR: [u8; 3] = [230, 60, 40];
const CAPTURE_COLOUR: [u8; 3] = [40, 120, 230];
const TARGET_COLOUR: [u8; 3] = [240, 200, 0];
const PLACED_COLOUR: [u8; 3] = [30, 190, 90];
const COP_COLOUR: [u8; 3] = [200, 60, 200];

fn ground(p: [f64; 2]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, 0.0]
}

fn on_ground(v: &nalgebra::Vector3<f64>) -> [f32; 3] {
    ground([v.x, v.y])
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// The scalar series of one telemetry sample, by name under `balance/`.
pub fn balance_series(tel: &BalanceTelemetry) -> [(&'static str, f64); 7] {
    [
        ("projection_error", tel.projection_error),
        ("instability", tel.instability.unwrap_or(f64::NAN)),
        ("fpe_distance_m", tel.fpe_distance.unwrap_or(f64::NAN)),
        ("capture_distance_m", tel.capture_distance),
        ("com_speed_mps", tel.com_velocity.norm()),
        ("step_needed", flag(tel.step_needed)),
        ("balanced", flag(tel.balanced)),
    ]
}

/// Logs one telemetry sample at `tel.time`, with the step targets and placed feet of
/// `steps` (all steps so far, so the latest list is always complete).
pub fn log_balance(rec: &Recorder, tel: &BalanceTelemetry, steps: &[StepEvent]) -> Result<(), RecordError> {
    let s = &rec.stream;
    rec.set_time(tel.time);
    match tel.fpe {
        Some(f) => s.log("world/balance/fpe", &rerun::Points3D::new([on_ground(&f)]).with_radii([0.02]).with_colors([FPE_COLOUR]))?,
        None => s.log("world/balance/fpe", &rerun::Clear::flat())?,
    }
    s.log(
        "world/balance/capture_point",
        &rerun::Points3D::new([on_ground(&tel.capture_point)]).with_radii([0.02]).with_colors([CAPTURE_COLOUR]),
    )?;
    s.log("world/balance/com_ground", &rerun::Points3D::new([on_ground(&tel.com)]).with_radii([0.01]))?;
    if tel.support.is_empty() {
        s.log("world/balance/support", &rerun::Clear::flat())?;
    } else {
        let mut ring: Vec<[f32; 3]> = tel.support.iter().map(on_ground).collect();
        ring.push(ring[0]);
        s.log("world/balance/support", &rerun::LineStrips3D::new([ring]))?;
    }
    if !steps.is_empty() {
        let targets: Vec<[f32; 3]> = steps.iter().map(|e| ground(e.target)).collect();
        let placed: Vec<[f32; 3]> = steps.iter().map(|e| ground(e.placed)).collect();
        s.log("world/steps/targets", &rerun::Points3D::new(targets).with_radii([0.025]).with_colors([TARGET_COLOUR]))?;
        s.log("world/steps/placed", &rerun::Points3D::new(placed).with_radii([0.015]).with_colors([PLACED_COLOUR]))?;
    }
    for (name, value) in balance_series(tel) {
        if value.is_finite() {
            rec.scalar(&format!("balance/{name}"), value)?;
        }
    }
    Ok(())
}

/// Logs a step's decision and touchdown as text entries at their own times.
pub fn log_step_event(rec: &Recorder, e: &StepEvent) -> Result<(), RecordError> {
    let s = &rec.stream;
    rec.set_time(e.decided_at);
    s.log("balance/decisions", &rerun::TextLog::new(format!("step {:?} foot toward ({:.3}, {:.3}) m", e.foot, e.target[0], e.target[1])))?;
    rec.set_time(e.touchdown_at);
    let fpe = e.fpe_at_contact.map_or("none".to_string(), |f| format!("({:.3}, {:.3})", f[0], f[1]));
    s.log(
        "balance/decisions",
        &rerun::TextLog::new(format!(
            "touchdown {:?} at ({:.3}, {:.3}) m, target ({:.3}, {:.3}); FPE {fpe}, capture point ({:.3}, {:.3})",
            e.foot, e.placed[0], e.placed[1], e.target[0], e.target[1], e.capture_at_contact[0], e.capture_at_contact[1]
        )),
    )?;
    Ok(())
}

/// Logs the humanoid's links as line segments at the world's time.
pub fn log_skeleton(rec: &Recorder, world: &World, h: &Humanoid) -> Result<(), RecordError> {
    let poses = (0..h.model.bodies.len()).map(|i| world.robot_body_pose(h.robot, i)).collect::<Result<Vec<_>, _>>();
    let Ok(poses) = poses else { return Ok(()) };
    super::log_skeleton_lines(rec, world.time(), &h.model, |i| Some(poses[i]))
}

/// Logs one step of a 3D walk at the world's time, every point on the ground under it: the
/// capture point, the 3DFPE (`world/balance/fpe`, cleared while no single step stops the
/// body), the COP commanded, the COM, the swing's target as it is re-placed
/// (`world/steps/next`, cleared outside a swing), every footstep's target and placed pads
/// (`world/steps/…`), and the series `walk/grf/{left,right}_n` (each foot's vertical
/// force), `walk/torque/<joint>` (the legs' hip, knee and ankle pitch torques commanded, and the
/// swinging arms' shoulders'),
/// `walk/speed_mps` (COM speed along the heading),
/// `walk/commanded_speed_mps`, `walk/gait_speed_mps`, `walk/heading_deg` and
/// `walk/commanded_heading_deg` (the heading the walker steers to).
pub fn log_walk(rec: &Recorder, world: &World, h: &Humanoid, w: &crate::stepping::walk::Walker3d) -> Result<(), RecordError> {
    let s = &rec.stream;
    rec.set_time(world.time());
    let t = &w.telemetry;
    let on = |p: [f64; 2]| [p[0] as f32, p[1] as f32, world.ground_height(p[0], p[1]).unwrap_or(0.0) as f32];
    s.log("world/balance/capture_point", &rerun::Points3D::new([on(t.capture_point)]).with_radii([0.02]).with_colors([CAPTURE_COLOUR]))?;
    match crate::stepping::telemetry::fpe_now(world, h) {
        Some(f) => s.log("world/balance/fpe", &rerun::Points3D::new([on([f.x, f.y])]).with_radii([0.02]).with_colors([FPE_COLOUR]))?,
        None => s.log("world/balance/fpe", &rerun::Clear::flat())?,
    }
    s.log("world/balance/cop", &rerun::Points3D::new([on(t.cop)]).with_radii([0.015]).with_colors([COP_COLOUR]))?;
    s.log("world/balance/com_ground", &rerun::Points3D::new([on([t.com[0], t.com[1]])]).with_radii([0.01]))?;
    match w.next_footstep() {
        Some((_, target)) => {
            s.log("world/steps/next", &rerun::Points3D::new([on(target)]).with_radii([0.03]).with_colors([TARGET_COLOUR]))?
        }
        None => s.log("world/steps/next", &rerun::Clear::flat())?,
    }
    if !w.footsteps.is_empty() {
        let targets: Vec<[f32; 3]> = w.footsteps.iter().map(|e| on(e.target)).collect();
        let placed: Vec<[f32; 3]> = w.footsteps.iter().map(|e| on(e.placed)).collect();
        s.log("world/steps/targets", &rerun::Points3D::new(targets).with_radii([0.025]).with_colors([TARGET_COLOUR]))?;
        s.log("world/steps/placed", &rerun::Points3D::new(placed).with_radii([0.015]).with_colors([PLACED_COLOUR]))?;
    }
    for foot in 0..2 {
        rec.scalar(["walk/grf/left_n", "walk/grf/right_n"][foot], h.foot_load(world, foot))?;
    }
    // The sagittal joints of the legs, what carries the body forward, and the swinging arms'.
    for (j, (a, tau)) in h.actuated.iter().zip(&w.last_torques).enumerate() {
        let arm = h.arms.iter().any(|arm| arm.swings && arm.pitch.actuated == j);
        if arm || ["hip_pitch", "knee", "ankle_pitch"].iter().any(|k| a.name.starts_with(k)) {
            rec.scalar(&format!("walk/torque/{}", a.name), *tau)?;
        }
    }
    let (sn, cs) = w.heading().sin_cos();
    rec.scalar("walk/speed_mps", t.com_velocity[0] * cs + t.com_velocity[1] * sn)?;
    rec.scalar("walk/commanded_speed_mps", w.commanded().speed)?;
    // The speed the gait follows on its way to the command (`WalkParams::acceleration`).
    rec.scalar("walk/gait_speed_mps", w.walking_command().speed)?;
    rec.scalar("walk/heading_deg", w.measured_heading().to_degrees())?;
    rec.scalar("walk/commanded_heading_deg", w.heading().to_degrees())?;
    Ok(())
}
