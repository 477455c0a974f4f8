//! Shared builders and independent numerical references for the dynamics tests.
#![allow(dead_code)]

use gaitlab::dynamics::{Dynamics, JointType};
use gaitlab::model::{Body, Joint, JointKind, Model, SpatialInertia};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

pub const G: f64 = 9.81;

/// Deterministic pseudo-random numbers in [-1, 1] (64-bit LCG).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407))
    }
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    pub fn vec(&mut self, n: usize, scale: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| scale * self.next())
    }
}

pub fn unit(x: f64, y: f64, z: f64) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(x, y, z))
}

pub fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]))
}

/// A rotated inertia tensor with principal moments (a, b, c) (triangle inequality holds
/// for the values used here).
pub fn inertia(abc: [f64; 3], rpy: [f64; 3]) -> Matrix3<f64> {
    let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    r.matrix() * Matrix3::from_diagonal(&Vector3::new(abc[0], abc[1], abc[2])) * r.matrix().transpose()
}

pub struct BodySpec {
    pub name: &'static str,
    pub parent: Option<usize>,
    pub kind: JointKind,
    pub origin: Isometry3<f64>,
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia: Matrix3<f64>,
    pub stiffness: f64,
    pub damping: f64,
}

pub fn body(s: BodySpec) -> Body {
    Body {
        name: s.name.to_string(),
        parent: s.parent,
        joint: Joint { damping: s.damping, stiffness: s.stiffness, ..Joint::new(format!("{}_joint", s.name), s.kind, s.origin) },
        inertia: SpatialInertia { mass: s.mass, com: Point3::new(s.com[0], s.com[1], s.com[2]), inertia_com: s.inertia },
        shapes: vec![],
        pads: vec![],
        visuals: vec![],
        merged_frames: vec![],
    }
}

fn simple(
    name: &'static str,
    parent: Option<usize>,
    kind: JointKind,
    origin: Isometry3<f64>,
    mass: f64,
    com: [f64; 3],
    inertia: Matrix3<f64>,
) -> Body {
    body(BodySpec { name, parent, kind, origin, mass, com, inertia, stiffness: 0.0, damping: 0.0 })
}

pub fn model(name: &str, bodies: Vec<Body>) -> Model {
    Model { name: name.to_string(), bodies, warnings: vec![], source: name.to_string() }
}

/// A single pendulum: revolute about y at the world origin, COM at (0, 0, −l).
pub fn pendulum(m: f64, l: f64, iyy: f64) -> Model {
    model(
        "pendulum",
        vec![simple(
            "bob",
            None,
            JointKind::Revolute { axis: unit(0.0, 1.0, 0.0) },
            Isometry3::identity(),
            m,
            [0.0, 0.0, -l],
            Matrix3::from_diagonal(&Vector3::new(iyy, iyy, 0.2 * iyy)),
        )],
    )
}

pub struct DoublePendulum {
    pub m1: f64,
    pub l1: f64,
    pub lc1: f64,
    pub i1: f64,
    pub m2: f64,
    pub lc2: f64,
    pub i2: f64,
}

pub const DP: DoublePendulum = DoublePendulum { m1: 1.3, l1: 0.8, lc1: 0.35, i1: 0.07, m2: 0.9, lc2: 0.4, i2: 0.05 };

/// A planar double pendulum swinging about y (closed forms in the tests).
pub fn double_pendulum(p: &DoublePendulum) -> Model {
    let ax = || JointKind::Revolute { axis: unit(0.0, 1.0, 0.0) };
    let tensor = |i: f64| Matrix3::from_diagonal(&Vector3::new(1.3 * i, i, 0.4 * i));
    model(
        "double_pendulum",
        vec![
            simple("upper", None, ax(), Isometry3::identity(), p.m1, [0.0, 0.0, -p.lc1], tensor(p.i1)),
            simple("lower", Some(0), ax(), Isometry3::translation(0.0, 0.0, -p.l1), p.m2, [0.0, 0.0, -p.lc2], tensor(p.i2)),
        ],
    )
}

/// A 3D double pendulum with skewed axes, offset COMs and rotated inertias.
pub fn double_pendulum_3d(stiffness: f64) -> Model {
    model(
        "double_pendulum_3d",
        vec![
            body(BodySpec {
                name: "a",
                parent: None,
                kind: JointKind::Revolute { axis: unit(0.2, 1.0, 0.1) },
                origin: pose([0.0, 0.0, 1.0], [0.1, 0.0, 0.3]),
                mass: 1.2,
                com: [0.05, 0.02, -0.3],
                inertia: inertia([0.03, 0.04, 0.02], [0.3, 0.2, 0.1]),
                stiffness,
                damping: 0.0,
            }),
            body(BodySpec {
                name: "b",
                parent: Some(0),
                kind: JointKind::Revolute { axis: unit(1.0, 0.3, 0.0) },
                origin: pose([0.02, 0.0, -0.6], [0.0, 0.4, 0.0]),
                mass: 0.8,
                com: [0.0, 0.04, -0.25],
                inertia: inertia([0.02, 0.015, 0.01], [0.5, -0.2, 0.7]),
                stiffness,
                damping: 0.0,
            }),
        ],
    )
}

/// A floating-base 3D tree with every joint kind: floating root, spherical,
/// skew revolute, prismatic, and a planar branch with a revolute child.
pub fn chain3d(stiffness: f64) -> Model {
    let b = |name, parent, kind, origin, mass, com, ii| {
        body(BodySpec { name, parent, kind, origin, mass, com, inertia: ii, stiffness, damping: 0.0 })
    };
    model(
        "chain3d",
        vec![
            body(BodySpec {
                name: "base",
                parent: None,
                kind: JointKind::Floating,
                origin: pose([0.1, -0.2, 1.0], [0.2, -0.1, 0.4]),
                mass: 3.0,
                com: [0.03, -0.02, 0.05],
                inertia: inertia([0.05, 0.06, 0.04], [0.1, 0.2, 0.3]),
                stiffness: 0.0,
                damping: 0.0,
            }),
            b(
                "ball",
                Some(0),
                JointKind::Spherical,
                pose([0.0, 0.1, -0.15], [0.3, 0.0, -0.2]),
                1.1,
                [0.01, 0.02, -0.2],
                inertia([0.02, 0.025, 0.01], [0.4, 0.1, 0.0]),
            ),
            b(
                "hinge",
                Some(1),
                JointKind::Revolute { axis: unit(0.3, 1.0, -0.2) },
                pose([0.0, 0.0, -0.4], [0.0, 0.2, 0.1]),
                0.9,
                [0.0, -0.03, -0.18],
                inertia([0.012, 0.015, 0.006], [-0.2, 0.3, 0.5]),
            ),
            b(
                "slider",
                Some(2),
                JointKind::Prismatic { axis: unit(0.1, 0.2, 1.0) },
                pose([0.02, 0.0, -0.35], [0.1, -0.3, 0.2]),
                0.5,
                [0.02, 0.01, -0.05],
                inertia([0.004, 0.005, 0.003], [0.6, 0.0, -0.4]),
            ),
            b(
                "plane",
                Some(0),
                JointKind::Planar { normal: unit(0.0, 0.6, 0.8) },
                pose([0.2, 0.0, 0.1], [0.0, 0.0, 0.5]),
                0.7,
                [0.05, 0.03, 0.02],
                inertia([0.006, 0.008, 0.005], [0.2, 0.4, -0.1]),
            ),
            b(
                "tip",
                Some(4),
                JointKind::Revolute { axis: unit(1.0, 0.0, 0.0) },
                pose([0.15, 0.0, 0.05], [0.0, 0.0, 0.0]),
                0.4,
                [0.1, 0.0, 0.0],
                inertia([0.001, 0.003, 0.0025], [0.0, 0.1, 0.2]),
            ),
        ],
    )
}

/// A 7-link planar biped-like tree (sagittal plane x–z, rotations about y): a planar
/// root (HAT with pelvis), and hip, knee, ankle revolutes on each leg (9 dofs, as the
/// model of Fig. 3.1).
pub fn biped7() -> Model {
    let y = || JointKind::Revolute { axis: unit(0.0, 1.0, 0.0) };
    let seg = |m: f64, l: f64| Matrix3::from_diagonal(&Vector3::new(m * l * l / 12.0, m * l * l / 12.0, 0.02 * m * l * l));
    let mut bodies = vec![simple(
        "hat",
        None,
        JointKind::Planar { normal: unit(0.0, 1.0, 0.0) },
        pose([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]),
        40.0,
        [0.0, 0.0, 0.3],
        seg(40.0, 0.8),
    )];
    for (k, side) in [(0usize, -0.1), (1, 0.1)] {
        let hip = bodies.len();
        let names = [["thigh_l", "shank_l", "foot_l"], ["thigh_r", "shank_r", "foot_r"]][k];
        bodies.push(simple(names[0], Some(0), y(), pose([0.0, side, 0.0], [0.0, 0.0, 0.0]), 8.0, [0.0, 0.0, -0.2], seg(8.0, 0.45)));
        bodies.push(simple(names[1], Some(hip), y(), pose([0.0, 0.0, -0.45], [0.0, 0.0, 0.0]), 3.5, [0.0, 0.0, -0.19], seg(3.5, 0.43)));
        bodies.push(simple(
            names[2],
            Some(hip + 1),
            y(),
            pose([0.0, 0.0, -0.43], [0.0, 0.0, 0.0]),
            1.0,
            [0.05, 0.0, -0.04],
            seg(1.0, 0.22),
        ));
    }
    model("biped7", bodies)
}

/// A random state: `q = neutral ⊕ ξ` (so quaternions are unit), `v` in [-s, s].
pub fn random_state(d: &Dynamics, seed: u64, s: f64) -> (DVector<f64>, DVector<f64>) {
    let mut r = Rng::new(seed);
    let q = d.integrate(&d.neutral_configuration(), &r.vec(d.nv(), 1.0), 1.0).unwrap();
    (q, r.vec(d.nv(), s))
}

pub fn e(n: usize, k: usize) -> DVector<f64> {
    let mut x = DVector::zeros(n);
    x[k] = 1.0;
    x
}

/// Frame Jacobian `[linear; angular]` by central differences of forward kinematics
/// along each velocity direction (`q ⊕ ±h e_k`).
pub fn fd_frame_jacobian(d: &Dynamics, q: &DVector<f64>, body: usize, point: &Point3<f64>) -> DMatrix<f64> {
    let h = 1e-6;
    let mut j = DMatrix::zeros(6, d.nv());
    for k in 0..d.nv() {
        let xp = d.body_pose(&d.integrate(q, &e(d.nv(), k), h).unwrap(), body).unwrap();
        let xm = d.body_pose(&d.integrate(q, &e(d.nv(), k), -h).unwrap(), body).unwrap();
        let dp = (xp * point - xm * point) / (2.0 * h);
        let dw = (xp.rotation * xm.rotation.inverse()).scaled_axis() / (2.0 * h);
        for r in 0..3 {
            j[(r, k)] = dp[r];
            j[(r + 3, k)] = dw[r];
        }
    }
    j
}

/// `J̇ v` by central differences of `J(q(t)) v` along `q(t) = q ⊕ v t` (constant `v`).
pub fn fd_jdot_v(d: &Dynamics, q: &DVector<f64>, v: &DVector<f64>, body: usize, point: &Point3<f64>) -> DVector<f64> {
    let h = 1e-6;
    let jp = d.frame_jacobian(&d.integrate(q, v, h).unwrap(), body, point).unwrap();
    let jm = d.frame_jacobian(&d.integrate(q, v, -h).unwrap(), body, point).unwrap();
    (jp - jm) * v / (2.0 * h)
}

/// Total mechanical energy: kinetic + gravity + joint springs.
pub fn energy(d: &Dynamics, q: &DVector<f64>, v: &DVector<f64>) -> f64 {
    d.kinetic_energy(q, v).unwrap() + d.potential_energy(q).unwrap() + d.spring_potential_energy(q).unwrap()
}

/// Inverse left Jacobian of SO(3): `φ̇ = J_l⁻¹(φ) ω` for `R = exp(φ) R0` with spatial ω.
fn so3_left_jacobian_inv(phi: &Vector3<f64>) -> Matrix3<f64> {
    let th = phi.norm();
    let k = phi.cross_matrix();
    let c = if th < 1e-4 { 1.0 / 12.0 + th * th / 720.0 } else { 1.0 / (th * th) - (1.0 + th.cos()) / (2.0 * th * th.sin()) };
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// `ξ̇` from `v` in the exponential chart `q = q0 ⊕ ξ` (identity on Euclidean blocks).
fn dexp_inv(d: &Dynamics, xi: &DVector<f64>, v: &DVector<f64>) -> DVector<f64> {
    let mut out = v.clone();
    for s in &d.layout().slots {
        let o = match s.kind {
            JointType::Spherical => s.v_offset,
            JointType::Floating => s.v_offset + 3,
            _ => continue,
        };
        let phi = Vector3::new(xi[o], xi[o + 1], xi[o + 2]);
        let w = so3_left_jacobian_inv(&phi) * Vector3::new(v[o], v[o + 1], v[o + 2]);
        out.fixed_rows_mut::<3>(o).copy_from(&w);
    }
    out
}

/// One 4th-order Runge–Kutta–Munthe-Kaas step: classical RK4 in the exponential chart
/// `q = q0 ⊕ ξ` around the current configuration, so quaternion joints keep 4th order.
/// Generalized accelerations `q̈(q, q̇, t)`.
pub type Acceleration<'a> = dyn Fn(&DVector<f64>, &DVector<f64>, f64) -> DVector<f64> + 'a;

pub fn rk4_step(d: &Dynamics, q: &DVector<f64>, v: &DVector<f64>, t: f64, h: f64, acc: &Acceleration<'_>) -> (DVector<f64>, DVector<f64>) {
    let at = |xi: &DVector<f64>| d.integrate(q, xi, 1.0).unwrap();
    let a1 = acc(q, v, t);
    let x1 = v.clone();
    let (xi2, v2) = (&x1 * (h / 2.0), v + &a1 * (h / 2.0));
    let a2 = acc(&at(&xi2), &v2, t + h / 2.0);
    let x2 = dexp_inv(d, &xi2, &v2);
    let (xi3, v3) = (&x2 * (h / 2.0), v + &a2 * (h / 2.0));
    let a3 = acc(&at(&xi3), &v3, t + h / 2.0);
    let x3 = dexp_inv(d, &xi3, &v3);
    let (xi4, v4) = (&x3 * h, v + &a3 * h);
    let a4 = acc(&at(&xi4), &v4, t + h);
    let x4 = dexp_inv(d, &xi4, &v4);
    let xi = (x1 + x2 * 2.0 + x3 * 2.0 + x4) * (h / 6.0);
    (at(&xi), v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0))
}

pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.amax()
}
