//! The spatial world on rapier3d (z up, the URDF convention).

/// The geometry the pads query the ground with (Rapier's own parry version).
pub use parry3d as parry;
pub use rapier3d as rapier;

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

/// Maps rapier3d's `f32` glam types onto the `f64` nalgebra frame of the core.
pub(crate) mod lift {
    use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
    use rapier3d::prelude::*;

    use crate::sim::GroundKind;

    pub const DIM: usize = 3;
    pub const UP: Vector = Vector::Z;

    pub fn vector(v: Vector) -> Vector3<f64> {
        Vector3::new(v.x as f64, v.y as f64, v.z as f64)
    }
    pub fn point(v: Vector) -> Point3<f64> {
        Point3::from(vector(v))
    }
    pub fn angular(w: AngVector) -> Vector3<f64> {
        vector(w)
    }
    pub fn to_vector(v: &Vector3<f64>) -> Vector {
        Vector::new(v.x as f32, v.y as f32, v.z as f32)
    }
    pub fn to_point(p: &Point3<f64>) -> Vector {
        to_vector(&p.coords)
    }
    pub fn to_angular(t: &Vector3<f64>) -> AngVector {
        to_vector(t)
    }
    pub fn pose(p: &Pose) -> Isometry3<f64> {
        let q = p.rotation;
        let rot = UnitQuaternion::new_normalize(Quaternion::new(q.w as f64, q.x as f64, q.y as f64, q.z as f64));
        Isometry3::from_parts(Translation3::from(vector(p.translation)), rot)
    }
    pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
        let q = iso.rotation.quaternion();
        let rot = Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize();
        Pose::from_parts(to_vector(&iso.translation.vector), rot)
    }

    /// Linear velocity of the body's centre of mass and its angular velocity,
    /// current even for multibody links (their `linvel` lags one substep).
    pub fn body_velocity(bodies: &RigidBodySet, multibodies: &MultibodyJointSet, handle: RigidBodyHandle) -> (Vector3<f64>, Vector3<f64>) {
        if let Some(link) = multibodies.rigid_body_link(handle) {
            // Jacobians exist once Rapier has stepped the multibody.
            if let Some(mb) = multibodies.get_multibody(link.multibody).filter(|mb| mb.body_jacobian(link.id).ncols() == mb.ndofs()) {
                let v = mb.body_jacobian(link.id) * mb.generalized_velocity();
                return (Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64), Vector3::new(v[3] as f64, v[4] as f64, v[5] as f64));
            }
        }
        let rb = &bodies[handle];
        (vector(rb.linvel()), angular(rb.angvel()))
    }

    /// Mass properties of a body with mass `mass`, centre `local_com` and a
    /// diagonal inertia; `inertia` is lifted, so only what rotates in this
    /// dimension counts.
    pub fn mass_properties(local_com: &Point3<f64>, mass: f64, inertia: &Vector3<f64>) -> MassProperties {
        MassProperties::new(to_point(local_com), mass as f32, to_vector(inertia))
    }

    /// A 20 m wide ground whose top surface is the plane z = 0.
    pub fn ground(kind: GroundKind) -> ColliderBuilder {
        const HALF: f32 = 10.0;
        match kind {
            GroundKind::HalfSpace => ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(UP)),
            GroundKind::Box => ColliderBuilder::cuboid(HALF, HALF, 0.5).translation(Vector::new(0.0, 0.0, -0.5)),
            GroundKind::Heightfield => {
                // parry's heightfields rise along their local y: turn y onto z.
                let heights = Array2::zeros(21, 21);
                ColliderBuilder::heightfield(heights, Vector::new(2.0 * HALF, 1.0, 2.0 * HALF)).rotation(Vector::new(
                    std::f32::consts::FRAC_PI_2,
                    0.0,
                    0.0,
                ))
            }
            GroundKind::Trimesh => {
                // A 4 × 4 grid of squares, two triangles each, normals up.
                let n = 5u32;
                let step = 2.0 * HALF / (n - 1) as f32;
                let vertices = (0..n * n).map(|i| Vector::new(-HALF + (i % n) as f32 * step, -HALF + (i / n) as f32 * step, 0.0)).collect();
                let mut triangles = Vec::new();
                for j in 0..n - 1 {
                    for i in 0..n - 1 {
                        let a = j * n + i;
                        triangles.push([a, a + 1, a + n + 1]);
                        triangles.push([a, a + n + 1, a + n]);
                    }
                }
                ColliderBuilder::trimesh(vertices, triangles).expect("the grid mesh is valid")
            }
        }
    }

    pub fn draw_cuboid(c: &Collider) -> Option<[f64; 3]> {
        c.shape().as_cuboid().map(|b| [b.half_extents.x as f64, b.half_extents.y as f64, b.half_extents.z as f64])
    }

    /// A revolute joint about `axis` (lifted 3D, in both bodies' frames).
    pub fn revolute(axis: &Vector3<f64>, anchor1: &Point3<f64>, anchor2: &Point3<f64>) -> RevoluteJointBuilder {
        RevoluteJointBuilder::new(to_vector(axis)).local_anchor1(to_point(anchor1)).local_anchor2(to_point(anchor2))
    }

    /// Mass properties from a full inertia tensor about the COM.
    pub fn mass_properties_tensor(local_com: &Point3<f64>, mass: f64, inertia: &nalgebra::Matrix3<f64>) -> MassProperties {
        let m = Matrix::from_cols_array(&std::array::from_fn(|k| inertia[(k % 3, k / 3)] as f32));
        MassProperties::with_inertia_matrix(to_point(local_com), mass as f32, m)
    }

    /// Revolute joints turn about the aligned frame's x axis.
    pub fn revolute_alignment(align: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        *align
    }

    /// Rapier coordinate per unit of model coordinate.
    pub fn coordinate_sign(_axis: &nalgebra::Unit<Vector3<f64>>, _motion: super::JointMotion) -> f64 {
        1.0
    }

    /// Locked axes and frame alignment of a multi-dof joint. A planar joint
    /// frees the aligned frame's x, y translations and its z rotation, z along
    /// the normal.
    pub fn multi_dof_locks(kind: &crate::model::JointKind) -> Option<(JointAxesMask, UnitQuaternion<f64>)> {
        use crate::model::JointKind;
        let id = UnitQuaternion::identity();
        match kind {
            JointKind::Spherical => Some((JointAxesMask::LOCKED_SPHERICAL_AXES, id)),
            JointKind::Floating => Some((JointAxesMask::empty(), id)),
            JointKind::Planar { normal } => {
                let align = UnitQuaternion::rotation_between(&Vector3::z(), normal)
                    .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
                Some((JointAxesMask::LIN_Z | JointAxesMask::ANG_X | JointAxesMask::ANG_Y, align))
            }
            _ => None,
        }
    }

    /// In space every pose is representable.
    pub fn in_plane(iso: &Isometry3<f64>) -> Isometry3<f64> {
        *iso
    }

    /// A collider for URDF geometry (URDF cylinders and capsules run along z).
    pub fn shape_collider(g: &crate::model::Geometry) -> Option<ColliderBuilder> {
        use crate::model::Geometry;
        Some(match g {
            Geometry::Box { half_extents: h } => ColliderBuilder::cuboid(h.x as f32, h.y as f32, h.z as f32),
            Geometry::Sphere { radius } => ColliderBuilder::ball(*radius as f32),
            Geometry::Cylinder { radius, length } => {
                let shape = SharedShape::cylinder(*length as f32 / 2.0, *radius as f32);
                ColliderBuilder::compound(vec![(Pose::rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0)), shape)])
            }
            Geometry::Capsule { radius, length } => ColliderBuilder::capsule_z(*length as f32 / 2.0, *radius as f32),
            Geometry::Mesh { vertices, .. } => {
                let points: Vec<Vector> = vertices.iter().map(to_point).collect();
                ColliderBuilder::convex_hull(&points)?
            }
        })
    }

    /// rapier3d's free root takes its rotation from the body pose: nothing to do.
    pub fn free_root_angle(_pose: &Pose) -> Option<(usize, Real)> {
        None
    }
}

impl World {
    /// Adds the ground `t`: a half-space for [`Terrain::Flat`], else a heightfield sampled
    /// from [`Terrain::height`] every 5 cm over [`terrain::REGION`] (its triangles linear
    /// between the samples).
    ///
    /// [`Terrain::Flat`]: crate::sim::terrain::Terrain::Flat
    /// [`Terrain::height`]: crate::sim::terrain::Terrain::height
    /// [`terrain::REGION`]: crate::sim::terrain::REGION
    pub fn add_terrain(&mut self, t: &crate::sim::terrain::Terrain) -> Result<rapier::prelude::ColliderHandle, crate::sim::SimError> {
        use rapier::prelude::*;
        t.validate()?;
        if *t == crate::sim::terrain::Terrain::Flat {
            return Ok(self.add_ground(crate::sim::GroundKind::HalfSpace));
        }
        const CELL: f64 = 0.05;
        let (x0, x1, y0, y1) = crate::sim::terrain::REGION;
        let (nx, ny) = (((x1 - x0) / CELL).round() as usize + 1, ((y1 - y0) / CELL).round() as usize + 1);
        // Rows run along the heightfield's local z, which the rotation below turns onto
        // world −y; columns along x. Heights are local y, turned onto world z.
        let mut heights = parry::utils::Array2::zeros(ny, nx);
        for i in 0..ny {
            for j in 0..nx {
                let (x, y) = (x0 + j as f64 * CELL, y1 - i as f64 * CELL);
                heights[(i, j)] = t.height(x, y) as f32;
            }
        }
        let (sx, sy) = ((x1 - x0) as f32, (y1 - y0) as f32);
        let centre = Vector::new(((x0 + x1) / 2.0) as f32, ((y0 + y1) / 2.0) as f32, 0.0);
        let collider = ColliderBuilder::heightfield(heights, Vector::new(sx, 1.0, sy))
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
            .translation(centre)
            .friction(0.6)
            .build();
        let c = self.physics.colliders.insert(collider);
        self.ground.push(c);
        Ok(c)
    }

    /// The height of the highest ground under (x, y) (m), by a ray cast down from 100 m:
    /// what a walker sees of the ground. `None` off every ground.
    pub fn ground_height(&self, x: f64, y: f64) -> Option<f64> {
        // A ray straight down a heightfield's cell edge can miss it (parry 0.31): look again
        // 0.1 mm aside.
        const ASIDE: f64 = 1e-4;
        [(0.0, 0.0), (ASIDE, ASIDE), (-ASIDE, ASIDE)].iter().find_map(|(dx, dy)| self.ground_height_exactly(x + dx, y + dy))
    }

    fn ground_height_exactly(&self, x: f64, y: f64) -> Option<f64> {
        use parry::query::Ray;
        const TOP: f64 = 100.0;
        let ray = Ray::new(lift::to_point(&nalgebra::Point3::new(x, y, TOP)), -lift::UP);
        self.ground
            .iter()
            .filter_map(|&g| {
                let c = &self.physics.colliders[g];
                c.shape().cast_ray(c.position(), &ray, 2.0 * TOP as f32, true).map(|toi| TOP - toi as f64)
            })
            .fold(None, |best: Option<f64>, h| Some(best.map_or(h, |b| b.max(h))))
    }
}
