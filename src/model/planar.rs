//! Planar (sagittal) check for the rapier2d builder, zero-coordinate kinematics and
//! the start pose.

use super::error::ModelError;
use super::tree::{JointKind, Model};
use nalgebra::{Isometry3, Point3, Unit, Vector2, Vector3};
use std::collections::HashMap;

/// World pose of every body at zero joint coordinates (root = its joint origin).
pub fn zero_poses(model: &Model) -> Vec<Isometry3<f64>> {
    let mut out: Vec<Isometry3<f64>> = Vec::with_capacity(model.bodies.len());
    for b in &model.bodies {
        let parent = b.parent.map(|p| out[p]).unwrap_or_else(Isometry3::identity);
        out.push(parent * b.joint.origin);
    }
    out
}

/// Whole-body COM at zero joint coordinates in the world frame: a root joined to the
/// world sits at its joint's origin (rotation included), a free root at the world origin
/// (the origin for a massless or empty model).
pub fn zero_com(model: &Model) -> Point3<f64> {
    let poses = zero_poses(model);
    let m = model.total_mass();
    if poses.is_empty() || m <= 0.0 {
        return Point3::origin();
    }
    let s: Vector3<f64> = model.bodies.iter().zip(&poses).map(|(b, p)| (p * b.inertia.com).coords * b.inertia.mass).sum();
    Point3::from(s / m)
}

/// How one joint maps onto the plane.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanarJoint {
    /// A root welded to the world.
    Fixed,
    /// A floating root: free in the plane (x, y, angle).
    Free,
    /// Rotation about the plane normal; the 2D angle is `sign * q`.
    Revolute { sign: f64 },
    /// Translation along `dir` (unit, plane coordinates) per unit of q.
    Prismatic { dir: Vector2<f64> },
    /// A URDF planar joint whose normal is the plane normal.
    Planar,
}

/// The plane a model moves in.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarInfo {
    /// Plane normal (world frame); its largest component is positive.
    pub normal: Unit<Vector3<f64>>,
    /// Plane axes (world frame): 2D x = `e1`, 2D y = `e2 = e1 × normal`. For the
    /// sagittal plane (normal +y) that is x forward and z up, and a rotation by +q
    /// about +y is a 2D rotation by −q (so `sign` is −1 for axis +y, +1 for −y).
    pub e1: Unit<Vector3<f64>>,
    pub e2: Unit<Vector3<f64>>,
    /// One entry per body, in body order.
    pub joints: Vec<PlanarJoint>,
}

impl PlanarInfo {
    /// Project a world point onto plane coordinates.
    pub fn project(&self, p: &Point3<f64>) -> Vector2<f64> {
        Vector2::new(p.coords.dot(&self.e1), p.coords.dot(&self.e2))
    }
}

/// Check that every moving joint rotates about one common axis or translates
/// perpendicular to it (at zero coordinates, world frame), naming the first joint
/// that does not. `normal` fixes the axis; by default it is the first revolute axis.
pub fn check_planar(model: &Model, normal: Option<Unit<Vector3<f64>>>) -> Result<PlanarInfo, ModelError> {
    const TOL: f64 = 1e-6;
    let poses = zero_poses(model);
    // Joint axes in the world: a joint's frame is its body's frame at zero coordinates.
    let axis_world = |i: usize, a: &Unit<Vector3<f64>>| poses[i].rotation * a.into_inner();
    let n = match normal {
        Some(n) => n,
        None => {
            let first = model.bodies.iter().enumerate().find_map(|(i, b)| match &b.joint.kind {
                JointKind::Revolute { axis } => Some(axis_world(i, axis)),
                JointKind::Planar { normal } => Some(axis_world(i, normal)),
                _ => None,
            });
            let v = first.unwrap_or(Vector3::y());
            let k = v.iamax();
            Unit::new_normalize(if v[k] < 0.0 { -v } else { v })
        }
    };
    let nv = n.into_inner();
    let x = Vector3::x();
    let x_in = x - nv * x.dot(&nv);
    let e1v = if x_in.norm() > 1e-6 {
        x_in
    } else {
        let z = Vector3::z();
        z - nv * z.dot(&nv)
    };
    let e1 = Unit::new_normalize(e1v);
    let e2 = Unit::new_normalize(e1.cross(&nv));
    let mut joints = Vec::with_capacity(model.bodies.len());
    for (i, b) in model.bodies.iter().enumerate() {
        let is_root = b.parent.is_none();
        let out = |reason: String| ModelError::OutOfPlane {
            file: model.source.clone(),
            joint: b.joint.name.clone(),
            normal: [nv.x, nv.y, nv.z],
            reason,
        };
        let pj = match &b.joint.kind {
            JointKind::Fixed => PlanarJoint::Fixed,
            JointKind::Floating if is_root => PlanarJoint::Free,
            JointKind::Floating => return Err(out("a floating joint below the root".into())),
            JointKind::Spherical => return Err(out("a spherical joint rotates out of the plane".into())),
            JointKind::Revolute { axis } => {
                let a = axis_world(i, axis);
                if a.cross(&nv).norm() > TOL {
                    return Err(out(format!("revolute axis ({:.4}, {:.4}, {:.4}) is not along the normal", a.x, a.y, a.z)));
                }
                PlanarJoint::Revolute { sign: -a.dot(&nv).signum() }
            }
            JointKind::Prismatic { axis } => {
                let a = axis_world(i, axis);
                if a.dot(&nv).abs() > TOL {
                    return Err(out(format!("prismatic axis ({:.4}, {:.4}, {:.4}) leaves the plane", a.x, a.y, a.z)));
                }
                PlanarJoint::Prismatic { dir: Vector2::new(a.dot(&e1), a.dot(&e2)) }
            }
            JointKind::Planar { normal } => {
                let a = axis_world(i, normal);
                if a.cross(&nv).norm() > TOL {
                    return Err(out(format!("planar normal ({:.4}, {:.4}, {:.4}) differs", a.x, a.y, a.z)));
                }
                PlanarJoint::Planar
            }
        };
        joints.push(pj);
    }
    Ok(PlanarInfo { normal: n, e1, e2, joints })
}

/// Initial joint coordinates and base pose, kept outside the immutable [`Model`].
#[derive(Clone, Debug, PartialEq)]
pub struct StartPose {
    /// Pose of the root body in the world (applied on top of a fixed root's origin is
    /// not allowed: it is used only for floating roots).
    pub base: Isometry3<f64>,
    /// 1-dof joint coordinates by joint name (rad or m); others start at zero.
    pub joints: HashMap<String, f64>,
}

impl Default for StartPose {
    fn default() -> Self {
        StartPose { base: Isometry3::identity(), joints: HashMap::new() }
    }
}

impl StartPose {
    /// Parse `"name=value,name=value"` (whitespace allowed).
    pub fn parse_assignments(text: &str) -> Result<HashMap<String, f64>, ModelError> {
        let mut out = HashMap::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (k, v) = item.split_once('=').ok_or_else(|| ModelError::StartPose {
                file: "start pose".into(),
                joint: item.into(),
                value: f64::NAN,
                reason: "expected name=value".into(),
            })?;
            let value: f64 = v.trim().parse().map_err(|_| ModelError::StartPose {
                file: "start pose".into(),
                joint: k.trim().into(),
                value: f64::NAN,
                reason: format!("'{}' is not a number", v.trim()),
            })?;
            out.insert(k.trim().to_string(), value);
        }
        Ok(out)
    }

    /// Check the pose against a model: names exist and are 1-dof moving joints, values
    /// are finite and within the joint limits, and mimic joints are not set directly.
    pub fn validate(&self, model: &Model) -> Result<(), ModelError> {
        let mut names: Vec<&String> = self.joints.keys().collect();
        names.sort();
        for name in names {
            let value = self.joints[name];
            let err =
                |reason: &str| ModelError::StartPose { file: model.source.clone(), joint: name.clone(), value, reason: reason.into() };
            if !value.is_finite() {
                return Err(err("not finite"));
            }
            let Some(b) = model.bodies.iter().find(|b| &b.joint.name == name) else {
                return Err(err("no moving joint of that name (fixed joints are merged)"));
            };
            if b.joint.kind.dofs() != 1 {
                return Err(err("not a 1-dof joint"));
            }
            if b.joint.mimic.is_some() {
                return Err(err("a mimic joint follows its leader and cannot be set"));
            }
            if let Some((lo, hi)) = b.joint.limits
                && (value < lo || value > hi)
            {
                return Err(ModelError::StartPose {
                    file: model.source.clone(),
                    joint: name.clone(),
                    value,
                    reason: format!("outside the limits [{lo}, {hi}]"),
                });
            }
        }
        let t = self.base.translation.vector;
        if t.iter().any(|v| !v.is_finite()) || self.base.rotation.coords.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::StartPose {
                file: model.source.clone(),
                joint: "(base)".into(),
                value: f64::NAN,
                reason: "base pose not finite".into(),
            });
        }
        Ok(())
    }
}

/// World height of the lowest pad point (sphere bottom, or Hunt–Crossley point) at
/// zero joint coordinates and identity base pose. The shipped planar models give 0
/// (their base chain already stands them on the ground); for a floating root, raising
/// the base by `-lowest_pad_z` stands the model on z = 0. `None` without pads.
pub fn lowest_pad_z(model: &Model) -> Option<f64> {
    super::pads::lowest_pad_point(model, &zero_poses(model))
}
