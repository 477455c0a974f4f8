//! A model's own look: each body's URDF `<visual>` geometry, logged once (static) under
//! `world/bodies/<body>/visual/<i>`, so it moves with the body's `Transform3D` that
//! [`Recorder::log_snapshot`] logs. Boxes, spheres, cylinders and capsules become Rerun's
//! primitives, meshes a `Mesh3D`; left limbs are blue, right limbs orange, the rest grey
//! (the stick figure's colours), so the trunk, head and limbs read at a glance.

use super::{RecordError, Recorder, quaternion, side_colour, v3 as point};
use crate::model::{Geometry, Model, Shape};
use nalgebra::Point3;

/// Logs every body's visual geometry once per recording (later calls do nothing).
pub fn log_visuals(rec: &Recorder, model: &Model) -> Result<(), RecordError> {
    if !rec.series().shaped.insert(format!("visuals of {}", model.source)) {
        return Ok(());
    }
    for body in &model.bodies {
        let colour = side_colour(&body.name);
        for (i, shape) in body.visuals.iter().enumerate() {
            log_shape(rec, &format!("world/bodies/{}/visual/{i}", body.name), shape, colour)?;
        }
    }
    Ok(())
}

fn log_shape(rec: &Recorder, path: &str, shape: &Shape, colour: rerun::Color) -> Result<(), RecordError> {
    let pose = &shape.pose;
    let centre = point(&Point3::from(pose.translation.vector));
    let s = &rec.stream;
    match &shape.geometry {
        Geometry::Box { half_extents: h } => s.log_static(
            path,
            &rerun::Boxes3D::from_centers_and_half_sizes([centre], [[h.x as f32, h.y as f32, h.z as f32]])
                .with_quaternions([quaternion(&pose.rotation)])
                .with_fill_mode(rerun::FillMode::Solid)
                .with_colors([colour]),
        )?,
        Geometry::Sphere { radius } => s.log_static(
            path,
            &rerun::Ellipsoids3D::from_centers_and_radii([centre], [*radius as f32])
                .with_fill_mode(rerun::FillMode::Solid)
                .with_colors([colour]),
        )?,
        // Both are along the shape frame's z; Rerun's cylinder is centred, its capsule
        // starts at its translation.
        Geometry::Cylinder { radius, length } => s.log_static(
            path,
            &rerun::Cylinders3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_centers([centre])
                .with_quaternions([quaternion(&pose.rotation)])
                .with_fill_mode(rerun::FillMode::Solid)
                .with_colors([colour]),
        )?,
        Geometry::Capsule { radius, length } => s.log_static(
            path,
            &rerun::Capsules3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_translations([point(&(pose * Point3::new(0.0, 0.0, -0.5 * length)))])
                .with_quaternions([quaternion(&pose.rotation)])
                .with_fill_mode(rerun::FillMode::Solid)
                .with_colors([colour]),
        )?,
        Geometry::Mesh { vertices, triangles } => s.log_static(
            path,
            &rerun::Mesh3D::new(vertices.iter().map(|v| point(&(pose * v))))
                .with_triangle_indices(triangles.iter().copied())
                .with_albedo_factor(colour.0),
        )?,
    }
    Ok(())
}
