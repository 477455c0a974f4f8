//! The planar walker's telemetry (thesis Ch. 5.5, issue 6) on the `sim_time` timeline.
//!
//! Entity layout (bodies, pads and GRF arrows come from [`Recorder::log_snapshot`]):
//! - `world/skeleton`: a line from each body's frame origin to its children's (to its
//!   centre of mass for a body without children), the stick figure in the x–z plane;
//! - `world/walk/com`, `world/walk/com_ref`: the HAT COM and the reference it tracks;
//! - `walk/com/{x,z}_m`, `walk/com_ref/{x,z}_m`, `walk/error/com_m`,
//!   `walk/error/torso_rad`: tracking;
//! - `walk/torque/<joint>_nm`: commanded joint torques;
//! - `walk/grf/{left,right}_{vertical,horizontal}_n`: each foot's ground force.

use super::{RecordError, Recorder, sagittal};
use crate::control::walk::WalkSample;
use crate::model::Model;
use crate::sim::Snapshot;

const COM_COLOUR: [u8; 3] = [230, 60, 40];
const REFERENCE_COLOUR: [u8; 3] = [40, 120, 230];

/// Lines between body frame origins, from a snapshot's poses matched to `model` by name.
pub fn log_stick_figure(rec: &Recorder, s: &Snapshot, model: &Model) -> Result<(), RecordError> {
    let pose = |i: usize| s.bodies.iter().find(|b| b.name == model.bodies[i].name).map(|b| b.pose);
    super::log_skeleton_lines(rec, s.time, model, pose)
}

/// One control step's tracking, torques, joint angles and foot forces; `joints` names the
/// torques of `sample.tau` and the angles of `sample.joints` (left hip, knee, ankle, then
/// right).
pub fn log_walk_sample(rec: &Recorder, sample: &WalkSample, joints: &[String; 6]) -> Result<(), RecordError> {
    rec.set_time(sample.t);
    rec.stream.log("world/walk/com", &rerun::Points3D::new([sagittal(sample.com)]).with_radii([0.02]).with_colors([COM_COLOUR]))?;
    rec.stream
        .log("world/walk/com_ref", &rerun::Points3D::new([sagittal(sample.com_ref)]).with_radii([0.02]).with_colors([REFERENCE_COLOUR]))?;
    let error = ((sample.com[0] - sample.com_ref[0]).powi(2) + (sample.com[1] - sample.com_ref[1]).powi(2)).sqrt();
    for (path, value) in [
        ("walk/com/x_m", sample.com[0]),
        ("walk/com/z_m", sample.com[1]),
        ("walk/com_ref/x_m", sample.com_ref[0]),
        ("walk/com_ref/z_m", sample.com_ref[1]),
        ("walk/error/com_m", error),
        ("walk/error/torso_rad", sample.torso - sample.torso_ref),
        ("walk/grf/left_vertical_n", sample.loads[0]),
        ("walk/grf/left_horizontal_n", sample.horizontal[0]),
        ("walk/grf/right_vertical_n", sample.loads[1]),
        ("walk/grf/right_horizontal_n", sample.horizontal[1]),
    ] {
        rec.scalar(path, value)?;
    }
    if let Some(c) = &sample.capture {
        // The stop's capture-point loop: where the capture point is, where it is sent, and
        // the COP and leading-foot share that send it there.
        for (path, value) in [
            ("walk/stop/capture_point_m", c.capture_point),
            ("walk/stop/capture_target_m", c.target),
            ("walk/stop/cop_m", c.cop),
            ("walk/stop/lead_share", c.lead_share),
        ] {
            rec.scalar(path, value)?;
        }
        rec.stream.log(
            "world/walk/capture_point",
            &rerun::Points3D::new([sagittal([c.capture_point, 0.0])]).with_radii([0.015]).with_colors([REFERENCE_COLOUR]),
        )?;
    }
    for (k, leg) in sample.tau.iter().enumerate() {
        for (j, tau) in leg.iter().enumerate() {
            rec.scalar(&format!("walk/torque/{}_nm", joints[3 * k + j]), *tau)?;
            // The angles show the posture behind the torques (a crouched knee carries more).
            rec.scalar(&format!("walk/angle/{}_rad", joints[3 * k + j]), sample.joints[k][j])?;
        }
    }
    Ok(())
}
