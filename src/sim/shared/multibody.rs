// A `model::Model` spawned as a Rapier multibody, planar or spatial (see `world.rs`).
//
// Each model body becomes a rigid body whose Rapier frame is the model frame,
// except a floating root, whose Rapier frame sits at its centre of mass: Rapier
// integrates a free root's origin with its COM velocity, so a root whose COM is
// off its origin would drift (see DEPENDENCY_NOTES). Joints become multibody
// joints with frames taken from the URDF origins; every one-dof joint is also
// registered as a `WorldJoint` so it can be read and actuated by name.

use nalgebra::{DVector, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::lift;
use super::rapier::prelude::*;
use super::world::{JointMotion, World, WorldJoint};
use crate::contact::{ContactLaw, Friction, HuntCrossley, VolumetricPad};
use crate::dynamics::{Dynamics, JointType, StateLayout, planar_axes};
use crate::model::{Geometry, JointKind, Model, PadLaw, PadSpec, StartPose};
use crate::sim::SimError;

/// Masses below this (kg) are raised to it so Rapier's multibody mass matrix
/// stays invertible; URDF massless frames carry no dynamics of their own.
const MIN_MASS: f64 = 1.0e-6;
const MIN_INERTIA: f64 = 1.0e-9;

/// Most degrees of freedom one spawned model may have: a 10,000-dof tree needs gigabytes
/// (Rapier keeps a dense mass matrix and a 6 × n Jacobian per link), while real humanoids
/// have a few dozen.
pub const MAX_DOFS: usize = 1024;

/// Collision groups: robot shapes touch the ground, not each other.
fn robot_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And)
}

/// What a spawned model is in this world.
#[derive(Clone, Debug)]
pub struct Robot {
    pub name: String,
    /// Rapier body of each model body, in model order.
    pub bodies: Vec<RigidBodyHandle>,
    /// The model frame of each body in its Rapier body frame.
    pub frames_in_body: Vec<Isometry3<f64>>,
    /// Indices into `World::joints` of this robot's one-dof joints.
    pub joints: Vec<usize>,
    /// Indices into `World::pads`.
    pub pads: Vec<usize>,
    pub warnings: Vec<String>,
    /// The `q`/`v` layout of the model's dynamics (see `crate::dynamics`).
    pub layout: StateLayout,
    /// Per model body: its parent, joint origin and kind, as in the model.
    pub tree: Vec<TreeJoint>,
}

/// A model joint as `World::robot_state` needs it.
#[derive(Clone, Debug)]
pub struct TreeJoint {
    pub parent: Option<usize>,
    pub origin: Isometry3<f64>,
    pub kind: JointKind,
    /// Index into `World::joints` of a one-dof joint.
    pub world_joint: Option<usize>,
}

fn pad_law(p: &PadSpec) -> ContactLaw {
    let friction = Friction { mu_static: p.mu_static, mu_dynamic: p.mu_dynamic, v_static: p.v_static, v_dynamic: p.v_dynamic };
    match p.law {
        PadLaw::Volumetric => {
            ContactLaw::Volumetric(VolumetricPad { radius: p.radius, stiffness: p.stiffness, damping: p.damping, friction })
        }
        PadLaw::HuntCrossley { k, p: exponent, c_max, y_max } => ContactLaw::HuntCrossley {
            radius: p.radius.max(1e-4),
            law: HuntCrossley { stiffness: k, exponent, damping_depth: y_max, max_damping: c_max, friction },
        },
    }
}

/// Rotation taking the frame x axis onto `axis`, the free axis of Rapier's
/// revolute and prismatic joints.
fn x_onto(axis: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    // Opposite to x: turn about y, which stays in the sagittal plane.
    UnitQuaternion::rotation_between(&Vector3::x(), axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI))
}

/// Spawns `model` in `world` in the start pose `start`. The joint coordinates
/// of `start` are model coordinates; a floating root takes `start.base`.
pub fn spawn_model(world: &mut World, model: &Model, start: &StartPose) -> Result<usize, SimError> {
    spawn(world, model, start).map_err(|e| e.in_model(&model.source))
}

fn spawn(world: &mut World, model: &Model, start: &StartPose) -> Result<usize, SimError> {
    if model.dofs() > MAX_DOFS {
        return Err(SimError::TooManyDofs { model: model.source.clone(), dofs: model.dofs(), limit: MAX_DOFS });
    }
    let dynamics = Dynamics::new(model).map_err(|e| SimError::Model(e.to_string()))?;
    start.validate(model).map_err(|e| SimError::Model(e.to_string()))?;
    if lift::DIM == 2 {
        crate::model::check_planar(model, Some(Vector3::y_axis())).map_err(|e| SimError::Model(e.to_string()))?;
    }
    // Start configuration in the dynamics layout, and every body's world pose.
    let mut q = dynamics.neutral_configuration();
    for slot in &dynamics.layout().slots {
        if slot.nq == 1 {
            if let Some(v) = start.joints.get(&slot.name) {
                q[slot.q_offset] = *v;
            }
        } else if slot.nq == 7 {
            let t = start.base.translation.vector;
            let r = start.base.rotation.quaternion();
            for (k, x) in [t.x, t.y, t.z, r.i, r.j, r.k, r.w].into_iter().enumerate() {
                q[slot.q_offset + k] = x;
            }
        }
    }
    let poses = dynamics.forward_kinematics(&q).map_err(|e| SimError::Model(e.to_string()))?;

    let mut robot = Robot {
        name: model.name.clone(),
        bodies: Vec::new(),
        frames_in_body: Vec::new(),
        joints: Vec::new(),
        pads: Vec::new(),
        warnings: model.warnings.clone(),
        layout: dynamics.layout().clone(),
        tree: model
            .bodies
            .iter()
            .map(|b| TreeJoint { parent: b.parent, origin: b.joint.origin, kind: b.joint.kind.clone(), world_joint: None })
            .collect(),
    };
    let root_floating = matches!(model.bodies[0].joint.kind, JointKind::Floating);
    for (i, body) in model.bodies.iter().enumerate() {
        let inertia = &body.inertia;
        let frame_in_body = if i == 0 && root_floating {
            lift::in_plane(&Isometry3::from_parts(Translation3::from(-inertia.com.coords), UnitQuaternion::identity()))
        } else {
            Isometry3::identity()
        };
        let local_com = frame_in_body * inertia.com;
        let mut tensor = inertia.inertia_com;
        for k in 0..3 {
            tensor[(k, k)] = tensor[(k, k)].max(MIN_INERTIA);
        }
        let props = lift::mass_properties_tensor(&local_com, inertia.mass.max(MIN_MASS), &tensor);
        let rapier_pose = poses[i] * frame_in_body.inverse();
        let handle =
            world.add_body(&body.name, RigidBodyBuilder::dynamic().pose(lift::to_pose(&rapier_pose)).additional_mass_properties(props));
        for shape in &body.shapes {
            match lift::shape_collider(&shape.geometry) {
                Some(builder) => {
                    let pose = frame_in_body * shape.pose;
                    let c = builder.position(lift::to_pose(&pose)).density(0.0).collision_groups(robot_groups()).build();
                    world.physics.colliders.insert_with_parent(c, handle, &mut world.physics.bodies);
                }
                None => robot.warnings.push(format!(
                    "body '{}': a {} shape is not supported in {}D; skipped",
                    body.name,
                    geometry_name(&shape.geometry),
                    lift::DIM
                )),
            }
        }
        for pad in &body.pads {
            let center = frame_in_body * pad.center;
            let rigid = world.rigid_pad_contact;
            let index = world.add_pad(&pad.name, handle, center, pad_law(pad), rigid)?;
            // Volumetric pads query the ground themselves and pair with nothing (`add_pad`);
            // rigid ones touch the ground through Rapier's narrow phase, not the robot.
            if rigid {
                world.physics.colliders[world.rigid_pads[index].collider].set_collision_groups(robot_groups());
            } else {
                robot.pads.push(index);
            }
        }
        robot.bodies.push(handle);
        robot.frames_in_body.push(frame_in_body);
    }

    // A root that is not free hangs from a fixed world anchor by its joint.
    let anchor = (!root_floating).then(|| world.add_body(&format!("{} world", model.name), RigidBodyBuilder::fixed()));
    for (i, body) in model.bodies.iter().enumerate() {
        let (parent, parent_frame) = match body.parent {
            Some(p) => (robot.bodies[p], robot.frames_in_body[p]),
            None => match anchor {
                Some(a) => (a, Isometry3::identity()),
                None => continue,
            },
        };
        let child = robot.bodies[i];
        let joint = &body.joint;
        let (locks, align) = match &joint.kind {
            JointKind::Fixed => (JointAxesMask::LOCKED_FIXED_AXES, UnitQuaternion::identity()),
            JointKind::Revolute { axis } => (JointAxesMask::LOCKED_REVOLUTE_AXES, lift::revolute_alignment(&x_onto(axis))),
            JointKind::Prismatic { axis } => (JointAxesMask::LOCKED_PRISMATIC_AXES, x_onto(axis)),
            other => match lift::multi_dof_locks(other) {
                Some(found) => found,
                None => {
                    return Err(SimError::Model(format!("joint '{}': {:?} joints are not supported in {}D", joint.name, other, lift::DIM)));
                }
            },
        };
        let frame1 = parent_frame * joint.origin * align;
        let frame2 = robot.frames_in_body[i] * align;
        let mut builder = GenericJointBuilder::new(locks)
            .local_frame1(lift::to_pose(&frame1))
            .local_frame2(lift::to_pose(&frame2))
            .contacts_enabled(false);
        // URDF position limits, in Rapier's coordinate (Rapier enforces them only when crossed).
        if let (Some((lo, hi)), JointKind::Revolute { axis } | JointKind::Prismatic { axis }) = (joint.limits, &joint.kind) {
            let (free, motion) = match joint.kind {
                JointKind::Revolute { .. } => (JointAxis::AngX, JointMotion::Revolute),
                _ => (JointAxis::LinX, JointMotion::Prismatic),
            };
            let sign = lift::coordinate_sign(&Unit::new_normalize((parent_frame * joint.origin).rotation * axis.into_inner()), motion);
            let (a, b) = (sign * lo, sign * hi);
            if a.is_finite() && b.is_finite() {
                builder = builder.limits(free, [a.min(b) as Real, a.max(b) as Real]);
            }
        }
        let generic = builder.build();
        let limited = generic.limit_axes;
        let handle = world
            .physics
            .multibody_joints
            .insert(parent, child, generic, true)
            .ok_or_else(|| SimError::Model(format!("joint '{}': Rapier refused it (a loop?)", joint.name)))?;
        for axis in [JointAxis::LinX, JointAxis::AngX] {
            if limited.contains(axis.into()) {
                world.limited_joints.push((handle, axis));
            }
        }
        let motion = match joint.kind {
            JointKind::Revolute { .. } => Some(JointMotion::Revolute),
            JointKind::Prismatic { .. } => Some(JointMotion::Prismatic),
            _ => None,
        };
        if let (Some(motion), JointKind::Revolute { axis } | JointKind::Prismatic { axis }) = (motion, &joint.kind) {
            let in_parent = parent_frame * joint.origin;
            if let Some(m) = &joint.mimic {
                robot.warnings.push(format!(
                    "joint '{}' mimics '{}': the coupling is not enforced in the simulation; drive it yourself",
                    joint.name, m.joint
                ));
            }
            world.joints.push(WorldJoint {
                name: joint.name.clone(),
                motion,
                parent,
                child,
                axis_in_parent: Unit::new_normalize(in_parent.rotation * axis.into_inner()),
                rest: in_parent * robot.frames_in_body[i].inverse(),
                effort: joint.effort,
                limits: joint.limits,
                stiffness: joint.stiffness,
                damping: joint.damping,
                friction: joint.friction,
            });
            robot.joints.push(world.joints.len() - 1);
            robot.tree[i].world_joint = Some(world.joints.len() - 1);
        }
    }

    // Mass properties now, not at the first step (pads and forces use the COM).
    for &h in &robot.bodies {
        let rb = &mut world.physics.bodies[h];
        rb.recompute_mass_properties_from_colliders(&world.physics.colliders);
    }
    // Rapier's coordinates start at zero: move them to the start pose.
    let links = &world.physics.multibody_joints;
    let coords: Vec<(usize, f64)> = robot
        .joints
        .iter()
        .filter_map(|&j| {
            let wj = &world.joints[j];
            let slot = dynamics.layout().joint(&wj.name)?;
            let link = links.rigid_body_link(wj.child)?;
            Some((link.id, lift::coordinate_sign(&wj.axis_in_parent, wj.motion) * q[slot.q_offset]))
        })
        .collect();
    if let Some(mb) = links
        .rigid_body_link(robot.bodies[0])
        .map(|link| link.multibody)
        .and_then(|id| world.physics.multibody_joints.get_multibody_mut(id))
    {
        mb.damping_mut().fill(0.0);
        let mut disp: Vec<Real> = vec![0.0; mb.ndofs()];
        for (id, value) in coords {
            if let Some(l) = mb.link(id) {
                disp[l.assembly_id()] = value as Real;
            }
        }
        // A free root's angle coordinate, which rapier2d does not take from the body pose.
        if root_floating && let Some((dof, angle)) = lift::free_root_angle(world.physics.bodies[robot.bodies[0]].position()) {
            disp[dof] = angle;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&world.physics.bodies, true);
        mb.update_rigid_bodies(&mut world.physics.bodies, true);
    }
    world.robots.push(robot);
    Ok(world.robots.len() - 1)
}

impl World {
    /// Moves a spawned robot to a new pose at runtime and stops it: named
    /// one-dof joints go to their coordinates (others keep theirs), a free root
    /// to `pose.base`, every velocity to zero.
    pub fn set_robot_pose(&mut self, robot: usize, pose: &StartPose) -> Result<(), SimError> {
        let r = self.robots.get(robot).ok_or_else(|| SimError::Model(format!("no robot {robot}")))?;
        let mut targets = Vec::new();
        for (name, value) in &pose.joints {
            let j = self.robot_joint(r, name)?;
            crate::sim::finite("joint coordinate", *value)?;
            if let Some((lo, hi)) = self.joints[j].limits
                && (*value < lo || *value > hi)
            {
                return Err(SimError::Model(format!("joint '{name}': {value} is outside its limits [{lo}, {hi}]")));
            }
            targets.push((j, *value));
        }
        let root = r.bodies[0];
        let root_floating = matches!(r.tree[0].kind, JointKind::Floating);
        let root_frame = r.frames_in_body[0];
        let links = &self.physics.multibody_joints;
        let Some(link) = links.rigid_body_link(root).copied() else { return Ok(()) };
        let moves: Vec<(usize, f64)> = targets
            .iter()
            .filter_map(|&(j, value)| {
                let wj = &self.joints[j];
                let (current, _) = self.joint_state(wj);
                let id = links.rigid_body_link(wj.child)?.id;
                Some((id, lift::coordinate_sign(&wj.axis_in_parent, wj.motion) * (value - current)))
            })
            .collect();
        let mut root_turn = None;
        if root_floating {
            let new_pose = lift::to_pose(&(pose.base * root_frame.inverse()));
            let old = lift::free_root_angle(self.physics.bodies[root].position());
            let new = lift::free_root_angle(&new_pose);
            if let (Some((dof, a0)), Some((_, a1))) = (old, new) {
                root_turn = Some((dof, a1 - a0));
            }
            self.physics.bodies[root].set_position(new_pose, true);
        }
        let mb = self.physics.multibody_joints.get_multibody_mut(link.multibody).expect("robot multibody");
        let mut disp: Vec<Real> = vec![0.0; mb.ndofs()];
        for (id, value) in moves {
            if let Some(l) = mb.link(id) {
                disp[l.assembly_id()] = value as Real;
            }
        }
        if let Some((dof, turn)) = root_turn {
            disp[dof] = turn;
        }
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.update_rigid_bodies(&mut self.physics.bodies, true);
        Ok(())
    }

    /// Index in `World::joints` of robot `r`'s joint named `name`.
    fn robot_joint(&self, r: &Robot, name: &str) -> Result<usize, SimError> {
        r.joints.iter().copied().find(|&j| self.joints[j].name == name).ok_or_else(|| SimError::UnknownJoint(name.to_string()))
    }

    /// Sets the rates of a spawned robot's named one-dof joints (rad/s or m/s); the
    /// others keep theirs. A start in motion, e.g. mid-stride at walking speed.
    pub fn set_robot_joint_rates(&mut self, robot: usize, rates: &[(String, f64)]) -> Result<(), SimError> {
        let r = self.robots.get(robot).ok_or_else(|| SimError::Model(format!("no robot {robot}")))?;
        let links = &self.physics.multibody_joints;
        let Some(root) = links.rigid_body_link(r.bodies[0]).copied() else {
            return Err(SimError::Model(format!("robot {robot} is not a multibody")));
        };
        let mut sets = Vec::new();
        for (name, rate) in rates {
            let j = self.robot_joint(r, name)?;
            crate::sim::finite("joint rate", *rate)?;
            let wj = &self.joints[j];
            let link =
                links.rigid_body_link(wj.child).ok_or_else(|| SimError::Model(format!("joint '{name}' is not a multibody joint")))?;
            sets.push((link.id, lift::coordinate_sign(&wj.axis_in_parent, wj.motion) * rate));
        }
        let mb = self.physics.multibody_joints.get_multibody_mut(root.multibody).expect("robot multibody");
        for (id, rate) in sets {
            if let Some(l) = mb.link(id) {
                let dof = l.assembly_id();
                mb.generalized_velocity_mut()[dof] = rate as Real;
            }
        }
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.update_rigid_bodies(&mut self.physics.bodies, true);
        Ok(())
    }

    /// World pose of body `body` of robot `robot`, in the model's body frame.
    pub fn robot_body_pose(&self, robot: usize, body: usize) -> Result<Isometry3<f64>, SimError> {
        let r = self.robots.get(robot).ok_or_else(|| SimError::NoBody(format!("robot {robot}")))?;
        let (h, f) =
            r.bodies.get(body).zip(r.frames_in_body.get(body)).ok_or_else(|| SimError::NoBody(format!("robot {robot} body {body}")))?;
        let rb = self.physics.bodies.get(*h).ok_or_else(|| SimError::NoBody(format!("{h:?}")))?;
        Ok(lift::pose(rb.position()) * f)
    }

    /// World velocity of a robot body's frame origin and its angular velocity.
    fn robot_body_twist(&self, robot: &Robot, body: usize) -> (Vector3<f64>, Vector3<f64>) {
        let h = robot.bodies[body];
        let (v, w) = self.body_velocity(h);
        let rb = &self.physics.bodies[h];
        let origin = (lift::pose(rb.position()) * robot.frames_in_body[body]).translation.vector;
        (v + w.cross(&(origin - lift::point(rb.center_of_mass()).coords)), w)
    }

    /// The whole state `(q, v)` of robot `robot` in its dynamics layout (see
    /// `crate::dynamics`): one-dof joints from `joint_state`; spherical, planar and
    /// floating joints (a free root included) from the relative pose and twist of
    /// the two model frames. In the plane, out-of-plane entries are zero.
    pub fn robot_state(&self, robot: usize) -> Result<(DVector<f64>, DVector<f64>), SimError> {
        let r = self.robots.get(robot).ok_or_else(|| SimError::NoBody(format!("robot {robot}")))?;
        let mut q = r.layout.neutral();
        let mut v = DVector::zeros(r.layout.nv);
        for (slot, tj) in r.layout.slots.iter().zip(&r.tree) {
            let (qo, vo) = (slot.q_offset, slot.v_offset);
            if let Some(j) = tj.world_joint {
                let (x, rate) = self.joint_state(&self.joints[j]);
                q[qo] = x;
                v[vo] = rate;
                continue;
            }
            if slot.kind == JointType::Fixed {
                continue;
            }
            // Joint frame (parent side) and the child frame, with their twists.
            let (parent_pose, (vp, wp)) = match tj.parent {
                Some(p) => (self.robot_body_pose(robot, p)?, self.robot_body_twist(r, p)),
                None => (Isometry3::identity(), (Vector3::zeros(), Vector3::zeros())),
            };
            let joint_frame = parent_pose * tj.origin;
            let child = self.robot_body_pose(robot, slot.body)?;
            let (vc, wc) = self.robot_body_twist(r, slot.body);
            let rel = joint_frame.inverse() * child;
            let to_joint = joint_frame.rotation.inverse();
            let lever = child.translation.vector - parent_pose.translation.vector;
            let v_rel = to_joint * (vc - (vp + wp.cross(&lever)));
            let w_rel = to_joint * (wc - wp);
            let t = rel.translation.vector;
            let quat = rel.rotation.coords; // (x, y, z, w)
            match &tj.kind {
                JointKind::Spherical => {
                    q.rows_mut(qo, 4).copy_from(&quat);
                    v.rows_mut(vo, 3).copy_from(&w_rel);
                }
                JointKind::Floating => {
                    q.rows_mut(qo, 3).copy_from(&t);
                    q.rows_mut(qo + 3, 4).copy_from(&quat);
                    v.rows_mut(vo, 3).copy_from(&v_rel);
                    v.rows_mut(vo + 3, 3).copy_from(&w_rel);
                }
                JointKind::Planar { normal } => {
                    let (t1, t2) = planar_axes(normal);
                    let s = rel.rotation.imag().dot(normal);
                    q[qo] = t.dot(&t1);
                    q[qo + 1] = t.dot(&t2);
                    q[qo + 2] = 2.0 * s.atan2(rel.rotation.w);
                    v[vo] = v_rel.dot(&t1);
                    v[vo + 1] = v_rel.dot(&t2);
                    v[vo + 2] = w_rel.dot(normal);
                }
                JointKind::Revolute { .. } | JointKind::Prismatic { .. } | JointKind::Fixed => {}
            }
        }
        Ok((q, v))
    }
}

fn geometry_name(g: &Geometry) -> &'static str {
    match g {
        Geometry::Box { .. } => "box",
        Geometry::Sphere { .. } => "sphere",
        Geometry::Cylinder { .. } => "cylinder",
        Geometry::Capsule { .. } => "capsule",
        Geometry::Mesh { .. } => "mesh",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal pendulum (revolute, ±0.3 rad) on a slider (prismatic along x,
    /// ±0.02 m): gravity swings the arm onto its limit and the reaction drives the slider
    /// onto its own.
    const SLIDER_PENDULUM: &str = r#"<?xml version="1.0"?>
<robot name="slider_pendulum">
  <link name="world"/>
  <link name="cart"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="slider" type="prismatic"><parent link="world"/><child link="cart"/><origin xyz="0 0 1"/><axis xyz="1 0 0"/>
    <limit lower="-0.02" upper="0.02" effort="100" velocity="10"/></joint>
  <joint name="pivot" type="revolute"><parent link="cart"/><child link="arm"/><axis xyz="0 -1 0"/>
    <limit lower="-0.3" upper="0.3" effort="100" velocity="10"/></joint>
</robot>"#;

    /// Limits armed only in the steps that start past them give the same numbers, bit for
    /// bit, as limits always armed (Rapier's own behaviour), through crossings of a
    /// revolute and a prismatic limit.
    #[test]
    fn arming_crossed_limits_only_changes_no_number() {
        let model = crate::model::load_str(SLIDER_PENDULUM, &crate::model::LoadOptions::default()).unwrap();
        let world = || {
            let mut w = World::new(1e-3).unwrap();
            spawn_model(&mut w, &model, &StartPose::default()).unwrap();
            w
        };
        let (mut armed, mut always) = (world(), world());
        assert_eq!(armed.limited_joints.len(), 2);
        always.limited_joints.clear();
        let (mut furthest, mut crossings) = ([0.0f64; 2], 0);
        for _ in 0..1500 {
            armed.step().unwrap();
            always.step().unwrap();
            for (j, name) in ["slider", "pivot"].into_iter().enumerate() {
                let (a, b) = (armed.joint_position_velocity(name).unwrap(), always.joint_position_velocity(name).unwrap());
                assert_eq!(a, b, "{name} at t = {} s", armed.time());
                furthest[j] = furthest[j].max(a.0.abs());
            }
            crossings += armed
                .limited_joints
                .iter()
                .filter(|&&(h, axis)| {
                    let (mb, id) = armed.physics.multibody_joints.get(h).unwrap();
                    mb.link(id).unwrap().joint.data.limit_axes.contains(axis.into())
                })
                .count();
        }
        // Both limits were reached, and armed in some steps only.
        assert!(furthest[0] > 0.019 && furthest[1] > 0.29, "furthest {furthest:?}");
        assert!(crossings > 0 && crossings < 2 * 1500, "{crossings} armed joint-steps");
    }
}
