//! The immutable kinematic tree every engine-facing layer is built from.
//!
//! A [`Model`] is plain data: bodies in topological order (a parent's index is
//! always smaller than its children's), each joined to its parent by exactly one
//! [`Joint`]. Fixed joints are merged away when a model is built, so every joint
//! here moves (except a root [`JointKind::Fixed`] to the world). Mutable state
//! (joint coordinates, velocities) lives elsewhere; see `dynamics`.
//!
//! Frames follow URDF: x forward, y left, z up. A body's frame is its URDF link
//! frame; at zero joint coordinates it coincides with its joint frame.

use nalgebra::{Isometry3, Matrix3, Point3, Unit, Vector3};

/// A whole model: a tree of rigid bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    /// Bodies in topological order; `bodies[0]` is the root.
    pub bodies: Vec<Body>,
    /// Non-fatal findings while building (skipped meshes, ignored tags).
    pub warnings: Vec<String>,
    /// Where the model came from (its file, or a label): later errors name it.
    pub source: String,
}

/// One rigid body (a URDF link, together with every link fixed to it).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    /// Index of the parent body; `None` for the root.
    pub parent: Option<usize>,
    /// The joint from the parent (or, for the root, from the world) to this body.
    pub joint: Joint,
    pub inertia: SpatialInertia,
    /// Collision geometry, in this body's frame.
    pub shapes: Vec<Shape>,
    /// Visual geometry (URDF `<visual>`), in this body's frame: drawn, never collided.
    pub visuals: Vec<Shape>,
    /// Volumetric foot pads, in this body's frame.
    pub pads: Vec<PadSpec>,
    /// Frames of links merged into this body by fixed joints, in this body's frame.
    pub merged_frames: Vec<(String, Isometry3<f64>)>,
}

/// Mass properties of a body, expressed in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Point3<f64>,
    /// Inertia tensor about the centre of mass, in body-frame axes.
    pub inertia_com: Matrix3<f64>,
}

impl SpatialInertia {
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        com: Point3::new(0.0, 0.0, 0.0),
        inertia_com: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Pose of the joint frame in the parent body frame (URDF `<origin>`); for the
    /// root, the base pose in the world at zero coordinates.
    pub origin: Isometry3<f64>,
    /// Position limits `(lower, upper)` (rad or m), if any.
    pub limits: Option<(f64, f64)>,
    /// Effort limit (N m or N): applied torques saturate here.
    pub effort: Option<f64>,
    /// Velocity limit (rad/s or m/s), informational.
    pub velocity: Option<f64>,
    /// Viscous damping (N m s/rad or N s/m), URDF `<dynamics damping>`.
    pub damping: f64,
    /// Coulomb friction (N m or N), URDF `<dynamics friction>`.
    pub friction: f64,
    /// Parallel spring stiffness (N m/rad), e.g. the flexible midfoot of Table B.1;
    /// the spring's rest position is zero.
    pub stiffness: f64,
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// A joint with no limits, no effort limit and no passive elements.
    pub fn new(name: impl Into<String>, kind: JointKind, origin: Isometry3<f64>) -> Joint {
        Joint {
            name: name.into(),
            kind,
            origin,
            limits: None,
            effort: None,
            velocity: None,
            damping: 0.0,
            friction: 0.0,
            stiffness: 0.0,
            mimic: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// Only for a root welded to the world.
    Fixed,
    /// Rotation about `axis` (joint frame); `continuous` joints are revolute without limits.
    Revolute {
        axis: Unit<Vector3<f64>>,
    },
    Prismatic {
        axis: Unit<Vector3<f64>>,
    },
    /// Ball joint (non-standard URDF `spherical`).
    Spherical,
    /// Six degrees of freedom (a free root gets one).
    Floating,
    /// Translation in the plane normal to `normal` plus rotation about it.
    Planar {
        normal: Unit<Vector3<f64>>,
    },
}

impl JointKind {
    /// Number of velocity degrees of freedom.
    pub fn dofs(&self) -> usize {
        match self {
            JointKind::Fixed => 0,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Spherical | JointKind::Planar { .. } => 3,
            JointKind::Floating => 6,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The joint this one follows: `q = multiplier * q_leader + offset`.
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// Collision or visual geometry in a body frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub name: Option<String>,
    pub pose: Isometry3<f64>,
    pub geometry: Geometry,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Box {
        half_extents: Vector3<f64>,
    },
    Sphere {
        radius: f64,
    },
    /// Axis along the shape frame's z (URDF convention).
    Cylinder {
        radius: f64,
        length: f64,
    },
    /// Axis along the shape frame's z; `length` excludes the end caps.
    Capsule {
        radius: f64,
        length: f64,
    },
    /// A loaded triangle mesh, already scaled, in the shape frame.
    Mesh {
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
    },
}

/// A volumetric sphere foot pad declared on a body (Eqs. 4.1–4.2, Table B.1).
#[derive(Clone, Debug, PartialEq)]
pub struct PadSpec {
    pub name: String,
    /// Sphere centre in the body frame.
    pub center: Point3<f64>,
    /// Sphere radius R (m).
    pub radius: f64,
    /// Volumetric stiffness k (N/m³).
    pub stiffness: f64,
    /// Hunt–Crossley style damping a (s/m).
    pub damping: f64,
    /// Static and dynamic friction coefficients and their transition speeds (m/s).
    pub mu_static: f64,
    pub mu_dynamic: f64,
    pub v_static: f64,
    pub v_dynamic: f64,
    /// Normal force law; `Volumetric` uses `stiffness`, `damping` and `radius`.
    pub law: PadLaw,
}

/// Which normal force law a pad follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PadLaw {
    /// Gonthier volumetric sphere, `f_N = k V (1 + a v_N)` (Eq. 4.1).
    Volumetric,
    /// Hunt–Crossley point at `center` (radius 0), `f_n = k y^p + c(y) ẏ` (Eq. 3.1) with the
    /// damping ramped from 0 to `c_max` over depth `y_max` (Table A.2: `y_1`).
    HuntCrossley { k: f64, p: f64, c_max: f64, y_max: f64 },
}

impl Model {
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Total velocity degrees of freedom (a floating base counts 6).
    pub fn dofs(&self) -> usize {
        self.bodies.iter().map(|b| b.joint.kind.dofs()).sum()
    }

    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }

    /// `body` and every body above it, up to the root.
    pub fn chain_to_root(&self, body: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(body), |&b| self.bodies[b].parent)
    }
}

/// Which side of the body a link is on, by the usual URDF naming (`thigh_l`, `l_knee`,
/// `shank_r_lower`, `left_foot`): what drawings colour the two sides by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodySide {
    Left,
    Right,
    Centre,
}

pub fn body_side(name: &str) -> BodySide {
    let n = name.to_ascii_lowercase();
    let named = |s: char, word: &str| {
        n.ends_with(&format!("_{s}")) || n.starts_with(&format!("{s}_")) || n.contains(&format!("_{s}_")) || n.contains(word)
    };
    if named('l', "left") {
        BodySide::Left
    } else if named('r', "right") {
        BodySide::Right
    } else {
        BodySide::Centre
    }
}
