//! The walker: an immutable `Body` (the model, its dynamics and index map, where it sits
//! in its world), the mutable `ModeState` and the run's statistics. One control step
//! reads sense → reference → phase events → leg tasks → solve → actuate: the state and pad
//! loads are sensed, the mode in force provides the reference ([`super::modes`]), the
//! phase machine's events plan swings and stops (`events`), each leg gets its task
//! (`tasks`), the torso-tracking controller (Eqs. 5.44–5.70) is solved and the
//! joint torques applied. A walker is spawned into a world ([`Walker::spawn`]; several
//! share one, touching only the ground) and steps with one call ([`Walker::step`],
//! [`step_all`]); [`run_with`] runs a whole scenario.

use std::collections::BTreeMap;
use std::ops::Range;
use std::time::Instant;

use nalgebra::{DMatrix, DVector, Point3};

use super::modes::{ModeState, Reference};
use super::*;
use crate::control::feedback::{self, LegTask, ModelMap, TorsoTarget};
use crate::control::gait::GaitSpec;
use crate::control::phase::{Phase, PhaseMachine, Transition};
use crate::control::swing;
use crate::control::torques::LegPhase;
use crate::control::{ControlError, Result};
use crate::dynamics::{Dynamics, Kinematics};
use crate::model::Model;
use crate::sim::GroundKind;
use crate::sim::dim2::World;

/// Runs a scenario; see the module docs for what works.
pub fn run(o: &WalkOptions) -> Result<WalkSummary> {
    run_with(o, |_, _| {})
}

/// The walking controller of one sagittal model: its `Body` and [`WalkOptions`]
/// (immutable), its mode state and the run's statistics. The world it drives is passed to
/// each [`Walker::control`], so the same walker runs in [`run`], beside others in one
/// world ([`step_all`]) and in a Bevy system.
pub struct Walker {
    pub options: WalkOptions,
    body: Body,
    modes: ModeState,
    stats: RunStats,
    /// Control steps taken.
    step: usize,
    /// A push under way: its horizontal force (N) and the step it ends before.
    push: Option<(f64, usize)>,
}

/// The immutable half of a walker: the model, its dynamics and index map, its start, and
/// its joints and pads in the world it was spawned into.
pub(super) struct Body {
    pub model: Model,
    pub d: Dynamics,
    pub map: ModelMap,
    /// The HAT COM at the start (world).
    pub p0: Point3<f64>,
    /// The hindfoot's angle with the foot flat (rad).
    pub flat_angle: f64,
    /// Each one-dof joint of the dynamics layout: its `q` and `v` offsets and world joint.
    state_joints: Vec<(usize, usize, usize)>,
    /// World joints of the six actuated joints, in [`ModelMap::actuated`] order.
    actuated: [usize; 6],
    /// The HAT's body in the world (pushes go on it).
    hat_body: crate::sim::dim2::rapier::dynamics::RigidBodyHandle,
    /// This walker's pads: indices into `World::pads` and into `World::rigid_pads`.
    pads: Range<usize>,
    rigid_pads: Range<usize>,
}

/// What one control step reads from the world.
pub(super) struct Sensed {
    pub t: f64,
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    /// HAT COM `[x, z, θ]` and its rates.
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    pub feet: FootLoads,
    /// Foot model: flat (pinned at both pads) only while both its heel and forefoot carry
    /// load; a foot with one pad loaded is the rigid foot pinned at its COP (Fig. 5.8E).
    /// Pinning an unloaded pad lets the model pull on the ground: a foot being unloaded
    /// keeps a ground couple that the zero-force share cannot remove (its forefoot carried
    /// 15–56 N to the end of the ramp, then a hip-torque step at release), and a stance foot
    /// rolled onto its forefoot is modelled as still flat.
    pub flat: [bool; 2],
}

/// The steps (the last ones) over which a walk's speed, step length and cadence are
/// measured.
pub const STEADY_STEPS: usize = 20;

/// The shortest control and physics step a walk takes (s).
pub const MIN_DT_S: f64 = 1e-4;
/// The longest (s): the pads' contact stiffness needs steps of a few milliseconds at
/// most, and the controller's gains (20 rad/s) are sampled at it.
pub const MAX_DT_S: f64 = 5e-3;

/// The lowest HAT COM (m) and largest torso angle (rad) of a walker still up.
const FALLEN_BELOW_M: f64 = 0.9;
const FALLEN_TORSO_RAD: f64 = 0.6;

fn check_options(o: &WalkOptions) -> Result<()> {
    // The pads need steps of a few milliseconds at most; below 0.1 ms a walk takes hours.
    crate::range::within("dt (s)", o.dt, MIN_DT_S, MAX_DT_S)?;
    // A day of walking: 10 km at 1.2 m/s is 8,333 s.
    crate::range::above("duration (s)", o.duration_s, 0.0, 86_400.0)?;
    Ok(())
}

impl Walker {
    /// A new world on a half-space (`o.stiction`, `o.rigid_contact`) with the walker of
    /// `o` spawned in it.
    pub fn new(o: &WalkOptions) -> Result<(Walker, World)> {
        check_options(o)?;
        let mut world = World::new(o.dt)?;
        world.stiction = o.stiction;
        world.rigid_pad_contact = o.rigid_contact;
        world.add_ground(GroundKind::HalfSpace);
        let walker = Walker::spawn(o, &mut world)?;
        Ok((walker, world))
    }

    /// Loads the model of `o`, stands it (or sets it in motion) in `world` for
    /// `o.scenario`, and sets the controller up. The world's ground and contact settings
    /// are the caller's, except that the pads are rigid with `o.rigid_contact`; its step must
    /// be `o.dt`. Spawned robots touch the ground, not each other.
    pub fn spawn(o: &WalkOptions, world: &mut World) -> Result<Walker> {
        check_options(o)?;
        if (world.dt() - o.dt).abs() > 1e-6 * o.dt {
            return Err(ControlError::Model(format!("the world steps at {} s, the walk's options at dt = {} s", world.dt(), o.dt)));
        }
        let (model, d, map) = load_model(o)?;
        let flat_angle = flat_foot_angle(&model, &d)?;
        let mut start = standing_start(&model, &d, o.ankle_back, o.stance_knee)?;
        let mut rates = Vec::new();
        let mut machine = PhaseMachine::standing();
        let mut starting = None;
        let plan = match o.scenario {
            Scenario::Walk(_) => {
                let (specs, gait) = gait_of(o, &map)?;
                // Gait time 0 is mid single stance on leg `first` (the limit cycle's section).
                let mut plan = GaitPlan {
                    specs,
                    t0: 0.0,
                    gait,
                    geometry: foot_geometry(&model, &d, &map, &start)?,
                    legs: leg_lengths(&model, &d)?,
                    swing: None,
                };
                if let Some(params) = o.start_standing {
                    // From standing: the SLIP's first double stance, the body at rest over
                    // the start's x0; gait time reaches the trailing leg's lift-off as the
                    // start ends.
                    let (gs, end) = plan_start(&plan.gait, params)?;
                    let set_off = STANDING_BEFORE_START_S;
                    plan.t0 = plan.gait.base.liftoff_s - (set_off + gs.duration());
                    let (pose, centres) = standing_walk_start(&plan, &end, &d, &map, flat_angle, gs.x0, gs.height)?;
                    start = pose;
                    let lead = 1 - plan.gait.first;
                    machine.phase = Phase::Double { leading: Some(lead) };
                    let height =
                        swing::Quintic::new(gs.height, 0.0, 0.0, end.com[1], end.vel[1], end.acc[1], START_HEIGHT_S.min(gs.duration()));
                    starting = Some(Starting { set_off, reference: gs, centres, lead, height });
                } else {
                    let w = walking_start(&plan, &d, &map, flat_angle)?;
                    (start, rates, plan.swing) = (w.pose, w.rates, w.swing);
                    machine.phase = match plan.swing {
                        Some((k, _)) => Phase::Single { stance: 1 - k },
                        None => Phase::Double { leading: Some(1 - plan.gait.first) },
                    };
                }
                Some(plan)
            }
            _ => None,
        };
        let (pads_before, rigid_before, rigid_setting) = (world.pads.len(), world.rigid_pads.len(), world.rigid_pad_contact);
        world.rigid_pad_contact = o.rigid_contact;
        let spawned = crate::sim::dim2::spawn_model(world, &model, &start);
        world.rigid_pad_contact = rigid_setting;
        let robot = spawned?;
        if !rates.is_empty() {
            world.set_robot_joint_rates(robot, &rates)?;
        }
        let joint = |name: &str| {
            world.robots[robot]
                .joints
                .iter()
                .copied()
                .find(|&j| world.joints[j].name == name)
                .ok_or_else(|| ControlError::Model(format!("{}: the spawned robot has no joint '{name}'", model.source)))
        };
        let mut state_joints = Vec::new();
        for slot in d.layout().slots.iter().filter(|s| s.nv > 0) {
            if slot.nv != 1 {
                return Err(ControlError::Model(format!("joint '{}' is not one-dof", slot.name)));
            }
            state_joints.push((slot.q_offset, slot.v_offset, joint(&slot.name)?));
        }
        let mut actuated = [0; 6];
        for (a, name) in actuated.iter_mut().zip(&map.actuated) {
            *a = joint(name)?;
        }
        let weight = model.total_mass() * crate::sim::GRAVITY;
        let theta0 = plan.as_ref().map_or(0.0, GaitPlan::theta0);
        let slip_gait = plan.as_ref().map(|p| GaitInfo::of(p.gait.last()));
        let hat_body = world.robots[robot].bodies[map.hat];
        let mut body = Body {
            hat_body,
            model,
            d,
            map,
            p0: Point3::origin(),
            flat_angle,
            state_joints,
            actuated,
            pads: pads_before..world.pads.len(),
            rigid_pads: rigid_before..world.rigid_pads.len(),
        };
        let (q0, _) = body.read_state(world);
        body.p0 = body.d.point_position(&q0, body.map.hat, &body.map.hat_com)?;
        let p0 = body.p0;
        let modes = ModeState {
            machine,
            rest: TorsoTarget { com: [p0.x, p0.z], com_vel: [0.0; 2], com_acc: [0.0; 2], theta0 },
            landed: None,
            swing_plan: None,
            plan,
            starting,
            stopping: None,
            stop_step: None,
            last_qdd: None,
            last_cop: [None, None],
        };
        let stats = RunStats::new(WalkSummary::empty(&body.map.actuated, weight, slip_gait));
        Ok(Walker { options: o.clone(), body, modes, stats, step: 0, push: None })
    }

    /// The model this walker controls.
    pub fn model(&self) -> &Model {
        &self.body.model
    }

    /// Names of the six actuated joints, in the order of [`WalkSample::tau`].
    pub fn actuated(&self) -> &[String; 6] {
        &self.body.map.actuated
    }

    /// Whether the run has stopped (fall or controller failure): `control` then does nothing.
    pub fn stopped(&self) -> bool {
        self.stats.summary.fell || self.stats.summary.stop_reason.is_some()
    }

    /// Changes the walk's gait to `to` over `steps` (1 to [`MAX_CHANGE_STEPS`]) steps, each
    /// on its own SLIP limit cycle as in a [`GaitChange`], from the first step not yet
    /// committed: the step under way and the one a planned swing lands in keep their
    /// timing and foot points. `to`'s torso lean and landing are not used (the walk's are
    /// kept). Refused, the walk unchanged, when not walking on the SLIP or stopping, with
    /// `steps` out of range, or when a step's SLIP has no walking cycle.
    pub fn change_gait(&mut self, to: GaitSpec, steps: usize) -> Result<()> {
        if self.modes.stopping.is_some() || self.stopped() {
            return Err(ControlError::Model("change of gait: the walk is stopping or has stopped".into()));
        }
        let Some(plan) = self.modes.plan.as_mut() else {
            return Err(ControlError::Model("change of gait: not walking on the SLIP".into()));
        };
        let now = self.step as f64 * self.options.dt + plan.t0;
        let landing = plan.swing.map(|(_, f)| plan.gait.step_at(f.t_start + f.duration + plan.t0 - 1e-6));
        let kept = plan.gait.step_at(now).max(landing.unwrap_or(0)).max(0);
        (plan.gait, plan.specs) = changed_after(&plan.gait, &plan.specs, kept, &to, steps, self.body.map.hat_mass)?;
        self.stats.summary.slip_gait = Some(GaitInfo::of(plan.gait.last()));
        Ok(())
    }

    /// Pushes the HAT at its COM with `impulse_ns` (N s, +x forward) spread evenly over the
    /// next `duration_s` (0.1 s is the push), as a force the controller is not told
    /// of. Refused: a non-finite impulse or one over 500 N s, a duration outside one control
    /// step to 1 s.
    pub fn push(&mut self, impulse_ns: f64, duration_s: f64) -> Result<()> {
        crate::range::within("push impulse (N s)", impulse_ns, -500.0, 500.0)?;
        crate::range::within("push duration (s)", duration_s, self.options.dt, 1.0)?;
        let steps = (duration_s / self.options.dt).round().max(1.0) as usize;
        self.push = Some((impulse_ns / (steps as f64 * self.options.dt), self.step + steps));
        Ok(())
    }

    /// One control step of a walker alone in its world: the contact and spring passes,
    /// then [`Walker::control_after_passes`]. The caller then advances the world
    /// ([`World::advance`]) and calls [`Walker::advanced`], or calls [`Walker::step`].
    pub fn control(&mut self, world: &mut World) -> Result<Option<WalkSample>> {
        if self.stopped() {
            return Ok(None);
        }
        world.contact_pass();
        world.spring_pass();
        self.control_after_passes(world)
    }

    /// The control step proper, the world's pad forces and joint springs already
    /// evaluated at the current pose: sense, the mode's reference, the phase events, the
    /// leg tasks, the control model solve (Eqs. 5.44–5.70) and the joint torques applied to
    /// `world`. `None` once the model has fallen or the controller failed
    /// ([`WalkSummary::stop_reason`] says which).
    pub fn control_after_passes(&mut self, world: &mut World) -> Result<Option<WalkSample>> {
        if self.stopped() {
            return Ok(None);
        }
        if let Some((force, until)) = self.push {
            if self.step < until {
                world.add_body_force(self.body.hat_body, nalgebra::Vector3::new(force, 0.0, 0.0))?;
            } else {
                self.push = None;
            }
        }
        let (o, b) = (&self.options, &self.body);
        let t = self.step as f64 * o.dt;
        let (s, kin, mass) = b.sense(world, t)?;
        self.stats.contacts.update(t, s.feet.load);
        if s.pos[1] < FALLEN_BELOW_M || s.pos[2].abs() > FALLEN_TORSO_RAD {
            self.stats.summary.fell = true;
            let why = format!("fell at t = {t:.3} s (HAT COM z = {:.3} m, torso {:.3} rad)", s.pos[1], s.pos[2]);
            self.stats.summary.stop_reason = Some(why);
            return Ok(None);
        }
        let r = self.modes.reference(o, t, &s.pos, &s.vel);
        let m = &mut self.modes;
        let swing_phase =
            m.swing_plan.map(|(_, p)| p.phase(t)).or_else(|| m.plan.as_ref().and_then(|p| p.swing).map(|(_, f)| f.phase(t))).unwrap_or(0.0);
        match m.machine.update(s.feet.load, swing_phase, r.release) {
            Transition::LiftOff(leg) => m.on_liftoff(o, b, &s, leg, self.stats.summary.steps_completed)?,
            Transition::Touchdown(lead) => m.on_touchdown(o, b, &s, lead, &mut self.stats.summary)?,
            Transition::None => {}
        }
        let legs = match super::tasks::leg_tasks(o, b, m, &s, &kin, r.load)? {
            Ok(legs) => legs,
            Err(why) => return Ok(self.halt(why)),
        };
        if let Phase::Single { .. } = m.machine.phase {
            self.stats.summary.single_stance_s += o.dt;
        }
        let (tau, qdd) = match b.solve(o, &s, (&kin, &mass), &r.target, &legs, r.sharing)? {
            Ok(solved) => solved,
            Err(e) => return Ok(self.halt(format!("controller failed at t = {t:.3} s: {e}"))),
        };
        self.modes.last_qdd = Some(qdd);
        self.actuate(world, t, tau)?;
        Ok(Some(self.record(world, &s, &r, tau)))
    }

    /// Ends the run with `why` as its stop reason.
    fn halt(&mut self, why: String) -> Option<WalkSample> {
        self.stats.summary.stop_reason = Some(why);
        None
    }

    /// Applies `tau` (saturated at the effort limits) and counts it.
    fn actuate(&mut self, world: &mut World, t: f64, tau: [[f64; 3]; 2]) -> Result<()> {
        let m = &self.modes;
        // A walk's double stances before its start sets off and from its stop's touchdown
        // on are standing, not steps.
        let standing = matches!(m.machine.phase, Phase::Double { .. })
            && (m.starting.as_ref().is_some_and(|st| t < st.set_off) || m.stopping.is_some());
        for k in 0..2 {
            let phase = if standing { LegPhase::Standing } else { LegPhase::of(m.machine.phase, k) };
            for j in 0..3 {
                let applied = world.apply_joint_torque_at(self.body.actuated[3 * k + j], tau[k][j])?;
                self.stats.torque(&self.body.map.actuated[3 * k + j], phase, j, tau[k][j], applied);
            }
        }
        Ok(())
    }

    /// Tracking, pad and stop statistics of this step, and its sample.
    fn record(&mut self, world: &World, s: &Sensed, r: &Reference, tau: [[f64; 3]; 2]) -> WalkSample {
        let (o, b) = (&self.options, &self.body);
        let (pos, vel, target) = (s.pos, s.vel, r.target);
        let err = ((pos[0] - target.com[0]).powi(2) + (pos[1] - target.com[1]).powi(2)).sqrt();
        self.stats.tracking(err, (pos[2] - target.theta0).abs());
        if s.t >= o.duration_s - 0.5 {
            self.stats.fz_sum += s.feet.load[0] + s.feet.load[1];
            self.stats.fz_n += 1;
        }
        for (pad, f) in b.own_pads(world) {
            self.stats.pad_depth(&pad.name, f.depth);
        }
        let weight = self.stats.summary.body_weight_n;
        if let (Some((_, cs)), Some(st)) = (self.modes.stopping.as_ref(), self.stats.summary.stop.as_mut()) {
            st.final_com_speed_mps = vel[0].hypot(vel[1]);
            st.final_com_from_feet_middle_m = pos[0] - 0.5 * (cs.lead_centre + cs.trail_centre);
            st.final_loads_n = s.feet.load;
            st.standing = st.final_com_speed_mps < 0.01 && s.feet.load.iter().all(|&f| f > 0.25 * weight && f < 0.75 * weight);
        }
        let sample = WalkSample {
            t: s.t,
            com: [pos[0], pos[1]],
            com_ref: target.com,
            torso: pos[2],
            torso_ref: target.theta0,
            loads: s.feet.load,
            horizontal: s.feet.horizontal,
            pads: s.feet.pads,
            tau,
            joints: [0, 1].map(|k| [0, 1, 2].map(|j| s.q[b.map.legs[k].q[j]])),
            cop: s.feet.cop,
            phase: self.modes.machine.phase,
            capture: r.capture,
        };
        if o.sample_every > 0 && self.step.is_multiple_of(o.sample_every) {
            self.stats.summary.samples.push(sample.clone());
        }
        sample
    }

    /// Call after the world has advanced past a [`Walker::control`] step.
    pub fn advanced(&mut self) {
        self.step += 1;
    }

    /// One whole step of a walker alone in its world: [`Walker::control`], the world's
    /// step and [`Walker::advanced`]. `None` (the world not stepped) once the run has stopped.
    pub fn step(&mut self, world: &mut World) -> Result<Option<WalkSample>> {
        let Some(sample) = self.control(world)? else { return Ok(None) };
        world.advance()?;
        self.advanced();
        Ok(Some(sample))
    }

    /// The run's summary so far; `realtime_factor` is left for the caller, who knows the
    /// wall time.
    pub fn summary(&self) -> WalkSummary {
        self.stats.summary(self.step as f64 * self.options.dt)
    }
}

/// One step of several walkers spawned into `world`: the contact and spring passes once,
/// each walker's [`Walker::control_after_passes`], the world's step. A walker that has
/// stopped applies no torque (its body goes limp) and yields `None`.
pub fn step_all(walkers: &mut [Walker], world: &mut World) -> Result<Vec<Option<WalkSample>>> {
    world.contact_pass();
    world.spring_pass();
    let samples = walkers.iter_mut().map(|w| w.control_after_passes(world)).collect::<Result<Vec<_>>>()?;
    world.advance()?;
    for w in walkers.iter_mut() {
        w.advanced();
    }
    Ok(samples)
}

impl Body {
    /// `(q, v)` in the dynamics layout, read joint by joint (every joint of the planar
    /// model is one-dof, its base chain included).
    fn read_state(&self, world: &World) -> (DVector<f64>, DVector<f64>) {
        let mut q = self.d.neutral_configuration();
        let mut v = DVector::zeros(self.d.nv());
        for &(qi, vi, j) in &self.state_joints {
            (q[qi], v[vi]) = world.joint_state(&world.joints[j]);
        }
        (q, v)
    }

    /// This walker's pads with this step's forces (hooked pads first, as `pad_forces` is).
    fn own_pads<'w>(&self, world: &'w World) -> impl Iterator<Item = (&'w crate::sim::dim2::Pad, &'w crate::contact::PadForce)> {
        let (forces, hooked) = (world.pad_forces(), world.pads.len());
        let rigid = self.rigid_pads.clone().map(move |i| (&world.rigid_pads[i], &forces[hooked + i]));
        self.pads.clone().map(move |i| (&world.pads[i], &forces[i])).chain(rigid)
    }

    /// The state, the torso's, and the feet's loads at `t`; the kinematic pass and mass
    /// matrix at the measured state (one of each per control step: the torso state, the
    /// velocity projection and the solve share them).
    fn sense(&self, world: &World, t: f64) -> Result<(Sensed, Kinematics<'_>, DMatrix<f64>)> {
        let (q, v) = self.read_state(world);
        let feet = loads_of(self.own_pads(world));
        let flat = [0, 1].map(|k| feet.pads[k].iter().all(|&f| f > PAD_LOADED_N));
        let kin = self.d.kinematics(&q, Some(&v))?;
        let mass = kin.mass_matrix();
        let (pos, vel) = feedback::torso_state_of(&kin, &self.map)?;
        Ok((Sensed { t, q, v, pos, vel, feet, flat }, kin, mass))
    }

    /// The torques and joint accelerations of the control model for the legs' tasks:
    /// the velocity projected onto the tasks' constraints, then Eqs. 5.44–5.70;
    /// `Err(reason)` inside when the model has no solution.
    #[allow(clippy::type_complexity)]
    fn solve(
        &self,
        o: &WalkOptions,
        s: &Sensed,
        (kin, mass): (&Kinematics, &DMatrix<f64>),
        target: &TorsoTarget,
        legs: &[LegTask; 2],
        sharing: feedback::Sharing,
    ) -> Result<std::result::Result<([[f64; 3]; 2], DVector<f64>), ControlError>> {
        let acc = feedback::commanded_torso_acceleration(&o.gains, target, &s.pos, &s.vel);
        let vc = feedback::project_velocity_of(kin, mass, &self.map, &s.v, legs)?;
        let solved = kin
            .with_velocity(&vc)
            .map_err(ControlError::from)
            .and_then(|k| feedback::solve_with_mass(&k, mass, &self.map, acc, legs, sharing));
        let sol = match solved {
            Ok(sol) => sol,
            Err(e) => return Ok(Err(e)),
        };
        let mut tau = sol.tau;
        // Rapier's rigid contact has no pad modes to damp (there the damping only fights
        // the solver's own corrections: 42 of 73 gaits walked with it, 55 without).
        if o.gains.contact_damping != [0.0; 3] && !o.rigid_contact {
            let damping = feedback::contact_mode_damping(&self.map, &s.v, &vc, o.gains.contact_damping);
            for k in 0..2 {
                for j in 0..3 {
                    tau[k][j] += damping[k][j];
                }
            }
        }
        Ok(Ok((tau, sol.qdd)))
    }
}

/// [`run`] with `observe` called every control step, after the controller and before
/// the world advances, with the world (its pad forces from this step's contact pass)
/// and that step's sample: the hook for recording and GRF files.
pub fn run_with(o: &WalkOptions, mut observe: impl FnMut(&World, &WalkSample)) -> Result<WalkSummary> {
    let (mut walker, mut world) = Walker::new(o)?;
    let n = (o.duration_s / o.dt).round() as usize;
    let wall = Instant::now();
    let mut engine = std::time::Duration::ZERO;
    for _ in 0..n {
        let Some(sample) = walker.control(&mut world)? else { break };
        observe(&world, &sample);
        let t = Instant::now();
        world.advance()?;
        engine += t.elapsed();
        walker.advanced();
    }
    let mut s = walker.summary();
    s.realtime_factor = s.simulated_s / wall.elapsed().as_secs_f64().max(1e-9);
    s.engine_realtime_factor = s.simulated_s / engine.as_secs_f64().max(1e-9);
    Ok(s)
}

impl WalkSummary {
    /// The summary before the first step.
    fn empty(actuated: &[String; 6], body_weight_n: f64, slip_gait: Option<GaitInfo>) -> WalkSummary {
        WalkSummary {
            steps_completed: 0,
            fell: false,
            stop_reason: None,
            double_stance_phases: 1,
            single_stance_s: 0.0,
            max_com_tracking_error_m: 0.0,
            max_com_tracking_error_by_step_m: vec![0.0],
            touchdowns: Vec::new(),
            rms_com_tracking_error_m: 0.0,
            mean_speed_mps: None,
            step_length_m: None,
            cadence_steps_per_min: None,
            contacts_per_stance: 0,
            max_torso_error_rad: 0.0,
            peak_joint_torque_nm: actuated.iter().map(|j| (j.clone(), 0.0)).collect(),
            joint_torques: BTreeMap::new(),
            joint_torques_by_phase: BTreeMap::new(),
            max_saturation_nm: 0.0,
            realtime_factor: 0.0,
            engine_realtime_factor: 0.0,
            body_weight_n,
            simulated_s: 0.0,
            final_mean_vertical_force_n: 0.0,
            max_pad_compression_m: BTreeMap::new(),
            slip_gait,
            stop: None,
            samples: Vec::new(),
        }
    }
}
