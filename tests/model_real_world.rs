//! Every real-world URDF in tests/data loads, with the link/dof/mass counts of its README,
//! and fixed-joint merging keeps mass, COM and inertia exact (checked against an
//! independent computation from urdf-rs's own reading of the file).

use gaitlab::model::*;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// The real-world inputs, copied into the repository (`tests/data/README.md`).
const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn load(name: &str, opts: &LoadOptions) -> Model {
    load_file(format!("{DIR}/{name}"), opts).unwrap_or_else(|e| panic!("{e}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Mass, COM and inertia about the COM of all links, in the root link frame, computed
/// from urdf-rs's structures with plain formulas (no gaitlab code).
fn independent(robot: &urdf_rs::Robot) -> (f64, Point3<f64>, Matrix3<f64>) {
    let pose = |p: &urdf_rs::Pose| {
        Isometry3::from_parts(
            Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
        )
    };
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = robot.links.iter().find(|l| !children.contains(&l.name.as_str())).unwrap();
    let mut world: HashMap<String, Isometry3<f64>> = HashMap::new();
    world.insert(root.name.clone(), Isometry3::identity());
    while world.len() < robot.links.len() {
        for j in &robot.joints {
            if let (Some(p), false) = (world.get(&j.parent.link).copied(), world.contains_key(&j.child.link)) {
                world.insert(j.child.link.clone(), p * pose(&j.origin));
            }
        }
    }
    let mut m = 0.0;
    let mut mc = Vector3::zeros();
    for l in &robot.links {
        let t = world[&l.name] * pose(&l.inertial.origin);
        m += l.inertial.mass.value;
        mc += t.translation.vector * l.inertial.mass.value;
    }
    let c = mc / m;
    let mut i_c = Matrix3::zeros();
    for l in &robot.links {
        let t = world[&l.name] * pose(&l.inertial.origin);
        let r = t.rotation.to_rotation_matrix().into_inner();
        let iv = &l.inertial.inertia;
        let local = Matrix3::new(iv.ixx, iv.ixy, iv.ixz, iv.ixy, iv.iyy, iv.iyz, iv.ixz, iv.iyz, iv.izz);
        let d = t.translation.vector - c;
        let mi = l.inertial.mass.value;
        i_c += r * local * r.transpose() + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * mi;
    }
    (m, Point3::from(c), i_c)
}

/// The same quantities from the merged model.
fn merged(model: &Model) -> (f64, Point3<f64>, Matrix3<f64>) {
    let poses = zero_poses(model);
    let root_inv = poses[0].inverse();
    let parts: Vec<SpatialInertia> =
        model.bodies.iter().zip(&poses).map(|(b, p)| mass::transform_inertia(&(root_inv * p), &b.inertia)).collect();
    let all = mass::combine(&parts);
    (all.mass, all.com, all.inertia_com)
}

fn check_against_urdf_rs(file: &str, model: &Model) {
    let robot = urdf_rs::read_file(format!("{DIR}/{file}")).unwrap();
    let (m0, c0, i0) = independent(&robot);
    let (m1, c1, i1) = merged(model);
    assert!(rel(m1, m0) < 1e-12, "{file}: mass {m1} vs {m0}");
    assert!((c1 - c0).norm() < 1e-12, "{file}: COM {c1} vs {c0}");
    let scale = i0.abs().max();
    assert!((i1 - i0).abs().max() < 1e-10 * scale, "{file}: inertia\n{i1}\nvs\n{i0}");
}

#[test]
fn unitree_h1_counts_mass_and_merging() {
    let m = load("unitree_h1.urdf", &LoadOptions::default());
    // README: 25 links, 19 revolute + 5 fixed joints, 59.3 kg, free root `pelvis`.
    assert_eq!(m.bodies.len(), 25 - 5);
    assert_eq!(m.dofs(), 6 + 19);
    assert!((m.total_mass() - 59.3).abs() < 0.05, "{}", m.total_mass());
    assert_eq!(m.bodies[0].name, "pelvis");
    assert_eq!(m.bodies[0].joint.kind, JointKind::Floating);
    let merged: usize = m.bodies.iter().map(|b| b.merged_frames.len()).sum();
    assert_eq!(merged, 5);
    assert!(m.warnings.iter().any(|w| w.contains("mujoco")), "{:?}", m.warnings);
    // Effort limits become torque saturation values.
    let knee = m.bodies.iter().find(|b| b.joint.name == "left_knee_joint").unwrap();
    assert!(knee.joint.effort.is_some_and(|e| e > 0.0));
    check_against_urdf_rs("unitree_h1.urdf", &m);
    // Parent indices are topological.
    for (i, b) in m.bodies.iter().enumerate() {
        if let Some(p) = b.parent {
            assert!(p < i);
        }
    }
}

#[test]
fn atlas_counts_mass_merging_and_point_pads() {
    let opts = LoadOptions { points_to_pads: Some(PointPadRule { radius: 0.01, ..PointPadRule::default() }), ..LoadOptions::default() };
    let m = load("atlas_minimal_contact.urdf", &opts);
    // README: 60 links (17 massless), 30 revolute + 29 fixed joints, 175.1 kg.
    assert_eq!(m.bodies.len(), 60 - 29);
    assert_eq!(m.dofs(), 6 + 30);
    assert!((m.total_mass() - 175.1).abs() < 0.05, "{}", m.total_mass());
    check_against_urdf_rs("atlas_minimal_contact.urdf", &m);
    // 8 zero-radius spheres per foot became pads; nothing else collides.
    for foot in ["l_foot", "r_foot"] {
        let b = &m.bodies[m.body_index(foot).unwrap()];
        assert_eq!(b.pads.len(), 8, "{foot}");
        assert!(b.shapes.is_empty());
        // Each pad's lowest point is where the point contact was: raise by R along z.
        for p in &b.pads {
            assert!((p.radius - 0.01).abs() < 1e-15);
            assert!((p.center.z - (-0.07645 + 0.01)).abs() < 1e-12, "{}", p.center);
        }
    }
    // 29 merged links plus Drake's 6 <frame> tags.
    let frames: usize = m.bodies.iter().map(|b| b.merged_frames.len()).sum();
    assert_eq!(frames, 29 + 6);
    assert!(m.warnings.iter().any(|w| w.contains("gazebo")));
    assert!(m.warnings.iter().any(|w| w.contains("transmission")));
    // Without the rule the zero spheres stay ordinary shapes.
    let plain = load("atlas_minimal_contact.urdf", &LoadOptions::default());
    assert_eq!(plain.bodies.iter().map(|b| b.pads.len()).sum::<usize>(), 0);
    assert_eq!(plain.bodies[plain.body_index("l_foot").unwrap()].shapes.len(), 8);
}

#[test]
fn compass_gait_world_root_and_planar_chain() {
    let m = load("compass_gait.urdf", &LoadOptions::default());
    // README: world (never declared) → fixed ramp pitched 0.04 rad → prismatic x →
    // prismatic z → continuous hip; 1.2 kg.
    assert!((m.total_mass() - 1.2).abs() < 1e-12);
    assert_eq!(m.dofs(), 4);
    assert_eq!(m.bodies[0].name, "ground");
    assert_eq!(m.bodies[0].joint.kind, JointKind::Fixed);
    let (_, pitch, _) = m.bodies[0].joint.origin.rotation.euler_angles();
    assert!((pitch - 0.04).abs() < 1e-12);
    // body is welded to stance_leg: 0.1 kg at z = 0.5 plus 1 kg at z = 1 + 1 (link + inertial origin).
    let stance = &m.bodies[m.body_index("stance_leg").unwrap()];
    assert!((stance.inertia.mass - 1.1).abs() < 1e-12);
    assert!((stance.inertia.com.z - (0.1 * 0.5 + 1.0 * 2.0) / 1.1).abs() < 1e-12);
    // Point masses: inertia about the COM is m d² about x and y.
    let d1: f64 = 0.5 - stance.inertia.com.z;
    let d2: f64 = 2.0 - stance.inertia.com.z;
    let ixx = 0.1 * d1 * d1 + 1.0 * d2 * d2;
    assert!((stance.inertia.inertia_com[(0, 0)] - ixx).abs() < 1e-12);
    assert!(stance.inertia.inertia_com[(2, 2)].abs() < 1e-15);
    // Massless prismatic links are kept: they carry the legs.
    assert_eq!(m.bodies[m.body_index("floating_base_x").unwrap()].inertia.mass, 0.0);
    // Planar: everything moves in the x–z plane (ramp pitch is about y); axes are −y.
    let p = check_planar(&m, None).unwrap();
    assert!((p.normal.y - 1.0).abs() < 1e-12);
    let hip = m.body_index("swing_leg").unwrap();
    assert_eq!(p.joints[hip], PlanarJoint::Revolute { sign: 1.0 });
    match &p.joints[m.body_index("floating_base_x").unwrap()] {
        PlanarJoint::Prismatic { dir } => {
            // The ramp pitch tilts the x slide by 0.04 rad in the plane.
            assert!((dir.x - 0.04f64.cos()).abs() < 1e-12 && (dir.y + 0.04f64.sin()).abs() < 1e-12, "{dir}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn planar_check_names_the_first_out_of_plane_joint() {
    let m = load("unitree_h1.urdf", &LoadOptions::default());
    let y = nalgebra::Unit::new_normalize(Vector3::y());
    match check_planar(&m, Some(y)) {
        Err(ModelError::OutOfPlane { joint, .. }) => assert_eq!(joint, "left_hip_yaw_joint"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn h1_foot_boxes_become_corner_pads() {
    let opts = LoadOptions {
        boxes_to_pads: Some(BoxPadRule {
            links: vec!["left_ankle_link".into(), "right_ankle_link".into()],
            radius: 0.005,
            params: PadParams::HEEL,
        }),
        ..LoadOptions::default()
    };
    let m = load("unitree_h1.urdf", &opts);
    let b = &m.bodies[m.body_index("left_ankle_link").unwrap()];
    assert_eq!(b.pads.len(), 4);
    assert!(!b.shapes.iter().any(|s| matches!(s.geometry, Geometry::Box { .. })));
    // Box 0.28 × 0.03 × 0.024 at (0.05, 0, −0.05): pads inset by R from the sides and bottom.
    let mut xs: Vec<f64> = b.pads.iter().map(|p| p.center.x).collect();
    xs.sort_by(f64::total_cmp);
    assert!((xs[0] - (0.05 - 0.14 + 0.005)).abs() < 1e-12 && (xs[3] - (0.05 + 0.14 - 0.005)).abs() < 1e-12);
    for p in &b.pads {
        assert!((p.center.z - (-0.05 - 0.012 + 0.005)).abs() < 1e-12);
        assert!((p.center.y.abs() - (0.015 - 0.005)).abs() < 1e-12);
        // The pad's lowest point is the box bottom.
        assert!((p.center.z - p.radius - (-0.062)).abs() < 1e-12);
    }
}

/// `inspect`'s COM for a model rooted at `world`: in the world frame, the fixed joint's
/// rotation included. By hand from the file (urdf-rs refuses its inertia-less links): in
/// the ramp frame 0.1 kg at z = 0.5 (stance leg), 1 kg at 1 + 1 (body), 0.1 kg at
/// 1 − 0.5 (swing leg on the hip at the body link's frame), the ramp pitched 0.04 rad.
#[test]
fn a_world_rooted_models_com_is_in_the_world_frame() {
    let m = load("compass_gait.urdf", &LoadOptions::default());
    let z = (0.1 * 0.5 + 1.0 * 2.0 + 0.1 * 0.5) / 1.2;
    let expected = Vector3::new(0.04f64.sin() * z, 0.0, 0.04f64.cos() * z);
    let com = zero_com(&m);
    assert!((com.coords - expected).norm() < 1e-12, "{com} vs {expected}");
    // 7 cm forward of the root frame's vertical, where a root-frame report puts it.
    assert!(com.x > 0.069, "{com}");
}
