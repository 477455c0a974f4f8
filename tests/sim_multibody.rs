//! URDF models as Rapier multibodies (`spawn_model`), joint read-out and
//! actuation, against the dynamics module (an independent RNEA/CRBA), closed
//! forms and conservation laws. Every test in `in_both_dims!` runs in the plane
//! (rapier2d) and in space (rapier3d).

use std::collections::HashMap;

use gaitlab::dynamics::Dynamics;
use gaitlab::model::{JointKind, LoadOptions, Model, StartPose, load_file, load_str, zero_poses};
use gaitlab::sim::SimError;
use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};

const G: f64 = 9.81;
/// The real-world inputs, copied into the repository (`tests/data/README.md`).
const REAL_WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn urdf_dir() -> String {
    format!("{}/urdf", env!("CARGO_MANIFEST_DIR"))
}

fn load(path: &str) -> Model {
    load_file(path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn inline(text: &str) -> Model {
    load_str(text, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// A start value for the k-th one-dof joint, inside its limits.
fn start_value(k: usize, limits: Option<(f64, f64)>) -> f64 {
    let s = ((k as f64 + 1.0) * 1.7).sin();
    match limits {
        Some((lo, hi)) if hi - lo < 4.0 => {
            let mid = 0.5 * (lo + hi);
            mid + 0.4 * (hi - lo) * s
        }
        _ => 0.5 * s,
    }
}

/// A start pose setting every one-dof, non-mimic joint.
fn busy_start(model: &Model, base: Isometry3<f64>) -> StartPose {
    let mut joints = HashMap::new();
    for (k, b) in model.bodies.iter().enumerate() {
        if b.joint.kind.dofs() == 1 && b.joint.mimic.is_none() {
            joints.insert(b.joint.name.clone(), start_value(k, b.joint.limits));
        }
    }
    StartPose { base, joints }
}

/// The configuration `start` describes, in the dynamics layout.
fn start_q(d: &Dynamics, start: &StartPose) -> DVector<f64> {
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if s.nq == 1 {
            q[s.q_offset] = start.joints.get(&s.name).copied().unwrap_or(0.0);
        } else if s.nq == 7 {
            let t = start.base.translation.vector;
            let r = start.base.rotation.coords;
            for k in 0..3 {
                q[s.q_offset + k] = t[k];
            }
            for k in 0..4 {
                q[s.q_offset + 3 + k] = r[k];
            }
        }
    }
    q
}

/// Pose difference (m + rad). In the plane only x, z and the pitch about y count.
fn pose_error(dim: usize, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    if dim == 2 {
        let (ta, tb) = (a.translation.vector, b.translation.vector);
        let pitch = |r: &UnitQuaternion<f64>| r.scaled_axis().y;
        let dp =
            (pitch(&a.rotation) - pitch(&b.rotation) + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        (ta.x - tb.x).abs() + (ta.z - tb.z).abs() + dp.abs()
    } else {
        (a.translation.vector - b.translation.vector).norm() + a.rotation.angle_to(&b.rotation)
    }
}

/// Largest |a − b| over the one-dof and planar-visible entries of two velocity-layout vectors.
fn max_abs_diff(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax()
}

/// A planar chain on a fixed base, used in both dimensions: a +y revolute (the
/// sign the shipped models do not use), a prismatic joint in the plane, and a
/// −y revolute with a spring–damper; inertial origins pitched (in plane).
fn planar_chain(damping: f64, stiffness: f64) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="chain" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="world"/>
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 2" rpy="0 0 0"/></joint>
  <link name="upper">
    <inertial><origin xyz="0.05 0 -0.3" rpy="0 0.3 0"/><mass value="3"/>
      <inertia ixx="0.09" iyy="0.08" izz="0.02" ixy="0" ixz="0.004" iyz="0"/></inertial>
  </link>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    <origin xyz="0.1 0 0" rpy="0 0.2 0"/><axis xyz="0 1 0"/><limit effort="500" velocity="50"/></joint>
  <link name="slider">
    <inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="1.5"/>
      <inertia ixx="0.02" iyy="0.03" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="slide" type="prismatic"><parent link="upper"/><child link="slider"/>
    <origin xyz="0 0 -0.6" rpy="0 -0.4 0"/><axis xyz="0.6 0 -0.8"/><limit lower="-2" upper="2" effort="500" velocity="5"/>
    <gaitlab:spring k="300"/></joint>
  <link name="lower">
    <inertial><origin xyz="0.2 0 -0.1" rpy="0 -0.5 0"/><mass value="2"/>
      <inertia ixx="0.05" iyy="0.04" izz="0.015" ixy="0" ixz="-0.003" iyz="0"/></inertial>
  </link>
  <joint name="elbow" type="continuous"><parent link="slider"/><child link="lower"/>
    <origin xyz="0.05 0 -0.2" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit effort="500" velocity="50"/>
    <dynamics damping="{damping}" friction="0"/><gaitlab:spring k="{stiffness}"/></joint>
</robot>"#
    )
}

/// A free planar body: a trunk whose COM is well off its frame origin, with an
/// arm and a leg on −y revolutes (the floating-base drift workaround's case).
const FREE_CHAIN: &str = r#"<?xml version="1.0"?>
<robot name="free">
  <link name="trunk"><inertial><origin xyz="0.1 0 0.25" rpy="0 0 0"/><mass value="5"/>
    <inertia ixx="0.2" iyy="0.15" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.15 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="trunk"/><child link="arm"/>
    <origin xyz="0.2 0 0.4"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="100" velocity="50"/></joint>
  <link name="leg"><inertial><origin xyz="0 0 -0.25" rpy="0 0 0"/><mass value="3"/>
    <inertia ixx="0.05" iyy="0.06" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="trunk"/><child link="leg"/>
    <origin xyz="-0.05 0 -0.1"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="100" velocity="50"/></joint>
</robot>"#;

/// One link on a revolute about `axis` at height 1 m: a point-like mass `m` at
/// `l` along x (a horizontal pendulum at q = 0).
fn horizontal_pendulum(axis: &str, m: f64, l: f64, ic: f64, effort: f64) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="pendulum">
  <link name="world"/>
  <link name="arm"><inertial><origin xyz="{l} 0 0"/><mass value="{m}"/>
    <inertia ixx="{ic}" iyy="{ic}" izz="{ic}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="pivot" type="continuous"><parent link="world"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="{axis}"/><limit effort="{effort}" velocity="50"/></joint>
</robot>"#
    )
}

/// Generalized gravity torque on the pendulum's pivot at q = 0: `a · (r × m g)`.
fn gravity_torque(axis: Vector3<f64>, m: f64, l: f64) -> f64 {
    axis.dot(&Vector3::new(l, 0.0, 0.0).cross(&Vector3::new(0.0, 0.0, -m * G)))
}

macro_rules! in_both_dims {
    ($($name:ident $body:block)*) => {
        mod planar { use gaitlab::sim::dim2 as sim; #[allow(unused_imports)] use super::*; $( #[test] fn $name() $body )* }
        mod spatial { use gaitlab::sim::dim3 as sim; #[allow(unused_imports)] use super::*; $( #[test] fn $name() $body )* }
    };
}

// ---------------------------------------------------------------- 3D or 2D only

#[test]
fn every_urdf_spawns_in_3d_in_its_start_pose() {
    use gaitlab::sim::dim3 as sim;
    let mut files: Vec<String> =
        ["unitree_h1.urdf", "atlas_minimal_contact.urdf", "compass_gait.urdf"].iter().map(|f| format!("{REAL_WORLD}/{f}")).collect();
    for f in ["peasgood7.urdf", "sagittal11.urdf", "humanoid3d.urdf"] {
        files.push(format!("{}/{f}", urdf_dir()));
    }
    for path in &files {
        let model = load(path);
        let base = Isometry3::from_parts(Translation3::new(0.3, -0.2, 1.4), UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3));
        let start = busy_start(&model, base);
        let mut world = sim::World::new(1e-3).unwrap();
        let r = sim::spawn_model(&mut world, &model, &start).unwrap_or_else(|e| panic!("{path}: {e}"));
        check_start_pose(&world, r, &model, &start, 3, path);
        for _ in 0..20 {
            world.step().unwrap_or_else(|e| panic!("{path}: {e}"));
        }
    }
}

#[test]
fn planar_models_spawn_in_2d_and_unitree_h1_names_an_out_of_plane_joint() {
    use gaitlab::sim::dim2 as sim;
    for path in
        [format!("{}/sagittal11.urdf", urdf_dir()), format!("{}/peasgood7.urdf", urdf_dir()), format!("{REAL_WORLD}/compass_gait.urdf")]
    {
        let model = load(&path);
        let start = busy_start(&model, Isometry3::identity());
        let mut world = sim::World::new(1e-3).unwrap();
        let r = sim::spawn_model(&mut world, &model, &start).unwrap_or_else(|e| panic!("{path}: {e}"));
        check_start_pose(&world, r, &model, &start, 2, &path);
        for _ in 0..20 {
            world.step().unwrap_or_else(|e| panic!("{path}: {e}"));
        }
    }
    // The joints of h1 whose world axis at zero pose is not along y (computed here).
    let h1 = load(&format!("{REAL_WORLD}/unitree_h1.urdf"));
    let poses = zero_poses(&h1);
    let out_of_plane: Vec<&str> = h1
        .bodies
        .iter()
        .zip(&poses)
        .filter_map(|(b, p)| match &b.joint.kind {
            JointKind::Revolute { axis } if (p.rotation * axis.into_inner()).cross(&Vector3::y()).norm() > 1e-6 => {
                Some(b.joint.name.as_str())
            }
            _ => None,
        })
        .collect();
    assert!(!out_of_plane.is_empty());
    let mut world = sim::World::new(1e-3).unwrap();
    match sim::spawn_model(&mut world, &h1, &StartPose::default()) {
        Err(SimError::Model(msg)) => {
            assert!(out_of_plane.iter().any(|j| msg.contains(&format!("'{j}'"))), "{msg} names none of {out_of_plane:?}");
        }
        other => panic!("unitree_h1 in 2D: expected a model error, got {other:?}"),
    }
}

/// Joint read-back by name, `robot_state` and every body pose against the
/// dynamics module's forward kinematics of the start configuration.
fn check_start_pose<W: StartView>(world: &W, r: usize, model: &Model, start: &StartPose, dim: usize, what: &str) {
    let d = Dynamics::new(model).unwrap();
    let q = start_q(&d, start);
    let poses = d.forward_kinematics(&q).unwrap();
    for (name, value) in &start.joints {
        let (got, rate) = world.joint(name).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!((got - value).abs() < 2e-5, "{what}: joint {name} reads {got}, set {value}");
        assert!(rate.abs() < 1e-6, "{what}: joint {name} moves at {rate}");
    }
    let (qr, vr) = world.state(r).unwrap();
    assert_eq!(qr.len(), d.nq());
    assert!(vr.amax() < 1e-6, "{what}: state velocity {}", vr.amax());
    for (i, pose) in poses.iter().enumerate() {
        let got = world.pose(r, i).unwrap();
        let err = pose_error(dim, &got, pose);
        assert!(err < 5e-5, "{what}: body {} pose error {err}\n{got}\n{pose}", model.bodies[i].name);
    }
    // The state read back reproduces the poses too (its q is the start q).
    let back = d.forward_kinematics(&qr).unwrap();
    for (i, (a, b)) in back.iter().zip(&poses).enumerate() {
        let err = pose_error(dim, a, b);
        assert!(err < 5e-5, "{what}: body {} from robot_state off by {err}", model.bodies[i].name);
    }
}

/// What `check_start_pose` needs of a world, in either dimension.
trait StartView {
    fn joint(&self, name: &str) -> Result<(f64, f64), SimError>;
    fn state(&self, r: usize) -> Result<(DVector<f64>, DVector<f64>), SimError>;
    fn pose(&self, r: usize, body: usize) -> Result<Isometry3<f64>, SimError>;
}

macro_rules! start_view {
    ($world:ty) => {
        impl StartView for $world {
            fn joint(&self, name: &str) -> Result<(f64, f64), SimError> {
                self.joint_position_velocity(name)
            }
            fn state(&self, r: usize) -> Result<(DVector<f64>, DVector<f64>), SimError> {
                self.robot_state(r)
            }
            fn pose(&self, r: usize, body: usize) -> Result<Isometry3<f64>, SimError> {
                self.robot_body_pose(r, body)
            }
        }
    };
}
start_view!(gaitlab::sim::dim2::World);
start_view!(gaitlab::sim::dim3::World);

#[test]
fn humanoid3d_free_in_space_keeps_its_com_under_internal_torques() {
    use gaitlab::sim::dim3 as sim;
    let model = load(&format!("{}/humanoid3d.urdf", urdf_dir()));
    let start = busy_start(&model, Isometry3::translation(0.0, 0.0, 1.0));
    let drive = [("hip_pitch_l", 20.0), ("knee_r", 8.0), ("lumbar_roll", 20.0), ("hip_yaw_r", 5.0), ("ankle_pitch_l", 2.0)];
    check_com_drift::<sim::World>(&model, &start, 1e-2, &|w, t| {
        for (k, (j, amplitude)) in drive.iter().enumerate() {
            w.apply_joint_torque(j, amplitude * (7.0 * t + k as f64).sin()).unwrap();
        }
    });
}

#[test]
fn rapier_accelerations_match_m_qdd_plus_c_on_a_skew_3d_chain() {
    use gaitlab::sim::dim3 as sim;
    // Axes x, (0, 0.6, 0.8) and −y; rotated joint and inertial origins; a welded tip.
    let text = r#"<?xml version="1.0"?>
<robot name="skew" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="world"/>
  <link name="a"><inertial><origin xyz="0 0.1 -0.2" rpy="0.3 0.1 -0.2"/><mass value="2"/>
    <inertia ixx="0.03" iyy="0.02" izz="0.015" ixy="0.002" ixz="0" iyz="-0.001"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="world"/><child link="a"/>
    <origin xyz="0 0 1.5" rpy="0.2 -0.1 0.4"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="100" velocity="50"/></joint>
  <link name="b"><inertial><origin xyz="0.2 0 -0.1" rpy="0 0.5 0"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.03" izz="0.025" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.05 0.1 -0.4" rpy="-0.3 0 0.2"/><axis xyz="0 0.6 0.8"/><limit lower="-3" upper="3" effort="100" velocity="50"/>
    <dynamics damping="0.2"/><gaitlab:spring k="4"/></joint>
  <link name="c"><inertial><origin xyz="0 0 -0.15"/><mass value="1"/>
    <inertia ixx="0.008" iyy="0.008" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.7"/><axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="100" velocity="5"/></joint>
  <link name="tip"><inertial><origin xyz="0 0 -0.05"/><mass value="0.5"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0.1 0 -0.3" rpy="0.4 0 0"/></joint>
</robot>"#;
    let model = inline(text);
    let start = busy_start(&model, Isometry3::identity());
    let mut world = sim::World::new(1e-3).unwrap();
    let r = sim::spawn_model(&mut world, &model, &start).unwrap();
    check_start_pose(&world, r, &model, &start, 3, "skew");
    let err = acceleration_error::<sim::World>(&model, &start, &[("j1", 6.0), ("j2", -3.0), ("j3", 10.0)]);
    assert!(err < 1.5e-3, "relative acceleration error {err}");
}

#[test]
fn spherical_pendulum_conserves_energy_read_through_robot_state() {
    use gaitlab::sim::dim3 as sim;
    // A ball joint whose zero pose is tilted 0.6 rad from hanging, below a revolute.
    let text = r#"<?xml version="1.0"?>
<robot name="ball">
  <link name="world"/>
  <link name="yoke"><inertial><origin xyz="0 0 -0.1"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.012" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="swivel" type="continuous"><parent link="world"/><child link="yoke"/>
    <origin xyz="0 0 2"/><axis xyz="0 0 1"/></joint>
  <link name="bob"><inertial><origin xyz="0.05 0 -0.5" rpy="0.2 0 0"/><mass value="2"/>
    <inertia ixx="0.04" iyy="0.05" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="ball" type="spherical"><parent link="yoke"/><child link="bob"/>
    <origin xyz="0 0 -0.2" rpy="0.6 0.3 0"/></joint>
</robot>"#;
    let model = inline(text);
    let mut start = StartPose::default();
    start.joints.insert("swivel".into(), 0.4);
    check_energy::<sim::World>(&model, &start);
}

// ------------------------------------------------------------- both dimensions

/// What the generic test drivers need of a world.
trait Engine: StartView + Sized {
    fn create(dt: f64) -> Self;
    fn spawn(&mut self, model: &Model, start: &StartPose) -> Result<usize, SimError>;
    fn gravity(&mut self, g: Vector3<f64>);
    fn step_once(&mut self) -> Result<(), SimError>;
    fn torque(&mut self, name: &str, tau: f64) -> Result<f64, SimError>;
    fn set_dt(&mut self, dt: f64);
    /// Mass-weighted mean of the Rapier bodies' world COMs of robot `r`.
    fn rapier_com(&self, r: usize) -> Vector3<f64>;
}

macro_rules! engine {
    ($sim:ident) => {
        impl Engine for gaitlab::sim::$sim::World {
            fn create(dt: f64) -> Self {
                Self::new(dt).unwrap()
            }
            fn spawn(&mut self, model: &Model, start: &StartPose) -> Result<usize, SimError> {
                gaitlab::sim::$sim::spawn_model(self, model, start)
            }
            fn gravity(&mut self, g: Vector3<f64>) {
                self.set_gravity(g)
            }
            fn step_once(&mut self) -> Result<(), SimError> {
                self.step()
            }
            fn torque(&mut self, name: &str, tau: f64) -> Result<f64, SimError> {
                self.apply_joint_torque(name, tau)
            }
            fn set_dt(&mut self, dt: f64) {
                self.physics.integration_parameters.dt = dt as _;
            }
            fn rapier_com(&self, r: usize) -> Vector3<f64> {
                let (mut m, mut s) = (0.0, Vector3::zeros());
                for h in &self.robots[r].bodies {
                    let rb = &self.physics.bodies[*h];
                    let c = rb.center_of_mass();
                    let c = if gaitlab::sim::$sim::DIM == 2 {
                        Vector3::new(c[0] as f64, 0.0, c[1] as f64)
                    } else {
                        Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64)
                    };
                    m += rb.mass() as f64;
                    s += c * rb.mass() as f64;
                }
                s / m
            }
        }
    };
}
engine!(dim2);
engine!(dim3);

/// Runs a free model with no gravity for 1 s at step `dt` under `drive`;
/// returns the largest COM excursion (m) by the dynamics module (q read off
/// Rapier) and by Rapier's own body COMs, and the largest linear momentum.
fn com_drift<W: Engine>(model: &Model, start: &StartPose, dt: f64, drive: &dyn Fn(&mut W, f64)) -> [f64; 3] {
    let d = Dynamics::new(model).unwrap();
    let mut w = W::create(dt);
    w.gravity(Vector3::zeros());
    let r = w.spawn(model, start).unwrap();
    let com = |w: &W| d.center_of_mass(&w.state(r).unwrap().0).unwrap().coords;
    let (c0, r0) = (com(&w), w.rapier_com(r));
    assert!((c0 - r0).norm() < 1e-5, "COMs at the start: dynamics {c0}, Rapier {r0}");
    let (mut dyn_drift, mut rapier_drift, mut p_max, mut moved) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let steps = (1.0 / dt).round() as usize;
    for k in 0..steps {
        drive(&mut w, k as f64 * dt);
        w.step_once().unwrap();
        let (q, v) = w.state(r).unwrap();
        dyn_drift = dyn_drift.max((com(&w) - c0).norm());
        rapier_drift = rapier_drift.max((w.rapier_com(r) - r0).norm());
        moved = moved.max((&q - &d.neutral_configuration()).amax());
        p_max = p_max.max(d.momentum_about(&q, &v, &Point::origin()).unwrap().0.norm());
    }
    assert!(moved > 0.1, "the torques must move the joints");
    eprintln!("dt {dt:.1e}: COM drift over 1 s: dynamics {dyn_drift:.2e} m, Rapier {rapier_drift:.2e} m; |p| <= {p_max:.2e} kg m/s");
    [dyn_drift, rapier_drift, p_max]
}

/// The COM stays put to within Rapier's first-order integration error: small
/// at 1 kHz and shrinking with the step (the floating-base bug the root-at-COM
/// frame avoids drifts at any step). Both COM measures must agree.
fn check_com_drift<W: Engine>(model: &Model, start: &StartPose, tolerance: f64, drive: &dyn Fn(&mut W, f64)) {
    let coarse = com_drift::<W>(model, start, 1e-3, drive);
    let fine = com_drift::<W>(model, start, 2.5e-4, drive);
    assert!(coarse[0] < tolerance && coarse[1] < tolerance, "COM drift {coarse:?} at 1 kHz");
    assert!((coarse[0] - coarse[1]).abs() < 1e-5, "the two COM measures differ: {coarse:?}");
    let floor = 2e-6;
    assert!(fine[0] < 0.4 * coarse[0] + floor, "COM drift does not shrink with dt: {coarse:?} then {fine:?}");
}

type Point = nalgebra::Point3<f64>;

/// Max |E − E0| of a passive model over `seconds` at step `dt`, with E from
/// the dynamics module on the state read off Rapier; also the largest kinetic
/// energy reached (the scale of the swing).
fn energy_drift<W: Engine>(model: &Model, start: &StartPose, seconds: f64, dt: f64) -> (f64, f64) {
    let d = Dynamics::new(model).unwrap();
    let mut w = W::create(dt);
    let r = w.spawn(model, start).unwrap();
    let energy = |w: &W| {
        let (q, v) = w.state(r).unwrap();
        d.kinetic_energy(&q, &v).unwrap() + d.potential_energy(&q).unwrap() + d.spring_potential_energy(&q).unwrap()
    };
    let e0 = energy(&w);
    let (mut drift, mut ke_max) = (0.0f64, 0.0f64);
    for _ in 0..(seconds / dt).round() as usize {
        w.step_once().unwrap();
        let (q, v) = w.state(r).unwrap();
        ke_max = ke_max.max(d.kinetic_energy(&q, &v).unwrap());
        drift = drift.max((energy(&w) - e0).abs());
    }
    assert!(ke_max > 0.1, "the model must swing (max kinetic energy {ke_max} J)");
    eprintln!("dt {dt:.1e}: energy drift {drift:.3e} J over {seconds} s, max kinetic energy {ke_max:.3} J");
    (drift, ke_max)
}

/// Energy is conserved to Rapier's O(dt) step error: under 1 % of the swing's
/// kinetic energy at 1 kHz, and shrinking with the step.
fn check_energy<W: Engine>(model: &Model, start: &StartPose) {
    let (coarse, scale) = energy_drift::<W>(model, start, 2.0, 1e-3);
    let (fine, _) = energy_drift::<W>(model, start, 2.0, 2.5e-4);
    assert!(coarse < 1e-2 * scale, "energy drift {coarse} J of {scale} J");
    assert!(fine < 0.5 * coarse + 1e-5 * scale, "energy drift does not shrink with dt: {coarse} then {fine}");
}

/// Over one small step, Rapier's accelerations for the joint torques `tau`
/// (by name) against `M⁻¹ (τ + τ_passive − C)` from the dynamics module.
/// The model first moves for 30 ms so that velocity terms count; the compared
/// step is 25 µs (Rapier's error is first order in it). Returns the relative
/// error |a_rapier − a_dynamics| / |a_dynamics|.
fn acceleration_error<W: Engine>(model: &Model, start: &StartPose, tau: &[(&str, f64)]) -> f64 {
    let d = Dynamics::new(model).unwrap();
    let mut w = W::create(1e-3);
    let r = w.spawn(model, start).unwrap();
    for k in 0..30 {
        for (j, t) in tau {
            w.torque(j, t * (1.0 + 0.3 * (k as f64 * 0.05).sin())).unwrap();
        }
        w.step_once().unwrap();
    }
    let dt = 2.5e-5;
    w.set_dt(dt);
    let (q0, v0) = w.state(r).unwrap();
    // Away from the limits, where Rapier adds constraint impulses.
    for b in &model.bodies {
        if let (Some((lo, hi)), Some(slot)) = (b.joint.limits, d.layout().joint(&b.joint.name)) {
            let x = q0[slot.q_offset];
            assert!(x > lo + 1e-2 && x < hi - 1e-2, "{} = {x} is at its limits [{lo}, {hi}]", b.joint.name);
        }
    }
    let mut generalized = d.passive_forces(&q0, &v0).unwrap();
    for (j, t) in tau {
        let applied = w.torque(j, *t).unwrap();
        assert_eq!(applied, *t, "{j}: keep the test torques under the effort limits");
        generalized[d.joint_slot(j).unwrap().v_offset] += applied;
    }
    w.step_once().unwrap();
    let (_, v1) = w.state(r).unwrap();
    let a_rapier = (&v1 - &v0) / dt;
    let a_dyn = d.forward_dynamics(&q0, &v0, &generalized, &[]).unwrap();
    let err = (&a_rapier - &a_dyn).norm() / a_dyn.norm();
    eprintln!(
        "|v| = {:.3}, |a| = {:.3}, relative acceleration error {err:.2e} (max entry {:.2e})",
        v0.norm(),
        a_dyn.norm(),
        max_abs_diff(&a_rapier, &a_dyn)
    );
    err
}

in_both_dims! {
    pose_set_at_runtime_is_honoured_and_stops_the_robot {
        // Spawn at zero, let it fall a little, then move it to a busy pose at runtime.
        let model = inline(FREE_CHAIN);
        let mut world = sim::World::new(1e-3).unwrap();
        let r = sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
        for _ in 0..50 { world.step().unwrap(); }
        let start = busy_start(&model, Isometry3::from_parts(Translation3::new(-0.3, 0.0, 0.7), UnitQuaternion::from_euler_angles(0.0, -0.4, 0.0)));
        world.set_robot_pose(r, &start).unwrap();
        check_start_pose(&world, r, &model, &start, sim::DIM, "free chain at runtime");
        let (_, v) = world.robot_state(r).unwrap();
        assert!(v.amax() < 1e-9, "velocities must be zero after a reset, got {}", v.amax());
        let bad = StartPose { joints: [("nope".to_string(), 0.1)].into_iter().collect(), ..StartPose::default() };
        assert!(matches!(world.set_robot_pose(r, &bad), Err(SimError::UnknownJoint(_))));
    }

    start_pose_of_an_inline_chain_is_honoured {
        let model = inline(&planar_chain(0.3, 5.0));
        let start = busy_start(&model, Isometry3::identity());
        let mut world = sim::World::new(1e-3).unwrap();
        let r = sim::spawn_model(&mut world, &model, &start).unwrap();
        check_start_pose(&world, r, &model, &start, sim::DIM, "chain");
    }

    free_chain_keeps_its_com_under_internal_torques {
        let model = inline(FREE_CHAIN);
        let start = busy_start(&model, Isometry3::from_parts(Translation3::new(0.2, 0.0, 1.0), UnitQuaternion::from_euler_angles(0.0, 0.3, 0.0)));
        check_com_drift::<sim::World>(&model, &start, 1e-2, &|w, t| {
            w.apply_joint_torque("shoulder", 4.0 * (9.0 * t).sin()).unwrap();
            w.apply_joint_torque("hip", -6.0 * (5.0 * t + 1.0).cos()).unwrap();
        });
    }

    rapier_accelerations_match_m_qdd_plus_c_on_an_inline_chain {
        let model = inline(&planar_chain(0.8, 12.0));
        let start = busy_start(&model, Isometry3::identity());
        let err = acceleration_error::<sim::World>(&model, &start, &[("shoulder", 9.0), ("slide", -20.0), ("elbow", 3.0)]);
        assert!(err < 1.5e-3, "relative acceleration error {err}");
    }

    rapier_accelerations_match_m_qdd_plus_c_on_sagittal11_in_the_air {
        let model = load(&format!("{}/sagittal11.urdf", urdf_dir()));
        let start = busy_start(&model, Isometry3::identity());
        let tau = [("hip_l", 40.0), ("hip_r", -25.0), ("knee_l", 15.0), ("knee_r", -10.0), ("ankle_l", 5.0), ("ankle_r", -4.0)];
        let tau: Vec<(&str, f64)> = tau.into_iter().filter(|(j, _)| model.bodies.iter().any(|b| b.joint.name == *j)).collect();
        assert_eq!(tau.len(), 6, "sagittal11 joint names changed");
        let err = acceleration_error::<sim::World>(&model, &start, &tau);
        assert!(err < 1.5e-3, "relative acceleration error {err}");
    }

    passive_chain_pendulum_conserves_energy {
        let model = inline(&planar_chain(0.0, 0.0));
        let mut start = StartPose::default();
        for (j, x) in [("shoulder", 0.6), ("slide", 0.05), ("elbow", -0.8)] {
            start.joints.insert(j.into(), x);
        }
        check_energy::<sim::World>(&model, &start);
    }

    applied_torque_m_g_l_holds_a_horizontal_pendulum {
        let (m, l, ic) = (2.0, 0.5, 0.01);
        for (axis, a) in [("0 -1 0", -Vector3::y()), ("0 1 0", Vector3::y())] {
            let model = inline(&horizontal_pendulum(axis, m, l, ic, 1000.0));
            let hold = -gravity_torque(a, m, l);
            assert!((hold.abs() - m * G * l).abs() < 1e-12);
            let mut world = sim::World::new(1e-3).unwrap();
            sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
            let mut worst: f64 = 0.0;
            for _ in 0..1000 {
                world.apply_joint_torque("pivot", hold).unwrap();
                world.step().unwrap();
                worst = worst.max(world.joint_position_velocity("pivot").unwrap().0.abs());
            }
            eprintln!("axis {axis}: held with |q| <= {worst:.2e} rad over 1 s");
            assert!(worst < 1e-4, "axis {axis}: the held pendulum moved {worst} rad");
            // Half the holding torque: q̈ = (τ + τ_g) / (I_c + m l²) (closed form).
            let mut world = sim::World::new(1e-4).unwrap();
            sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
            world.apply_joint_torque("pivot", 0.5 * hold).unwrap();
            world.step().unwrap();
            let qdd = world.joint_position_velocity("pivot").unwrap().1 / 1e-4;
            let expected = (0.5 * hold - hold) / (ic + m * l * l);
            assert!((qdd - expected).abs() < 1e-3 * expected.abs(), "axis {axis}: q̈ {qdd} vs {expected}");
        }
    }

    position_limits_stop_a_falling_pendulum {
        // Horizontal at q = 0 between limits of ±0.4 rad: gravity swings it onto one limit,
        // where it must stop and stay (the world arms a limit's constraint only in the
        // steps that start past it).
        let text = horizontal_pendulum("0 -1 0", 2.0, 0.5, 0.01, 10.0).replace(r#"type="continuous""#, r#"type="revolute""#).replace(r#"<limit effort"#, r#"<limit lower="-0.4" upper="0.4" effort"#);
        let model = inline(&text);
        let mut world = sim::World::new(1e-3).unwrap();
        sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
        let mut extreme = 0.0f64;
        for _ in 0..2000 {
            world.step().unwrap();
            extreme = extreme.max(world.joint_position_velocity("pivot").unwrap().0.abs());
        }
        let (q, rate) = world.joint_position_velocity("pivot").unwrap();
        eprintln!("limited pendulum: furthest {extreme:.4} rad, at rest at {q:.4} rad ({rate:.2e} rad/s)");
        assert!(extreme < 0.41, "passed its limit to {extreme} rad");
        assert!((q.abs() - 0.4).abs() < 0.01 && rate.abs() < 1e-2, "not resting on its limit: {q} rad, {rate} rad/s");
    }

    joint_torques_saturate_at_the_effort_limit {
        let (m, l, ic) = (2.0, 0.5, 0.01);
        let limit = 3.0;
        let model = inline(&horizontal_pendulum("0 -1 0", m, l, ic, limit));
        let tau_g = gravity_torque(-Vector3::y(), m, l);
        for request in [100.0, -100.0, 2.0] {
            let mut world = sim::World::new(1e-4).unwrap();
            sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
            let applied = world.apply_joint_torque("pivot", request).unwrap();
            let expected_applied = if request.abs() > limit { limit * request.signum() } else { request };
            assert_eq!(applied, expected_applied);
            world.step().unwrap();
            let qdd = world.joint_position_velocity("pivot").unwrap().1 / 1e-4;
            let expected = (expected_applied + tau_g) / (ic + m * l * l);
            assert!((qdd - expected).abs() < 1e-3 * expected.abs(), "request {request}: q̈ {qdd} vs {expected}");
        }
    }

    pd_servo_settles_where_it_balances_gravity {
        let (m, l, ic) = (2.0, 0.5, 0.01);
        let model = inline(&horizontal_pendulum("0 -1 0", m, l, ic, 1000.0));
        let mut world = sim::World::new(1e-3).unwrap();
        sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
        let (target, kp, kd) = (0.3, 60.0, 4.0);
        for _ in 0..4000 {
            world.servo_joint("pivot", target, kp, kd).unwrap();
            world.step().unwrap();
        }
        let (q, rate) = world.joint_position_velocity("pivot").unwrap();
        // At rest kp (target − q) balances gravity about −y: m g l cos q (closed form).
        let residual = kp * (target - q) - m * G * l * q.cos();
        assert!(rate.abs() < 1e-4 && residual.abs() < 1e-3, "q {q}, q̇ {rate}, residual {residual}");
    }

    implicit_drive_settles_where_it_balances_gravity_and_lets_go {
        // Rapier's own spring–damper (`drive_joint`): at rest k (target − q) balances
        // gravity, m g l cos q, with either axis sign; stiff gains on a light link stay
        // stable; released, the link falls at q̈ = τ_g / (I_c + m l²).
        let (m, l, ic) = (0.2, 0.1, 1e-4);
        for (axis, a) in [("0 -1 0", -Vector3::y()), ("0 1 0", Vector3::y())] {
            let model = inline(&horizontal_pendulum(axis, m, l, ic, 1000.0));
            let mut world = sim::World::new(1e-3).unwrap();
            sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
            let pivot = world.joint_index("pivot").unwrap();
            let (target, k, d) = (0.3, 2000.0, 27.5);
            for _ in 0..3000 {
                world.drive_joint(pivot, target, 0.0, k, d, f64::MAX).unwrap();
                world.step().unwrap();
            }
            let (q, rate) = world.joint_position_velocity("pivot").unwrap();
            let gravity = gravity_torque(a, m, l) * q.cos();
            let residual = k * (target - q) + gravity;
            assert!(rate.abs() < 1e-4 && residual.abs() < 0.01 * m * G * l, "axis {axis}: q {q}, q̇ {rate}, residual {residual}");
            world.release_joint(pivot).unwrap();
            let before = world.joint_position_velocity("pivot").unwrap().1;
            world.step().unwrap();
            let qdd = (world.joint_position_velocity("pivot").unwrap().1 - before) / 1e-3;
            let expected = gravity / (ic + m * l * l);
            assert!((qdd - expected).abs() < 0.02 * expected.abs(), "axis {axis}: released q̈ {qdd} vs {expected}");
        }
    }

    unknown_joints_and_bad_input_are_errors {
        let model = inline(&horizontal_pendulum("0 -1 0", 1.0, 0.3, 0.01, 10.0));
        let mut world = sim::World::new(1e-3).unwrap();
        let r = sim::spawn_model(&mut world, &model, &StartPose::default()).unwrap();
        let unknown = || SimError::UnknownJoint("nope".into());
        assert_eq!(world.joint_position_velocity("nope"), Err(unknown()));
        assert_eq!(world.apply_joint_torque("nope", 1.0), Err(unknown()));
        assert_eq!(world.servo_joint("nope", 0.0, 1.0, 1.0), Err(unknown()));
        let nan = world.apply_joint_torque("pivot", f64::NAN).unwrap_err();
        assert!(matches!(nan, SimError::JointEffort { ref joint, .. } if joint == "pivot"), "{nan}");
        assert!(nan.to_string().contains("'pivot'"), "{nan}");
        assert!(world.robot_state(r + 1).is_err());
        assert!(world.robot_body_pose(r, 7).is_err());
        let mut bad = StartPose::default();
        bad.joints.insert("nope".into(), 0.1);
        assert!(matches!(sim::spawn_model(&mut world, &model, &bad), Err(SimError::Model(_))));
        bad.joints.clear();
        bad.joints.insert("pivot".into(), f64::INFINITY);
        assert!(matches!(sim::spawn_model(&mut world, &model, &bad), Err(SimError::Model(_))));
    }
}
