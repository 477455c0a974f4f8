//! `<visual>` geometry: every visual of a file reaches the model, in the right place after
//! fixed joints are merged (checked against urdf-rs's own reading of the file, composed with
//! plain formulas), and a broken visual costs a warning, never the model.

use gaitlab::model::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::collections::HashMap;

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]), UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]))
}

/// A geometry's kind and sizes, comparable between the two readers.
fn key_urdf_rs(g: &urdf_rs::Geometry) -> (&'static str, Vec<f64>) {
    match g {
        urdf_rs::Geometry::Box { size } => ("box", vec![size[0] / 2.0, size[1] / 2.0, size[2] / 2.0]),
        urdf_rs::Geometry::Sphere { radius } => ("sphere", vec![*radius]),
        urdf_rs::Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, *length]),
        urdf_rs::Geometry::Capsule { radius, length } => ("capsule", vec![*radius, *length]),
        urdf_rs::Geometry::Mesh { .. } => ("mesh", vec![]),
    }
}

fn key(g: &Geometry) -> (&'static str, Vec<f64>) {
    match g {
        Geometry::Box { half_extents } => ("box", half_extents.iter().copied().collect()),
        Geometry::Sphere { radius } => ("sphere", vec![*radius]),
        Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, *length]),
        Geometry::Capsule { radius, length } => ("capsule", vec![*radius, *length]),
        Geometry::Mesh { .. } => ("mesh", vec![]),
    }
}

/// A visual's kind and sizes, and its world pose at zero joint coordinates.
type Placed = ((&'static str, Vec<f64>), Isometry3<f64>);

/// Every visual's world pose at zero joint coordinates, by both readers, matched one to one.
fn visuals_match(path: &str) {
    let robot = urdf_rs::read_file(path).unwrap();
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = robot.links.iter().find(|l| !children.contains(&l.name.as_str())).unwrap();
    let mut link_world: HashMap<String, Isometry3<f64>> = HashMap::from([(root.name.clone(), Isometry3::identity())]);
    while link_world.len() < robot.links.len() {
        for j in &robot.joints {
            if let (Some(p), false) = (link_world.get(&j.parent.link).copied(), link_world.contains_key(&j.child.link)) {
                link_world.insert(j.child.link.clone(), p * pose(&j.origin));
            }
        }
    }
    let mut expected: Vec<Placed> = Vec::new();
    for l in &robot.links {
        for v in &l.visual {
            expected.push((key_urdf_rs(&v.geometry), link_world[&l.name] * pose(&v.origin)));
        }
    }

    let model = load_file(path, &LoadOptions::default()).unwrap();
    let mut body_world: Vec<Isometry3<f64>> = Vec::new();
    for b in &model.bodies {
        // At zero coordinates a body frame is its joint frame; the root's origin is its base pose.
        let parent = b.parent.map_or(Isometry3::identity(), |p| body_world[p]);
        body_world.push(parent * b.joint.origin);
    }
    // The root's base pose is the root link frame (identity here).
    let mut got: Vec<Placed> = Vec::new();
    for (i, b) in model.bodies.iter().enumerate() {
        for v in &b.visuals {
            got.push((key(&v.geometry), body_world[i] * v.pose));
        }
    }
    assert!(!expected.is_empty(), "{path} has visuals");
    assert_eq!(got.len(), expected.len(), "{path}: every visual is kept");
    for (k, world) in &expected {
        let found = got.iter().position(|(gk, gw)| {
            gk.0 == k.0
                && gk.1.iter().zip(&k.1).all(|(a, b)| (a - b).abs() < 1e-12)
                && (gw.translation.vector - world.translation.vector).norm() < 1e-9
                && gw.rotation.angle_to(&world.rotation) < 1e-9
        });
        let i = found.unwrap_or_else(|| panic!("{path}: no model visual {k:?} at {world}"));
        got.swap_remove(i);
    }
}

#[test]
fn every_visual_of_the_shipped_models_is_in_place() {
    for name in ["humanoid3d.urdf", "sagittal11.urdf", "peasgood7.urdf"] {
        visuals_match(&format!("{}/urdf/{name}", env!("CARGO_MANIFEST_DIR")));
    }
}

#[test]
fn a_visual_on_a_fixed_link_moves_into_its_body() {
    // b is fixed to a, a quarter turn about z and 1 m up; b's box sits 1 m along b's x:
    // in a's frame that is (0, 1, 1), turned a quarter about z.
    let text = r#"<robot name="r">
      <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>
      <link name="b"><visual><origin xyz="1 0 0"/><geometry><box size="0.2 0.4 0.6"/></geometry></visual></link>
      <joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>
    </robot>"#;
    let m = load_str(text, &LoadOptions::default()).unwrap();
    assert_eq!(m.bodies.len(), 1);
    let v = &m.bodies[0].visuals;
    assert_eq!(v.len(), 1);
    assert!((v[0].pose.translation.vector - nalgebra::Vector3::new(0.0, 1.0, 1.0)).norm() < 1e-12, "{}", v[0].pose);
    assert!((v[0].pose.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(
        matches!(v[0].geometry, Geometry::Box { half_extents } if (half_extents - nalgebra::Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-15)
    );
    // Visuals are never collision shapes.
    assert!(m.bodies[0].shapes.is_empty());
}

#[test]
fn a_broken_visual_is_a_warning_that_names_it() {
    let text = r#"<robot name="r">
      <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>
        <visual name="shell"><geometry><sphere radius="-0.1"/></geometry></visual>
        <visual><geometry/></visual>
        <visual><geometry><cylinder radius="0.1" length="0.5"/></geometry></visual>
      </link>
    </robot>"#;
    let m = load_str(text, &LoadOptions::default()).unwrap();
    assert_eq!(m.bodies[0].visuals.len(), 1, "the good visual is kept");
    assert_eq!(m.warnings.len(), 2, "{:?}", m.warnings);
    assert!(m.warnings[0].contains("link 'a' > visual 'shell'") && m.warnings[0].contains("-0.1"), "{}", m.warnings[0]);
    assert!(m.warnings[1].contains("link 'a' > visual") && m.warnings[1].contains("visual skipped"), "{}", m.warnings[1]);
}

#[test]
fn sides_are_read_from_the_usual_names() {
    for (name, side) in [
        ("thigh_l", BodySide::Left),
        ("l_knee_link", BodySide::Left),
        ("shank_l_lower", BodySide::Left),
        ("LeftFoot", BodySide::Left),
        ("foot_r", BodySide::Right),
        ("R_HIP", BodySide::Right),
        ("right_ankle", BodySide::Right),
        ("pelvis", BodySide::Centre),
        ("torso", BodySide::Centre),
        ("hat", BodySide::Centre),
    ] {
        assert_eq!(body_side(name), side, "{name}");
    }
    // Every leg body of the shipped humanoid has a side, and the two legs mirror each other.
    let m = load_file(format!("{}/urdf/humanoid3d.urdf", env!("CARGO_MANIFEST_DIR")), &LoadOptions::default()).unwrap();
    let count = |s| m.bodies.iter().filter(|b| body_side(&b.name) == s).count();
    assert!(count(BodySide::Left) >= 3 && count(BodySide::Left) == count(BodySide::Right));
}
