//! Reduced-model gaits: COM paths (model and SLIP reference), legs, ground
//! reaction forces and joint torques, on the `sim_time` timeline.

use super::{GRF_SCALE, RecordError, Recorder, sagittal};
use crate::reduced::GaitSample;

const LEGS: [&str; 2] = ["left", "right"];

/// Logs every sample of a reduced-model run.
pub fn log_gait(rec: &Recorder, samples: &[GaitSample]) -> Result<(), RecordError> {
    let s = &rec.stream;
    let com_path: Vec<[f32; 3]> = samples.iter().map(|x| sagittal(x.com)).collect();
    let ref_path: Vec<[f32; 3]> = samples.iter().map(|x| sagittal(x.com_ref)).collect();
    s.log_static("slip/com_path", &rerun::LineStrips3D::new([com_path]))?;
    s.log_static("slip/reference_com_path", &rerun::LineStrips3D::new([ref_path]))?;
    for x in samples {
        rec.set_time(x.t);
        s.log("slip/com", &rerun::Points3D::new([sagittal(x.com)]).with_radii([0.03]))?;
        s.log("slip/reference_com", &rerun::Points3D::new([sagittal(x.com_ref)]).with_radii([0.02]))?;
        let strips: Vec<Vec<[f32; 3]>> =
            x.legs.iter().filter(|l| !l.is_empty()).map(|l| l.iter().map(|p| sagittal(*p)).collect()).collect();
        s.log("slip/legs", &rerun::LineStrips3D::new(strips))?;
        for (leg, name) in LEGS.iter().enumerate() {
            if let Some(c) = x.contacts[leg] {
                let f = x.grf[leg];
                s.log(
                    format!("slip/grf/{name}"),
                    &rerun::Arrows3D::from_vectors([[f[0] as f32 * GRF_SCALE, 0.0, f[1] as f32 * GRF_SCALE]]).with_origins([sagittal(c)]),
                )?;
            } else {
                s.log(format!("slip/grf/{name}"), &rerun::Clear::flat())?;
            }
            rec.scalar(&format!("slip/grf/{name}_vertical_n"), x.grf[leg][1])?;
            rec.scalar(&format!("slip/grf/{name}_horizontal_n"), x.grf[leg][0])?;
            for (j, joint) in ["hip", "knee", "ankle"].iter().enumerate() {
                rec.scalar(&format!("slip/torque/{name}_{joint}_nm"), x.torques[leg][j])?;
            }
        }
        rec.scalar("slip/torso_rad", x.torso)?;
        let e = [x.com[0] - x.com_ref[0], x.com[1] - x.com_ref[1]];
        rec.scalar("slip/com_error_m", (e[0] * e[0] + e[1] * e[1]).sqrt())?;
    }
    Ok(())
}
