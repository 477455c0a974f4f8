//! Pad declarations, real-world text quirks (CRLF, BOM, leading whitespace, trailing
//! NUL), meshes through `package://` search paths, and the remaining joint kinds.

use gaitlab::model::*;
use nalgebra::Point3;

fn base(extra_links: &str, extra_joints: &str) -> String {
    format!(
        r#"<robot name="r" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="leg"><inertial><mass value="3"/><inertia ixx="0.1" iyy="0.1" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  {extra_links}
  {extra_joints}
</robot>"#
    )
}

const FOOT: &str = r#"
  <link name="foot">
    <inertial><mass value="1"/><inertia ixx="0.003" iyy="0.004" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="pad_heel"><origin xyz="-0.05 0 -0.04"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision name="toe"><origin xyz="0.15 0 -0.06"/><geometry><sphere radius="0.02"/></geometry></collision>
    <collision name="sole"><origin xyz="0.05 0 -0.07"/><geometry><box size="0.25 0.1 0.02"/></geometry></collision>
    <gaitlab:pad collision="toe" preset="forefoot" k="5e8" mu_static="0.9"/>
    <gaitlab:pad name="pad_hidden" xyz="0.05 0.03 -0.06" radius="0.01" a="0.2"/>
    <gaitlab:pad name="pad_point" xyz="0.1 0 -0.08" law="hunt_crossley" p="1.5"/>
  </link>
  <link name="toe_tip">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="pad_tip"><geometry><sphere radius="0.01"/></geometry></collision>
  </link>"#;

const FOOT_JOINTS: &str = r#"
  <joint name="ankle" type="revolute"><parent link="leg"/><child link="foot"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.5" effort="150" velocity="10"/><dynamics damping="0.5" friction="0.1"/><gaitlab:spring k="20"/></joint>
  <joint name="toe_fix" type="fixed"><parent link="foot"/><child link="toe_tip"/><origin xyz="0.2 0 -0.05" rpy="0 0 1.5707963267948966"/></joint>"#;

#[test]
fn pad_declarations() {
    let m = load_str(&base(FOOT, FOOT_JOINTS), &LoadOptions::default()).unwrap();
    let foot = &m.bodies[m.body_index("foot").unwrap()];
    let pad = |n: &str| foot.pads.iter().find(|p| p.name == n).unwrap_or_else(|| panic!("no pad {n}"));
    // `pad_` sphere without an extension element: Table B.1 heel values.
    let heel = pad("pad_heel");
    assert_eq!(heel.radius, 0.04);
    assert_eq!(heel.center, Point3::new(-0.05, 0.0, -0.04));
    assert_eq!(
        (heel.stiffness, heel.damping, heel.mu_static, heel.mu_dynamic, heel.v_static, heel.v_dynamic),
        (3.72e7, 0.0648, 0.6, 0.5, 0.005, 0.01)
    );
    // Named by the extension: forefoot preset, with overrides.
    let toe = pad("toe");
    assert_eq!((toe.stiffness, toe.damping, toe.mu_static, toe.mu_dynamic), (5e8, 4.12e-3, 0.9, 0.5));
    // Declared without a collision element.
    let hidden = pad("pad_hidden");
    assert_eq!((hidden.radius, hidden.damping, hidden.stiffness), (0.01, 0.2, 3.72e7));
    // A Hunt–Crossley point with Table A.2 defaults and one override.
    let point = pad("pad_point");
    assert_eq!(point.law, PadLaw::HuntCrossley { k: 8.0e5, p: 1.5, c_max: 1000.0, y_max: 0.01 });
    assert_eq!((point.radius, point.mu_static, point.v_dynamic), (0.0, 0.8, 2.0));
    // The pad on the welded toe_tip is moved into the foot frame.
    let tip = pad("pad_tip");
    assert!((tip.center - Point3::new(0.2, 0.0, -0.05)).norm() < 1e-15);
    // Pads are not rigid shapes; the sole box is.
    assert_eq!(foot.shapes.len(), 1);
    assert_eq!(foot.shapes[0].name.as_deref(), Some("sole"));
    // Joint extras.
    let j = &foot.joint;
    assert_eq!(
        (j.damping, j.friction, j.stiffness, j.effort, j.velocity, j.limits),
        (0.5, 0.1, 20.0, Some(150.0), Some(10.0), Some((-0.8, 0.5)))
    );
    // A standard reader (urdf-rs) still parses the file and sees the pad spheres.
    let robot = urdf_rs::read_from_string(&base(FOOT, FOOT_JOINTS)).unwrap();
    let f = robot.links.iter().find(|l| l.name == "foot").unwrap();
    assert_eq!(f.collision.len(), 3);
}

#[test]
fn undeclared_gaitlab_prefix_is_bound() {
    let text = base(FOOT, FOOT_JOINTS).replace(" xmlns:gaitlab=\"urn:gaitlab:urdf\"", "");
    let m = load_str(&text, &LoadOptions::default()).unwrap();
    assert_eq!(m.bodies[1].pads.len(), 5);
    // Other undeclared prefixes are bound with a warning and their elements ignored.
    let text = base("<vendor:thing a=\"1\"/>", "").replace("<link name=\"leg\">", "<link name=\"leg\"><vendor:tag/>");
    let m = load_str(&text, &LoadOptions::default()).unwrap();
    assert!(m.warnings.iter().any(|w| w.contains("vendor")), "{:?}", m.warnings);
}

#[test]
fn bad_pads_are_errors() {
    let bad = [
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><collision name="b"><geometry><box size="1 1 1"/></geometry></collision><gaitlab:pad collision="b"/></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><gaitlab:pad collision="missing"/></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><gaitlab:pad name="p" radius="-0.1"/></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><gaitlab:pad name="p" radius="0.1" k="-3"/></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><gaitlab:pad name="p" radius="0.1" v_static="1" v_dynamic="0.5"/></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><collision name="pad_x"><geometry><sphere radius="0"/></geometry></collision></link>"#,
        r#"<link name="f"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><gaitlab:pad name="p" radius="0.1" preset="toe"/></link>"#,
    ];
    for (k, l) in bad.iter().enumerate() {
        let text = base(l, r#"<joint name="j" type="fixed"><parent link="leg"/><child link="f"/></joint>"#);
        let e = load_str(&text, &LoadOptions { source_name: Some("pads.urdf".into()), ..LoadOptions::default() })
            .expect_err(&format!("case {k}"));
        assert!(matches!(e, ModelError::InvalidValue { ref element, .. } if element.contains("link 'f'")), "case {k}: {e}");
    }
}

#[test]
fn crlf_bom_whitespace_and_nul_are_tolerated() {
    let clean = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/compass_gait.urdf")).unwrap();
    let reference = load_str(&clean, &LoadOptions::default()).unwrap();
    let dirty = format!("\u{feff} \n\t  {}\0\0", clean.replace('\n', "\r\n"));
    assert_eq!(load_str(&dirty, &LoadOptions::default()).unwrap(), reference);
    // Multi-byte text in comments and names does not trip the prefix scan.
    let unicode = clean.replace("<!-- ground -->", "<!-- Boden: µ ≈ 0.8, ß — ö --> Bodenplatte µ ≈ ö");
    assert_eq!(load_str(&unicode, &LoadOptions::default()).unwrap(), reference);
    let (s, _) = urdf::sanitize(&dirty);
    assert!(s.starts_with("<?xml") && !s.contains('\r') && !s.ends_with('\0'));
}

#[test]
fn meshes_resolve_through_search_paths_and_missing_ones_are_skipped() {
    let dir = std::env::temp_dir().join(format!("gaitlab_model_mesh_{}", std::process::id()));
    let meshes = dir.join("mypkg").join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    // A unit tetrahedron, ASCII STL and OBJ.
    let tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        format!(
            "facet normal 0 0 0\nouter loop\nvertex {} {} {}\nvertex {} {} {}\nvertex {} {} {}\nendloop\nendfacet\n",
            a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]
        )
    };
    let (o, x, y, z) = ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let stl = format!("solid t\n{}{}{}{}endsolid t\n", tri(o, y, x), tri(o, x, z), tri(o, z, y), tri(x, y, z));
    std::fs::write(meshes.join("tet.stl"), stl).unwrap();
    std::fs::write(dir.join("tet.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n").unwrap();
    let text = r#"<robot name="m">
      <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>
        <collision><geometry><mesh filename="package://mypkg/meshes/tet.stl" scale="2 2 2"/></geometry></collision>
        <collision><geometry><mesh filename="tet.obj"/></geometry></collision>
        <collision><geometry><mesh filename="package://mypkg/meshes/absent.dae"/></geometry></collision>
        <visual><geometry><mesh filename="package://nowhere/v.stl"/></geometry></visual>
        <visual><geometry><mesh filename="tet.obj"/></geometry></visual>
      </link></robot>"#;
    let opts = LoadOptions { mesh_search_paths: vec![dir.clone()], base_dir: Some(dir.clone()), ..LoadOptions::default() };
    let m = load_str(text, &opts).unwrap();
    let shapes = &m.bodies[0].shapes;
    assert_eq!(shapes.len(), 2);
    for (s, scale) in shapes.iter().zip([2.0, 1.0]) {
        let Geometry::Mesh { vertices, triangles } = &s.geometry else { panic!() };
        assert_eq!(triangles.len(), 4);
        let max = vertices.iter().map(|v| v.x.max(v.y).max(v.z)).fold(0.0, f64::max);
        assert!((max - scale).abs() < 1e-6, "{max}");
    }
    // The visual mesh that exists is drawn; the missing one is one summary warning.
    assert_eq!(m.bodies[0].visuals.len(), 1);
    assert!(matches!(&m.bodies[0].visuals[0].geometry, Geometry::Mesh { triangles, .. } if triangles.len() == 4));
    assert_eq!(m.warnings.len(), 2, "{:?}", m.warnings);
    assert!(m.warnings[0].contains("absent.dae") && m.warnings[0].contains("skipped"));
    assert!(m.warnings[1].contains("v.stl") && m.warnings[1].contains("not drawn"), "{}", m.warnings[1]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn other_joint_kinds_and_mimic() {
    let l = |n: &str| {
        format!("<link name=\"{n}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>")
    };
    let text = format!(
        r#"<robot name="k">{}{}{}{}{}{}
        <joint name="ball" type="spherical"><parent link="a"/><child link="b"/></joint>
        <joint name="slide" type="planar"><parent link="b"/><child link="c"/><axis xyz="0 0 2"/></joint>
        <joint name="free" type="floating"><parent link="c"/><child link="d"/></joint>
        <joint name="spin" type="continuous"><parent link="d"/><child link="e"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="3" velocity="1"/></joint>
        <joint name="follow" type="prismatic"><parent link="e"/><child link="f"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="5" velocity="1"/><mimic joint="spin" multiplier="0.5" offset="0.01"/></joint>
        </robot>"#,
        l("a"),
        l("b"),
        l("c"),
        l("d"),
        l("e"),
        l("f")
    );
    let m = load_str(&text, &LoadOptions::default()).unwrap();
    let kinds: Vec<usize> = m.bodies.iter().map(|b| b.joint.kind.dofs()).collect();
    assert_eq!(kinds, [6, 3, 3, 6, 1, 1]);
    assert!(matches!(m.bodies[2].joint.kind, JointKind::Planar { normal } if (normal.z - 1.0).abs() < 1e-15));
    // Continuous joints have no position limits even if a <limit> gives some.
    assert_eq!(m.bodies[4].joint.limits, None);
    assert_eq!(m.bodies[4].joint.effort, Some(3.0));
    let mimic = m.bodies[5].joint.mimic.as_ref().unwrap();
    assert_eq!((mimic.joint.as_str(), mimic.multiplier, mimic.offset), ("spin", 0.5, 0.01));
    let e = check_planar(&m, None).unwrap_err();
    assert!(matches!(e, ModelError::OutOfPlane { ref joint, .. } if joint == "ball"), "{e}");
}
