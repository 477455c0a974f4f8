//! One pad against a locally planar ground: from geometry and velocity to the
//! force, couple and telemetry that the engine glue applies.

use nalgebra::{Point3, Unit, Vector3};

use super::{HuntCrossley, VolumetricPad, sphere_cap};

/// The force law a pad obeys.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ContactLaw {
    /// Gonthier volumetric sphere (Eqs. 4.1–4.2).
    Volumetric(VolumetricPad),
    /// Hunt–Crossley point at the sphere's deepest point (Eq. 3.1), the Ch. 3 baseline.
    HuntCrossley { radius: f64, law: HuntCrossley },
}

impl ContactLaw {
    /// The law's friction parameters.
    pub fn friction(&self) -> &super::Friction {
        match self {
            ContactLaw::Volumetric(p) => &p.friction,
            ContactLaw::HuntCrossley { law, .. } => &law.friction,
        }
    }

    pub fn radius(&self) -> f64 {
        match self {
            ContactLaw::Volumetric(p) => p.radius,
            ContactLaw::HuntCrossley { radius, .. } => *radius,
        }
    }
}

/// Where a pad meets the ground this step (world frame, ground assumed at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPoint {
    /// Sphere centre.
    pub center: Point3<f64>,
    /// Ground normal, pointing out of the ground.
    pub normal: Unit<Vector3<f64>>,
    /// Penetration of the sphere's deepest point below the ground plane (m).
    pub depth: f64,
    /// Velocity of the material point at the sphere centre.
    pub velocity: Vector3<f64>,
    /// Angular velocity of the pad's body.
    pub angular_velocity: Vector3<f64>,
}

impl ContactPoint {
    fn velocity_at(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.velocity + self.angular_velocity.cross(&(p - self.center))
    }
}

/// What a pad exerts on its body, and the per-pad telemetry.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct PadForce {
    pub depth: f64,
    pub volume: f64,
    /// Force application point: the volume centroid (point contact: deepest point).
    pub point: Point3<f64>,
    /// Centre of pressure: the application point projected onto the ground plane.
    pub cop: Point3<f64>,
    pub normal_force: Vector3<f64>,
    pub friction_force: Vector3<f64>,
    /// Eq. 4.2 rolling resistance couple.
    pub rolling_torque: Vector3<f64>,
    /// Coulomb spin friction couple about the normal.
    pub spin_torque: Vector3<f64>,
    /// Tangential velocity of the application point (m/s).
    pub slip_velocity: Vector3<f64>,
    /// Radius at which the spin couple acts (m; 0 for a point contact).
    pub spin_radius: f64,
}

impl PadForce {
    pub fn force(&self) -> Vector3<f64> {
        self.normal_force + self.friction_force
    }
    pub fn couple(&self) -> Vector3<f64> {
        self.rolling_torque + self.spin_torque
    }
    pub fn in_contact(&self) -> bool {
        self.depth > 0.0
    }
}

/// Evaluates a pad's contact law. Zero depth gives exactly zero force, and every
/// term grows continuously from there.
pub fn evaluate(law: &ContactLaw, c: &ContactPoint) -> PadForce {
    let n = c.normal.into_inner();
    if !(c.depth > 0.0) {
        return PadForce { point: c.center, cop: c.center, ..PadForce::default() };
    }
    match law {
        ContactLaw::Volumetric(pad) => {
            let cap = sphere_cap(pad.radius, c.depth);
            let point = c.center - n * cap.centroid_from_center;
            let v = c.velocity_at(&point);
            let v_n = -v.dot(&n);
            let fn_mag = pad.normal_force(cap.volume, v_n);
            let slip = v + n * v_n;
            let friction_force = coulomb(&pad.friction, fn_mag, &slip);
            // Eq. 4.2: [J_c] is axisymmetric about n, so on the tangential part it is j_transverse.
            let w_n = c.angular_velocity.dot(&n);
            let w_t = c.angular_velocity - n * w_n;
            let rolling_torque = -pad.stiffness * pad.damping * cap.j_transverse * w_t;
            let spin_speed = w_n.abs() * cap.spin_radius;
            let spin_torque = -n * w_n.signum() * pad.friction.coefficient(spin_speed) * fn_mag * cap.spin_radius;
            PadForce {
                depth: cap.depth,
                volume: cap.volume,
                point,
                cop: point + n * cap.centroid_depth,
                normal_force: n * fn_mag,
                friction_force,
                rolling_torque,
                spin_torque: if w_n == 0.0 { Vector3::zeros() } else { spin_torque },
                slip_velocity: slip,
                spin_radius: cap.spin_radius,
            }
        }
        ContactLaw::HuntCrossley { radius, law } => {
            let point = c.center - n * *radius;
            let v = c.velocity_at(&point);
            let v_n = -v.dot(&n);
            let fn_mag = law.normal_force(c.depth, v_n);
            let slip = v + n * v_n;
            PadForce {
                depth: c.depth,
                volume: 0.0,
                point,
                cop: point + n * c.depth,
                normal_force: n * fn_mag,
                friction_force: coulomb(&law.friction, fn_mag, &slip),
                slip_velocity: slip,
                ..PadForce::default()
            }
        }
    }
}

/// Coulomb friction opposing the slip velocity, `|f| = μ(|v|) f_N` (Eq. 3.2).
fn coulomb(friction: &super::Friction, normal: f64, slip: &Vector3<f64>) -> Vector3<f64> {
    let speed = slip.norm();
    if speed == 0.0 || normal == 0.0 {
        return Vector3::zeros();
    }
    -slip / speed * friction.coefficient(speed) * normal
}
