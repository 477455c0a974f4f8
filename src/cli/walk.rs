//! `walk`: the 11-dof sagittal model on its volumetric feet under torso-tracking control
//! (Ch. 5.5). The settings are `scenario::walk::Walk`: flags here are shortcuts for its keys.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use gaitlab::control::stop::StopPlacement;
use gaitlab::control::walk::{self, DoubleStanceForces};
use gaitlab::range::parse_name;
use gaitlab::scenario::walk::{Contact, LandingRule, Mode, Preset, Reference, Start, Walk};

use super::output::{OutputArgs, stage};
use super::scenario::ScenarioArgs;
use crate::shortcuts;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct WalkArgs {
    /// `2`: the sagittal model (`urdf/sagittal11.urdf`, torso tracking of a SLIP
    /// reference); `3`: the 3D humanoid (`urdf/humanoid3d.urdf`) walking on a velocity
    /// command, its steps placed by the capture point [default: 2].
    #[arg(long, value_name = "2|3", value_parser = clap::value_parser!(u8).range(2..=3), help_heading = "Mode")]
    pub dim: Option<u8>,
    /// --dim 3: turning rate (degrees per second, positive to the left), up to ±45.
    #[arg(long, value_name = "DEG_S", help_heading = "Mode")]
    pub turn_rate: Option<f64>,
    /// --dim 3: sideways speed (m/s, positive to the left), up to ±0.2.
    #[arg(long, value_name = "M_S", help_heading = "Mode")]
    pub sideways: Option<f64>,
    /// --dim 3: a 0.1 s push at the pelvis while walking, `NS@DEG@S`: impulse (N s), from
    /// this many degrees off the walking direction (90: to the left), this many seconds
    /// after the walk begins; repeatable.
    #[arg(long, value_name = "NS@DEG@S", help_heading = "Mode")]
    pub push: Vec<String>,
    /// --dim 3: a new command once this many steps are taken, `STEPS:SPEED[:DEG_S[:M_S]]`
    /// (speed, turning rate, sideways speed; e.g. `10:1.2`, `20:1.0:15`); repeatable.
    #[arg(long, value_name = "STEPS:SPEED[:DEG_S[:M_S]]", help_heading = "Mode")]
    pub then: Vec<String>,
    /// --dim 3: the ground, `flat`, `slope:DEG` (rising along +x beyond the first 0.6 m)
    /// or `bumps:M` (random heights within ±M on a 0.1 m grid) [default: flat].
    #[arg(long, value_name = "flat|slope:DEG|bumps:M", value_parser = |s: &str| s.parse::<gaitlab::sim::terrain::Terrain>(), help_heading = "Simulation")]
    pub ground: Option<gaitlab::sim::terrain::Terrain>,
    /// `stand` (quiet standing), `step` (one step from standing and stop) or `walk`
    /// [default: walk].
    #[arg(long, value_name = "stand|step|walk", value_parser = parse_name::<Mode>, help_heading = "Mode")]
    pub mode: Option<Mode>,
    /// Walk: steps to take, 2 or more (--dim 3: 1 or more) [default: 20].
    #[arg(long, help_heading = "Mode")]
    pub steps: Option<usize>,
    /// Walk: begin from `standing` (quiet standing on the SLIP's double-stance feet) or
    /// `in-motion` (mid single stance, moving with the SLIP) [default: standing].
    #[arg(long, value_name = "standing|in-motion", value_parser = parse_name::<Start>, help_heading = "Mode")]
    pub start: Option<Start>,
    /// Walk: stop on the last touchdown and stand on both feet.
    #[arg(long, help_heading = "Mode")]
    pub stop: bool,
    /// With --stop: put the stopping foot at the foot placement estimator (`fpe`, Eqs.
    /// 6.1–6.9 for the load hand-over) or at the capture point (`capture-point`) [default: fpe].
    #[arg(long, value_name = "fpe|capture-point", value_parser = parse_name::<StopPlacement>, help_heading = "Mode")]
    pub stop_at: Option<StopPlacement>,
    /// A gait ready to walk, in place of the gait options: `default` (0.6 m/s), `brisk`
    /// (1.0 m/s) or `fast` (1.2 m/s, reached from standing through `brisk`).
    #[arg(long, value_name = "default|brisk|fast", value_parser = parse_name::<Preset>, help_heading = "Gait")]
    pub gait: Option<Preset>,
    /// Walking speed of the SLIP reference (m/s) [default: 0.6; with --dim 3, 0.8].
    #[arg(long, help_heading = "Gait")]
    pub speed: Option<f64>,
    /// The reference: `point` (the point-foot SLIP of the --slip-* options) or `human`
    /// (a roller-foot SLIP chosen from --speed with human step length and cadence; without
    /// --slip-rest-length, the first of 1.25, 1.27, 1.29, 1.23 m the model starts from)
    /// [default: point].
    #[arg(long, value_name = "point|human", value_parser = parse_name::<Reference>, help_heading = "Gait")]
    pub reference: Option<Reference>,
    /// SLIP leg rest length, HAT COM to ground (m).
    #[arg(long, help_heading = "Gait")]
    pub slip_rest_length: Option<f64>,
    /// SLIP leg stiffness (N/m).
    #[arg(long, help_heading = "Gait")]
    pub slip_stiffness: Option<f64>,
    /// Angle between the SLIP's legs at touchdown (rad): with the stiffness it sets the
    /// step length and the double-stance time.
    #[arg(long, help_heading = "Gait")]
    pub slip_leg_angle: Option<f64>,
    /// Where the SLIP's foot point sits on the flat foot, ahead of the ankle (m).
    #[arg(long, help_heading = "Gait")]
    pub slip_foot_point: Option<f64>,
    /// Forward lean of the torso held while walking (rad).
    #[arg(long, help_heading = "Gait")]
    pub torso_lean: Option<f64>,
    /// Toe-down pitch of the swing foot at each landing, from flat (rad; negative: heel first).
    #[arg(long, help_heading = "Gait")]
    pub landing_toe_down: Option<f64>,
    /// How each double stance splits the ground force: `parallel` forces, or `slip-legs`,
    /// each foot's force leaning like its SLIP leg toward the mass.
    #[arg(long, value_name = "parallel|slip-legs", value_parser = parse_name::<DoubleStanceForces>, help_heading = "Gait")]
    pub double_stance_forces: Option<DoubleStanceForces>,
    /// When a walking step's swing foot counts as landed: `on-contact` (its first contact
    /// late in the swing) or `planned` (at the reference's touchdown, or once it carries
    /// 40 N: no touch-and-go on the default gait) [default: on-contact].
    #[arg(long, value_name = "on-contact|planned", value_parser = parse_name::<LandingRule>, help_heading = "Gait")]
    pub landing: Option<LandingRule>,
    /// Begin on the gait at this speed (m/s) and change to the walk's over --change-steps.
    #[arg(long, help_heading = "Gait")]
    pub start_speed: Option<f64>,
    /// With --start-speed: begin on the default gait's SLIP (rest length, stiffness, leg
    /// angle, foot point) instead of the walk's.
    #[arg(long, requires = "start_speed", help_heading = "Gait")]
    pub start_on_default_slip: bool,
    /// With --start-speed: steps over which the speed changes [default: 4].
    #[arg(long, requires = "start_speed", help_heading = "Gait")]
    pub change_steps: Option<usize>,
    /// Planar gait model URDF [default: urdf/sagittal11.urdf].
    #[arg(long, help_heading = "Simulation")]
    pub model: Option<PathBuf>,
    /// Foot contact: the model's pads (`volumetric`), Table A.2's Hunt–Crossley points at
    /// the pad spheres (`hunt-crossley`), or Rapier's rigid contact (`rigid`).
    #[arg(long, value_name = "volumetric|hunt-crossley|rigid", value_parser = parse_name::<Contact>, help_heading = "Simulation")]
    pub contact: Option<Contact>,
    /// Control and physics step (s), 1e-4 to 5e-3 [default: 0.001] (`--dim 3`: 5e-4 to
    /// 5e-3; the 3D walker holds at 1 ms, its pads throw the feet off at 2 ms).
    #[arg(long, help_heading = "Simulation")]
    pub dt: Option<f64>,
    /// Simulated time (s) [default: what the mode needs].
    #[arg(long, help_heading = "Simulation")]
    pub seconds: Option<f64>,
    /// Compare the walk's stances with the measured human stance in this OpenSim `.sto`
    /// (e.g. `tests/data/referenceGRF.sto`): `grf_comparison` in the summary.
    #[arg(long, value_name = "FILE", help_heading = "Simulation")]
    pub reference_grf: Option<PathBuf>,
    /// Write `time_s,left_vertical_n,left_horizontal_n,right_vertical_n,right_horizontal_n`
    /// at every step to this CSV file.
    #[arg(long, value_name = "FILE", help_heading = "Outputs")]
    pub grf_csv: Option<PathBuf>,
    /// Write, at every step, time, each foot's vertical and horizontal force and centre of
    /// pressure, and each leg's hip, knee and ankle angles (rad) and torques (N m) to this
    /// CSV file, with a header row (`--dim 3`: each foot's force x, y, z and COP x, y, every
    /// actuated joint's angle and torque, the COM and the heading).
    #[arg(long, value_name = "FILE", help_heading = "Outputs")]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Bodies and pads are recorded every this many steps (50 Hz, a display rate); tracking and forces every step.
pub(super) const SNAPSHOT_EVERY: usize = 20;

pub fn walk(a: &WalkArgs) -> anyhow::Result<()> {
    if a.dim == Some(3) {
        return super::walk3d::walk3d(a);
    }
    if let Some((flag, _)) = [
        ("--turn-rate", a.turn_rate.is_some()),
        ("--sideways", a.sideways.is_some()),
        ("--push", !a.push.is_empty()),
        ("--then", !a.then.is_empty()),
        ("--ground", a.ground.is_some()),
    ]
    .iter()
    .find(|(_, g)| *g)
    {
        anyhow::bail!("{flag} is a flag of the 3D walker: add --dim 3");
    }
    let (stop, on_default) = (a.stop.then_some(true), a.start_on_default_slip.then_some(true));
    let (mut s, _) = a.scenario.load::<Walk>(shortcuts! {
        "mode" => a.mode, "steps" => a.steps, "start" => a.start, "stop" => stop, "stop_at" => a.stop_at,
        "gait" => a.gait, "speed" => a.speed, "reference" => a.reference, "slip.rest_length" => a.slip_rest_length, "slip.stiffness" => a.slip_stiffness,
        "slip.leg_angle" => a.slip_leg_angle, "slip.foot_point" => a.slip_foot_point, "torso_lean" => a.torso_lean,
        "landing_toe_down" => a.landing_toe_down, "double_stance_forces" => a.double_stance_forces, "landing" => a.landing,
        "change.from_speed" => a.start_speed, "change.on_default_slip" => on_default, "change.steps" => a.change_steps,
        "model" => a.model, "contact" => a.contact, "dt" => a.dt, "seconds" => a.seconds, "reference_grf" => a.reference_grf,
    })?;
    let opts = s.options()?;
    // The echo names the rest length a human reference took (`Walk::options` chooses one
    // when the default's start fails), so that it reads back as this run.
    if let (walk::Scenario::Walk(spec), Reference::Human, None) = (opts.scenario, s.reference, s.gait) {
        s.slip.rest_length = spec.rest_length;
    }
    let (model, _, map) = walk::load_model(&opts)?;
    if let Some(path) = &s.reference_grf {
        gaitlab::experiments::reference_grf::read_sto(path)?;
    }
    // The walk's gait (its limit cycle) before any output file: a gait that does not
    // exist fails here.
    walk::Walker::new(&opts)?;
    let csv_file = stage(a.grf_csv.as_ref())?;
    let table_file = stage(a.csv.as_ref())?;
    let mut table = table_file.as_ref().map(|f| csv_writer(f, &walk::WalkSample::csv_header())).transpose()?;
    let mut csv = csv_file
        .as_ref()
        .map(|f| csv_writer(f, "time_s,left_vertical_n,left_horizontal_n,right_vertical_n,right_horizontal_n"))
        .transpose()?;
    // The recording's view frames the walk: x from the start to the fastest gait's speed
    // over the walk's time (the planar walker walks along x, its body a 1.8 m box).
    let path = match opts.scenario {
        walk::Scenario::Walk(spec) => {
            let fastest =
                opts.planned_changes.iter().map(|c| c.to.speed).chain(opts.gait_change.map(|c| c.from.speed)).fold(spec.speed, f64::max);
            Some(([0.0, 0.0, 0.0], [fastest * opts.duration_s, 0.0, 1.8]))
        }
        _ => None,
    };
    let rec = a.output.recorder_framing("gaitlab walk", path)?;
    let bar = super::output::progress(opts.duration_s, opts.dt, a.output.json);
    let mut error: Option<String> = None;
    let mut k = 0usize;
    let report = s.run_options_with(&opts, |world, sample| {
        bar.inc(1);
        if let Some((path, w)) = &mut table
            && let Err(e) = writeln!(w, "{}", sample.csv_row())
        {
            error.get_or_insert(format!("writing {}: {e}", path.display()));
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
    for (path, mut w) in csv.into_iter().chain(table) {
        w.flush().with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(e) = error {
        anyhow::bail!(e);
    }
    if let Some(e) = &report.grf_comparison_error {
        eprintln!("gaitlab walk: no GRF comparison: {e}");
    }
    a.output.finish(Some(&s), &report, rec, csv_file.into_iter().chain(table_file))?;
    if !a.output.json {
        super::output::emit(&torque_table(&report.summary))?;
    }
    Ok(())
}

/// A CSV file at its staged path, its header row written: the file's name for messages
/// and the writer.
fn csv_writer<'a>(
    staged: &'a super::staged::Staged,
    header: &str,
) -> anyhow::Result<(&'a std::path::Path, std::io::BufWriter<std::fs::File>)> {
    let file = std::fs::File::create(staged.path()).with_context(|| format!("creating {}", staged.target().display()))?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(w, "{header}")?;
    Ok((staged.target(), w))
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
