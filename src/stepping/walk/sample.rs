//! One control step of a 3D walk as a gait lab records it: each foot's ground force and
//! centre of pressure, every actuated joint's angle and commanded torque, the COM and the
//! heading (the rows of `gaitlab walk --dim 3 --csv`); and [`GaitLab`], which gathers the
//! feet's loads over a walk into contacts per stance and the stance's vertical-force shape
//! (the two humps of human walking), with the sagittal walker's measures
//! (`control::gait_metrics`, `experiments::reference_grf`).

use super::Walker3d;
use crate::control::gait_metrics::ContactCounter;
use crate::experiments::reference_grf::{self, MeasuredGrf, StanceShape};
use crate::sim::dim3::World;
use crate::stepping::{Humanoid, Result, SteppingError};

/// One step's record.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkSample3d {
    pub t: f64,
    /// Each foot's summed pad force (world x, y, z; N).
    pub force: [[f64; 3]; 2],
    /// Each foot's centre of pressure (world x, y; m), `None` while it carries no load.
    pub cop: [Option<[f64; 2]>; 2],
    /// Angle (rad) and commanded torque (N m, before saturation) of each actuated joint,
    /// in `Humanoid::actuated` order.
    pub joints: Vec<f64>,
    pub torques: Vec<f64>,
    /// Whole-body COM (x, y, z) and the commanded heading and torso yaw (rad).
    pub com: [f64; 3],
    pub heading: f64,
    pub torso_yaw: f64,
}

impl WalkSample3d {
    /// The state after the world's last step: its pad forces, joints, and the walker's
    /// last command and telemetry.
    pub fn read(world: &World, h: &Humanoid, w: &Walker3d) -> Result<WalkSample3d> {
        let forces = world.pad_forces();
        let foot = |i: usize| {
            let pads: Vec<_> = h.feet[i].pads.iter().filter_map(|p| forces.get(p.world_pad)).collect();
            let f = pads.iter().map(|p| p.force()).sum::<nalgebra::Vector3<f64>>();
            let n: f64 = pads.iter().map(|p| p.normal_force.z).sum();
            let cop = (n > 1e-9).then(|| {
                let c = pads.iter().map(|p| p.cop.coords * p.normal_force.z).sum::<nalgebra::Vector3<f64>>() / n;
                [c.x, c.y]
            });
            ([f.x, f.y, f.z], cop)
        };
        let (left, right) = (foot(0), foot(1));
        let (q, _) = h.state(world)?;
        let mut torques = w.last_torques.clone();
        torques.resize(h.actuated.len(), 0.0);
        Ok(WalkSample3d {
            t: world.time(),
            force: [left.0, right.0],
            cop: [left.1, right.1],
            joints: h.actuated.iter().map(|a| q[a.q_index]).collect(),
            torques,
            com: w.telemetry.com,
            heading: w.heading(),
            torso_yaw: w.telemetry.torso_yaw,
        })
    }

    /// The CSV header: time, per foot force and COP, per joint angle and torque (named by
    /// the model's joints), COM, heading and torso yaw.
    pub fn csv_header(h: &Humanoid) -> String {
        let mut cols = vec!["time_s".to_string()];
        for side in ["left", "right"] {
            cols.extend(["fx_n", "fy_n", "fz_n", "cop_x_m", "cop_y_m"].map(|c| format!("{side}_{c}")));
        }
        cols.extend(h.actuated.iter().map(|a| format!("{}_rad", a.name)));
        cols.extend(h.actuated.iter().map(|a| format!("{}_nm", a.name)));
        cols.extend(["com_x_m", "com_y_m", "com_z_m", "heading_rad", "torso_yaw_rad"].map(String::from));
        cols.join(",")
    }

    /// One CSV row in [`WalkSample3d::csv_header`]'s order (a foot's COP empty while it is
    /// unloaded).
    pub fn csv_row(&self) -> String {
        let mut out = format!("{:.4}", self.t);
        for (f, cop) in self.force.iter().zip(&self.cop) {
            out += &format!(",{:.3},{:.3},{:.3}", f[0], f[1], f[2]);
            match cop {
                Some([x, y]) => out += &format!(",{x:.5},{y:.5}"),
                None => out += ",,",
            }
        }
        for v in self.joints.iter().chain(&self.torques) {
            out += &format!(",{v:.5}");
        }
        out += &format!(",{:.5},{:.5},{:.5},{:.5},{:.5}", self.com[0], self.com[1], self.com[2], self.heading, self.torso_yaw);
        out
    }
}

/// The feet's vertical loads over a walk, as a force plate under each foot would read
/// them.
#[derive(Clone, Debug, Default)]
pub struct GaitLab {
    contacts: ContactCounter,
    time: Vec<f64>,
    loads: [Vec<f64>; 2],
}

/// Stances shorter than this are not a stance (s).
const MIN_STANCE_S: f64 = 0.2;

impl GaitLab {
    /// The vertical loads (N) of both feet at `t`.
    pub fn add(&mut self, t: f64, loads: [f64; 2]) {
        self.contacts.update(t, loads);
        self.time.push(t);
        for (series, l) in self.loads.iter_mut().zip(loads) {
            series.push(l);
        }
    }

    /// The index of the first sample at or after `from` (s).
    fn first_at(&self, from: f64) -> usize {
        self.time.partition_point(|&t| t < from)
    }

    /// Most separate contacts of one foot in one stance (1: every landing clean).
    pub fn contacts_per_stance(&self) -> usize {
        self.contacts.max_per_stance()
    }

    /// The humps and valley of the mean vertical force of the complete stances that begin
    /// after `from` (s), in body weights of `weight_n`; `None` without a complete stance.
    pub fn stance_shape(&self, from: f64, weight_n: f64) -> Option<StanceShape> {
        let k = self.first_at(from);
        let profiles: Vec<_> =
            self.loads.iter().flat_map(|l| reference_grf::stances(&self.time[k..], &l[k..], weight_n, MIN_STANCE_S)).collect();
        reference_grf::mean_profile(&profiles).map(|p| reference_grf::shape(&p))
    }

    /// The walk's stances after `from` against the measured human stance in `reference`.
    pub fn compare(&self, reference: &MeasuredGrf, from: f64, weight_n: f64) -> Result<reference_grf::GrfComparison> {
        let k = self.first_at(from);
        reference_grf::compare(reference, &self.time[k..], [&self.loads[0][k..], &self.loads[1][k..]], weight_n, 0.0)
            .map_err(|e| SteppingError::Invalid(format!("comparing the walk's ground forces: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::GaitLab;

    /// A force plate's record at 1 kHz: the left foot touches for 15 ms, lifts for 50 ms
    /// and lands for a half-sine stance of 0.6 s peaking at 1.2 body weights; the right
    /// foot lands cleanly after it.
    fn lab(weight: f64) -> GaitLab {
        let mut lab = GaitLab::default();
        let stance =
            |t: f64, t0: f64| if (t0..t0 + 0.6).contains(&t) { 1.2 * weight * (std::f64::consts::PI * (t - t0) / 0.6).sin() } else { 0.0 };
        for i in 0..2000 {
            let t = i as f64 * 1e-3;
            let tap = if (0.1..0.115).contains(&t) { 0.2 * weight } else { 0.0 };
            lab.add(t, [tap + stance(t, 0.165), stance(t, 1.0)]);
        }
        lab
    }

    #[test]
    fn a_touch_and_go_is_two_contacts_in_one_stance() {
        assert_eq!(lab(800.0).contacts_per_stance(), 2);
    }

    #[test]
    fn a_half_sine_stance_has_its_peak_in_the_middle_and_no_valley() {
        let w = 800.0;
        let s = lab(w).stance_shape(0.0, w).expect("complete stances");
        // The tap is not a stance (shorter than 0.2 s); both stances are the half sine.
        for (peak, at) in [(s.first_peak_bw, s.first_peak_at), (s.second_peak_bw, s.second_peak_at)] {
            assert!((peak - 1.2).abs() < 0.01 && (at - 0.5).abs() < 0.03, "peak {peak} at {at}");
        }
        assert!((s.valley_bw - 1.2).abs() < 0.01, "valley {}", s.valley_bw);
        // From after the left stance, only the right one counts.
        assert!(lab(w).stance_shape(0.9, w).is_some() && lab(w).stance_shape(1.7, w).is_none());
    }
}
