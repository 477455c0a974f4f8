//! Every kind of bad URDF gives its own error, naming the file, the element and the value.

use gaitlab::model::*;

fn opts() -> LoadOptions {
    LoadOptions { source_name: Some("bad.urdf".into()), ..LoadOptions::default() }
}

fn err(urdf: &str) -> (ModelError, String) {
    err_with(urdf, &opts())
}

fn err_with(urdf: &str, options: &LoadOptions) -> (ModelError, String) {
    let e = load_str(urdf, options).expect_err("must fail");
    let msg = e.to_string();
    assert!(msg.contains("bad.urdf"), "no file name in: {msg}");
    (e, msg)
}

const INERT: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!("<link name=\"{name}\">{INERT}</link>")
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
    )
}

fn robot(body: &str) -> String {
    format!("<robot name=\"r\">{body}</robot>")
}

#[test]
fn malformed_xml() {
    let (e, msg) = err("<robot name=\"r\"><link name=\"a\"></robot>");
    assert!(matches!(e, ModelError::Xml { .. }), "{msg}");
    let (e, _) = err("<model name=\"r\"/>");
    assert!(matches!(e, ModelError::NotUrdf { ref found, .. } if found == "model"));
}

#[test]
fn missing_parent_and_child_links() {
    let (e, msg) = err(&robot(&format!("{}{}", link("a"), joint("j", "revolute", "ghost", "a"))));
    assert!(
        matches!(e, ModelError::MissingLink { ref role, ref link, ref joint, .. } if role == "parent" && link == "ghost" && joint == "j"),
        "{msg}"
    );
    assert!(msg.contains("'ghost'") && msg.contains("'j'"));
    let (e, _) = err(&robot(&format!("{}{}", link("a"), joint("j", "revolute", "a", "nobody"))));
    assert!(matches!(e, ModelError::MissingLink { ref role, ref link, .. } if role == "child" && link == "nobody"));
}

#[test]
fn cycles() {
    // Every link has a parent: no root at all.
    let body = format!(
        "{}{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("ab", "revolute", "a", "b"),
        joint("bc", "revolute", "b", "c"),
        joint("ca", "revolute", "c", "a")
    );
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::Cycle { ref links, .. } if links.len() == 3), "{msg}");
    // A root plus a detached loop.
    let body = format!("{}{}{}{}{}", link("r"), link("b"), link("c"), joint("bc", "revolute", "b", "c"), joint("cb", "revolute", "c", "b"));
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::Cycle { ref links, .. } if links == &["b".to_string(), "c".to_string()]), "{msg}");
}

#[test]
fn several_roots_and_two_parents() {
    let (e, msg) = err(&robot(&format!("{}{}", link("a"), link("b"))));
    assert!(matches!(e, ModelError::SeveralRoots { ref roots, .. } if roots.len() == 2), "{msg}");
    let body = format!("{}{}{}{}{}", link("a"), link("b"), link("c"), joint("ac", "revolute", "a", "c"), joint("bc", "revolute", "b", "c"));
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::TwoParents { ref link, .. } if link == "c"), "{msg}");
    // Two links joined to an undeclared world are two roots too.
    let body = format!("{}{}{}{}", link("a"), link("b"), joint("wa", "fixed", "world", "a"), joint("wb", "fixed", "world", "b"));
    let (e, _) = err(&robot(&body));
    assert!(matches!(e, ModelError::SeveralRoots { .. }));
}

#[test]
fn bad_masses() {
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>"#));
    assert!(matches!(e, ModelError::BadMass { ref link, mass, .. } if link == "a" && mass == -2.0), "{msg}");
    assert!(msg.contains("-2"));
    // A massless link moving on a revolute joint with nothing massive below it (a finger, a
    // sensor frame) is welded to its parent by default, with a warning ...
    let body = format!("{}<link name=\"tip\"/>{}", link("a"), joint("j", "revolute", "a", "tip"));
    let m = load_str(&robot(&body), &opts()).unwrap();
    assert_eq!(m.bodies.len(), 1);
    assert!(m.warnings.iter().any(|w| w.contains("'j'") && w.contains("welded")));
    // ... and refused when welding is switched off.
    let (e, msg) = err_with(&robot(&body), &LoadOptions { weld_massless_leaves: false, ..opts() });
    assert!(matches!(e, ModelError::MasslessMovingLink { ref link, ref joint, .. } if link == "tip" && joint == "j"), "{msg}");
    // A massless intermediate link is fine: its child has mass.
    let body = format!(
        "{}<link name=\"mid\"/>{}{}{}",
        link("a"),
        link("c"),
        joint("j1", "revolute", "a", "mid"),
        joint("j2", "revolute", "mid", "c")
    );
    let m = load_str(&robot(&body), &opts()).unwrap();
    assert_eq!(m.bodies.len(), 3);
    // An entirely massless robot.
    let (e, _) = err(&robot(r#"<link name="a"/>"#));
    assert!(matches!(e, ModelError::BadMass { .. }));
}

#[test]
fn bad_inertias() {
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass value="1"/><inertia ixx="-0.1" iyy="1" izz="1"/></inertial></link>"#));
    assert!(
        matches!(e, ModelError::BadInertia { ref link, ref reason, .. } if link == "a" && reason.contains("positive definite")),
        "{msg}"
    );
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="3"/></inertial></link>"#));
    assert!(matches!(e, ModelError::BadInertia { ref reason, .. } if reason.contains("triangle")), "{msg}");
    // Off-diagonal terms so large the tensor is indefinite.
    let (e, _) = err(&robot(r#"<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="2"/></inertial></link>"#));
    assert!(matches!(e, ModelError::BadInertia { .. }));
    // Rounding-level violations pass (thin rod: 0 + I = I).
    load_str(&robot(r#"<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="0"/></inertial></link>"#), &opts()).unwrap();
}

#[test]
fn unsupported_joint_type() {
    let body = format!("{}{}{}", link("a"), link("b"), joint("j", "ball", "a", "b"));
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::UnsupportedJoint { ref joint, ref kind, .. } if joint == "j" && kind == "ball"), "{msg}");
    assert!(msg.contains("\"ball\""));
}

#[test]
fn bad_values_name_element_and_value() {
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass value="heavy"/></inertial></link>"#));
    assert!(
        matches!(e, ModelError::InvalidValue { ref element, ref value, .. } if element.contains("link 'a'") && element.contains("mass") && value == "heavy"),
        "{msg}"
    );
    let (e, _) = err(&robot(r#"<link name="a"><inertial><mass value="NaN"/></inertial></link>"#));
    assert!(matches!(e, ModelError::InvalidValue { .. }));
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass/></inertial></link>"#));
    assert!(matches!(e, ModelError::MissingAttribute { ref attribute, .. } if attribute == "value"), "{msg}");
    let (e, _) = err(&robot(&format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"inf\" upper=\"1\"/></joint>",
        link("a"),
        link("b")
    )));
    assert!(
        matches!(e, ModelError::InvalidValue { ref element, ref attribute, .. } if element == "joint 'j' > limit" && attribute == "lower")
    );
    let (e, _) = err(&robot(&format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1 2\"/></joint>",
        link("a"),
        link("b")
    )));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "xyz"));
    let (e, _) = err(&robot(&format!("{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/></joint>", link("a"), link("b"))));
    assert!(matches!(e, ModelError::MissingElement { ref child, .. } if child == "child"));
    let (e, _) = err(&robot(&format!("{}{}", link("a"), link("a"))));
    assert!(matches!(e, ModelError::Duplicate { ref name, .. } if name == "a"));
    let (e, _) = err(&robot(
        r#"<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><collision><geometry><sphere radius="-1"/></geometry></collision></link>"#,
    ));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "radius"));
    let (e, _) = err(&robot(&format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit effort=\"-5\" velocity=\"1\"/></joint>",
        link("a"),
        link("b")
    )));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "effort"));
    let (e, _) = err(&robot(&format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><mimic joint=\"nope\"/></joint>",
        link("a"),
        link("b")
    )));
    assert!(matches!(e, ModelError::InvalidValue { ref value, .. } if value == "nope"));
    let (e, _) = err("<robot name=\"r\"></robot>");
    assert!(matches!(e, ModelError::Empty { .. }));
}

#[test]
fn unreadable_file() {
    let e = load_file("/nonexistent/robot.urdf", &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, ModelError::Io { ref file, .. } if file == "/nonexistent/robot.urdf"));
}

#[test]
fn start_pose_is_checked() {
    let body = format!("{}{}{}", link("a"), link("b"), joint("j", "revolute", "a", "b"));
    let m = load_str(&robot(&body), &opts()).unwrap();
    let mut pose = StartPose { joints: StartPose::parse_assignments("j = 0.5").unwrap(), ..StartPose::default() };
    pose.validate(&m).unwrap();
    pose.joints.insert("j".into(), 2.0);
    assert!(matches!(pose.validate(&m), Err(ModelError::StartPose { ref joint, value, .. }) if joint == "j" && value == 2.0));
    pose.joints = StartPose::parse_assignments("k=0").unwrap();
    assert!(matches!(pose.validate(&m), Err(ModelError::StartPose { ref joint, .. }) if joint == "k"));
    assert!(StartPose::parse_assignments("j=abc").is_err());
    assert!(StartPose::parse_assignments("j").is_err());
}

/// What robot packages ship and Pinocchio loads: accepted, each with a warning.
#[test]
fn real_world_quirks_load_with_a_warning() {
    // Zero mass with an inertia (a foot frame): a massless body has no rotational inertia.
    let body = format!(
        "{}<link name=\"frame\"><inertial><mass value=\"0\"/><inertia ixx=\"1e-3\" iyy=\"1e-3\" izz=\"1e-3\"/></inertial></link>{}",
        link("a"),
        joint("j", "fixed", "a", "frame")
    );
    let m = load_str(&robot(&body), &opts()).unwrap();
    assert_eq!(m.bodies[0].inertia.inertia_com, load_str(&robot(&link("a")), &opts()).unwrap().bodies[0].inertia.inertia_com);
    assert!(m.warnings.iter().any(|w| w.contains("'frame'") && w.contains("zero mass")), "{:?}", m.warnings);
    // A tensor that is zero up to rounding noise is a point mass.
    let noisy = robot(r#"<link name="a"><inertial><mass value="2"/><inertia ixx="0" iyy="0" izz="0" ixy="2.4e-35"/></inertial></link>"#);
    let m = load_str(&noisy, &opts()).unwrap();
    assert_eq!(m.bodies[0].inertia.inertia_com, nalgebra::Matrix3::zeros());
    assert!(m.warnings.iter().any(|w| w.contains("rounding")), "{:?}", m.warnings);
    // pybullet's lower > upper: no limit.
    let body = format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 1 0\"/><limit lower=\"1\" upper=\"-1\" effort=\"5\"/></joint>",
        link("a"),
        link("b")
    );
    let m = load_str(&robot(&body), &opts()).unwrap();
    assert_eq!(m.bodies[1].joint.limits, None);
    assert_eq!(m.bodies[1].joint.effort, Some(5.0));
    assert!(m.warnings.iter().any(|w| w.contains("'j'") && w.contains("no limit")), "{:?}", m.warnings);
}

/// Numbers that would overflow later are refused where they are written.
#[test]
fn overflowing_values_are_refused_at_load() {
    let (e, msg) = err(&robot(r#"<link name="a"><inertial><mass value="1e308"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>"#));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, ref value, .. } if attribute == "value" && value == "1e308"), "{msg}");
    assert!(msg.contains("link 'a' > inertial > mass"), "{msg}");
    let (e, msg) = err(&robot(
        r#"<link name="a"><inertial><origin xyz="1e308 0 0"/><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>"#,
    ));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "xyz"), "{msg}");
    for bound in ["1e308", "inf", "-inf"] {
        let body = format!(
            "{}{}<joint name=\"j\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"-1\" upper=\"{bound}\" effort=\"1\" velocity=\"1\"/></joint>",
            link("a"),
            link("b")
        );
        let (e, msg) = err(&robot(&body));
        assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "upper"), "{bound}: {msg}");
    }
    // A huge axis is a direction: normalised without overflow.
    let body = format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"1e300 1e300 1e300\"/></joint>",
        link("a"),
        link("b")
    );
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::InvalidValue { ref attribute, .. } if attribute == "xyz"), "{msg}");
    let body = format!(
        "{}{}<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"3e5 3e5 3e5\"/></joint>",
        link("a"),
        link("b")
    );
    let m = load_str(&robot(&body), &opts()).unwrap();
    let JointKind::Revolute { axis } = &m.bodies[1].joint.kind else { panic!() };
    assert!((axis.into_inner() - nalgebra::Vector3::repeat(1.0 / 3f64.sqrt())).norm() < 1e-12);
}

/// Hostile sizes fail fast with the file named.
#[test]
fn deep_nesting_and_huge_trees_are_refused_by_name() {
    let deep = format!("<robot name=\"r\">{}{}</robot>", "<a>".repeat(150_000), "</a>".repeat(150_000));
    let (e, msg) = err(&deep);
    assert!(matches!(e, ModelError::Xml { .. }) && msg.contains("nested deeper"), "{msg}");
    // A cycle through many links lists a few of them, not all.
    let mut body = String::new();
    for i in 0..1000 {
        body += &link(&format!("l{i}"));
        body += &joint(&format!("j{i}"), "revolute", &format!("l{i}"), &format!("l{}", (i + 1) % 1000));
    }
    let (e, msg) = err(&robot(&body));
    assert!(matches!(e, ModelError::Cycle { ref links, .. } if links.len() == 1000));
    assert!(msg.contains("and 990 more") && msg.len() < 300, "{msg}");
}

#[test]
fn an_unknown_mesh_format_is_named_in_the_warning() {
    let body = r#"<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial><collision><geometry><mesh filename="foot.xyz"/></geometry></collision></link>"#;
    let dir = std::env::temp_dir().join(format!("gaitlab-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("foot.xyz"), "not a mesh").unwrap();
    let m = load_str(&robot(body), &LoadOptions { base_dir: Some(dir.clone()), ..opts() }).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let w = m.warnings.iter().find(|w| w.contains("foot.xyz")).expect("a warning");
    assert!(w.contains("not a mesh format") && !w.contains("{path"), "{w}");
}
