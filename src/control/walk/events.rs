//! The phase events and what they change: a lift-off plans the swing (a one-leg lift, a
//! single step's heel strike, or the SLIP's next foot point, the stopping step's at the
//! foot placement estimator); a touchdown counts the step and starts the shift of a single
//! step or the capture-point stop.

use nalgebra::Point3;

use super::modes::{Landed, ModeState};
use super::walker::{Body, Sensed};
use super::*;
use crate::control::Result;
use crate::control::phase::Landing;
use crate::control::stop::{self, CaptureStop, MassState, StopPlacement};
use crate::control::swing::{FootSwing, SwingTrajectory};

impl ModeState {
    /// Leg `leg` has lifted off at `t`: plan its swing.
    pub(super) fn on_liftoff(&mut self, o: &WalkOptions, b: &Body, s: &Sensed, leg: usize, steps_completed: usize) -> Result<()> {
        let (t, q, v) = (s.t, &s.q, &s.v);
        let (model, d, map) = (&b.model, &b.d, &b.map);
        let lm = &map.legs[leg];
        let qj = [0, 1, 2].map(|j| q[lm.q[j]]);
        let vj = [0, 1, 2].map(|j| v[lm.v[j]]);
        let aj = self.last_qdd.as_ref().map(|a| [0, 1, 2].map(|j| a[lm.v[j]])).unwrap_or([0.0; 3]);
        match o.scenario {
            Scenario::OneLeg { swing_s, lift_hip, lift_knee, .. } => {
                let goal = [lift_hip, lift_knee, -(lift_hip + lift_knee)];
                self.swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.0; 3])));
            }
            Scenario::Step { swing_s, step_length, .. } => {
                let goal = heel_strike_posture(model, d, map, q, leg, step_length)?;
                // Clearance: extra hip and knee flexion mid-swing.
                self.swing_plan = Some((leg, SwingTrajectory::plan(t, swing_s, qj, vj, aj, goal, [0.35, -0.8, 0.25])));
            }
            Scenario::Walk(_) => {
                let p = self.plan.as_mut().expect("a walk has a gait plan");
                let tg = t + p.t0;
                let (t_td, foot) = p.gait.next_touchdown(tg, leg);
                let ankle = d.point_position(q, map.legs[leg].hindfoot, &Point3::origin())?;
                let angle = -d.body_pose(q, map.legs[leg].hindfoot)?.rotation.scaled_axis().y;
                // The landing foot is the next step's stance foot: that step's foot point.
                let mut land = foot - p.spec(p.gait.step_at(t_td) + 1).foot_point;
                self.machine.landing = o.landing;
                if let Some(ws) = o.stop.filter(|ws| steps_completed + 1 == ws.step) {
                    // The stopping step puts its foot's centre at the FPE (or the capture
                    // point) of the SLIP's touchdown state, each evaluated for the hand-over.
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
                    self.stop_step =
                        Some(StopStep { fpe_ahead_of_com_m: fpe.map(|x| x - g.com[0]), capture_ahead_of_com_m: capture - g.com[0] });
                    land = fpe.unwrap_or(capture) - p.geometry.centre_ahead_of_ankle;
                    // Its swing is not the reference's: it lands where it meets the ground.
                    self.machine.landing = Landing::OnContact;
                }
                let to = [land, p.geometry.ankle_height - SWING_LANDING_DEPTH, p.landing_angle(b.flat_angle)];
                p.swing = Some((leg, FootSwing::new(t, (t_td - tg).max(MIN_SWING_S), [ankle.x, ankle.z, angle], to, SWING_CLEARANCE)));
            }
            Scenario::Stand => {}
        }
        Ok(())
    }

    /// Leg `lead` has landed at `t`: count the step; a walk's stopping step starts the
    /// capture-point stop, a single step the shift to the middle of the feet.
    pub(super) fn on_touchdown(&mut self, o: &WalkOptions, b: &Body, s: &Sensed, lead: usize, summary: &mut WalkSummary) -> Result<()> {
        let (t, q, pos, vel) = (s.t, &s.q, s.pos, s.vel);
        let (model, d, map) = (&b.model, &b.d, &b.map);
        summary.double_stance_phases += 1;
        summary.steps_completed += 1;
        summary.max_com_tracking_error_by_step_m.push(0.0);
        summary.touchdowns.push(TouchdownAt { time_s: t, hat_com_x_m: pos[0] });
        self.swing_plan = None;
        let Some(p) = self.plan.as_mut() else {
            // COM reference: to the middle of the two ankles.
            let ankle = |k: usize| d.point_position(q, map.legs[k].hindfoot, &Point3::origin()).map(|p| p.x);
            let mid = 0.5 * (ankle(0)? + ankle(1)?) + (b.p0.x - ankle(1 - lead)?);
            self.landed = Some(Landed { lead, t, from_x: self.rest.com[0], to_x: mid });
            return Ok(());
        };
        p.swing = None;
        let Some(ws) = o.stop.filter(|ws| summary.steps_completed == ws.step) else { return Ok(()) };
        // The stop starts: the capture loop on the two feet as they landed.
        let (lead_centre, trail_centre) = (foot_mid_x(d, map, model, q, lead), foot_mid_x(d, map, model, q, 1 - lead));
        let g = p.gait.sample(t + p.t0);
        let now = MassState { pos: [pos[0], pos[1]], vel: [vel[0], vel[1]], acc: g.acc };
        let rest = stop::handover_capture(now, ws.params.handover_s, ws.params.gravity)?;
        let cs = CaptureStop::new(ws.params, trail_centre, lead_centre, STOP_FOOT_MARGIN * p.geometry.half_span, g.com[1], t, rest)?;
        summary.stop = Some(StopSummary {
            touchdown_s: t,
            step_length_m: lead_centre - trail_centre,
            capture_point_ahead_of_lead_centre_m: stop::capture_point(pos[0], vel[0], cs.omega()) - lead_centre,
            final_com_speed_mps: vel[0].hypot(vel[1]),
            final_com_from_feet_middle_m: pos[0] - 0.5 * (lead_centre + trail_centre),
            final_loads_n: s.feet.load,
            aimed: self.stop_step.unwrap_or(StopStep { fpe_ahead_of_com_m: None, capture_ahead_of_com_m: rest - pos[0] }),
            standing: false,
        });
        self.stopping = Some((lead, cs));
        Ok(())
    }
}
