//! The SLIP gait of a walk's steps: one gait, a change over steps at the start, and the
//! changes planned during the walk, each step's limit cycle searched from the one before.

use super::*;
use crate::control::feedback::ModelMap;
use crate::control::gait::{GaitSpec, SlipGait};
use crate::control::{ControlError, Result};

/// The SLIP gait a [`Scenario::Walk`] follows (an error for other scenarios).
pub fn walk_gait(o: &WalkOptions) -> Result<SlipGait> {
    let (_, _, map) = load_model(o)?;
    Ok(gait_of(o, &map)?.1)
}

/// The gaits of a walk's steps (step 0's first, then each of a change; the last goes on)
/// and the walk's SLIP gait.
pub(super) fn gait_of(o: &WalkOptions, map: &ModelMap) -> Result<(Vec<GaitSpec>, SlipGait)> {
    let Scenario::Walk(spec) = o.scenario else {
        return Err(ControlError::Model("not a walking scenario".into()));
    };
    let (mut specs, mut gait) = match o.gait_change {
        None => (vec![spec], spec_gait(&spec, map)?),
        Some(change) => first_change(change, &spec, map)?,
    };
    let mut after = -1;
    for c in &o.planned_changes {
        if c.after_step <= after {
            return Err(ControlError::BadOption {
                name: "walk planned_changes after_step".into(),
                value: c.after_step as f64,
                expected: "steps from 0 on, each later than the change before",
            });
        }
        after = c.after_step;
        (gait, specs) = changed_after(&gait, &specs, c.after_step, &c.to, c.steps, map.hat_mass)?;
    }
    Ok((specs, gait))
}

/// A walk's first steps on another gait ([`GaitChange`]): the gaits of its steps and the
/// SLIP gait.
pub(super) fn first_change(change: GaitChange, spec: &GaitSpec, map: &ModelMap) -> Result<(Vec<GaitSpec>, SlipGait)> {
    if !(1..=MAX_CHANGE_STEPS).contains(&change.steps) {
        return Err(ControlError::BadOption {
            name: "walk gait_change steps".into(),
            value: change.steps as f64,
            expected: CHANGE_STEPS_EXPECTED,
        });
    }
    let specs: Vec<GaitSpec> = (0..=change.steps as i64).map(|n| change.spec(spec, n)).collect();
    // One step's cycle at a time, each searched from the one before, so a missing cycle
    // is named by its step.
    let said = |n: usize, e: ControlError| {
        let g = &specs[n];
        ControlError::Model(format!(
            "change of gait: step {n} ({} m/s, rest length {} m, {} N/m, leg angle {} rad): {e}; another --change-steps puts the steps elsewhere",
            g.speed, g.rest_length, g.stiffness, g.leg_angle
        ))
    };
    let mut gait = spec_gait(&specs[0], map).map_err(|e| said(0, e))?;
    for (n, s) in specs.iter().enumerate().skip(1) {
        check_spec(s)?;
        gait = gait.changed_after(n as i64 - 1, &[(s.slip(map.hat_mass), s.speed)]).map_err(|e| said(n, e.into()))?;
    }
    Ok((specs, gait))
}

/// `gait` (with its steps' gaits `specs`) changed to `to` over `steps` steps after step
/// `kept`, from that step's gait, the steps' cycles searched together
/// ([`SlipGait::changed_after`]): the new SLIP gait and steps' gaits.
pub(super) fn changed_after(
    gait: &SlipGait,
    specs: &[GaitSpec],
    kept: i64,
    to: &GaitSpec,
    steps: usize,
    hat_mass: f64,
) -> Result<(SlipGait, Vec<GaitSpec>)> {
    if !(1..=MAX_CHANGE_STEPS).contains(&steps) {
        return Err(ControlError::BadOption {
            name: "walk change of gait steps".into(),
            value: steps as f64,
            expected: CHANGE_STEPS_EXPECTED,
        });
    }
    check_spec(to)?;
    let last = *specs.last().expect("a walk has a gait");
    let change = GaitChange { from: specs.get(kept.max(0) as usize).copied().unwrap_or(last), steps };
    let new: Vec<GaitSpec> = (1..=steps as i64).map(|j| change.spec(to, j)).collect();
    let cycles: Vec<_> = new.iter().map(|g| (g.slip(hat_mass), g.speed)).collect();
    let gait =
        gait.clone().changed_after(kept, &cycles).map_err(|e| ControlError::Model(format!("change of gait after step {kept}: {e}")))?;
    let mut out = specs.to_vec();
    out.resize(kept.max(0) as usize + 1, last);
    out.extend(new);
    Ok((gait, out))
}

/// The SLIP gait of one spec, its options checked.
pub(super) fn spec_gait(spec: &GaitSpec, map: &ModelMap) -> Result<SlipGait> {
    check_spec(spec)?;
    Ok(SlipGait::new(&spec.slip(map.hat_mass), spec.speed, 0, 0.0)?)
}

pub(super) fn check_spec(spec: &GaitSpec) -> Result<()> {
    let sizes = [
        ("walk speed", spec.speed),
        ("walk rest_length", spec.rest_length),
        ("walk stiffness", spec.stiffness),
        ("walk leg_angle", spec.leg_angle),
    ];
    crate::control::require_positive(&sizes, "a finite value above 0")?;
    // Angles that keep the foot a foot: a landing or a lean past 0.5 rad is not a gait.
    let angle = "a finite angle under 0.5 rad in magnitude";
    for (name, value, limit, expected) in [
        ("foot_point", spec.foot_point, f64::INFINITY, "a finite distance"),
        ("torso_lean", spec.torso_lean, 0.5, angle),
        ("landing_toe_down", spec.landing_toe_down, 0.5, angle),
    ] {
        if !(value.is_finite() && value.abs() < limit) {
            return Err(ControlError::BadOption { name: format!("walk {name}"), value, expected });
        }
    }
    let r = spec.roll_radius;
    if !(r.is_finite() && r >= 0.0 && r < 0.9 * spec.rest_length) {
        return Err(ControlError::BadOption { name: "walk roll_radius".into(), value: r, expected: "a radius from 0 to 0.9 rest lengths" });
    }
    Ok(())
}
