//! Fixed-joint merging with rotated joint origins and rotated inertial frames keeps
//! mass, COM and inertia exact: checked against the angular momentum of the links
//! summed one by one (a different formulation from the merged tensor).

use gaitlab::model::*;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

/// A base with a revolute child `arm`, to which `a` is fixed, to which `b` is fixed with
/// rotated origins and rotated inertial frames.
const URDF: &str = r#"<robot name="merge">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="2"/><inertia ixx="0.1" iyy="0.2" izz="0.25"/></inertial></link>
  <link name="arm">
    <inertial><origin xyz="0.1 0.02 -0.03" rpy="0.3 -0.2 0.7"/><mass value="1.5"/>
      <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0.001" ixz="-0.002" iyz="0.0015"/></inertial>
  </link>
  <link name="a">
    <inertial><origin xyz="0.0 0.05 0.1" rpy="-0.4 0.9 0.1"/><mass value="0.7"/>
      <inertia ixx="0.005" iyy="0.007" izz="0.009" ixy="0.0004" ixz="0" iyz="-0.0003"/></inertial>
  </link>
  <link name="b">
    <inertial><origin xyz="-0.02 0.0 0.04" rpy="1.1 0.2 -0.6"/><mass value="0.3"/>
      <inertia ixx="0.001" iyy="0.0015" izz="0.002"/></inertial>
    <collision name="tip"><origin xyz="0.01 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.01" length="0.1"/></geometry></collision>
  </link>
  <link name="empty"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0.2 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="3"/></joint>
  <joint name="fa" type="fixed"><parent link="arm"/><child link="a"/><origin xyz="0.3 -0.1 0.05" rpy="0.5 -0.3 1.2"/></joint>
  <joint name="fb" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.1 0.2 -0.1" rpy="-0.7 0.4 0.2"/></joint>
  <joint name="fe" type="fixed"><parent link="b"/><child link="empty"/><origin xyz="0.05 0 0" rpy="0 0 1"/></joint>
</robot>"#;

fn iso(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]))
}

fn tensor(d: [f64; 6]) -> Matrix3<f64> {
    // ixx iyy izz ixy ixz iyz
    Matrix3::new(d[0], d[3], d[4], d[3], d[1], d[5], d[4], d[5], d[2])
}

#[test]
fn merged_body_has_the_momentum_of_its_links() {
    let m = load_str(URDF, &LoadOptions::default()).unwrap();
    assert_eq!(m.bodies.len(), 2);
    let arm = &m.bodies[1];
    assert_eq!(arm.name, "arm");
    let names: Vec<&str> = arm.merged_frames.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["a", "b", "empty"]);

    // Links in the arm frame, composed by hand from the URDF numbers.
    let t_a = iso([0.3, -0.1, 0.05], [0.5, -0.3, 1.2]);
    let t_b = t_a * iso([0.1, 0.2, -0.1], [-0.7, 0.4, 0.2]);
    let links = [
        (1.5, Isometry3::identity() * iso([0.1, 0.02, -0.03], [0.3, -0.2, 0.7]), tensor([0.02, 0.03, 0.04, 0.001, -0.002, 0.0015])),
        (0.7, t_a * iso([0.0, 0.05, 0.1], [-0.4, 0.9, 0.1]), tensor([0.005, 0.007, 0.009, 0.0004, 0.0, -0.0003])),
        (0.3, t_b * iso([-0.02, 0.0, 0.04], [1.1, 0.2, -0.6]), tensor([0.001, 0.0015, 0.002, 0.0, 0.0, 0.0])),
    ];
    let total: f64 = links.iter().map(|l| l.0).sum();
    assert!((arm.inertia.mass - total).abs() < 1e-15);

    // Rigid motion with angular velocity w and origin velocity v: the linear and angular
    // momentum about the arm origin, link by link, must equal the merged body's.
    for (w, v) in
        [(Vector3::new(0.3, -1.2, 0.8), Vector3::new(0.5, 0.1, -0.2)), (Vector3::new(-2.0, 0.4, 0.1), Vector3::new(0.0, -1.0, 0.7))]
    {
        let mut p_links = Vector3::zeros();
        let mut h_links = Vector3::zeros();
        for (mass, frame, i_local) in &links {
            let c = frame.translation.vector;
            let r = frame.rotation.to_rotation_matrix().into_inner();
            let vc = v + w.cross(&c);
            p_links += vc * *mass;
            h_links += r * i_local * r.transpose() * w + c.cross(&(vc * *mass));
        }
        let c = arm.inertia.com.coords;
        let vc = v + w.cross(&c);
        let p_body = vc * arm.inertia.mass;
        let h_body = arm.inertia.inertia_com * w + c.cross(&p_body);
        assert!((p_links - p_body).norm() < 1e-13, "{p_links} vs {p_body}");
        assert!((h_links - h_body).norm() < 1e-13, "{h_links} vs {h_body}");
    }
    // Merged collision geometry is expressed in the body frame.
    let tip = &arm.shapes[0];
    #[allow(clippy::approx_constant)] // the digits the URDF above is written with
    let expected = t_b * iso([0.01, 0.0, 0.0], [0.0, 1.5707963, 0.0]);
    assert!((tip.pose.translation.vector - expected.translation.vector).norm() < 1e-14);
    assert!(tip.pose.rotation.angle_to(&expected.rotation) < 1e-12);
    // The merged frame of `empty` composes all three fixed origins.
    let e = arm.merged_frames.iter().find(|(n, _)| n == "empty").unwrap().1;
    let expected = t_b * iso([0.05, 0.0, 0.0], [0.0, 0.0, 1.0]);
    assert!((e.translation.vector - expected.translation.vector).norm() < 1e-14);
    // The revolute joint keeps its origin, axis, limits and effort.
    assert_eq!(arm.joint.limits, Some((-1.0, 1.0)));
    assert_eq!(arm.joint.effort, Some(10.0));
    assert_eq!(arm.joint.velocity, Some(3.0));
    let o = iso([0.0, 0.2, 0.3], [0.1, 0.2, 0.3]);
    assert!(arm.joint.origin.rotation.angle_to(&o.rotation) < 1e-14);
}

#[test]
fn combine_matches_a_point_cloud() {
    // Eight point masses at cube corners, grouped two ways, must give the same tensor
    // as the direct sum m (|r|² E − r rᵀ).
    let pts: Vec<(f64, Point3<f64>)> = (0..8)
        .map(|k| {
            let s = |b: usize| if k & b != 0 { 1.0 } else { -1.0 };
            (0.5 + k as f64 * 0.1, Point3::new(0.2 * s(1) + 0.05, 0.3 * s(2), 0.1 * s(4) - 0.02))
        })
        .collect();
    let point = |m: f64, p: Point3<f64>| SpatialInertia { mass: m, com: p, inertia_com: Matrix3::zeros() };
    let first = mass::combine(&pts[..4].iter().map(|(m, p)| point(*m, *p)).collect::<Vec<_>>());
    let second = mass::combine(&pts[4..].iter().map(|(m, p)| point(*m, *p)).collect::<Vec<_>>());
    let both = mass::combine(&[first, second]);
    let mut direct = Matrix3::zeros();
    let mt: f64 = pts.iter().map(|p| p.0).sum();
    let c: Vector3<f64> = pts.iter().map(|(m, p)| p.coords * *m).sum::<Vector3<f64>>() / mt;
    for (m, p) in &pts {
        let d = p.coords - c;
        direct += (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * *m;
    }
    assert!((both.inertia_com - direct).abs().max() < 1e-14);
    assert!((both.com.coords - c).norm() < 1e-15);
}

#[test]
fn inertial_rpy_rotates_the_tensor() {
    // A diagonal tensor (1, 2, 3) turned 90° about z swaps ixx and iyy.
    let u = r#"<robot name="r"><link name="l"><inertial><origin rpy="0 0 1.5707963267948966"/><mass value="1"/>
        <inertia ixx="1" iyy="2" izz="3"/></inertial></link></robot>"#;
    let m = load_str(u, &LoadOptions::default()).unwrap();
    let i = m.bodies[0].inertia.inertia_com;
    assert!((i[(0, 0)] - 2.0).abs() < 1e-12 && (i[(1, 1)] - 1.0).abs() < 1e-12 && (i[(2, 2)] - 3.0).abs() < 1e-12);
    assert!(i[(0, 1)].abs() < 1e-12);
}
