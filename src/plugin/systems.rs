//! The plugin's systems: spawning characters, the clock, one engine step's four stages,
//! and interpolation. They only call the library's APIs (`stepping`, `control::walk`,
//! `sim`), so a plain loop over those computes the same steps.

use std::collections::BTreeMap;

use bevy::ecs::world::World as Ecs;
use bevy::prelude::*;
use nalgebra::{Isometry3, Vector2, Vector3};

use super::axes::{from_bevy, point_to_bevy, to_bevy, vec_from_bevy, vec_to_bevy};
use super::character::*;
use super::{GaitClock, GaitStep, GaitWorld, PadTelemetry};
use crate::dynamics::Dynamics;
use crate::model::StartPose;
use crate::sim::{dim2, dim3};
use crate::stepping::walk::{WalkPhase, Walker3d};
use crate::stepping::{Humanoid, Stepper, standing_joints};

/// A walking character's 3DFPE in its telemetry is computed every this many engine steps.
const FPE_EVERY: u64 = 10;

/// Builds every new [`Character`] in the engine, with its link entities.
pub(super) fn spawn_characters(
    mut commands: Commands,
    new: Query<(Entity, &Character, &Transform), Without<CharacterEngine>>,
    failed: Query<(), With<CharacterError>>,
    gait: Option<ResMut<GaitWorld>>,
    clock: Res<GaitClock>,
    mut stopped: MessageWriter<CharacterStopped>,
) {
    let Some(mut gait) = gait else { return };
    for (entity, c, placement) in &new {
        if failed.contains(entity) {
            continue;
        }
        let pose = from_bevy(placement);
        let step = clock.step.as_secs_f64();
        let built = match &c.controller {
            // The walker's own world steps once per engine step: at the clock's rate.
            Controller::PlanarWalk(o) if (o.dt - step).abs() > 1e-9 => {
                Err(format!("the walker's dt {} s is not the plugin's step {step} s (GaitPlugin::rate_hz)", o.dt))
            }
            _ => build(&mut gait.world, c, &pose),
        };
        match built {
            Ok((engine, bodies)) => {
                let root = bodies.first().map(|b| b.2).unwrap_or(pose);
                commands.entity(entity).insert((
                    to_bevy(&root),
                    CharacterTelemetry::default(),
                    JointDrives::default(),
                    Pending::default(),
                    Produced::Nothing,
                ));
                for (i, (name, shapes, p)) in bodies.into_iter().enumerate() {
                    let link = commands
                        .spawn((
                            CharacterLink { character: entity, body: i, name },
                            LinkShapes(shapes),
                            LinkPoses { previous: p, current: p },
                            to_bevy(&(root.inverse() * p)),
                        ))
                        .id();
                    commands.entity(entity).add_child(link);
                }
                commands.entity(entity).insert(engine);
            }
            Err(message) => {
                tracing::error!("gaitlab: character {entity} ({}) not spawned: {message}", c.model.source);
                commands.entity(entity).insert(CharacterError { message: message.clone() });
                stopped.write(CharacterStopped { character: entity, message });
            }
        }
    }
}

/// The joints whose child body belongs to robot `robot` of a world, by name.
macro_rules! robot_joints {
    ($world:expr, $robot:expr) => {{
        let bodies = &$world.robots[$robot].bodies;
        $world
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| bodies.contains(&j.child))
            .map(|(i, j)| (j.name.clone(), i))
            .collect::<BTreeMap<_, _>>()
    }};
}

/// A body of a new character: its name, shapes and pose (engine frame, world).
type Seed = (String, Vec<crate::model::Shape>, Isometry3<f64>);

/// The bodies of `model` in robot `robot` of a world, placed by `placement`.
fn seeds<W: BodyPoses>(model: &crate::model::Model, world: &W, robot: usize, placement: &Isometry3<f64>) -> Result<Vec<Seed>, String> {
    // What a renderer draws: the URDF's visual geometry, else its collision geometry.
    let look = |b: &crate::model::Body| if b.visuals.is_empty() { b.shapes.clone() } else { b.visuals.clone() };
    model.bodies.iter().enumerate().map(|(i, b)| Ok((b.name.clone(), look(b), placement * world.pose(robot, i)?))).collect()
}

/// A world's body poses, planar or spatial.
trait BodyPoses {
    fn pose(&self, robot: usize, body: usize) -> Result<Isometry3<f64>, String>;
}

impl BodyPoses for dim3::World {
    fn pose(&self, robot: usize, body: usize) -> Result<Isometry3<f64>, String> {
        self.robot_body_pose(robot, body).map_err(|e| e.to_string())
    }
}

impl BodyPoses for dim2::World {
    fn pose(&self, robot: usize, body: usize) -> Result<Isometry3<f64>, String> {
        self.robot_body_pose(robot, body).map_err(|e| e.to_string())
    }
}

/// A character in the engine, and its bodies.
fn build(world: &mut dim3::World, c: &Character, placement: &Isometry3<f64>) -> Result<(CharacterEngine, Vec<Seed>), String> {
    let here = Isometry3::identity();
    match &c.controller {
        Controller::Limp => {
            let dynamics = Dynamics::new(&c.model).map_err(|e| e.to_string())?;
            let start = StartPose { base: *placement, ..StartPose::default() };
            let robot = dim3::spawn_model(world, &c.model, &start).map_err(|e| e.to_string())?;
            let joints = robot_joints!(world, robot);
            let bodies = world.robots[robot].bodies.clone();
            let pads = world.pads.iter().enumerate().filter(|(_, p)| bodies.contains(&p.body)).map(|(i, _)| i).collect();
            let p = seeds(&c.model, world, robot, &here)?;
            Ok((CharacterEngine::Limp { robot, dynamics: Box::new(dynamics), joints, pads }, p))
        }
        Controller::Stand | Controller::PushRecovery { .. } => {
            let at = placement.translation.vector;
            let h = Humanoid::spawn_at(world, &c.model, standing_joints(), Vector2::new(at.x, at.y)).map_err(|e| e.to_string())?;
            let (q, _) = h.state(world).map_err(|e| e.to_string())?;
            let mut stepper = Stepper::new(&h, &q).map_err(|e| e.to_string())?;
            let steps_per_push = match c.controller {
                Controller::PushRecovery { steps_per_push } => steps_per_push,
                _ => 0,
            };
            if steps_per_push == 0 {
                stepper.params.max_steps = 0;
            }
            let joints = robot_joints!(world, h.robot);
            let p = seeds(&c.model, world, h.robot, &here)?;
            Ok((CharacterEngine::Humanoid { humanoid: Box::new(h), stepper: Box::new(stepper), steps_per_push, joints }, p))
        }
        Controller::Walk => {
            let at = placement.translation.vector;
            let h = Humanoid::spawn_at(world, &c.model, standing_joints(), Vector2::new(at.x, at.y)).map_err(|e| e.to_string())?;
            let (q, _) = h.state(world).map_err(|e| e.to_string())?;
            let walker = Walker3d::new(&h, &q).map_err(|e| e.to_string())?;
            let joints = robot_joints!(world, h.robot);
            let p = seeds(&c.model, world, h.robot, &here)?;
            let command = crate::stepping::walk::WalkCommand::default();
            Ok((CharacterEngine::Walking { humanoid: Box::new(h), walker: Box::new(walker), command, joints }, p))
        }
        Controller::PlanarWalk(o) => {
            let (walker, plane) = crate::control::walk::Walker::new(o).map_err(|e| e.to_string())?;
            let dynamics = Dynamics::new(walker.model()).map_err(|e| e.to_string())?;
            let joints = robot_joints!(plane, 0);
            let p = seeds(walker.model(), &plane, 0, placement)?;
            Ok((
                CharacterEngine::Planar {
                    world: Box::new(plane),
                    walker: Box::new(walker),
                    dynamics: Box::new(dynamics),
                    placement: *placement,
                    joints,
                },
                p,
            ))
        }
    }
}

/// The clock: as many engine steps as the frame's virtual time holds.
pub(super) fn run_engine(ecs: &mut Ecs) {
    let delta = ecs.resource::<Time<Virtual>>().delta();
    let n = ecs.resource_mut::<GaitClock>().advance(delta);
    for _ in 0..n {
        ecs.run_schedule(GaitStep);
    }
}

/// A character's pushes for this step, taken before its control.
#[derive(Component, Default)]
pub(super) struct Pending {
    push: Option<Vector3<f64>>,
    /// Steps already sent in a `StepTelemetry`.
    reported: usize,
}

pub(super) fn take_commands(
    mut commands: Commands,
    mut pushes: MessageReader<Push>,
    mut walks: MessageReader<WalkCommand>,
    mut engines: Query<(&mut CharacterEngine, &mut Pending), Without<CharacterError>>,
) {
    for p in pushes.read() {
        match engines.get_mut(p.character) {
            Ok((_, mut pending)) => *pending.push.get_or_insert_with(Vector3::zeros) += vec_from_bevy(p.impulse),
            Err(_) => tracing::warn!("gaitlab: push for {} ignored: not a running character", p.character),
        }
    }
    for w in walks.read() {
        let refused = match engines.get_mut(w.character) {
            Ok((mut engine, _)) => match &mut *engine {
                CharacterEngine::Planar { walker, .. } => walker.change_gait(w.gait, w.steps).err().map(|e| e.to_string()),
                CharacterEngine::Walking { .. } => {
                    Some("a walking humanoid walks on its WalkVelocity component, not on WalkCommand messages".into())
                }
                _ => Some("walk commands go to planar walkers; this character does not walk".into()),
            },
            Err(_) => Some("not a running character".into()),
        };
        if let Some(message) = refused {
            tracing::warn!("gaitlab: walk command for {} refused: {message}", w.character);
            if let Ok(mut e) = commands.get_entity(w.character) {
                e.insert(CommandRefused { message });
            }
        } else if let Ok(mut e) = commands.get_entity(w.character) {
            e.remove::<CommandRefused>();
        }
    }
}

/// What one character's control produced this step, for `WriteBack`.
#[derive(Component)]
#[allow(clippy::large_enum_variant)]
pub(super) enum Produced {
    Humanoid { telemetry: Box<crate::stepping::BalanceTelemetry>, push: Option<Vector3<f64>>, torque_ratio: f64, applied_ratio: f64 },
    Walker(Box<crate::control::walk::WalkSample>),
    Walking,
    Nothing,
}

/// What `control_characters` reads and writes of each character.
type Controlled = (Entity, &'static mut CharacterEngine, &'static mut Pending, &'static mut Produced, Option<&'static WalkVelocity>);

/// Each character's controller, on the state at the start of the step.
pub(super) fn control_characters(
    mut commands: Commands,
    gait: Option<ResMut<GaitWorld>>,
    mut characters: Query<Controlled, Without<CharacterError>>,
    mut stopped: MessageWriter<CharacterStopped>,
) {
    let Some(mut gait) = gait else { return };
    if gait.error.is_some() {
        return;
    }
    for (entity, mut engine, mut pending, mut produced, velocity) in &mut characters {
        let push = pending.push.take();
        let out: Result<Produced, String> = match &mut *engine {
            CharacterEngine::Limp { robot, .. } => match push {
                Some(impulse) => push_body(&mut gait.world, *robot, &impulse).map(|_| Produced::Nothing),
                None => Ok(Produced::Nothing),
            },
            CharacterEngine::Humanoid { humanoid, stepper, steps_per_push, .. } => {
                let world = &mut gait.world;
                let pushed = match &push {
                    Some(impulse) => {
                        stepper.params.max_steps = stepper.steps.len().saturating_add(*steps_per_push);
                        humanoid.apply_impulse(world, impulse)
                    }
                    None => Ok(()),
                };
                pushed.and_then(|()| stepper.control(world, humanoid)).map_err(|e| e.to_string()).map(
                    |(telemetry, torque_ratio, applied_ratio)| Produced::Humanoid {
                        telemetry: Box::new(telemetry),
                        push,
                        torque_ratio,
                        applied_ratio,
                    },
                )
            }
            CharacterEngine::Walking { humanoid, walker, command, .. } => {
                let world = &mut gait.world;
                let wanted = velocity.map(|v| v.0).unwrap_or_default();
                if wanted != *command {
                    match walker.command(wanted) {
                        Ok(()) => {
                            *command = wanted;
                            commands.entity(entity).remove::<CommandRefused>();
                        }
                        Err(e) => {
                            // Refused once per change: the walker goes on as before.
                            *command = wanted;
                            tracing::warn!("gaitlab: walk velocity for {entity} refused: {e}");
                            commands.entity(entity).insert(CommandRefused { message: e.to_string() });
                        }
                    }
                }
                let pushed = match &push {
                    Some(impulse) => humanoid.apply_impulse(world, impulse),
                    None => Ok(()),
                };
                pushed
                    .and_then(|()| walker.control(world, humanoid))
                    .map_err(|e| e.to_string())
                    .and_then(|_| if walker.fallen() { Err("the walking humanoid fell".to_string()) } else { Ok(Produced::Walking) })
            }
            CharacterEngine::Planar { world, walker, placement, .. } => {
                // A push acts along the walker's plane: its component on the plane's x
                // axis (the walking direction), over one step as on the other characters.
                let pushed = match push {
                    Some(impulse) => walker.push(placement.inverse_transform_vector(&impulse).x, walker.options.dt),
                    None => Ok(()),
                };
                pushed
                    .and_then(|()| walker.control(world))
                    .map_err(|e| e.to_string())
                    .map(|s| s.map_or(Produced::Nothing, |s| Produced::Walker(Box::new(s))))
            }
        };
        match out {
            Ok(p) => *produced = p,
            Err(message) => {
                *produced = Produced::Nothing;
                stop(&mut commands, &mut stopped, entity, message);
            }
        }
    }
}

fn stop(commands: &mut Commands, stopped: &mut MessageWriter<CharacterStopped>, entity: Entity, message: String) {
    tracing::error!("gaitlab: character {entity} stopped: {message}");
    commands.entity(entity).insert(CharacterError { message: message.clone() });
    stopped.write(CharacterStopped { character: entity, message });
}

/// An impulse at a robot's root body, as a force held over the coming step.
fn push_body(world: &mut dim3::World, robot: usize, impulse: &Vector3<f64>) -> Result<(), String> {
    if !impulse.iter().all(|x| x.is_finite()) {
        return Err(format!("push impulse {:?} N s is not finite", impulse.as_slice()));
    }
    let f = crate::stepping::push::push_force(impulse, world.dt());
    let handle = world.robots[robot].bodies[0];
    let rb = world.physics.bodies.get_mut(handle).ok_or("the root body is missing from the world")?;
    rb.add_force(dim3::lift::to_vector(&f), true);
    Ok(())
}

/// One joint drive on a world, planar or spatial (the same calls on either).
macro_rules! drive {
    ($world:expr, $index:expr, $drive:expr) => {
        match *$drive {
            JointDrive::Torque(tau) => $world.apply_joint_torque_at($index, tau).map(|_| ()),
            JointDrive::Target { position, velocity, stiffness, damping } => {
                $world.drive_joint($index, position, velocity, stiffness, damping, f64::MAX)
            }
        }
    };
}

/// Every character's [`JointDrives`], after its controller.
pub(super) fn apply_joint_drives(
    mut commands: Commands,
    gait: Option<ResMut<GaitWorld>>,
    mut characters: Query<(Entity, &mut CharacterEngine, &JointDrives), Without<CharacterError>>,
    mut stopped: MessageWriter<CharacterStopped>,
) {
    let Some(mut gait) = gait else { return };
    for (entity, mut engine, drives) in &mut characters {
        for (name, drive) in &drives.0 {
            let Some(index) = engine.joint(name) else {
                stop(&mut commands, &mut stopped, entity, format!("JointDrives: no joint '{name}' on this character"));
                break;
            };
            let done = match &mut *engine {
                CharacterEngine::Planar { world, .. } => drive!(world, index, drive),
                _ => drive!(gait.world, index, drive),
            };
            if let Err(e) = done {
                stop(&mut commands, &mut stopped, entity, format!("JointDrives '{name}': {e}"));
                break;
            }
        }
    }
}

/// The shared world's step; each planar walker's own world's.
pub(super) fn step_worlds(
    mut commands: Commands,
    gait: Option<ResMut<GaitWorld>>,
    mut planar: Query<(Entity, &mut CharacterEngine, &Produced), Without<CharacterError>>,
    mut stopped: MessageWriter<CharacterStopped>,
    mut pads: MessageWriter<PadTelemetry>,
) {
    if let Some(mut gait) = gait
        && gait.error.is_none()
    {
        match gait.world.step() {
            Ok(()) => {
                let w = &gait.world;
                pads.write(PadTelemetry {
                    time: w.time(),
                    names: w.pads.iter().map(|p| p.name.clone()).collect(),
                    pads: w.pad_forces().to_vec(),
                });
            }
            Err(e) => {
                tracing::error!("gaitlab: the engine world stopped: {e}");
                gait.error = Some(e);
            }
        }
    }
    for (entity, mut engine, produced) in &mut planar {
        if let CharacterEngine::Planar { world, walker, .. } = &mut *engine
            && matches!(produced, Produced::Walker(_))
        {
            match world.advance() {
                Ok(()) => walker.advanced(),
                Err(e) => stop(&mut commands, &mut stopped, entity, e.to_string()),
            }
        }
    }
}

/// Poses, telemetry components and messages after the step.
#[allow(clippy::type_complexity)]
pub(super) fn write_back(
    gait: Option<Res<GaitWorld>>,
    mut characters: Query<(Entity, &CharacterEngine, &Produced, &mut Pending, &mut CharacterTelemetry, &Children), Without<CharacterError>>,
    mut links: Query<(&CharacterLink, &mut LinkPoses)>,
    mut steps: MessageWriter<StepTelemetry>,
    mut walks: MessageWriter<WalkTelemetry>,
    mut walks3d: MessageWriter<Walk3dTelemetry>,
) {
    let Some(gait) = gait else { return };
    for (entity, engine, produced, mut pending, mut tel, children) in &mut characters {
        // Poses first.
        let pose = |body: usize| -> Option<Isometry3<f64>> {
            match engine {
                CharacterEngine::Limp { robot, .. } => gait.world.robot_body_pose(*robot, body).ok(),
                CharacterEngine::Humanoid { humanoid, .. } | CharacterEngine::Walking { humanoid, .. } => {
                    gait.world.robot_body_pose(humanoid.robot, body).ok()
                }
                CharacterEngine::Planar { world, placement, .. } => world.robot_body_pose(0, body).ok().map(|p| placement * p),
            }
        };
        for child in children.iter() {
            if let Ok((link, mut poses)) = links.get_mut(child)
                && let Some(p) = pose(link.body)
            {
                poses.previous = poses.current;
                poses.current = p;
            }
        }
        match engine {
            CharacterEngine::Limp { robot, dynamics, pads, .. } => {
                let w = &gait.world;
                let forces = w.pad_forces();
                tel.time = w.time();
                tel.phase = "limp".into();
                tel.pads =
                    pads.iter().filter_map(|&i| forces.get(i).map(|f| pad_reading(&w.pads[i].name, f, &Isometry3::identity()))).collect();
                if let Ok((q, v)) = w.robot_state(*robot)
                    && let Ok(b) = dynamics.whole_body(&q, &v)
                {
                    tel.com = point_to_bevy(&b.com);
                    tel.com_velocity = vec_to_bevy(&b.com_velocity);
                }
            }
            CharacterEngine::Humanoid { humanoid, stepper, .. } => {
                tel.time = gait.world.time();
                tel.pads = humanoid_pads(&gait.world, humanoid);
                tel.phase = match stepper.swinging().map(|f| humanoid.feet[f].side) {
                    Some(side) => format!("swing {side:?}").to_lowercase(),
                    None => "standing".into(),
                };
                if let Produced::Humanoid { telemetry, push, torque_ratio, applied_ratio } = produced {
                    tel.com = vec_to_bevy(&telemetry.com);
                    tel.com_velocity = vec_to_bevy(&telemetry.com_velocity);
                    tel.fpe = telemetry.fpe.map(|p| vec_to_bevy(&p));
                    tel.capture_point = Some(vec_to_bevy(&telemetry.capture_point));
                    tel.support_polygon = telemetry.support.iter().map(vec_to_bevy).collect();
                    let from = pending.reported.min(stepper.steps.len());
                    pending.reported = stepper.steps.len();
                    steps.write(StepTelemetry {
                        character: entity,
                        telemetry: (**telemetry).clone(),
                        push: *push,
                        new_steps: stepper.steps[from..].to_vec(),
                        swinging: stepper.swinging().map(|f| humanoid.feet[f].side),
                        torque_ratio: *torque_ratio,
                        applied_ratio: *applied_ratio,
                    });
                }
            }
            CharacterEngine::Walking { humanoid, walker, .. } => {
                tel.time = gait.world.time();
                tel.pads = humanoid_pads(&gait.world, humanoid);
                let phase = walker.phase();
                tel.phase = match phase {
                    WalkPhase::Swing { foot, .. } => format!("swing {:?}", humanoid.feet[foot].side).to_lowercase(),
                    other => format!("{other:?}").split_whitespace().next().unwrap_or("").to_lowercase(),
                };
                let t = walker.telemetry;
                let ground = |p: [f64; 2]| vec_to_bevy(&Vector3::new(p[0], p[1], 0.0));
                tel.com = vec_to_bevy(&Vector3::from(t.com));
                tel.com_velocity = vec_to_bevy(&Vector3::from(t.com_velocity));
                tel.capture_point = Some(ground(t.capture_point));
                // The 3DFPE costs a tenth of a walking step (10 µs of 98): refreshed every
                // FPE_EVERY engine steps, a frame's worth at 100 Hz.
                if gait.world.steps().is_multiple_of(FPE_EVERY) {
                    tel.fpe = crate::stepping::telemetry::fpe_now(&gait.world, humanoid).map(|f| ground([f.x, f.y]));
                }
                if matches!(produced, Produced::Walking) {
                    let from = pending.reported.min(walker.footsteps.len());
                    pending.reported = walker.footsteps.len();
                    walks3d.write(Walk3dTelemetry {
                        character: entity,
                        phase,
                        telemetry: t,
                        heading: walker.heading(),
                        new_footsteps: walker.footsteps[from..].to_vec(),
                    });
                }
            }
            CharacterEngine::Planar { world, dynamics, placement, .. } => {
                let forces = world.pad_forces();
                tel.time = world.time();
                tel.pads = world.pads.iter().zip(forces).map(|(p, f)| pad_reading(&p.name, f, placement)).collect();
                if let Ok((q, v)) = world.robot_state(0)
                    && let Ok(b) = dynamics.whole_body(&q, &v)
                {
                    tel.com = point_to_bevy(&(placement * b.com));
                    tel.com_velocity = vec_to_bevy(&(placement.rotation * b.com_velocity));
                }
                if let Produced::Walker(sample) = produced {
                    tel.phase = format!("{:?}", sample.phase);
                    walks.write(WalkTelemetry { character: entity, sample: (**sample).clone() });
                }
            }
        }
        tel.ground_force = tel.pads.iter().map(|p| p.force).sum();
    }
}

/// The readings of a humanoid's foot pads after the world's last step.
fn humanoid_pads(w: &dim3::World, humanoid: &Humanoid) -> Vec<PadReading> {
    let forces = w.pad_forces();
    humanoid
        .feet
        .iter()
        .flat_map(|f| &f.pads)
        .filter_map(|p| forces.get(p.world_pad).map(|f| pad_reading(&w.pads[p.world_pad].name, f, &Isometry3::identity())))
        .collect()
}

/// Rendered transforms between the last two engine steps: the character follows its root
/// body, each link sits relative to it.
#[allow(clippy::type_complexity)]
pub(super) fn interpolate(
    clock: Res<GaitClock>,
    mut characters: Query<(&mut Transform, &Children), (With<CharacterEngine>, Without<CharacterLink>)>,
    mut links: Query<(&CharacterLink, &LinkPoses, &mut Transform), Without<CharacterEngine>>,
) {
    let alpha = clock.overstep() as f64;
    let blend = |p: &LinkPoses| -> Isometry3<f64> {
        let t = p.previous.translation.vector.lerp(&p.current.translation.vector, alpha);
        let r = p.previous.rotation.slerp(&p.current.rotation, alpha);
        Isometry3::from_parts(t.into(), r)
    };
    for (mut root_transform, children) in &mut characters {
        let Some(root) = children.iter().find_map(|c| links.get(c).ok().filter(|(l, _, _)| l.body == 0).map(|(_, p, _)| blend(p))) else {
            continue;
        };
        *root_transform = to_bevy(&root);
        let inverse = root.inverse();
        for child in children.iter() {
            if let Ok((_, poses, mut t)) = links.get_mut(child) {
                *t = to_bevy(&(inverse * blend(poses)));
            }
        }
    }
}
