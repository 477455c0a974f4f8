//! `walk`: the 11-dof sagittal model on its volumetric feet under torso-tracking control
//! (Ch. 5.5, issue 6). What runs today: quiet standing (`--steps 0`) and gait initiation,
//! one step and stop (`--steps 1`). `--steps 2` or more follows the SLIP's walking limit
//! cycle from a start in motion (0.6–1.0 m/s on the pads within 1 cm of the SLIP, 1.2 m/s
//! within 3 cm; within 1 cm at 1.2 m/s on `--contact rigid`), `--gait fast` reaches 1.2 m/s
//! from standing within 1 cm on the pads, and `--stop` ends the walk standing on both feet
//! (see
//! `control::walk` and `control::stop` for what was measured).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use gaitlab::control::gait::GaitSpec;
use gaitlab::control::stop::StopPlacement;
use gaitlab::control::walk::{self, DoubleStanceForces, GaitChange, Scenario, WalkOptions};
use gaitlab::experiments::reference_grf;

use super::output::{OutputArgs, stage};
use gaitlab::range::parse_name;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct WalkArgs {
    /// Planar gait model URDF (default urdf/sagittal11.urdf).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Steps to take: 0 stands still, 1 starts from standing, steps with the right leg and
    /// stops; 2 or more walk on the SLIP's limit cycle from a start in motion
    /// (20 steps at the default 0.6 m/s; 1.2 m/s with `--gait fast`, see the README).
    #[arg(long, default_value_t = 1)]
    pub steps: usize,
    /// After the walk's steps, stop in the double stance of the last touchdown (the
    /// capture point brought to rest over the leading foot, then to the middle of the
    /// feet) and stand; for `--steps` 2 or more.
    #[arg(long)]
    pub stop: bool,
    /// Where `--stop` puts the stopping step's foot: `fpe`, at the foot placement estimator
    /// (thesis Eqs. 6.1–6.9, evaluated for the load hand-over; the capture point where it
    /// has no root), or `capture-point`, at the linear inverted pendulum's capture point
    /// after the hand-over.
    #[arg(long, value_name = "fpe|capture-point", value_parser = parse_name::<StopPlacement>, default_value = "fpe", requires = "stop")]
    pub stop_at: StopPlacement,
    /// Begin the walk from quiet standing in the SLIP's double-stance stance (the body
    /// gathered into the walk by the pendulum over the feet) instead of already moving;
    /// for `--steps` 2 or more.
    #[arg(long)]
    pub from_standing: bool,
    /// A gait ready to walk, in place of `--speed`, the `--slip-…` options and
    /// `--double-stance-forces`: `default` (0.6 m/s), `brisk` (1.0 m/s, forces like the
    /// SLIP legs) or `fast` (1.2 m/s, within 1 cm of the SLIP: it starts from standing and
    /// speeds up through `brisk`, its 13th step the first at 1.2 m/s); for `--steps` 2 or
    /// more.
    #[arg(long, value_enum, conflicts_with_all = ["speed", "start_speed", "slip_rest_length", "slip_stiffness", "slip_leg_angle", "slip_foot_point", "torso_lean", "landing_toe_down", "double_stance_forces"])]
    pub gait: Option<GaitPreset>,
    /// Walking speed of the SLIP reference (m/s), for `--steps` 2 or more.
    #[arg(long, default_value_t = GaitSpec::default().speed)]
    pub speed: f64,
    /// Begin the walk (and a start from standing) at this speed (m/s) and change to
    /// `--speed` over `--change-steps` steps, each on its own SLIP limit cycle; for
    /// `--steps` 2 or more.
    #[arg(long)]
    pub start_speed: Option<f64>,
    /// With `--start-speed`: begin on the default gait's SLIP (rest length, stiffness, leg
    /// angle, foot point) instead of the walk's, changing those to the walk's too.
    #[arg(long, requires = "start_speed")]
    pub start_on_default_slip: bool,
    /// Steps over which `--start-speed` changes to `--speed`.
    #[arg(long, default_value_t = 4, requires = "start_speed")]
    pub change_steps: usize,
    /// SLIP leg rest length, HAT COM to ground (m), for `--steps` 2 or more.
    #[arg(long, default_value_t = GaitSpec::default().rest_length)]
    pub slip_rest_length: f64,
    /// SLIP leg stiffness (N/m), for `--steps` 2 or more.
    #[arg(long, default_value_t = GaitSpec::default().stiffness)]
    pub slip_stiffness: f64,
    /// Angle between the SLIP's legs at touchdown (rad), for `--steps` 2 or more: with the
    /// stiffness it sets the step length and the double-stance time.
    #[arg(long, default_value_t = GaitSpec::default().leg_angle)]
    pub slip_leg_angle: f64,
    /// Where the SLIP's foot point sits on the flat foot, ahead of the ankle (m).
    #[arg(long, default_value_t = GaitSpec::default().foot_point)]
    pub slip_foot_point: f64,
    /// Forward lean of the torso held while walking (rad), for `--steps` 2 or more.
    #[arg(long, default_value_t = GaitSpec::default().torso_lean)]
    pub torso_lean: f64,
    /// Toe-down pitch of the swing foot at each landing, from flat (rad; negative: heel
    /// first), for `--steps` 2 or more.
    #[arg(long, default_value_t = GaitSpec::default().landing_toe_down)]
    pub landing_toe_down: f64,
    /// How each double stance of a walk splits the ground force between the feet:
    /// `parallel` forces, or `slip-legs`, each foot's force leaning like its SLIP leg toward
    /// the mass (lower hip torques from 0.6 to 1.0 m/s; 1.2 m/s gaits begun in motion fall
    /// with it, `--gait fast` uses it); for `--steps` 2 or more.
    #[arg(long, value_name = "parallel|slip-legs", value_parser = parse_name::<DoubleStanceForces>, default_value = "parallel")]
    pub double_stance_forces: DoubleStanceForces,
    /// Control and physics step (s): the controller and the world both run at this step.
    /// At 0.5 and 0.25 ms the default gait needs `--landing-toe-down 0.03` (see
    /// `control::walk`).
    #[arg(long, default_value_t = WalkOptions::default().dt)]
    pub dt: f64,
    /// Simulated time (s; default 4 for a step, 2 for standing).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Foot contact: the model's own pads (`volumetric`, Table B.1 in sagittal11), Table
    /// A.2's Hunt–Crossley points at the same pad spheres (`hunt-crossley`), or Rapier's
    /// own rigid contact on the pad spheres (`rigid`; its friction forces are not read
    /// back, so the GRF file's horizontal columns are zero).
    #[arg(long, value_enum, default_value_t = FootContact::Volumetric)]
    pub contact: FootContact,
    /// Write `time_s,left_vertical_n,left_horizontal_n,right_vertical_n,right_horizontal_n`
    /// at every step to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub grf_csv: Option<PathBuf>,
    /// Compare the walk's vertical ground forces, stance by stance, with the measured
    /// human half gait cycle in this OpenSim `.sto` file (e.g.
    /// `tests/data/referenceGRF.sto`): `grf_comparison` in the summary gives
    /// both stances' humps and valley and their RMS difference.
    #[arg(long, value_name = "FILE")]
    pub reference_grf: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The gaits `--gait` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GaitPreset {
    /// [`GaitSpec::default`], parallel double-stance forces.
    Default,
    /// [`GaitSpec::brisk`], forces leaning like the SLIP legs.
    Brisk,
    /// [`GaitSpec::fast`], reached from standing ([`WalkOptions::fast_from_standing`]).
    Fast,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FootContact {
    Volumetric,
    HuntCrossley,
    Rigid,
}

/// Bodies and pads are recorded every this many steps; tracking and forces every step.
const SNAPSHOT_EVERY: usize = 10;

pub fn walk(a: &WalkArgs) -> anyhow::Result<()> {
    let mut opts = match a.steps {
        0 => WalkOptions { scenario: Scenario::Stand, ..WalkOptions::default() },
        1 => WalkOptions::one_step(),
        n => {
            if !(a.speed.is_finite() && a.speed > 0.0) {
                anyhow::bail!("--speed {}: must be a positive speed in m/s", a.speed);
            }
            let spec = match a.gait {
                None => GaitSpec {
                    speed: a.speed,
                    rest_length: a.slip_rest_length,
                    stiffness: a.slip_stiffness,
                    leg_angle: a.slip_leg_angle,
                    foot_point: a.slip_foot_point,
                    torso_lean: a.torso_lean,
                    landing_toe_down: a.landing_toe_down,
                },
                Some(GaitPreset::Default) => GaitSpec::default(),
                // The fast walk is a walk on the brisk gait that changes to the fast one.
                Some(GaitPreset::Brisk | GaitPreset::Fast) => GaitSpec::brisk(),
            };
            let gait_change = match a.start_speed {
                None => None,
                Some(v) if !(v.is_finite() && v > 0.0) => anyhow::bail!("--start-speed {v}: must be a positive speed in m/s"),
                Some(_) if !(1..=walk::MAX_CHANGE_STEPS).contains(&a.change_steps) => {
                    anyhow::bail!("--change-steps {}: a change of speed takes 1 to {} steps", a.change_steps, walk::MAX_CHANGE_STEPS)
                }
                Some(speed) => {
                    let slip = if a.start_on_default_slip {
                        GaitSpec { torso_lean: spec.torso_lean, landing_toe_down: spec.landing_toe_down, ..GaitSpec::default() }
                    } else {
                        spec
                    };
                    Some(GaitChange { from: GaitSpec { speed, ..slip }, steps: a.change_steps })
                }
            };
            // The gait's period comes from the model's HAT mass: the model first.
            let mut model =
                WalkOptions { urdf: a.model.clone().unwrap_or_else(|| WalkOptions::default().urdf), gait_change, ..WalkOptions::default() };
            match a.gait {
                Some(GaitPreset::Fast) => model = model.on_the_way_to_fast(),
                Some(GaitPreset::Brisk) => model.double_stance_forces = DoubleStanceForces::SlipLegs,
                _ => model.double_stance_forces = a.double_stance_forces,
            }
            let o = if a.stop { model.walking_and_stopping(spec, n)? } else { model.walking(spec, n)? };
            if a.from_standing || a.gait == Some(GaitPreset::Fast) { o.starting_from_standing()? } else { o }
        }
    };
    let slip_legs = a.double_stance_forces != DoubleStanceForces::Parallel;
    if (a.stop || a.from_standing || a.start_speed.is_some() || slip_legs || a.gait.is_some()) && a.steps < 2 {
        anyhow::bail!(
            "--stop, --from-standing, --start-speed, --double-stance-forces and --gait shape a walk: they need --steps 2 or more (--steps 1 starts from standing and stops)"
        );
    }
    if let Some(ws) = opts.stop.as_mut() {
        ws.params.placement = a.stop_at;
    }
    match a.contact {
        FootContact::Volumetric => {}
        FootContact::HuntCrossley => opts.pads = Some(gaitlab::model::pads::PadParams::HUNT_CROSSLEY),
        FootContact::Rigid => opts.rigid_contact = true,
    }
    if let Some(model) = &a.model {
        opts.urdf = model.clone();
    }
    opts.dt = gaitlab::range::within("--dt (s)", a.dt, walk::MIN_DT_S, walk::MAX_DT_S)?;
    if let Some(seconds) = a.seconds {
        if !(seconds.is_finite() && seconds > 0.0) {
            anyhow::bail!("--seconds {seconds}: must be a positive number of seconds");
        }
        opts.duration_s = seconds;
    }
    // Loaded here too (the runner loads it again, a fraction of a millisecond) so that a bad
    // model fails before any output file is created.
    let (model, _, map) = walk::load_model(&opts)?;
    let reference = match &a.reference_grf {
        Some(path) => Some(reference_grf::read_sto(path)?),
        None => None,
    };
    // The walk's gait (its limit cycle) before any output file: a gait that does not
    // exist fails here.
    walk::Walker::new(&opts)?;
    let csv_file = stage(a.grf_csv.as_ref())?;
    let mut csv = match &csv_file {
        Some(staged) => {
            let file = std::fs::File::create(staged.path()).with_context(|| format!("creating {}", staged.target().display()))?;
            let mut w = std::io::BufWriter::new(file);
            writeln!(w, "time_s,left_vertical_n,left_horizontal_n,right_vertical_n,right_horizontal_n")?;
            Some((staged.target(), w))
        }
        None => None,
    };
    let (mut time, mut loads) = (Vec::new(), [Vec::new(), Vec::new()]);
    let rec = a.output.recorder("gaitlab walk")?;
    let bar = super::output::progress(opts.duration_s, opts.dt, a.output.json);
    let mut error: Option<String> = None;
    let mut k = 0usize;
    let summary = walk::run_with(&opts, |world, sample| {
        bar.inc(1);
        if reference.is_some() {
            time.push(sample.t);
            for f in 0..2 {
                loads[f].push(sample.loads[f]);
            }
        }
        if let Some((path, w)) = &mut csv {
            let [lv, rv] = sample.loads;
            let [lh, rh] = sample.horizontal;
            if let Err(e) = writeln!(w, "{:.4},{lv:.3},{lh:.3},{rv:.3},{rh:.3}", sample.t) {
                error.get_or_insert(format!("writing {}: {e}", path.display()));
            }
        }
        #[cfg(feature = "rerun")]
        if let Some(rec) = &rec {
            use gaitlab::record::walk::{log_stick_figure, log_walk_sample};
            let go = || -> Result<(), gaitlab::record::RecordError> {
                if k.is_multiple_of(SNAPSHOT_EVERY) {
                    let s = world.snapshot();
                    rec.log_snapshot(&s)?;
                    log_stick_figure(rec, &s, &model)?;
                }
                log_walk_sample(rec, sample, &map.actuated)
            };
            if let Err(e) = go() {
                error.get_or_insert(format!("recording failed: {e}"));
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (&rec, world, &model, &map);
        k += 1;
    })?;
    bar.finish_and_clear();
    if let Some((path, mut w)) = csv {
        w.flush().with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(e) = error {
        anyhow::bail!(e);
    }
    // A walk that ended before a whole stance still reports how it ended.
    let grf_comparison =
        reference.and_then(|r| match reference_grf::compare(&r, &time, [&loads[0], &loads[1]], summary.body_weight_n, GRF_SMOOTHING_S) {
            Ok(c) => Some(c),
            Err(e) => {
                eprintln!("gaitlab walk: no GRF comparison with {}: {e}", r.source.display());
                None
            }
        });
    a.output.finish(&WalkReport { summary: &summary, grf_comparison }, rec, csv_file)?;
    if !a.output.json {
        super::output::emit(&torque_table(&summary))?;
    }
    Ok(())
}

/// The commanded torques' 95th percentiles by phase and joint kind (N m per kg, beside
/// human walking's peaks), the lines a reader compares with the thesis's human ranges.
fn torque_table(s: &gaitlab::control::walk::WalkSummary) -> String {
    let kinds = gaitlab::control::torques::JOINT_KINDS;
    let mut out = format!("\n{:<44}{}\n", "commanded torque, 95th percentile (N m/kg)", kinds.map(|k| format!("{k:>6}")).join(""));
    let rows = std::iter::once(("whole walk", &s.joint_torques)).chain(s.joint_torques_by_phase.iter().map(|(p, t)| (p.as_str(), t)));
    for (name, t) in rows {
        out +=
            &format!("  {name:<42}{}\n", kinds.map(|k| t.get(k).map_or("     -".into(), |x| format!("{:6.2}", x.p95_nm_per_kg))).join(""));
    }
    let human = gaitlab::control::torques::HUMAN_WALKING_PEAK_NM_PER_KG.map(|x| format!("{x:6.2}")).join("");
    out + &format!("  {:<42}{human}\n", "human walking peak")
}

/// The model's loads are smoothed over this before their stances are compared (s): the
/// pads' 30 Hz bounce is not in force-plate data sampled at about 100 Hz.
const GRF_SMOOTHING_S: f64 = 0.03;

/// The walk's summary, with the GRF comparison when one was asked for.
#[derive(serde::Serialize)]
struct WalkReport<'a> {
    #[serde(flatten)]
    summary: &'a walk::WalkSummary,
    #[serde(skip_serializing_if = "Option::is_none")]
    grf_comparison: Option<reference_grf::GrfComparison>,
}
