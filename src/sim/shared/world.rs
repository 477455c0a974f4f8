// Engine glue shared by `dim2` and `dim3`: compiled once in each, against the
// engine (`super::rapier`) and vector adapter (`super::lift`) of that dimension.

use nalgebra::{Point3, Unit, Vector3};

use super::lift;
use super::parry::query;
use super::rapier::prelude::*;
use crate::contact::{self, ContactLaw, ContactPoint, PadForce};
use crate::sim::{BodyState, DrawShape, GroundKind, SimError, SimWorld, Snapshot, finite, positive};

/// `user_data` tag of pad colliders; the low bits hold the pad index.
const PAD_TAG: u128 = 1 << 64;

/// Switches off Rapier's rigid response for every pair that involves a pad:
/// the pad's force comes from its contact law alone.
#[derive(Clone, Copy, Debug, Default)]
pub struct PadContactHooks;

impl PhysicsHooks for PadContactHooks {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        let is_pad = |h: ColliderHandle| ctx.colliders.get(h).is_some_and(|c| c.user_data & PAD_TAG != 0);
        if is_pad(ctx.collider1) || is_pad(ctx.collider2) {
            // A guard: volumetric pads pair with nothing (`add_pad`), but a pad given
            // collision groups again must still get no rigid response.
            Some(SolverFlags::empty())
        } else {
            Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
        }
    }
}

/// A pad: a sphere collider on a body, with the law that gives its force.
#[derive(Clone, Debug)]
pub struct Pad {
    pub name: String,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    pub law: ContactLaw,
}

/// What a one-dof joint lets move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointMotion {
    Revolute,
    Prismatic,
}

/// A one-dof joint between two bodies of this world, read and actuated
/// through the bodies it joins (Rapier keeps its own coordinates private):
/// its coordinate is the child's rotation (or displacement) relative to the
/// parent about (along) the axis, zero at the model's zero pose. Passive
/// elements act in parallel: a linear spring–damper (the flexible midfoot of
/// Table B.1, URDF `<dynamics damping>`) and Coulomb friction.
#[derive(Clone, Debug)]
pub struct WorldJoint {
    pub name: String,
    pub motion: JointMotion,
    pub parent: RigidBodyHandle,
    pub child: RigidBodyHandle,
    /// Joint axis in the parent body's frame (lifted 3D).
    pub axis_in_parent: Unit<Vector3<f64>>,
    /// Child frame relative to the parent frame at zero coordinate.
    pub rest: nalgebra::Isometry3<f64>,
    /// Effort limit (N m or N); torques saturate here.
    pub effort: Option<f64>,
    pub limits: Option<(f64, f64)>,
    pub stiffness: f64,
    pub damping: f64,
    pub friction: f64,
}

/// Slip rate (rad/s or m/s) over which joint Coulomb friction is smoothed.
const JOINT_FRICTION_RATE: f64 = 1.0e-2;

/// The engine world: Rapier's pipeline plus pads, ground and telemetry.
pub struct World {
    pub physics: PhysicsWorld,
    pub pads: Vec<Pad>,
    /// Pads left to Rapier's own rigid contact (no hook, no force law); their forces are
    /// read back from the solver's impulses, after the hooked pads' in `pad_forces`.
    pub rigid_pads: Vec<Pad>,
    /// Spawn models' pads as rigid-contact pads (the Rapier baseline).
    pub rigid_pad_contact: bool,
    pub ground: Vec<ColliderHandle>,
    /// Every named one-dof joint (robots' joints and scene springs).
    pub joints: Vec<WorldJoint>,
    /// Models spawned by `spawn_model`.
    pub robots: Vec<super::multibody::Robot>,
    names: Vec<(RigidBodyHandle, String)>,
    pad_forces: Vec<PadForce>,
    /// Each pad's stick state (parallel to `pads`), when `stiction` is on.
    pad_stick: Vec<contact::StickState>,
    /// Sticking as an elastic anchor (see `contact::stiction`); `None` leaves Eq. 3.2's
    /// velocity-regularised friction alone, which chatters on light bodies at 1 ms.
    pub stiction: Option<contact::Stiction>,
    time: f64,
    steps: u64,
    /// Stop when any body's speed exceeds this (m/s or rad/s): a blown-up run.
    pub speed_limit: f64,
    /// Multibody joints with position limits, and the axis limited.
    pub(crate) limited_joints: Vec<(MultibodyJointHandle, JointAxis)>,
}

impl World {
    /// An empty world stepping at `dt` seconds with gravity `GRAVITY` down.
    pub fn new(dt: f64) -> Result<World, SimError> {
        let mut physics = PhysicsWorld::new();
        physics.gravity = lift::UP * -(crate::sim::GRAVITY as f32);
        physics.integration_parameters.dt = positive("time step", dt)? as Real;
        // Pad forces are evaluated once per step and held over Rapier's substeps.
        // With several substeps a held force advances positions by only part of
        // its impulse (10/16 of it with four), which makes every stiff pad an
        // energy source (the step map's determinant is 1 + 0.375 (ω dt)²).
        // One substep is the symplectic Euler step, whose map preserves area.
        physics.integration_parameters.num_solver_iterations = 1;
        Ok(World {
            physics,
            pads: Vec::new(),
            rigid_pads: Vec::new(),
            rigid_pad_contact: false,
            ground: Vec::new(),
            joints: Vec::new(),
            robots: Vec::new(),
            names: Vec::new(),
            pad_forces: Vec::new(),
            pad_stick: Vec::new(),
            stiction: Some(contact::Stiction::default()),
            time: 0.0,
            steps: 0,
            speed_limit: 100.0,
            limited_joints: Vec::new(),
        })
    }

    pub fn add_ground(&mut self, kind: GroundKind) -> ColliderHandle {
        let c = self.physics.colliders.insert(lift::ground(kind).friction(0.6).build());
        self.ground.push(c);
        c
    }

    /// Adds a named rigid body; names appear in telemetry and blow-up reports.
    pub fn add_body(&mut self, name: &str, body: RigidBodyBuilder) -> RigidBodyHandle {
        let h = self.physics.bodies.insert(body.can_sleep(false).build());
        self.names.push((h, name.to_string()));
        h
    }

    pub fn body_name(&self, h: RigidBodyHandle) -> &str {
        self.names.iter().find(|(b, _)| *b == h).map(|(_, n)| n.as_str()).unwrap_or("?")
    }

    /// Attaches a pad sphere centred at `center` (body frame, lifted 3D) and returns its
    /// index in `pads`. With `rigid_contact`, the sphere is an ordinary Rapier collider
    /// instead, indexed in `rigid_pads`: the rigid-contact baseline, with no hook and no
    /// force law.
    pub fn add_pad(
        &mut self,
        name: &str,
        body: RigidBodyHandle,
        center: Point3<f64>,
        law: ContactLaw,
        rigid_contact: bool,
    ) -> Result<usize, SimError> {
        match law {
            ContactLaw::Volumetric(p) => {
                p.validated()?;
            }
            ContactLaw::HuntCrossley { radius, law } => {
                positive("pad radius", radius)?;
                law.validated()?;
            }
        }
        if !self.physics.bodies.contains(body) {
            return Err(SimError::NoBody(format!("{body:?}")));
        }
        let index = if rigid_contact { self.rigid_pads.len() } else { self.pads.len() };
        let mut builder = ColliderBuilder::ball(law.radius() as Real)
            .translation(lift::to_point(&center))
            .density(0.0)
            .friction(law_friction(&law) as Real);
        if !rigid_contact {
            // The pad queries the ground itself (`pad_contact`): it pairs with nothing in
            // Rapier's broad and narrow phases, which would only make manifolds for the
            // hook to discard.
            builder = builder
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .user_data(PAD_TAG | index as u128)
                .collision_groups(InteractionGroups::none());
        }
        let collider = self.physics.colliders.insert_with_parent(builder.build(), body, &mut self.physics.bodies);
        let pad = Pad { name: name.to_string(), body, collider, law };
        if rigid_contact {
            self.rigid_pads.push(pad);
        } else {
            self.pads.push(pad);
        }
        Ok(index)
    }

    /// Deepest contact of a pad with any ground collider at the current pose.
    fn pad_contact(&self, pad: &Pad) -> ContactPoint {
        let colliders = &self.physics.colliders;
        let pc = &colliders[pad.collider];
        let (linvel, angvel) = lift::body_velocity(&self.physics.bodies, &self.physics.multibody_joints, pad.body);
        let rb = &self.physics.bodies[pad.body];
        let center = lift::point(pc.position().translation);
        let com = lift::point(rb.center_of_mass());
        let mut best = ContactPoint {
            center,
            normal: Vector3::z_axis(),
            depth: 0.0,
            velocity: linvel + angvel.cross(&(center - com)),
            angular_velocity: angvel,
        };
        for &g in &self.ground {
            let gc = &colliders[g];
            let hit = query::contact(gc.position(), gc.shape(), pc.position(), pc.shape(), 0.0);
            if let Ok(Some(c)) = hit {
                let depth = -(c.dist as f64);
                if depth > best.depth {
                    best.depth = depth;
                    best.normal = Unit::new_normalize(lift::vector(c.normal1));
                }
            }
        }
        best
    }

    /// Evaluates every pad's law at the current pose and applies the forces and
    /// couples to the pads' bodies (plain rigid bodies or multibody links).
    pub fn contact_pass(&mut self) {
        self.pad_forces.clear();
        self.pad_stick.resize(self.pads.len(), contact::StickState::default());
        let dt = self.dt();
        for i in 0..self.pads.len() {
            let pad = &self.pads[i];
            let point = self.pad_contact(pad);
            let mut f = contact::evaluate(&pad.law, &point);
            match (&self.stiction, f.in_contact()) {
                (Some(params), true) => {
                    let n = point.normal;
                    let s = contact::stiction::stick(
                        params,
                        pad.law.friction(),
                        &n,
                        f.normal_force.norm(),
                        &f.slip_velocity,
                        point.angular_velocity.dot(&n),
                        f.spin_radius,
                        &self.pad_stick[i],
                        dt,
                    );
                    f.friction_force = s.force;
                    f.spin_torque = n.into_inner() * s.spin;
                    self.pad_stick[i] = s.state;
                }
                _ => self.pad_stick[i] = contact::StickState::default(),
            }
            let rb = &mut self.physics.bodies[pad.body];
            if f.in_contact() {
                rb.add_force_at_point(lift::to_vector(&f.force()), lift::to_point(&f.point), true);
                rb.add_torque(lift::to_angular(&f.couple()), true);
            }
            self.pad_forces.push(f);
        }
        // The rigid pads: what Rapier's solver applied in the last step (telemetry only).
        for i in 0..self.rigid_pads.len() {
            let f = self.rigid_pad_force(&self.rigid_pads[i]);
            self.pad_forces.push(f);
        }
    }

    /// Coordinate and rate of a joint at the current state.
    pub fn joint_state(&self, j: &WorldJoint) -> (f64, f64) {
        let bodies = &self.physics.bodies;
        let (pp, cp) = (lift::pose(bodies[j.parent].position()), lift::pose(bodies[j.child].position()));
        let rel = pp.inverse() * cp * j.rest.inverse();
        let axis = pp.rotation * j.axis_in_parent.into_inner();
        let (vp, wp) = lift::body_velocity(bodies, &self.physics.multibody_joints, j.parent);
        let (vc, wc) = lift::body_velocity(bodies, &self.physics.multibody_joints, j.child);
        match j.motion {
            JointMotion::Revolute => {
                let q = rel.rotation.quaternion();
                let angle = 2.0 * q.imag().dot(&j.axis_in_parent).atan2(q.w);
                let angle = (angle + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
                (angle, (wc - wp).dot(&axis))
            }
            JointMotion::Prismatic => {
                // Velocities of the child origin and of the parent's material point there.
                let (pc, pcom) = (lift::point(bodies[j.child].center_of_mass()), lift::point(bodies[j.parent].center_of_mass()));
                let origin = Point3::from(cp.translation.vector);
                let v_child = vc + wc.cross(&(origin - pc));
                let v_parent = vp + wp.cross(&(origin - pcom));
                (rel.translation.vector.dot(&j.axis_in_parent), (v_child - v_parent).dot(&axis))
            }
        }
    }

    /// Applies a generalized force `tau` to joint `index` exactly: equal and
    /// opposite couples (revolute) or forces at the child origin (prismatic).
    pub fn apply_joint_effort(&mut self, index: usize, tau: f64) {
        let WorldJoint { motion, parent, child, axis_in_parent, .. } = &self.joints[index];
        let bodies = &mut self.physics.bodies;
        let pp = lift::pose(bodies[*parent].position());
        let axis = pp.rotation * axis_in_parent.into_inner();
        match motion {
            JointMotion::Revolute => {
                bodies[*child].add_torque(lift::to_angular(&(axis * tau)), true);
                bodies[*parent].add_torque(lift::to_angular(&(axis * -tau)), true);
            }
            JointMotion::Prismatic => {
                let at = lift::to_point(&Point3::from(lift::pose(bodies[*child].position()).translation.vector));
                bodies[*child].add_force_at_point(lift::to_vector(&(axis * tau)), at, true);
                bodies[*parent].add_force_at_point(lift::to_vector(&(axis * -tau)), at, true);
            }
        }
    }

    /// Passive joint efforts: `−k q − c q̇ − F tanh(q̇ / 0.01)` on every joint.
    pub fn spring_pass(&mut self) {
        for i in 0..self.joints.len() {
            let j = &self.joints[i];
            if j.stiffness == 0.0 && j.damping == 0.0 && j.friction == 0.0 {
                continue;
            }
            let (q, rate) = self.joint_state(j);
            let tau = -j.stiffness * q - j.damping * rate - j.friction * (rate / JOINT_FRICTION_RATE).tanh();
            self.apply_joint_effort(i, tau);
        }
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize, SimError> {
        self.joints.iter().position(|j| j.name == name).ok_or_else(|| SimError::UnknownJoint(name.to_string()))
    }

    /// Joint coordinate and rate by name.
    pub fn joint_position_velocity(&self, name: &str) -> Result<(f64, f64), SimError> {
        Ok(self.joint_state(&self.joints[self.joint_index(name)?]))
    }

    /// Applies a torque (force) to a named joint for the coming step, saturated
    /// at its effort limit; returns what was applied.
    pub fn apply_joint_torque(&mut self, name: &str, tau: f64) -> Result<f64, SimError> {
        let index = self.joint_index(name)?;
        self.apply_joint_torque_at(index, tau)
    }

    /// [`World::apply_joint_torque`] on joint `index` of `World::joints` (names repeat
    /// when several robots share a model; `Robot::tree` holds each one's indices).
    pub fn apply_joint_torque_at(&mut self, index: usize, tau: f64) -> Result<f64, SimError> {
        let joint = self.joints.get(index).ok_or_else(|| SimError::UnknownJoint(format!("#{index}")))?;
        if !tau.is_finite() {
            return Err(SimError::JointEffort { joint: joint.name.clone(), value: tau });
        }
        let limit = joint.effort.unwrap_or(f64::INFINITY);
        let applied = tau.clamp(-limit, limit);
        self.apply_joint_effort(index, applied);
        Ok(applied)
    }

    /// Drives joint `index` to `target` (rad or m) moving at `rate` by an implicit
    /// spring–damper (stiffness `k`, damping `d`, force up to `max_force`) that Rapier solves
    /// with the step: stable at gains an explicit torque (`apply_joint_torque`) would blow up
    /// with on a light link at 1 ms. It stays on until [`World::release_joint`].
    pub fn drive_joint(&mut self, index: usize, target: f64, rate: f64, k: f64, d: f64, max_force: f64) -> Result<(), SimError> {
        for (what, v) in [("drive target", target), ("drive rate", rate)] {
            finite(what, v)?;
        }
        let j = self.joints.get(index).ok_or_else(|| SimError::UnknownJoint(format!("#{index}")))?;
        let sign = lift::coordinate_sign(&j.axis_in_parent, j.motion);
        let axis = if j.motion == JointMotion::Revolute { JointAxis::AngX } else { JointAxis::LinX };
        let link = self
            .physics
            .multibody_joints
            .rigid_body_link(j.child)
            .copied()
            .ok_or_else(|| SimError::Model(format!("joint '{}' is not a multibody joint", j.name)))?;
        let mb = self
            .physics
            .multibody_joints
            .get_multibody_mut(link.multibody)
            .ok_or_else(|| SimError::Model(format!("joint '{}' has no multibody", j.name)))?;
        let data = &mut mb.link_mut(link.id).ok_or_else(|| SimError::Model(format!("joint '{}' has no link", j.name)))?.joint.data;
        data.set_motor_model(axis, MotorModel::ForceBased);
        data.set_motor(axis, (sign * target) as Real, (sign * rate) as Real, k as Real, d as Real);
        data.set_motor_max_force(axis, max_force as Real);
        Ok(())
    }

    /// Stops driving joint `index` (see [`World::drive_joint`]).
    pub fn release_joint(&mut self, index: usize) -> Result<(), SimError> {
        let j = self.joints.get(index).ok_or_else(|| SimError::UnknownJoint(format!("#{index}")))?;
        if let Some(link) = self.physics.multibody_joints.rigid_body_link(j.child).copied()
            && let Some(l) = self.physics.multibody_joints.get_multibody_mut(link.multibody).and_then(|mb| mb.link_mut(link.id))
        {
            l.joint.data.motor_axes = JointAxesMask::empty();
        }
        Ok(())
    }

    /// A PD servo on a named joint: `kp (target − q) − kd q̇`, saturated.
    pub fn servo_joint(&mut self, name: &str, target: f64, kp: f64, kd: f64) -> Result<f64, SimError> {
        let (q, rate) = self.joint_position_velocity(name)?;
        self.apply_joint_torque(name, kp * (target - q) - kd * rate)
    }

    /// The force Rapier's own solver applied to rigid pad `pad` over the last step: the
    /// normal impulses of its contacts over the step time, at the sphere's lowest point.
    /// Friction impulses are not read (the horizontal force is left zero).
    fn rigid_pad_force(&self, pad: &Pad) -> PadForce {
        let (mut normal, mut depth) = (0.0f64, 0.0f64);
        for pair in self.physics.narrow_phase.contact_pairs_with(pad.collider) {
            for m in pair.manifolds() {
                for p in &m.points {
                    normal += p.data.impulse.abs() as f64;
                    depth = depth.max(-(p.dist as f64));
                }
            }
        }
        let center = lift::point(self.physics.colliders[pad.collider].position().translation);
        let bottom = center - Vector3::z() * pad.law.radius();
        let force = normal / self.dt();
        PadForce {
            // In contact whenever the solver pushed, even at Rapier's allowed zero depth.
            depth: if force > 0.0 { depth.max(f64::MIN_POSITIVE) } else { 0.0 },
            point: bottom,
            cop: bottom,
            normal_force: Vector3::z() * force,
            ..PadForce::default()
        }
    }

    /// The largest normal impulse Rapier's own solver applied to any contact of
    /// `collider` in the last step (0 for a volumetric pad, which Rapier never touches).
    pub fn rigid_impulse(&self, collider: ColliderHandle) -> f64 {
        let mut max: f64 = 0.0;
        for pair in self.physics.narrow_phase.contact_pairs_with(collider) {
            for m in pair.manifolds() {
                for p in &m.points {
                    max = max.max(p.data.impulse.abs() as f64);
                }
            }
        }
        max
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Checks every body for non-finite or runaway state after a step.
    fn check(&self) -> Result<(), SimError> {
        for (h, rb) in self.physics.bodies.iter() {
            if !rb.is_dynamic() {
                continue;
            }
            let (v, w) = (lift::vector(rb.linvel()), lift::angular(rb.angvel()));
            let p = lift::vector(rb.translation());
            let what = if !(p.iter().chain(v.iter()).chain(w.iter()).all(|x| x.is_finite())) {
                Some("a non-finite position or velocity".to_string())
            } else if v.norm() > self.speed_limit || w.norm() > 10.0 * self.speed_limit {
                Some(format!("runaway speed {:.3e} m/s, {:.3e} rad/s", v.norm(), w.norm()))
            } else {
                None
            };
            if let Some(what) = what {
                return Err(SimError::BlowUp { step: self.steps, time: self.time, body: self.body_name(h).to_string(), what });
            }
        }
        Ok(())
    }

    /// One fixed step: pad forces and joint springs at the current pose, the
    /// Rapier step, then user forces cleared for the next step's controllers.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.contact_pass();
        self.spring_pass();
        self.advance()
    }

    /// The Rapier step with the pad hook, then user forces cleared and the
    /// state checked.
    pub fn advance(&mut self) -> Result<(), SimError> {
        self.arm_crossed_limits();
        self.physics.step_with_events(&PadContactHooks, &());
        for (_, rb) in self.physics.bodies.iter_mut() {
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        self.steps += 1;
        self.time = self.steps as f64 * self.dt();
        self.check()
    }

    /// Switches each limited joint's limit on only where the joint is past it. Rapier
    /// builds a limit's constraint every step, one solve with the multibody's mass
    /// matrix each, but a joint inside its limits gets zero impulse bounds, so the
    /// constraint does nothing: leaving those out changes no number and saves the
    /// solves (most joints are inside their limits in most steps). That holds with one
    /// substep, whose constraints are built from the coordinates read here, and without
    /// a Rapier motor on the axis (a motor reads the limits); otherwise every limit
    /// stays on.
    fn arm_crossed_limits(&mut self) {
        let one_substep = self.physics.integration_parameters.num_solver_iterations == 1
            && self.physics.bodies.iter().all(|(_, rb)| rb.additional_solver_iterations() == 0);
        for &(handle, axis) in &self.limited_joints {
            let Some((multibody, id)) = self.physics.multibody_joints.get_mut(handle) else { continue };
            let Some(link) = multibody.link_mut(id) else { continue };
            let joint = &mut link.joint;
            let (x, limits) = (joint.coords()[axis as usize], joint.data.limits[axis as usize]);
            let exact = one_substep && !joint.data.motor_axes.contains(axis.into());
            joint.data.limit_axes.set(axis.into(), !exact || x < limits.min || x > limits.max);
        }
    }

    pub fn dt(&self) -> f64 {
        self.physics.integration_parameters.dt as f64
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn pad_forces(&self) -> &[PadForce] {
        &self.pad_forces
    }

    /// Kinetic plus gravitational potential energy of every dynamic body
    /// (Rapier's own body velocities; multibody links lag one substep).
    pub fn mechanical_energy(&self) -> f64 {
        let g = crate::sim::GRAVITY;
        self.physics
            .bodies
            .iter()
            .filter(|(_, rb)| rb.is_dynamic())
            .map(|(_, rb)| rb.kinetic_energy() as f64 + rb.mass() as f64 * g * lift::point(rb.center_of_mass()).z)
            .sum()
    }

    /// Adds a dynamic body with its frame at its centre of mass.
    pub fn add_dynamic_body(
        &mut self,
        name: &str,
        position: Point3<f64>,
        mass: f64,
        inertia: Vector3<f64>,
    ) -> Result<RigidBodyHandle, SimError> {
        positive("body mass", mass)?;
        for (what, x) in [("body position", position.coords), ("body inertia", inertia)] {
            for v in x.iter() {
                finite(what, *v)?;
            }
        }
        let props = lift::mass_properties(&Point3::origin(), mass, &inertia);
        Ok(self.add_body(name, RigidBodyBuilder::dynamic().translation(lift::to_point(&position)).additional_mass_properties(props)))
    }

    /// Gravity (lifted 3D; the default is `GRAVITY` down).
    pub fn set_gravity(&mut self, g: Vector3<f64>) {
        self.physics.gravity = lift::to_vector(&g);
    }

    /// Adds a force (N, lifted 3D, world frame) at a body's centre of mass for the coming
    /// step (cleared after it, as every outside force is).
    pub fn add_body_force(&mut self, h: RigidBodyHandle, force: Vector3<f64>) -> Result<(), SimError> {
        for x in force.iter() {
            finite("force", *x)?;
        }
        let rb = self.physics.bodies.get_mut(h).ok_or_else(|| SimError::NoBody(format!("{h:?}")))?;
        rb.add_force(lift::to_vector(&force), true);
        Ok(())
    }

    /// A body's centre-of-mass velocity and angular velocity (lifted 3D).
    pub fn body_velocity(&self, h: RigidBodyHandle) -> (Vector3<f64>, Vector3<f64>) {
        lift::body_velocity(&self.physics.bodies, &self.physics.multibody_joints, h)
    }

    /// Sets a plain rigid body's velocities (lifted 3D), checked for finiteness.
    pub fn set_body_velocity(&mut self, h: RigidBodyHandle, linear: Vector3<f64>, angular: Vector3<f64>) -> Result<(), SimError> {
        for x in linear.iter().chain(angular.iter()) {
            finite("velocity", *x)?;
        }
        let rb = self.physics.bodies.get_mut(h).ok_or_else(|| SimError::NoBody(format!("{h:?}")))?;
        rb.set_linvel(lift::to_vector(&linear), true);
        rb.set_angvel(lift::to_angular(&angular), true);
        Ok(())
    }

    pub fn snapshot(&self) -> Snapshot {
        let bodies = self
            .names
            .iter()
            .filter_map(|(h, name)| {
                let rb = self.physics.bodies.get(*h)?;
                let pose = lift::pose(rb.position());
                // Pads are drawn by their own entries (`pad_centers`, coloured by load): not twice.
                let shapes = rb
                    .colliders()
                    .iter()
                    .filter(|ch| !self.pads.iter().any(|p| p.collider == **ch))
                    .filter_map(|ch| {
                        let c = &self.physics.colliders[*ch];
                        let local = pose.inverse() * lift::pose(c.position());
                        let center = Point3::from(local.translation.vector);
                        if let Some(ball) = c.shape().as_ball() {
                            Some(DrawShape::Sphere { center, radius: ball.radius as f64 })
                        } else {
                            lift::draw_cuboid(c).map(|half_extents| DrawShape::Box { center, half_extents })
                        }
                    })
                    .collect();
                Some(BodyState { name: name.clone(), pose, com: lift::point(rb.center_of_mass()), shapes })
            })
            .collect();
        Snapshot {
            time: self.time,
            step: self.steps,
            bodies,
            pad_names: self.pads.iter().map(|p| p.name.clone()).collect(),
            pad_radii: self.pads.iter().map(|p| p.law.radius()).collect(),
            pad_centers: self.pads.iter().map(|p| lift::point(self.physics.colliders[p.collider].translation())).collect(),
            pad_forces: self.pad_forces.clone(),
        }
    }
}

fn law_friction(law: &ContactLaw) -> f64 {
    match law {
        ContactLaw::Volumetric(p) => p.friction.mu_static,
        ContactLaw::HuntCrossley { law, .. } => law.friction.mu_static,
    }
}

impl SimWorld for World {
    fn apply_passive_forces(&mut self) {
        self.contact_pass();
        self.spring_pass();
    }
    fn advance(&mut self) -> Result<(), SimError> {
        World::advance(self)
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn dt(&self) -> f64 {
        World::dt(self)
    }
    fn snapshot(&self) -> Snapshot {
        World::snapshot(self)
    }
    fn pad_forces(&self) -> &[PadForce] {
        &self.pad_forces
    }
    fn mechanical_energy(&self) -> f64 {
        World::mechanical_energy(self)
    }
    fn body_motion(&self, name: &str) -> Option<(Point3<f64>, Vector3<f64>)> {
        let (h, _) = self.names.iter().find(|(_, n)| n == name)?;
        let com = lift::point(self.physics.bodies.get(*h)?.center_of_mass());
        Some((com, self.body_velocity(*h).0))
    }
    fn max_rigid_pad_impulse(&self) -> f64 {
        self.rigid_pads.iter().map(|p| self.rigid_impulse(p.collider)).fold(0.0, f64::max)
    }
}
