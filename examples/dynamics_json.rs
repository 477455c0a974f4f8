//! Prints, as JSON, a few small models (their parameters) together with the mass
//! matrix, bias forces, gravity forces and inverse dynamics that `gaitlab::dynamics`
//! computes for them, so an independent library can check the numbers:
//!
//!     cargo run --example dynamics_json > dyn.json
//!     python3 scripts/crosscheck_pinocchio.py dyn.json
//!
//! Joint velocities follow `gaitlab::dynamics` conventions (spherical and floating
//! angular velocities in the joint frame, floating linear velocity of the origin).

use gaitlab::dynamics::{Dynamics, JointType};
use gaitlab::model::{Body, Joint, JointKind, Model, SpatialInertia};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use serde_json::{Value, json};

fn rot_inertia(abc: [f64; 3], rpy: [f64; 3]) -> Matrix3<f64> {
    let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    r.matrix() * Matrix3::from_diagonal(&Vector3::from(abc)) * r.matrix().transpose()
}

#[allow(clippy::too_many_arguments)] // one row of the table of bodies below
fn body(
    name: &str,
    parent: Option<usize>,
    kind: JointKind,
    xyz: [f64; 3],
    rpy: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: Matrix3<f64>,
) -> Body {
    Body {
        name: name.into(),
        parent,
        joint: Joint::new(
            format!("{name}_joint"),
            kind,
            Isometry3::from_parts(Translation3::from(Vector3::from(xyz)), UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2])),
        ),
        inertia: SpatialInertia { mass, com: Point3::from(com), inertia_com: inertia },
        shapes: vec![],
        pads: vec![],
        visuals: vec![],
        merged_frames: vec![],
    }
}

fn axis(x: f64, y: f64, z: f64) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(x, y, z))
}

fn models() -> Vec<Model> {
    let rev = |x, y, z| JointKind::Revolute { axis: axis(x, y, z) };
    let pri = |x, y, z| JointKind::Prismatic { axis: axis(x, y, z) };
    let m = |name: &str, bodies| Model { name: name.into(), bodies, warnings: vec![], source: name.into() };
    vec![
        m(
            "double_pendulum_3d",
            vec![
                body(
                    "a",
                    None,
                    rev(0.2, 1.0, 0.1),
                    [0.0, 0.0, 1.0],
                    [0.1, 0.0, 0.3],
                    1.2,
                    [0.05, 0.02, -0.3],
                    rot_inertia([0.03, 0.04, 0.02], [0.3, 0.2, 0.1]),
                ),
                body(
                    "b",
                    Some(0),
                    rev(1.0, 0.3, 0.0),
                    [0.02, 0.0, -0.6],
                    [0.0, 0.4, 0.0],
                    0.8,
                    [0.0, 0.04, -0.25],
                    rot_inertia([0.02, 0.015, 0.01], [0.5, -0.2, 0.7]),
                ),
            ],
        ),
        m(
            "branched_rp_tree",
            vec![
                body(
                    "l0",
                    None,
                    rev(0.0, 0.0, 1.0),
                    [0.0, 0.0, 0.5],
                    [0.0, 0.0, 0.0],
                    2.0,
                    [0.0, 0.01, 0.1],
                    rot_inertia([0.02, 0.03, 0.025], [0.0, 0.1, 0.0]),
                ),
                body(
                    "l1",
                    Some(0),
                    rev(0.0, 1.0, 0.0),
                    [0.0, 0.0, 0.2],
                    [0.2, 0.0, 0.0],
                    1.5,
                    [0.1, 0.0, 0.02],
                    rot_inertia([0.01, 0.012, 0.008], [0.3, 0.0, 0.2]),
                ),
                body(
                    "l2",
                    Some(1),
                    pri(1.0, 0.1, 0.0),
                    [0.3, 0.0, 0.0],
                    [0.0, 0.3, 0.1],
                    0.7,
                    [0.05, 0.0, 0.0],
                    rot_inertia([0.004, 0.005, 0.003], [0.2, 0.2, 0.2]),
                ),
                body(
                    "l3",
                    Some(2),
                    rev(0.3, -0.4, 0.8),
                    [0.1, 0.02, 0.0],
                    [0.1, -0.2, 0.0],
                    0.5,
                    [0.0, 0.03, 0.04],
                    rot_inertia([0.002, 0.003, 0.0025], [0.0, 0.5, 0.1]),
                ),
                body(
                    "l4",
                    Some(0),
                    rev(1.0, 0.0, 0.0),
                    [0.0, 0.1, 0.0],
                    [0.0, 0.0, 0.5],
                    0.9,
                    [0.0, 0.1, 0.0],
                    rot_inertia([0.006, 0.002, 0.006], [0.1, 0.0, 0.0]),
                ),
                body(
                    "l5",
                    Some(4),
                    pri(0.0, 0.0, 1.0),
                    [0.0, 0.2, 0.0],
                    [0.0, 0.0, 0.0],
                    0.3,
                    [0.0, 0.0, 0.02],
                    rot_inertia([0.001, 0.001, 0.0005], [0.0, 0.0, 0.3]),
                ),
            ],
        ),
        m(
            "floating_ball_chain",
            vec![
                body(
                    "base",
                    None,
                    JointKind::Floating,
                    [0.1, -0.2, 1.0],
                    [0.2, -0.1, 0.4],
                    3.0,
                    [0.03, -0.02, 0.05],
                    rot_inertia([0.05, 0.06, 0.04], [0.1, 0.2, 0.3]),
                ),
                body(
                    "ball",
                    Some(0),
                    JointKind::Spherical,
                    [0.0, 0.1, -0.15],
                    [0.3, 0.0, -0.2],
                    1.1,
                    [0.01, 0.02, -0.2],
                    rot_inertia([0.02, 0.025, 0.01], [0.4, 0.1, 0.0]),
                ),
                body(
                    "hinge",
                    Some(1),
                    rev(0.3, 1.0, -0.2),
                    [0.0, 0.0, -0.4],
                    [0.0, 0.2, 0.1],
                    0.9,
                    [0.0, -0.03, -0.18],
                    rot_inertia([0.012, 0.015, 0.006], [-0.2, 0.3, 0.5]),
                ),
                body(
                    "slider",
                    Some(2),
                    pri(0.1, 0.2, 1.0),
                    [0.02, 0.0, -0.35],
                    [0.1, -0.3, 0.2],
                    0.5,
                    [0.02, 0.01, -0.05],
                    rot_inertia([0.004, 0.005, 0.003], [0.6, 0.0, -0.4]),
                ),
            ],
        ),
    ]
}

fn vecj(v: &DVector<f64>) -> Value {
    json!(v.iter().copied().collect::<Vec<f64>>())
}

fn matj(m: &DMatrix<f64>) -> Value {
    json!((0..m.nrows()).map(|r| m.row(r).iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    for (k, model) in models().into_iter().enumerate() {
        let d = Dynamics::new(&model)?;
        // A deterministic, non-trivial state: q = neutral ⊕ ξ.
        let xi = DVector::from_fn(d.nv(), |i, _| 0.7 * ((i + 3 * k) as f64 * 1.3).sin());
        let q = d.integrate(&d.neutral_configuration(), &xi, 1.0)?;
        let v = DVector::from_fn(d.nv(), |i, _| 1.1 * ((i + k) as f64 * 0.9 + 0.4).cos());
        let a = DVector::from_fn(d.nv(), |i, _| 2.0 * ((i + 2 * k) as f64 * 0.7 - 0.2).sin());
        let bodies: Vec<Value> = model
            .bodies
            .iter()
            .zip(&d.layout().slots)
            .map(|(b, s)| {
                let (kind, ax) = match &b.joint.kind {
                    JointKind::Revolute { axis } => ("revolute", axis.into_inner()),
                    JointKind::Prismatic { axis } => ("prismatic", axis.into_inner()),
                    _ if s.kind == JointType::Spherical => ("spherical", Vector3::zeros()),
                    _ if s.kind == JointType::Floating => ("floating", Vector3::zeros()),
                    _ => ("unsupported", Vector3::zeros()),
                };
                let o = &b.joint.origin;
                json!({
                    "name": b.name,
                    "parent": b.parent,
                    "joint": kind,
                    "axis": [ax.x, ax.y, ax.z],
                    "origin_xyz": o.translation.vector.iter().copied().collect::<Vec<f64>>(),
                    "origin_quat_xyzw": o.rotation.coords.iter().copied().collect::<Vec<f64>>(),
                    "mass": b.inertia.mass,
                    "com": b.inertia.com.coords.iter().copied().collect::<Vec<f64>>(),
                    "inertia": (0..3).map(|r| (0..3).map(|c| b.inertia.inertia_com[(r, c)]).collect::<Vec<f64>>()).collect::<Vec<_>>(),
                    "q_offset": s.q_offset, "nq": s.nq, "v_offset": s.v_offset, "nv": s.nv,
                })
            })
            .collect();
        let z = DVector::zeros(d.nv());
        out.push(json!({
            "name": model.name,
            "gravity": d.gravity().iter().copied().collect::<Vec<f64>>(),
            "bodies": bodies,
            "q": vecj(&q), "v": vecj(&v), "a": vecj(&a),
            "mass_matrix": matj(&d.mass_matrix(&q)?),
            "bias_forces": vecj(&d.bias_forces(&q, &v)?),
            "gravity_forces": vecj(&d.inverse_dynamics(&q, &z, &z, &[])?),
            "inverse_dynamics": vecj(&d.inverse_dynamics(&q, &v, &a, &[])?),
            "kinetic_energy": d.kinetic_energy(&q, &v)?,
            "com": d.center_of_mass(&q)?.coords.iter().copied().collect::<Vec<f64>>(),
        }));
    }
    println!("{}", serde_json::to_string_pretty(&Value::Array(out))?);
    Ok(())
}
