//! The walker: one control step reads the state and pad loads, takes the phase's
//! reference (standing, start, SLIP walk, stop), solves the torso-tracking controller and
//! applies the torques; `run_with` steps it with the world.

use std::collections::BTreeMap;
use std::time::Instant;

use nalgebra::{DVector, Point3};

use super::*;
use crate::control::feedback::{self, LegTask, ModelMap, Sharing, TorsoTarget};
use crate::control::gait::GaitSpec;
use crate::control::gait_metrics::{self, ContactCounter};
use crate::control::phase::{Landing, Phase, PhaseMachine, Transition};
use crate::control::stop::{self, CaptureStop, MassState, StopPlacement};
use crate::control::swing::{self, FootSwing, SwingTrajectory, min_jerk};
use crate::control::torques::{LegPhase, RunTorques};
use crate::control::{ControlError, Result};
use crate::dynamics::Dynamics;
use crate::model::Model;
use crate::sim::GroundKind;
use crate::sim::dim2::World;

/// Runs a scenario; see the module docs for what works.
pub fn run(o: &WalkOptions) -> Result<WalkSummary> {
    run_with(o, |_, _| {})
}

/// The walking controller of one sagittal model: the immutable model data (model, its
/// dynamics and index map, the options) and the controller's mutable state (phase
/// machine, swing plan, references, run statistics). The world it drives is passed to
/// each [`Walker::control`], so the same walker runs in [`run`] and in a Bevy system.
pub struct Walker {
    pub options: WalkOptions,
    model: Model,
    d: Dynamics,
    map: ModelMap,
    p0: Point3<f64>,
    flat_angle: f64,
    target: TorsoTarget,
    /// After a touchdown: (leading leg, time, COM x from, COM x to).
    landed: Option<(usize, f64, f64, f64)>,
    machine: PhaseMachine,
    swing_plan: Option<(usize, SwingTrajectory)>,
    last_qdd: Option<DVector<f64>>,
    last_cop: [Option<f64>; 2],
    /// The SLIP gait of [`Scenario::Walk`].
    plan: Option<GaitPlan>,
    /// A stop under way: the leading leg and the capture loop.
    stopping: Option<(usize, CaptureStop)>,
    /// Where the stopping step was aimed, once its swing is planned.
    stop_step: Option<StopStep>,
    /// A start from standing: when it sets off (s), the reference, the foot centres
    /// (trailing, leading) and the leading leg.
    starting: Option<Starting>,
    /// Control steps taken.
    step: usize,
    summary: WalkSummary,
    /// Commanded torques of the hips, knees and ankles.
    torques: RunTorques,
    /// Separate ground contacts per stance, from the feet's loads.
    contacts: ContactCounter,
    sq: f64,
    nsq: usize,
    fz_sum: f64,
    fz_n: usize,
}

/// The steps (the last ones) over which a walk's speed, step length and cadence are
/// measured.
pub const STEADY_STEPS: usize = 20;

/// The shortest control and physics step a walk takes (s).
pub const MIN_DT_S: f64 = 1e-4;
/// The longest (s): the pads' contact stiffness needs steps of a few milliseconds at
/// most, and the controller's gains (20 rad/s) are sampled at it.
pub const MAX_DT_S: f64 = 5e-3;

impl Walker {
    /// Loads the model, stands it on a half-space in a new world, and sets the controller
    /// up for `o.scenario`.
    pub fn new(o: &WalkOptions) -> Result<(Walker, World)> {
        // The pads need steps of a few milliseconds at most; below 0.1 ms a walk takes hours.
        crate::range::within("dt (s)", o.dt, MIN_DT_S, MAX_DT_S)?;
        // A day of walking: 10 km at 1.2 m/s is 8,333 s.
        crate::range::above("duration (s)", o.duration_s, 0.0, 86_400.0)?;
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
        let mut world = World::new(o.dt)?;
        world.stiction = o.stiction;
        world.rigid_pad_contact = o.rigid_contact;
        world.add_ground(GroundKind::HalfSpace);
        let robot = crate::sim::dim2::spawn_model(&mut world, &model, &start)?;
        if !rates.is_empty() {
            world.set_robot_joint_rates(robot, &rates)?;
        }
        let weight = model.total_mass() * crate::sim::GRAVITY;
        let (q0, _) = read_state(&world, &d)?;
        let p0 = d.point_position(&q0, map.hat, &map.hat_com)?;
        let summary = WalkSummary {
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
            peak_joint_torque_nm: map.actuated.iter().map(|j| (j.clone(), 0.0)).collect(),
            joint_torques: BTreeMap::new(),
            joint_torques_by_phase: BTreeMap::new(),
            max_saturation_nm: 0.0,
            realtime_factor: 0.0,
            engine_realtime_factor: 0.0,
            body_weight_n: weight,
            simulated_s: 0.0,
            final_mean_vertical_force_n: 0.0,
            max_pad_compression_m: BTreeMap::new(),
            slip_gait: plan.as_ref().map(|p| GaitInfo::of(p.gait.last())),
            stop: None,
            samples: Vec::new(),
        };
        let walker = Walker {
            options: o.clone(),
            target: TorsoTarget {
                com: [p0.x, p0.z],
                com_vel: [0.0; 2],
                com_acc: [0.0; 2],
                theta0: plan.as_ref().map_or(0.0, GaitPlan::theta0),
            },
            model,
            d,
            map,
            p0,
            flat_angle,
            landed: None,
            machine,
            plan,
            stopping: None,
            stop_step: None,
            starting,
            swing_plan: None,
            last_qdd: None,
            last_cop: [None, None],
            step: 0,
            summary,
            torques: Default::default(),
            contacts: ContactCounter::default(),
            sq: 0.0,
            nsq: 0,
            fz_sum: 0.0,
            fz_n: 0,
        };
        Ok((walker, world))
    }

    /// The model this walker controls.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Names of the six actuated joints, in the order of [`WalkSample::tau`].
    pub fn actuated(&self) -> &[String; 6] {
        &self.map.actuated
    }

    /// Whether the run has stopped (fall or controller failure): `control` then does nothing.
    pub fn stopped(&self) -> bool {
        self.summary.fell || self.summary.stop_reason.is_some()
    }

    /// Changes the walk's gait to `to` over `steps` (1 to [`MAX_CHANGE_STEPS`]) steps, each
    /// on its own SLIP limit cycle as in a [`GaitChange`], from the first step not yet
    /// committed: the step under way and the one a planned swing lands in keep their
    /// timing and foot points. `to`'s torso
    /// lean and landing are not used (the walk's are kept). Refused, the walk unchanged,
    /// when not walking on the SLIP or stopping, with `steps` out of range, or when a step's
    /// SLIP has no walking cycle.
    pub fn change_gait(&mut self, to: GaitSpec, steps: usize) -> Result<()> {
        if self.stopping.is_some() || self.stopped() {
            return Err(ControlError::Model("change of gait: the walk is stopping or has stopped".into()));
        }
        let Some(plan) = self.plan.as_mut() else {
            return Err(ControlError::Model("change of gait: not walking on the SLIP".into()));
        };
        let now = self.step as f64 * self.options.dt + plan.t0;
        let landing = plan.swing.map(|(_, f)| plan.gait.step_at(f.t_start + f.duration + plan.t0 - 1e-6));
        let kept = plan.gait.step_at(now).max(landing.unwrap_or(0)).max(0);
        (plan.gait, plan.specs) = changed_after(&plan.gait, &plan.specs, kept, &to, steps, self.map.hat_mass)?;
        self.summary.slip_gait = Some(GaitInfo::of(plan.gait.last()));
        Ok(())
    }

    /// One control step: contact and spring passes, sensing, the phase machine, the
    /// control model solve (Eqs. 5.44–5.70) and the joint torques applied to `world`,
    /// which the caller then advances ([`World::advance`]). `None` once the model has
    /// fallen or the controller failed ([`WalkSummary::stop_reason`] says which).
    pub fn control(&mut self, world: &mut World) -> Result<Option<WalkSample>> {
        if self.stopped() {
            return Ok(None);
        }
        let Walker {
            options: o,
            model,
            d,
            map,
            p0,
            flat_angle,
            target,
            landed,
            machine,
            swing_plan,
            last_qdd,
            last_cop,
            plan,
            stopping,
            stop_step,
            starting,
            step,
            summary: s,
            torques,
            contacts,
            sq,
            nsq,
            fz_sum,
            fz_n,
        } = self;
        let (model, d, map, p0) = (&*model, &*d, &*map, *p0);
        let t = *step as f64 * o.dt;
        world.contact_pass();
        world.spring_pass();
        let (q, v) = read_state(world, d)?;
        let fl = foot_loads(world);
        let (loads, cop) = (fl.load, fl.cop);
        contacts.update(t, loads);
        // Foot model: flat (pinned at both pads) only while both its heel and
        // forefoot carry load; a foot with one pad loaded is the rigid foot
        // pinned at its COP (Fig. 5.8E). Pinning an unloaded pad lets the model
        // pull on the ground: a foot being unloaded keeps a ground couple that
        // the zero-force share cannot remove (its forefoot carried 15–56 N to
        // the end of the ramp, then a hip-torque step at release), and a stance
        // foot rolled onto its forefoot is modelled as still flat.
        let flat = [0, 1].map(|k| fl.pads[k].iter().all(|&f| f > PAD_LOADED_N));
        // Planned shares of the double-stance load (Eqs. 5.65–5.67 weights):
        // equal in quiet standing. (Measured loads as weights feed back on
        // themselves: the more loaded leg is told to push harder.)
        let mut share = [1.0, 1.0];
        // One kinematic pass at the measured state serves the torso state and the velocity
        // projection (which reads only its poses), one mass matrix the projection and solve.
        let kin = d.kinematics(&q, Some(&v))?;
        let mass = kin.mass_matrix();
        let (pos, vel) = feedback::torso_state_of(&kin, map)?;

        // Fall detection: HAT COM height or torso angle out of range.
        if pos[1] < 0.9 || pos[2].abs() > 0.6 {
            s.fell = true;
            s.stop_reason = Some(format!("fell at t = {t:.3} s (HAT COM z = {:.3} m, torso {:.3} rad)", pos[1], pos[2]));
            return Ok(None);
        }

        // Scenario: unloading ramp and release.
        let mut scale = [1.0, 1.0];
        let mut sharing = Sharing::HipWrench;
        let mut release = None;
        if let Some((leg, release_s, unload_s, _)) = o.scenario.lift()
            && t >= release_s
            && matches!(machine.phase, Phase::Double { .. })
            && swing_plan.is_none()
            && landed.is_none()
        {
            let r = ((t - release_s) / unload_s).clamp(0.0, 1.0);
            // Minimum-jerk ramp of the leg's ground-force share, 1 → 0.
            scale[leg] = 1.0 - min_jerk(r).0;
            sharing = Sharing::GroundForce;
            if r >= 1.0 {
                release = Some(leg);
            }
        }
        // After touchdown: the leading leg's ground-force share ramps 0 → 1
        // (continuous with swing, where it carried nothing) while the COM
        // reference moves to the middle of the new base of support; the feet
        // share the ground moments too (`Sharing::GroundWrench`), so neither
        // foot is driven onto its toe or heel while the other has room.
        if let (Some((lead, t_td, x0, x1)), Scenario::Step { shift_s, .. }) = (*landed, o.scenario) {
            let r = (t - t_td) / shift_s;
            let (b, db, ddb) = min_jerk(r);
            if r < 1.0 {
                scale[lead] = b;
            }
            sharing = Sharing::GroundWrench;
            target.com[0] = x0 + (x1 - x0) * b;
            target.com_vel[0] = if r < 1.0 { (x1 - x0) * db / shift_s } else { 0.0 };
            target.com_acc[0] = if r < 1.0 { (x1 - x0) * ddb / (shift_s * shift_s) } else { 0.0 };
        }
        // Walking on the SLIP: the reference COM (with its velocity and acceleration,
        // Eqs. 5.44–5.45), the double-stance shares (each leg's SLIP vertical force,
        // which starts from zero at the SLIP's touchdown and returns to zero at its
        // lift-off, so the load hand-over is continuous) and the release of the trailing
        // leg when the SLIP lifts it.
        if let Some(p) = plan.as_ref() {
            let g = p.gait.sample(t + p.t0);
            target.com = g.com;
            target.com_vel = g.vel;
            target.com_acc = g.acc;
            share = g.load.map(|f| f.max(0.0));
            sharing = match o.double_stance_forces {
                DoubleStanceForces::Parallel => Sharing::GroundWrench,
                // Each SLIP leg's slope, foot point (on the ground) to mass; a leg the
                // SLIP has in the air has no load share, so its slope does not matter.
                DoubleStanceForces::SlipLegs => Sharing::SlipLegs { slope: g.cop.map(|f| f.map_or(0.0, |x| (g.com[0] - x) / g.com[1])) },
            };
            if let Phase::Double { leading } = machine.phase {
                release = (0..2).find(|&k| g.foot[k].is_none() && Some(k) != leading);
            }
        }
        // Starting from standing: the pendulum reference from rest to the SLIP's lift-off
        // state, the shares the lever rule of its COP between the feet; no leg is released
        // until the SLIP lifts the trailing one.
        if let Some(st) = starting.as_ref().filter(|st| t < st.set_off + st.reference.duration()) {
            let (x, xd, xdd, cop) = st.reference.sample(t - st.set_off);
            let (z, zd, zdd) = st.height(t - st.set_off);
            target.com = [x, z];
            target.com_vel = [xd, zd];
            target.com_acc = [xdd, zdd];
            let [c_trail, c_lead] = st.centres;
            let w = ((cop - c_trail) / (c_lead - c_trail)).clamp(0.0, 1.0);
            share[st.lead] = w;
            share[1 - st.lead] = 1.0 - w;
            release = None;
            // The pendulum's shares, not the SLIP legs': parallel forces.
            sharing = Sharing::GroundWrench;
        }
        // Stopping: the capture-point loop sets the horizontal acceleration (its own
        // feedback, so no COM error term) and the shares, the height is held, and no leg is
        // released.
        let mut capture = None;
        if let Some((lead, cs)) = stopping.as_mut() {
            let c = cs.command(t, pos[0], vel[0], o.dt);
            target.com = [pos[0], cs.height];
            target.com_vel = [vel[0], 0.0];
            target.com_acc = [c.acc_x, 0.0];
            share[*lead] = c.lead_share;
            share[1 - *lead] = 1.0 - c.lead_share;
            release = None;
            // The capture loop's shares, not the SLIP legs': parallel forces.
            sharing = Sharing::GroundWrench;
            capture = Some(c);
        }
        let swing_phase =
            swing_plan.map(|(_, p)| p.phase(t)).or_else(|| plan.as_ref().and_then(|p| p.swing).map(|(_, f)| f.phase(t))).unwrap_or(0.0);
        match machine.update(loads, swing_phase, release) {
            Transition::LiftOff(leg) => {
                let lm = &map.legs[leg];
                let qj = [0, 1, 2].map(|j| q[lm.q[j]]);
                let vj = [0, 1, 2].map(|j| v[lm.v[j]]);
                let aj = last_qdd.as_ref().map(|a| [0, 1, 2].map(|j| a[lm.v[j]])).unwrap_or([0.0; 3]);
                match o.scenario {
                    Scenario::OneLeg { swing_s, lift_hip, lift_knee, .. } => {
                        let goal = [lift_hip, lift_knee, -(lift_hip + lift_knee)];
                        *swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.0; 3])));
                    }
                    Scenario::Step { swing_s, step_length, .. } => {
                        let goal = heel_strike_posture(model, d, map, &q, leg, step_length)?;
                        // Clearance: extra hip and knee flexion mid-swing.
                        *swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.35, -0.8, 0.25])));
                    }
                    Scenario::Walk(_) => {
                        let p = plan.as_mut().expect("a walk has a gait plan");
                        let tg = t + p.t0;
                        let (t_td, foot) = p.gait.next_touchdown(tg, leg);
                        let ankle = d.point_position(&q, map.legs[leg].hindfoot, &Point3::origin())?;
                        let angle = -d.body_pose(&q, map.legs[leg].hindfoot)?.rotation.scaled_axis().y;
                        // The landing foot is the next step's stance foot: that step's foot point.
                        let mut land = foot - p.spec(p.gait.step_at(t_td) + 1).foot_point;
                        machine.landing = o.landing;
                        if let Some(ws) = o.stop.filter(|ws| s.steps_completed + 1 == ws.step) {
                            // The stopping step puts its foot's centre at the FPE (or the capture
                            // point) of the SLIP's touchdown state, each evaluated for the
                            // hand-over.
                            let g = p.gait.sample(t_td);
                            let at_touchdown = MassState { pos: g.com, vel: g.vel, acc: g.acc };
                            let capture = stop::handover_capture(at_touchdown, ws.params.handover_s, ws.params.gravity)?;
                            let fpe = match ws.params.placement {
                                StopPlacement::Fpe => stop::fpe_after_handover(
                                    at_touchdown,
                                    ws.params.handover_s,
                                    map.hat_mass,
                                    model.bodies[map.hat].inertia.inertia_com[(1, 1)],
                                    ws.params.gravity,
                                )?,
                                StopPlacement::CapturePoint => None,
                            };
                            *stop_step = Some(StopStep {
                                fpe_ahead_of_com_m: fpe.map(|x| x - g.com[0]),
                                capture_ahead_of_com_m: capture - g.com[0],
                            });
                            land = fpe.unwrap_or(capture) - p.geometry.centre_ahead_of_ankle;
                            // Its swing is not the reference's: it lands where it meets the
                            // ground.
                            machine.landing = Landing::OnContact;
                        }
                        let to = [land, p.geometry.ankle_height - SWING_LANDING_DEPTH, p.landing_angle(*flat_angle)];
                        p.swing =
                            Some((leg, FootSwing::new(t, (t_td - tg).max(MIN_SWING_S), [ankle.x, ankle.z, angle], to, SWING_CLEARANCE)));
                    }
                    Scenario::Stand => {}
                }
            }
            Transition::Touchdown(lead) => {
                s.double_stance_phases += 1;
                s.steps_completed += 1;
                s.max_com_tracking_error_by_step_m.push(0.0);
                s.touchdowns.push(TouchdownAt { time_s: t, hat_com_x_m: pos[0] });
                *swing_plan = None;
                if let Some(p) = plan.as_mut() {
                    p.swing = None;
                    if let Some(ws) = o.stop.filter(|ws| s.steps_completed == ws.step) {
                        // The stop starts: the capture loop on the two feet as they landed.
                        let (lead_centre, trail_centre) = (foot_mid_x(d, map, model, &q, lead), foot_mid_x(d, map, model, &q, 1 - lead));
                        let g = p.gait.sample(t + p.t0);
                        let now = MassState { pos: [pos[0], pos[1]], vel: [vel[0], vel[1]], acc: g.acc };
                        let rest = stop::handover_capture(now, ws.params.handover_s, ws.params.gravity)?;
                        let cs = CaptureStop::new(
                            ws.params,
                            trail_centre,
                            lead_centre,
                            STOP_FOOT_MARGIN * p.geometry.half_span,
                            g.com[1],
                            t,
                            rest,
                        )?;
                        s.stop = Some(StopSummary {
                            touchdown_s: t,
                            step_length_m: lead_centre - trail_centre,
                            capture_point_ahead_of_lead_centre_m: stop::capture_point(pos[0], vel[0], cs.omega()) - lead_centre,
                            final_com_speed_mps: vel[0].hypot(vel[1]),
                            final_com_from_feet_middle_m: pos[0] - 0.5 * (lead_centre + trail_centre),
                            final_loads_n: loads,
                            aimed: stop_step.unwrap_or(StopStep { fpe_ahead_of_com_m: None, capture_ahead_of_com_m: rest - pos[0] }),
                            standing: false,
                        });
                        *stopping = Some((lead, cs));
                    }
                } else {
                    // COM reference: to the middle of the two ankles.
                    let ankle = |k: usize| d.point_position(&q, map.legs[k].hindfoot, &Point3::origin()).map(|p| p.x);
                    let mid = 0.5 * (ankle(0)? + ankle(1)?) + (p0.x - ankle(1 - lead)?);
                    *landed = Some((lead, t, target.com[0], mid));
                }
            }
            Transition::None => {}
        }

        // In double stance after a touchdown, a foot that is not flat (the
        // landing foot on its heel, or either foot rocked onto a pad) is turned
        // back to flat under control: a foot on one pin turns freely in the
        // control model, an uncontrolled mode that let the landed foot tip
        // toe-up about its heel and the trailing foot roll over its toe. One
        // foot at a time (its row replaces the moment share), the leading
        // foot first (the step's landed leg, or a walk's leading leg).
        let lead = match (machine.phase, *landed) {
            (Phase::Double { .. }, Some((lead, ..))) => Some(lead),
            (Phase::Double { leading }, None) if plan.is_some() => leading,
            _ => None,
        };
        let rolling = lead.and_then(|lead| [lead, 1 - lead].into_iter().find(|&k| !flat[k]));

        // Leg tasks.
        let mut legs = [LegTask::Stance { cop: [0.0; 2], load: 0.0, flat: false }; 2];
        for k in 0..2 {
            let swinging = matches!(machine.phase, Phase::Single { stance } if stance != k);
            legs[k] = if rolling == Some(k) {
                // Heel or toe rocker: pinned at the COP, the foot turned to flat
                // by a critically damped PD on its angle (ω = 20 rad/s).
                let hf = map.legs[k].hindfoot;
                let phi = -kin.body_pose(hf)?.rotation.scaled_axis().y;
                let rate = -kin.frame_velocity(hf, &Point3::origin())?[4];
                let x = cop[k].or(last_cop[k]).unwrap_or_else(|| foot_mid_x(d, map, model, &q, k));
                last_cop[k] = Some(x);
                let foot_acc = -400.0 * (phi - *flat_angle) - 40.0 * rate;
                LegTask::Rolling { cop: [x, 0.0], load: share[k] * scale[k], foot_acc }
            } else if swinging {
                let lm = &map.legs[k];
                let qj = [0, 1, 2].map(|j| q[lm.q[j]]);
                let vj = [0, 1, 2].map(|j| v[lm.v[j]]);
                let reference = match plan.as_ref() {
                    Some(p) => match p.swing_reference(t, o.dt) {
                        Some(r) => r,
                        None => {
                            s.stop_reason = Some(format!("swing of leg {k} out of reach at t = {t:.3} s"));
                            return Ok(None);
                        }
                    },
                    None => swing_plan.expect("a swinging leg has a plan").1.sample(t),
                };
                LegTask::Swing { qdd: swing::computed_torque_acceleration(&o.gains, &reference, &qj, &vj) }
            } else {
                let x = match cop[k] {
                    Some(x) => x,
                    None => last_cop[k].unwrap_or_else(|| foot_mid_x(d, map, model, &q, k)),
                };
                last_cop[k] = Some(x);
                LegTask::Stance { cop: [x, 0.0], load: share[k] * scale[k], flat: flat[k] }
            };
        }
        if let Phase::Single { .. } = machine.phase {
            s.single_stance_s += o.dt;
        }

        let acc = feedback::commanded_torso_acceleration(&o.gains, target, &pos, &vel);
        let vc = feedback::project_velocity_of(&kin, &mass, map, &v, &legs)?;
        let solved =
            kin.with_velocity(&vc).map_err(ControlError::from).and_then(|k| feedback::solve_with_mass(&k, &mass, map, acc, &legs, sharing));
        let sol = match solved {
            Ok(sol) => sol,
            Err(e) => {
                s.stop_reason = Some(format!("controller failed at t = {t:.3} s: {e}"));
                return Ok(None);
            }
        };
        *last_qdd = Some(sol.qdd.clone());
        let mut tau = sol.tau;
        // Rapier's rigid contact has no pad modes to damp (there the damping only fights
        // the solver's own corrections: 42 of 73 gaits walked with it, 55 without).
        if o.gains.contact_damping != [0.0; 3] && !o.rigid_contact {
            let damping = feedback::contact_mode_damping(map, &v, &vc, o.gains.contact_damping);
            for k in 0..2 {
                for j in 0..3 {
                    tau[k][j] += damping[k][j];
                }
            }
        }
        // A walk's double stances before its start sets off and from its stop's touchdown
        // on are standing, not steps.
        let standing =
            matches!(machine.phase, Phase::Double { .. }) && (starting.as_ref().is_some_and(|st| t < st.set_off) || stopping.is_some());
        for k in 0..2 {
            let phase = if standing { LegPhase::Standing } else { LegPhase::of(machine.phase, k) };
            for j in 0..3 {
                let name = &map.actuated[3 * k + j];
                let applied = world.apply_joint_torque(name, tau[k][j])?;
                torques.add(phase, j, tau[k][j], applied);
                s.max_saturation_nm = s.max_saturation_nm.max((applied - tau[k][j]).abs());
                let peak = s.peak_joint_torque_nm.get_mut(name).expect("joint");
                *peak = peak.max(applied.abs());
            }
        }
        let err = ((pos[0] - target.com[0]).powi(2) + (pos[1] - target.com[1]).powi(2)).sqrt();
        s.max_com_tracking_error_m = s.max_com_tracking_error_m.max(err);
        if let Some(step) = s.max_com_tracking_error_by_step_m.last_mut() {
            *step = step.max(err);
        }
        s.max_torso_error_rad = s.max_torso_error_rad.max((pos[2] - target.theta0).abs());
        *sq += err * err;
        *nsq += 1;
        if t >= o.duration_s - 0.5 {
            *fz_sum += loads[0] + loads[1];
            *fz_n += 1;
        }
        for (pad, f) in world.pads.iter().chain(&world.rigid_pads).zip(world.pad_forces()) {
            // (The name is cloned only the first time: this runs every control step.)
            match s.max_pad_compression_m.get_mut(&pad.name) {
                Some(deepest) => *deepest = deepest.max(f.depth),
                None => {
                    s.max_pad_compression_m.insert(pad.name.clone(), f.depth.max(0.0));
                }
            }
        }
        let weight = s.body_weight_n;
        if let (Some((_, cs)), Some(st)) = (stopping.as_ref(), s.stop.as_mut()) {
            st.final_com_speed_mps = vel[0].hypot(vel[1]);
            st.final_com_from_feet_middle_m = pos[0] - 0.5 * (cs.lead_centre + cs.trail_centre);
            st.final_loads_n = loads;
            st.standing = st.final_com_speed_mps < 0.01 && loads.iter().all(|&f| f > 0.25 * weight && f < 0.75 * weight);
        }
        let sample = WalkSample {
            t,
            com: [pos[0], pos[1]],
            com_ref: target.com,
            torso: pos[2],
            torso_ref: target.theta0,
            loads,
            horizontal: fl.horizontal,
            pads: fl.pads,
            tau,
            joints: [0, 1].map(|k| [0, 1, 2].map(|j| q[map.legs[k].q[j]])),
            cop,
            phase: machine.phase,
            capture,
        };
        if o.sample_every > 0 && *step % o.sample_every == 0 {
            s.samples.push(sample.clone());
        }
        Ok(Some(sample))
    }

    /// Call after the world has advanced past a [`Walker::control`] step.
    pub fn advanced(&mut self) {
        self.step += 1;
    }

    /// The run's summary so far; `realtime_factor` is left for the caller, who knows the
    /// wall time.
    pub fn summary(&self) -> WalkSummary {
        let mut s = self.summary.clone();
        s.simulated_s = self.step as f64 * self.options.dt;
        s.rms_com_tracking_error_m = if self.nsq > 0 { (self.sq / self.nsq as f64).sqrt() } else { 0.0 };
        s.final_mean_vertical_force_n = if self.fz_n > 0 { self.fz_sum / self.fz_n as f64 } else { 0.0 };
        let body_mass = s.body_weight_n / crate::sim::GRAVITY;
        s.joint_torques = self.torques.stats(body_mass);
        s.joint_torques_by_phase = self.torques.stats_by_phase(body_mass);
        let td: Vec<(f64, f64)> = s.touchdowns.iter().map(|t| (t.time_s, t.hat_com_x_m)).collect();
        let steady = gait_metrics::last_steps(&td, STEADY_STEPS);
        s.mean_speed_mps = steady.map(|m| m.mean_speed_mps);
        s.step_length_m = steady.map(|m| m.step_length_m);
        s.cadence_steps_per_min = steady.map(|m| m.cadence_steps_per_min);
        s.contacts_per_stance = self.contacts.max_per_stance();
        s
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
