//! The planar (sagittal) world on rapier2d: engine x forward, engine y up.

/// The geometry the pads query the ground with (Rapier's own parry version).
pub use parry2d as parry;
pub use rapier2d as rapier;

#[path = "shared/world.rs"]
#[allow(clippy::duplicate_mod)] // one source compiled for each engine, by design
mod world;
pub use world::*;

/// 2 or 3: the dimension of this engine.
pub const DIM: usize = lift::DIM;

#[path = "shared/scenes.rs"]
#[allow(clippy::duplicate_mod)] // one source compiled for each engine, by design
mod scenes;
pub use scenes::*;

#[path = "shared/multibody.rs"]
#[allow(clippy::duplicate_mod)] // one source compiled for each engine, by design
mod multibody;
pub use multibody::*;

/// Maps rapier2d's `f32` glam types onto the `f64` 3D frame of the core:
/// `(x, y)` ↦ `(x, 0, y)`, and a 2D angle ↦ a rotation about −y.
pub(crate) mod lift {
    use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
    use rapier2d::prelude::*;

    use crate::sim::GroundKind;

    pub const DIM: usize = 2;
    pub const UP: Vector = Vector::Y;

    pub fn vector(v: Vector) -> Vector3<f64> {
        Vector3::new(v.x as f64, 0.0, v.y as f64)
    }
    pub fn point(v: Vector) -> Point3<f64> {
        Point3::from(vector(v))
    }
    pub fn angular(w: AngVector) -> Vector3<f64> {
        Vector3::new(0.0, -(w as f64), 0.0)
    }
    pub fn to_vector(v: &Vector3<f64>) -> Vector {
        Vector::new(v.x as f32, v.z as f32)
    }
    pub fn to_point(p: &Point3<f64>) -> Vector {
        to_vector(&p.coords)
    }
    pub fn to_angular(t: &Vector3<f64>) -> AngVector {
        -t.y as f32
    }
    pub fn pose(p: &Pose) -> Isometry3<f64> {
        let rot = UnitQuaternion::from_axis_angle(&-Vector3::y_axis(), p.rotation.angle() as f64);
        Isometry3::from_parts(Translation3::from(vector(p.translation)), rot)
    }
    pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
        Pose::new(to_vector(&iso.translation.vector), plane_angle(&iso.rotation) as f32)
    }
    /// The rotation's component about −y; anything out of plane is dropped.
    fn plane_angle(r: &UnitQuaternion<f64>) -> f64 {
        let (axis, angle) = r.axis_angle().map(|(a, t)| (a.into_inner(), t)).unwrap_or((Vector3::y(), 0.0));
        -axis.y * angle
    }
    /// The pose as the plane sees it: y and out-of-plane rotation dropped.
    pub fn in_plane(iso: &Isometry3<f64>) -> Isometry3<f64> {
        let t = iso.translation.vector;
        let rot = UnitQuaternion::from_axis_angle(&-Vector3::y_axis(), plane_angle(&iso.rotation));
        Isometry3::from_parts(Translation3::new(t.x, 0.0, t.z), rot)
    }

    /// See the spatial twin: current COM velocity and angular velocity.
    pub fn body_velocity(bodies: &RigidBodySet, multibodies: &MultibodyJointSet, handle: RigidBodyHandle) -> (Vector3<f64>, Vector3<f64>) {
        if let Some(link) = multibodies.rigid_body_link(handle) {
            // Jacobians exist once Rapier has stepped the multibody.
            if let Some(mb) = multibodies.get_multibody(link.multibody).filter(|mb| mb.body_jacobian(link.id).ncols() == mb.ndofs()) {
                let v = mb.body_jacobian(link.id) * mb.generalized_velocity();
                return (vector(Vector::new(v[0], v[1])), angular(v[2]));
            }
        }
        let rb = &bodies[handle];
        (vector(rb.linvel()), angular(rb.angvel()))
    }

    /// Planar mass properties: the inertia about the axis normal to the plane
    /// (lifted y) is the one that counts.
    pub fn mass_properties(local_com: &Point3<f64>, mass: f64, inertia: &Vector3<f64>) -> MassProperties {
        MassProperties::new(to_point(local_com), mass as f32, inertia.y as f32)
    }

    /// A 20 m wide ground whose top surface is the line y = 0. In the plane a
    /// triangle mesh surface becomes a polyline.
    pub fn ground(kind: GroundKind) -> ColliderBuilder {
        const HALF: f32 = 10.0;
        match kind {
            GroundKind::HalfSpace => ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(UP)),
            GroundKind::Box => ColliderBuilder::cuboid(HALF, 0.5).translation(Vector::new(0.0, -0.5)),
            GroundKind::Heightfield => ColliderBuilder::heightfield(vec![0.0; 21], Vector::new(2.0 * HALF, 1.0)),
            GroundKind::Trimesh => {
                let vertices = (0..9).map(|i| Vector::new(-HALF + i as f32 * 2.5, 0.0)).collect();
                ColliderBuilder::polyline(vertices, None)
            }
        }
    }

    pub fn draw_cuboid(c: &Collider) -> Option<[f64; 3]> {
        c.shape().as_cuboid().map(|b| [b.half_extents.x as f64, 0.05, b.half_extents.y as f64])
    }

    /// A revolute joint; in the plane its axis is always the plane normal.
    pub fn revolute(_axis: &Vector3<f64>, anchor1: &Point3<f64>, anchor2: &Point3<f64>) -> RevoluteJointBuilder {
        RevoluteJointBuilder::new().local_anchor1(to_point(anchor1)).local_anchor2(to_point(anchor2))
    }

    /// Planar mass properties: the inertia about the plane normal (y).
    pub fn mass_properties_tensor(local_com: &Point3<f64>, mass: f64, inertia: &nalgebra::Matrix3<f64>) -> MassProperties {
        MassProperties::new(to_point(local_com), mass as f32, inertia[(1, 1)] as f32)
    }

    /// In the plane a revolute joint always turns about the normal: no alignment.
    pub fn revolute_alignment(_align: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        UnitQuaternion::identity()
    }

    /// A planar revolute coordinate is the angle about −y: a joint about +y
    /// counts the other way.
    pub fn coordinate_sign(axis: &nalgebra::Unit<Vector3<f64>>, motion: super::JointMotion) -> f64 {
        match motion {
            super::JointMotion::Revolute => -axis.y.signum(),
            super::JointMotion::Prismatic => 1.0,
        }
    }

    /// Locked axes and frame alignment of a multi-dof joint: in the plane only a
    /// planar joint about the plane normal (a free planar joint).
    pub fn multi_dof_locks(kind: &crate::model::JointKind) -> Option<(JointAxesMask, UnitQuaternion<f64>)> {
        use crate::model::JointKind;
        match kind {
            JointKind::Planar { normal } if normal.y.abs() > 1.0 - 1e-9 => Some((JointAxesMask::empty(), UnitQuaternion::identity())),
            _ => None,
        }
    }

    /// A collider for URDF geometry projected onto the sagittal plane.
    pub fn shape_collider(g: &crate::model::Geometry) -> Option<ColliderBuilder> {
        use crate::model::Geometry;
        Some(match g {
            Geometry::Box { half_extents: h } => ColliderBuilder::cuboid(h.x as f32, h.z as f32),
            Geometry::Sphere { radius } => ColliderBuilder::ball(*radius as f32),
            Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                ColliderBuilder::capsule_y(*length as f32 / 2.0, *radius as f32)
            }
            Geometry::Mesh { .. } => return None,
        })
    }

    /// rapier2d's free root joint keeps its angle as a coordinate that setting the
    /// body pose does not update: the root dof and the angle to displace it by.
    pub fn free_root_angle(pose: &Pose) -> Option<(usize, Real)> {
        Some((2, pose.rotation.angle()))
    }
}
