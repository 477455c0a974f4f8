//! Balance telemetry of a humanoid in a world: the whole-body equivalent pendulum
//! (App. C.2, Eqs. C.32–C.36) from `Dynamics::segment_states`, its 3DFPE and capture point
//! (Eqs. 7.43–7.51), the support polygon of the pads in contact and the Sec. 8.2
//! instability measure.

use nalgebra::Vector3;

use super::{Humanoid, Result};
use crate::balance::{self, FpeOptions, GroundPlane, Segment, SupportPolygon};
use crate::dynamics::Kinematics;
use crate::sim::GRAVITY;
use crate::sim::dim3::World;

/// A pad counts as in contact above this normal force (N).
pub const CONTACT_FORCE: f64 = 1.0;
/// A foot counts as in contact above this total normal force (N).
pub const FOOT_CONTACT_FORCE: f64 = 20.0;

/// Balance telemetry of one instant.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BalanceTelemetry {
    pub time: f64,
    pub com: Vector3<f64>,
    pub com_velocity: Vector3<f64>,
    /// 3DFPE on the ground (Eq. 7.49), `None` when no single step stops the body.
    pub fpe: Option<Vector3<f64>>,
    /// Capture point (Eq. 7.50).
    pub capture_point: Vector3<f64>,
    /// Projection error ε of Eq. 7.44.
    pub projection_error: f64,
    /// Step direction û (Eq. 7.43).
    pub step_direction: Vector3<f64>,
    /// Support polygon (counter-clockwise, on the ground): the hull of the pad centres of
    /// every foot on the ground (see [`feet_on_ground`]), the region the stance controller can move the COP over.
    /// Empty in flight.
    pub support: Vec<Vector3<f64>>,
    /// Signed distances polygon → FPE and → capture point (positive outside) (m).
    pub fpe_distance: Option<f64>,
    pub capture_distance: f64,
    /// Sec. 8.2: distance outside the polygon of the FPE over the leg length (0 inside).
    pub instability: Option<f64>,
    /// Both FPE and capture point inside the polygon.
    pub balanced: bool,
    /// Both outside (or no FPE and the capture point outside): the stepping condition.
    pub step_needed: bool,
    /// Feet (left, right) carrying more than [`FOOT_CONTACT_FORCE`].
    pub feet_in_contact: [bool; 2],
}

/// Equivalent single body of the humanoid in the state `k` (massless bodies skipped).
pub fn equivalent_pendulum(k: &Kinematics) -> Result<balance::EquivalentPendulum> {
    let segs: Vec<Segment> = k
        .segment_states()
        .into_iter()
        .filter(|s| s.mass > 0.0)
        .map(|s| Segment {
            mass: s.mass,
            com: s.com.coords,
            inertia: s.inertia,
            velocity: s.velocity,
            angular_velocity: s.angular_velocity,
        })
        .collect();
    Ok(balance::equivalent_pendulum(&segs)?)
}

/// The 3DFPE (Eq. 7.49) of `h` as it moves now, on the ground; `None` while no single step
/// stops the body, or when the state cannot be read. A walk places its feet by the capture
/// point; this is for its telemetry and recording.
pub fn fpe_now(world: &World, h: &Humanoid) -> Option<Vector3<f64>> {
    let (q, v) = h.state(world).ok()?;
    let k = h.dynamics.kinematics(&q, Some(&v)).ok()?;
    estimate(&k).ok()?.1.fpe
}

/// The equivalent pendulum of the state `k` and its 3DFPE and capture point over flat ground.
fn estimate(k: &Kinematics) -> Result<(balance::EquivalentPendulum, balance::Fpe3d)> {
    let body = equivalent_pendulum(k)?;
    let est = balance::fpe_3d(&body.body_state(), &GroundPlane::z_up(), GRAVITY, &FpeOptions::default())?;
    Ok((body, est))
}

/// Telemetry in the state `k` (of `h.dynamics`, with velocities) with the pad forces of
/// the world's last step.
pub fn measure(world: &World, h: &Humanoid, k: &Kinematics) -> Result<BalanceTelemetry> {
    let ground = GroundPlane::z_up();
    let (body, est) = estimate(k)?;
    let feet_in_contact = feet_in_contact(world, h);
    let on_ground = feet_on_ground(world, h, k);
    let mut contacts = Vec::new();
    for (i, down) in on_ground.iter().enumerate() {
        if *down {
            contacts.extend(h.pad_centers(k, i).iter().map(|p| Vector3::new(p.x, p.y, 0.0)));
        }
    }
    let base = BalanceTelemetry {
        time: world.time(),
        com: body.com,
        com_velocity: body.com_velocity,
        fpe: est.fpe,
        capture_point: est.capture_point,
        projection_error: est.projection_error,
        step_direction: est.u,
        support: Vec::new(),
        fpe_distance: None,
        capture_distance: f64::INFINITY,
        instability: None,
        balanced: false,
        step_needed: true,
        feet_in_contact,
    };
    if contacts.is_empty() {
        return Ok(base);
    }
    let state = balance::balance_state(&contacts, &ground, &est)?;
    let fpe_out = state.fpe_inside != Some(true);
    Ok(BalanceTelemetry {
        support: state.polygon.vertices.clone(),
        fpe_distance: state.fpe_distance,
        capture_distance: state.capture_distance,
        instability: state.instability,
        balanced: state.balanced,
        step_needed: fpe_out && !state.capture_inside,
        ..base
    })
}

/// Feet (left, right) whose pads carry more than [`FOOT_CONTACT_FORCE`] in the last step.
pub fn feet_in_contact(world: &World, h: &Humanoid) -> [bool; 2] {
    let forces = world.pad_forces();
    let load = |i: usize| -> f64 { h.feet[i].pads.iter().filter_map(|p| forces.get(p.world_pad)).map(|f| f.normal_force.norm()).sum() };
    [load(0) > FOOT_CONTACT_FORCE, load(1) > FOOT_CONTACT_FORCE]
}

/// A foot within this height (m) of the ground counts as part of the base of support.
pub const ON_GROUND_HEIGHT: f64 = 0.01;

/// Feet that are loaded or whose lowest pad is within [`ON_GROUND_HEIGHT`] of the ground
/// (z = 0) in the state `k`: the feet that can take load within a few milliseconds.
pub fn feet_on_ground(world: &World, h: &Humanoid, k: &Kinematics) -> [bool; 2] {
    let loaded = feet_in_contact(world, h);
    [0, 1].map(|i| loaded[i] || lowest_pad(h, k, i) < ON_GROUND_HEIGHT)
}

/// Height of the lowest point of a foot's pads above z = 0 in the state `k` (m).
pub fn lowest_pad(h: &Humanoid, k: &Kinematics, foot: usize) -> f64 {
    h.pad_centers(k, foot).iter().zip(&h.feet[foot].pads).map(|(c, p)| c.z - p.radius).fold(f64::INFINITY, f64::min)
}

/// Support polygon of the individual pads in contact, from their centres of pressure
/// (`None` in flight). Narrower than the telemetry's foot polygon when a heel or toe lifts.
pub fn support_polygon(world: &World, h: &Humanoid) -> Result<Option<SupportPolygon>> {
    let forces = world.pad_forces();
    let pts: Vec<Vector3<f64>> = h
        .feet
        .iter()
        .flat_map(|f| f.pads.iter())
        .filter_map(|p| forces.get(p.world_pad))
        .filter(|f| f.normal_force.norm() > CONTACT_FORCE)
        .map(|f| f.cop.coords)
        .collect();
    if pts.is_empty() {
        return Ok(None);
    }
    Ok(Some(SupportPolygon::new(&pts, &GroundPlane::z_up())?))
}
