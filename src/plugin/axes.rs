//! The one axis convention between the engine and Bevy.
//!
//! The engine (URDF, Rapier, the thesis) is z-up with x forward and y to the left; Bevy is
//! y-up. A point or vector `(x, y, z)` of the engine is `(x, z, −y)` in Bevy: forward
//! stays +X, up becomes +Y, left becomes −Z. Poses change frame both ways, so an identity
//! `Transform` is an identity engine pose, and a body upright in the engine stands upright
//! in Bevy. Geometry given in an engine body frame (a URDF box, a cylinder along its z)
//! is placed under a Bevy entity with [`shape_transform`].

use bevy::prelude::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The rotation taking engine axes to Bevy axes: −90° about x.
fn engine_to_bevy() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2)
}

/// An engine vector in Bevy axes: `(x, y, z)` → `(x, z, −y)`.
pub fn vec_to_bevy(v: &Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.z as f32, -v.y as f32)
}

/// A Bevy vector in engine axes: `(x, y, z)` → `(x, −z, y)`.
pub fn vec_from_bevy(v: Vec3) -> Vector3<f64> {
    Vector3::new(v.x as f64, -v.z as f64, v.y as f64)
}

/// An engine point in Bevy axes.
pub fn point_to_bevy(p: &Point3<f64>) -> Vec3 {
    vec_to_bevy(&p.coords)
}

/// An engine pose as a Bevy `Transform` (frame changed on both sides).
pub fn to_bevy(pose: &Isometry3<f64>) -> Transform {
    let c = engine_to_bevy();
    let q = (c * pose.rotation * c.inverse()).into_inner();
    Transform::from_translation(vec_to_bevy(&pose.translation.vector))
        .with_rotation(Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32))
}

/// A Bevy `Transform` (its scale ignored) as an engine pose.
pub fn from_bevy(t: &Transform) -> Isometry3<f64> {
    let c = engine_to_bevy();
    let r = t.rotation;
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w as f64, r.x as f64, r.y as f64, r.z as f64));
    Isometry3::from_parts(Translation3::from(vec_from_bevy(t.translation)), c.inverse() * q * c)
}

/// Where geometry defined in an engine frame `pose` of a body (a URDF shape's origin)
/// sits under that body's Bevy entity: the shape's own axes stay engine axes, so a
/// cylinder built along its local z is the URDF's cylinder.
pub fn shape_transform(pose: &Isometry3<f64>) -> Transform {
    let c = engine_to_bevy();
    let q = (c * pose.rotation).into_inner();
    Transform::from_translation(vec_to_bevy(&pose.translation.vector))
        .with_rotation(Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_up_is_bevy_up_and_forward_stays_forward() {
        assert_eq!(vec_to_bevy(&Vector3::z()), Vec3::Y);
        assert_eq!(vec_to_bevy(&Vector3::x()), Vec3::X);
        assert_eq!(vec_to_bevy(&Vector3::y()), -Vec3::Z);
        // A right-handed change: x × y = z holds on both sides.
        let (x, y) = (vec_to_bevy(&Vector3::x()), vec_to_bevy(&Vector3::y()));
        assert_eq!(x.cross(y), Vec3::Y);
    }

    #[test]
    fn poses_go_both_ways_and_act_on_points_alike() {
        let pose = Isometry3::from_parts(Translation3::new(0.3, -1.2, 0.9), UnitQuaternion::from_euler_angles(0.4, -0.7, 1.9));
        let t = to_bevy(&pose);
        let back = from_bevy(&t);
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-6);
        // The pose moves a point in the engine as its Transform moves it in Bevy.
        let p = Point3::new(0.2, 0.5, -0.1);
        let engine = point_to_bevy(&(pose * p));
        let bevy = t.transform_point(point_to_bevy(&p));
        assert!((engine - bevy).length() < 1e-5, "{engine} against {bevy}");
        // A yaw about the engine's up is a turn about Bevy's up.
        let yaw = to_bevy(&Isometry3::rotation(Vector3::z() * 0.5));
        let (axis, angle) = yaw.rotation.to_axis_angle();
        assert!((axis - Vec3::Y).length() < 1e-6 && (angle - 0.5).abs() < 1e-6);
    }

    #[test]
    fn a_shape_keeps_its_engine_axes_under_its_body() {
        // A URDF cylinder along its z, on a body at identity: upright in Bevy.
        let t = shape_transform(&Isometry3::identity());
        assert!((t.transform_point(Vec3::Z) - Vec3::Y).length() < 1e-6);
    }
}
