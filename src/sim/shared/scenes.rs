// Scenes shared by `dim2` and `dim3` (see `world.rs`): the experiments build on them.

use nalgebra::{Isometry3, Point3, Vector3};

use super::lift;
use super::rapier::prelude::*;
use super::world::{JointMotion, World, WorldJoint};
use crate::contact::ContactLaw;
use crate::model::foot::TwoSegmentFoot;
use crate::sim::{GroundKind, SimError, positive};

/// One pad sphere (`law`) carrying `mass` on `ground`, its lowest point `height` above it:
/// a body named "pad body" with one pad named "pad" (rigid: left to Rapier's contact).
pub fn drop_scene(ground: GroundKind, mass: f64, height: f64, law: ContactLaw, rigid: bool) -> Result<World, SimError> {
    positive("mass", mass)?;
    let radius = positive("radius", law.radius())?;
    crate::sim::finite("height", height)?;
    let mut world = World::new(crate::sim::DEFAULT_DT)?;
    world.add_ground(ground);
    let inertia = 0.4 * mass * radius * radius;
    let start = Point3::new(0.0, 0.0, radius + height);
    let body = world.add_dynamic_body("pad body", start, mass, Vector3::repeat(inertia))?;
    world.add_pad("pad", body, Point3::origin(), law, rigid)?;
    Ok(world)
}

/// The two-segment foot of Fig. 4.2d as a two-link multibody: hind foot (root,
/// free) and forefoot on the tarsal revolute joint with its spring–damper.
/// Every body frame sits at the body's centre of mass, which sidesteps Rapier's
/// floating-base drift for roots whose COM is off their origin.
pub struct FootHandles {
    pub hind: RigidBodyHandle,
    pub fore: RigidBodyHandle,
}

/// Adds the foot with its tarsal joint at `tarsal` (world, lifted 3D).
pub fn add_two_segment_foot(
    world: &mut World,
    foot: &TwoSegmentFoot,
    tarsal: Point3<f64>,
    rigid_contact: bool,
) -> Result<FootHandles, SimError> {
    foot.validated()?;
    let j = |v: f64| Vector3::repeat(v);
    let hind_com = tarsal + foot.hind_com.coords;
    let fore_com = tarsal + foot.fore_com.coords;
    let hind = world.add_dynamic_body("hind foot", hind_com, foot.hind_mass, j(foot.hind_inertia))?;
    let fore = world.add_dynamic_body("forefoot", fore_com, foot.fore_mass, j(foot.fore_inertia))?;
    let axis = Vector3::y();
    let joint = lift::revolute(&axis, &Point3::from(-foot.hind_com.coords), &Point3::from(-foot.fore_com.coords));
    world.physics.multibody_joints.insert(hind, fore, joint, true);
    if let Some(link) = world.physics.multibody_joints.rigid_body_link(hind).copied()
        && let Some(mb) = world.physics.multibody_joints.get_multibody_mut(link.multibody)
    {
        mb.damping_mut().fill(0.0);
    }
    world.joints.push(WorldJoint {
        name: "tarsal".into(),
        motion: JointMotion::Revolute,
        parent: hind,
        child: fore,
        axis_in_parent: Vector3::y_axis(),
        rest: Isometry3::translation(foot.fore_com.x - foot.hind_com.x, 0.0, foot.fore_com.z - foot.hind_com.z),
        effort: Some(0.0),
        limits: None,
        stiffness: foot.tarsal_stiffness,
        damping: foot.tarsal_damping,
        friction: 0.0,
    });
    let heel = Point3::from(foot.heel - foot.hind_com.coords);
    let ball = Point3::from(foot.metatarsal - foot.fore_com.coords);
    world.add_pad("heel", hind, heel, ContactLaw::Volumetric(foot.heel_pad), rigid_contact)?;
    world.add_pad("forefoot", fore, ball, ContactLaw::Volumetric(foot.forefoot_pad), rigid_contact)?;
    Ok(FootHandles { hind, fore })
}

/// The foot-drop scene: a two-segment foot on flat ground, its heel pad
/// `height` above it.
pub fn foot_drop_scene(height: f64, rigid_contact: bool) -> Result<(World, FootHandles), SimError> {
    let foot = TwoSegmentFoot::table_b1();
    let mut world = World::new(crate::sim::DEFAULT_DT)?;
    world.add_ground(crate::sim::GroundKind::HalfSpace);
    let tarsal = Point3::new(0.0, 0.0, height + foot.heel_pad.radius - foot.heel.z);
    let handles = add_two_segment_foot(&mut world, &foot, tarsal, rigid_contact)?;
    Ok((world, handles))
}
