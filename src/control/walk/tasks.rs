//! Each leg's task in the control model this step, from the phase and the feet's
//! measured loads: a stance foot pinned flat or at its centre of pressure, a foot turned
//! back to flat under control, or a swing leg on its computed-torque reference.

use super::modes::ModeState;
use super::walker::{Body, Sensed};
use super::*;
use crate::control::Result;
use crate::control::feedback::LegTask;
use crate::control::phase::Phase;
use crate::control::swing;
use crate::dynamics::Kinematics;

/// The two legs' tasks; `Err(reason)` inside when a swing's reference is out of reach.
pub(super) fn leg_tasks(
    o: &WalkOptions,
    b: &Body,
    m: &mut ModeState,
    s: &Sensed,
    kin: &Kinematics,
    load: [f64; 2],
) -> Result<std::result::Result<[LegTask; 2], String>> {
    let (model, d, map) = (&b.model, &b.d, &b.map);
    // In double stance after a touchdown, a foot that is not flat (the landing foot on its
    // heel, or either foot rocked onto a pad) is turned back to flat under control: a foot
    // on one pin turns freely in the control model, an uncontrolled mode that let the
    // landed foot tip toe-up about its heel and the trailing foot roll over its toe. One
    // foot at a time (its row replaces the moment share), the leading foot first (the
    // step's landed leg, or a walk's leading leg).
    let lead = match (m.machine.phase, m.landed) {
        (Phase::Double { .. }, Some(l)) => Some(l.lead),
        (Phase::Double { leading }, None) if m.plan.is_some() => leading,
        _ => None,
    };
    let rolling = lead.and_then(|lead| [lead, 1 - lead].into_iter().find(|&k| !s.flat[k]));
    let mut legs = [LegTask::Stance { cop: [0.0; 2], load: 0.0, flat: false }; 2];
    for k in 0..2 {
        let swinging = matches!(m.machine.phase, Phase::Single { stance } if stance != k);
        legs[k] = if rolling == Some(k) {
            // Heel or toe rocker: pinned at the COP, the foot turned to flat by a
            // critically damped PD on its angle (ω = 20 rad/s).
            let hf = map.legs[k].hindfoot;
            let phi = -kin.body_pose(hf)?.rotation.scaled_axis().y;
            let rate = -kin.frame_velocity(hf, &nalgebra::Point3::origin())?[4];
            let x = s.feet.cop[k].or(m.last_cop[k]).unwrap_or_else(|| foot_mid_x(d, map, model, &s.q, k));
            m.last_cop[k] = Some(x);
            let foot_acc = -400.0 * (phi - b.flat_angle) - 40.0 * rate;
            LegTask::Rolling { cop: [x, 0.0], load: load[k], foot_acc }
        } else if swinging {
            let lm = &map.legs[k];
            let qj = [0, 1, 2].map(|j| s.q[lm.q[j]]);
            let vj = [0, 1, 2].map(|j| s.v[lm.v[j]]);
            let reference = match m.plan.as_ref() {
                Some(p) => match p.swing_reference(s.t, o.dt) {
                    Some(r) => r,
                    None => return Ok(Err(format!("swing of leg {k} out of reach at t = {:.3} s", s.t))),
                },
                None => m.swing_plan.expect("a swinging leg has a plan").1.sample(s.t),
            };
            LegTask::Swing { qdd: swing::computed_torque_acceleration(&o.gains, &reference, &qj, &vj) }
        } else {
            let x = match s.feet.cop[k] {
                Some(x) => x,
                None => m.last_cop[k].unwrap_or_else(|| foot_mid_x(d, map, model, &s.q, k)),
            };
            m.last_cop[k] = Some(x);
            LegTask::Stance { cop: [x, 0.0], load: load[k], flat: s.flat[k] }
        };
    }
    Ok(Ok(legs))
}
