//! `GaitRenderPlugin` (cargo feature `render`): meshes for the characters' bodies and
//! gizmos for what their controllers see. Add it beside [`GaitPlugin`](super::GaitPlugin)
//! in an app that renders (`DefaultPlugins`); headless apps leave it out.
//!
//! Meshes: every [`LinkShapes`] shape (the URDF's visual geometry, else its collision
//! geometry) becomes a child entity of its link with a `Mesh3d`: boxes, spheres, cylinders
//! and capsules as Bevy primitives (built along the shape's own z, as URDF defines them),
//! triangle meshes as they were loaded. Colours come from the character's [`CharacterLook`]:
//! its colour on the trunk and head, lighter on left limbs, darker on right limbs (the
//! URDF's `_l`/`_r` names), so the sides differ.
//!
//! Gizmos ([`ShowTelemetry`], on by default): each pad as a sphere from green (unloaded) to
//! red ([`PAD_FULL_DEPTH`] deep), its ground reaction force as an arrow
//! ([`GRF_METRES_PER_NEWTON`]), the COM, the 3DFPE (Eq. 7.49) and capture point
//! (Eq. 7.50) on the ground, and the support polygon.

use bevy::prelude::*;

use super::axes::shape_transform;
use super::character::{CharacterLink, CharacterTelemetry, LinkShapes};
use crate::model::{Geometry, Shape};

/// Metres of gizmo arrow per newton of ground reaction force.
pub const GRF_METRES_PER_NEWTON: f32 = 1.0e-3;
/// A pad compressed this deep (m) is drawn fully red.
pub const PAD_FULL_DEPTH: f64 = 0.005;

/// How a character's bodies look; a character without one is grey.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct CharacterLook {
    pub colour: Color,
}

impl Default for CharacterLook {
    fn default() -> Self {
        CharacterLook { colour: Color::srgb(0.62, 0.62, 0.62) }
    }
}

/// Whether the telemetry gizmos are drawn.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShowTelemetry(pub bool);

/// Meshes for characters' bodies and gizmos for their telemetry.
#[derive(Default)]
pub struct GaitRenderPlugin;

impl Plugin for GaitRenderPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(ShowTelemetry(true))
            .add_systems(Update, add_meshes)
            .add_systems(PostUpdate, draw_telemetry.after(bevy::transform::TransformSystems::Propagate));
    }
}

/// Left limbs lighter, right limbs darker than the character's colour; the rest as it is.
pub fn side_shade(colour: Color, body: &str) -> Color {
    let c = colour.to_srgba();
    let mix = |t: f32, to: f32| Color::srgb(c.red + (to - c.red) * t, c.green + (to - c.green) * t, c.blue + (to - c.blue) * t);
    match crate::model::body_side(body) {
        crate::model::BodySide::Left => mix(0.45, 1.0),
        crate::model::BodySide::Right => mix(0.45, 0.0),
        crate::model::BodySide::Centre => colour,
    }
}

/// A shape's mesh in its own frame (engine axes: cylinders and capsules along z).
pub fn shape_mesh(shape: &Shape) -> Mesh {
    let along_z = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2); // Bevy's primitives stand along y
    match &shape.geometry {
        Geometry::Box { half_extents: h } => Mesh::from(Cuboid::new(2.0 * h.x as f32, 2.0 * h.y as f32, 2.0 * h.z as f32)),
        Geometry::Sphere { radius } => Mesh::from(Sphere::new(*radius as f32)),
        Geometry::Cylinder { radius, length } => Mesh::from(Cylinder::new(*radius as f32, *length as f32)).rotated_by(along_z),
        Geometry::Capsule { radius, length } => Mesh::from(Capsule3d::new(*radius as f32, *length as f32)).rotated_by(along_z),
        Geometry::Mesh { vertices, triangles } => {
            let positions: Vec<[f32; 3]> = vertices.iter().map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect();
            let indices = triangles.iter().flatten().copied().collect();
            let mut mesh = Mesh::new(bevy::mesh::PrimitiveTopology::TriangleList, bevy::asset::RenderAssetUsages::default())
                .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
                .with_inserted_indices(bevy::mesh::Indices::U32(indices));
            mesh.duplicate_vertices();
            mesh.compute_flat_normals();
            mesh
        }
    }
}

/// New links get one mesh child per shape.
fn add_meshes(
    mut commands: Commands,
    links: Query<(Entity, &CharacterLink, &LinkShapes), Added<LinkShapes>>,
    looks: Query<&CharacterLook>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    for (entity, link, shapes) in &links {
        let look = looks.get(link.character).copied().unwrap_or_default();
        let material =
            materials.add(StandardMaterial { base_color: side_shade(look.colour, &link.name), perceptual_roughness: 0.7, ..default() });
        for shape in &shapes.0 {
            let child = commands
                .spawn((Mesh3d(meshes.add(shape_mesh(shape))), MeshMaterial3d(material.clone()), shape_transform(&shape.pose)))
                .id();
            commands.entity(entity).add_child(child);
        }
    }
}

/// Green (unloaded) to red (`PAD_FULL_DEPTH` deep).
pub fn pad_colour(depth: f64) -> Color {
    let t = (depth / PAD_FULL_DEPTH).clamp(0.0, 1.0) as f32;
    Color::srgb(t, 1.0 - t, 0.15)
}

fn draw_telemetry(show: Res<ShowTelemetry>, characters: Query<&CharacterTelemetry>, mut gizmos: Gizmos) {
    if !show.0 {
        return;
    }
    let ground = |p: Vec3| Vec3::new(p.x, 0.002, p.z);
    // Before its first engine step a character has no telemetry to draw.
    for t in characters.iter().filter(|t| t.time > 0.0) {
        for pad in &t.pads {
            gizmos.sphere(Isometry3d::from_translation(pad.point), 0.02, pad_colour(pad.depth));
            if pad.force.length() > 1.0 {
                gizmos.arrow(pad.point, pad.point + pad.force * GRF_METRES_PER_NEWTON, Color::srgb(1.0, 0.85, 0.1));
            }
        }
        gizmos.sphere(Isometry3d::from_translation(t.com), 0.04, Color::srgb(0.9, 0.2, 0.2));
        gizmos.line(t.com, ground(t.com), Color::srgb(0.9, 0.2, 0.2));
        if let Some(p) = t.fpe {
            gizmos.sphere(Isometry3d::from_translation(ground(p)), 0.03, Color::srgb(0.95, 0.3, 0.1));
        }
        if let Some(p) = t.capture_point {
            gizmos.sphere(Isometry3d::from_translation(ground(p)), 0.03, Color::srgb(0.15, 0.45, 0.95));
        }
        if t.support_polygon.len() >= 2 {
            let closed = t.support_polygon.iter().chain(t.support_polygon.first()).map(|p| ground(*p));
            gizmos.linestrip(closed, Color::srgb(0.1, 0.8, 0.4));
        }
    }
}
