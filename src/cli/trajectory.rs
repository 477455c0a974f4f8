//! `trajectory-walk`: the thesis's Ch. 3 joint-trajectory walker (`control::trajectory`).

use clap::Args;
use gaitlab::control::trajectory::{self, FootContact, TrajectoryOptions};
use gaitlab::range::parse_name;

use super::output::OutputArgs;
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct TrajectoryArgs {
    /// Steps (touchdowns) to walk [default: 10, as each evaluation of Sec. 3.5].
    #[arg(long)]
    pub steps: Option<usize>,
    /// Target speed (m/s), also the start speed [default: the nominal gait's, 0.6].
    #[arg(long)]
    pub speed: Option<f64>,
    /// `hunt-crossley` (the model's two points per foot, Table A.2) or `volumetric`
    /// (Table B.1's spheres there) [default: hunt-crossley].
    #[arg(long, value_name = "hunt-crossley|volumetric", value_parser = parse_name::<FootContact>)]
    pub contact: Option<FootContact>,
    /// Print the nominal gait (Eq. 3.3 fitted to the torso-tracking walker) and how well
    /// the series fits, and run nothing.
    #[arg(long)]
    pub nominal: bool,
    /// Write each control step (time, stride time and rate, HAT pitch and set angle, base
    /// position and speed, foot loads, joint angles and targets) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(serde::Serialize)]
struct NominalReport {
    period_s: f64,
    speed_mps: f64,
    pitch_rad: f64,
    start_phase: f64,
    fit_rms_rad: [f64; 3],
}

pub fn trajectory_walk(a: &TrajectoryArgs) -> anyhow::Result<()> {
    if a.nominal {
        let (s, _) = a.scenario.load::<TrajectoryOptions>(shortcuts! { "speed" => a.speed })?;
        let n = match s.gait_source {
            trajectory::GaitSource::Designed => {
                trajectory::designed_gait(&gaitlab::model::load_file(s.model_path(), &Default::default())?, s.speed)?
            }
            trajectory::GaitSource::TorsoWalker => trajectory::nominal_from_walker()?,
        };
        let report = NominalReport {
            period_s: n.period_s,
            speed_mps: n.speed,
            pitch_rad: n.pitch,
            start_phase: n.start_phase,
            fit_rms_rad: n.fit_rms_rad,
        };
        return a.output.finish(None::<&TrajectoryOptions>, &report, None, []);
    }
    let (s, _) = a.scenario.load::<TrajectoryOptions>(shortcuts! { "steps" => a.steps, "speed" => a.speed, "contact" => a.contact })?;
    let file = super::output::stage(a.csv.as_ref())?;
    let mut text = String::new();
    if file.is_some() {
        let joints = ["hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"];
        text = format!(
            "time_s,stride_s,rate,pitch_rad,pitch_set_rad,x_m,speed_mps,left_n,right_n,{},{}\n",
            joints.map(|j| format!("{j}_rad")).join(","),
            joints.map(|j| format!("{j}_target_rad")).join(",")
        );
    }
    let summary = trajectory::run_with(&s, |_, x| {
        if file.is_some() {
            use std::fmt::Write;
            let row: Vec<String> = [x.t, x.stride, x.rate, x.pitch, x.pitch_set, x.x, x.speed, x.loads[0], x.loads[1]]
                .into_iter()
                .chain(x.angles.iter().flatten().copied())
                .chain(x.targets.iter().flatten().copied())
                .map(|v| format!("{v:.5}"))
                .collect();
            let _ = writeln!(text, "{}", row.join(","));
        }
    })?;
    if let Some(f) = &file {
        std::fs::write(f.path(), &text)?;
    }
    a.output.finish(Some(&s), &summary, None, file)
}
