//! `walk --dim 3`: the 3D humanoid walking on a velocity command (issue 20), steps placed
//! by the capture point (`stepping::walk`). The sagittal walker's gait flags do not apply
//! and are refused by name.

use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{CommandChange, Walk3dOptions, WalkPush, run_with};
use gaitlab::stepping::walk::sample::WalkSample3d;
use std::io::Write;

use anyhow::Context;

use super::walk::WalkArgs;

/// Forward speed when `--speed` is not given (m/s).
const DEFAULT_SPEED: f64 = 0.8;
/// Steps when `--steps` is not given.
const DEFAULT_STEPS: usize = 20;

/// The summary's `scenario`: what this run was asked.
#[derive(serde::Serialize)]
struct Echo {
    command: &'static str,
    dim: u8,
    model: Option<std::path::PathBuf>,
    speed_mps: f64,
    turn_rate_deg_s: f64,
    sideways_mps: f64,
    steps: usize,
    stop: bool,
    pushes: Vec<WalkPush>,
    changes: Vec<CommandChange>,
    ground: String,
    dt: f64,
}

/// `NS@DEG@S` → a 0.1 s push.
fn parse_push(text: &str) -> anyhow::Result<WalkPush> {
    let parts: Vec<&str> = text.split('@').collect();
    let number = |i: usize, what: &str| -> anyhow::Result<f64> {
        let s = parts.get(i).ok_or_else(|| anyhow::anyhow!("--push {text}: expected NS@DEG@S (impulse, direction, time); no {what}"))?;
        s.trim().parse::<f64>().map_err(|_| anyhow::anyhow!("--push {text}: the {what} '{s}' is not a number"))
    };
    if parts.len() != 3 {
        anyhow::bail!("--push {text}: expected NS@DEG@S (impulse N s, direction degrees, time s), e.g. 24@90@5");
    }
    let push = WalkPush {
        impulse_ns: number(0, "impulse")?,
        direction_deg: number(1, "direction")?,
        at_s: number(2, "time")?,
        duration_s: WalkPush::DURATION_S,
    };
    push.validate().map_err(|e| anyhow::anyhow!("--push {text}: {e}"))?;
    Ok(push)
}

/// `STEPS:SPEED[:DEG_S[:M_S]]` → a command change.
fn parse_change(text: &str) -> anyhow::Result<CommandChange> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=4).contains(&parts.len()) {
        anyhow::bail!("--then {text}: expected STEPS:SPEED[:DEG_S[:M_S]], e.g. 10:1.2 or 20:1.0:15");
    }
    let number = |i: usize, what: &str| -> anyhow::Result<f64> {
        parts
            .get(i)
            .map_or(Ok(0.0), |s| s.trim().parse::<f64>().map_err(|_| anyhow::anyhow!("--then {text}: the {what} '{s}' is not a number")))
    };
    let after_steps = parts[0]
        .trim()
        .parse::<usize>()
        .map_err(|_| anyhow::anyhow!("--then {text}: the step count '{}' is not a whole number", parts[0]))?;
    let command = WalkCommand {
        speed: number(1, "speed")?,
        turn_rate: number(2, "turning rate")?.to_radians(),
        sideways: number(3, "sideways speed")?,
    };
    command.validate().map_err(|e| anyhow::anyhow!("--then {text}: {e}"))?;
    Ok(CommandChange { after_steps, command })
}

pub fn walk3d(a: &WalkArgs) -> anyhow::Result<()> {
    let planar_only = [
        ("--mode", a.mode.is_some()),
        ("--start", a.start.is_some()),
        ("--stop-at", a.stop_at.is_some()),
        ("--gait", a.gait.is_some()),
        ("--reference", a.reference.is_some()),
        ("--slip-rest-length", a.slip_rest_length.is_some()),
        ("--slip-stiffness", a.slip_stiffness.is_some()),
        ("--slip-leg-angle", a.slip_leg_angle.is_some()),
        ("--slip-foot-point", a.slip_foot_point.is_some()),
        ("--torso-lean", a.torso_lean.is_some()),
        ("--landing-toe-down", a.landing_toe_down.is_some()),
        ("--double-stance-forces", a.double_stance_forces.is_some()),
        ("--landing", a.landing.is_some()),
        ("--start-speed", a.start_speed.is_some()),
        ("--contact", a.contact.is_some()),
        ("--seconds", a.seconds.is_some()),
        ("--grf-csv", a.grf_csv.is_some()),
        ("--config", a.scenario.config.is_some()),
        ("--set", !a.scenario.set.is_empty()),
    ];
    if let Some((flag, _)) = planar_only.iter().find(|(_, given)| *given) {
        anyhow::bail!(
            "{flag} is a flag of the sagittal walker (--dim 2); --dim 3 takes --speed, --turn-rate, --sideways, --steps, --stop, --push, --then, --ground, --model, --dt, --csv, --reference-grf"
        );
    }
    let command = WalkCommand {
        speed: a.speed.unwrap_or(DEFAULT_SPEED),
        turn_rate: a.turn_rate.unwrap_or(0.0).to_radians(),
        sideways: a.sideways.unwrap_or(0.0),
    };
    let pushes = a.push.iter().map(|p| parse_push(p)).collect::<anyhow::Result<Vec<_>>>()?;
    let changes = a.then.iter().map(|c| parse_change(c)).collect::<anyhow::Result<Vec<_>>>()?;
    let opts = Walk3dOptions {
        model: a.model.clone(),
        command,
        steps: a.steps.unwrap_or(DEFAULT_STEPS),
        stop: a.stop,
        pushes: pushes.clone(),
        changes: changes.clone(),
        ground: a.ground.unwrap_or(gaitlab::sim::terrain::Terrain::Flat),
        reference_grf: a.reference_grf.clone(),
        dt: a.dt.unwrap_or(gaitlab::sim::DEFAULT_DT),
        ..Walk3dOptions::default()
    };
    opts.validate()?;
    let echo = Echo {
        command: "walk",
        dim: 3,
        model: a.model.clone(),
        speed_mps: command.speed,
        turn_rate_deg_s: command.turn_rate.to_degrees(),
        sideways_mps: command.sideways,
        steps: opts.steps,
        stop: opts.stop,
        pushes,
        changes,
        ground: opts.ground.to_string(),
        dt: opts.dt,
    };
    // The file is created now (an unwritable path fails before the run); its header, which
    // names the model's joints, comes with the first row.
    let table_file = super::staged::stage(a.csv.as_ref())?;
    let mut table = table_file
        .as_ref()
        .map(|f| -> anyhow::Result<_> {
            let file = std::fs::File::create(f.path()).with_context(|| format!("creating {}", f.target().display()))?;
            Ok((f.target(), std::io::BufWriter::new(file)))
        })
        .transpose()?;
    let rec = a.output.recorder_framing("gaitlab walk3d", Some(expected_path(&opts)))?;
    // A progress bar over the walk's expected time (a human step at the speed).
    let expected = opts.steps as f64 * 60.0 / gaitlab::reduced::human_gait::human_cadence(command.speed.max(0.5)) + 1.0;
    let bar = super::output::progress(expected, opts.dt, a.output.json);
    let mut error: Option<String> = None;
    let mut k = 0usize;
    let summary = run_with(&opts, |world, h, w| {
        bar.inc(1);
        if let Some((path, file)) = &mut table {
            let header = if k == 0 { format!("{}\n", WalkSample3d::csv_header(h)) } else { String::new() };
            let row = WalkSample3d::read(world, h, w).map(|s| header + &s.csv_row());
            if let Err(e) = row.map_err(|e| e.to_string()).and_then(|r| writeln!(file, "{r}").map_err(|e| e.to_string())) {
                error.get_or_insert(format!("writing {}: {e}", path.display()));
            }
        }
        #[cfg(feature = "rerun")]
        if let Some(rec) = &rec {
            use gaitlab::record::stepping::{log_skeleton, log_walk};
            let go = || -> Result<(), gaitlab::record::RecordError> {
                log_walk(rec, world, h, w)?;
                if k.is_multiple_of(super::walk::SNAPSHOT_EVERY) {
                    rec.log_snapshot(&world.snapshot())?;
                    log_skeleton(rec, world, h)?;
                }
                Ok(())
            };
            if let Err(e) = go() {
                error.get_or_insert(format!("recording failed: {e}"));
            }
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (&rec, world, h, w);
        k += 1;
    })?;
    bar.finish_and_clear();
    if let Some((path, mut file)) = table {
        file.flush().with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(e) = error {
        anyhow::bail!(e);
    }
    if let Some(e) = &summary.grf_comparison_error {
        eprintln!("gaitlab walk: no GRF comparison: {e}");
    }
    if let Some(r) = rec {
        r.finish()?;
    }
    super::output::check_finite(&summary)?;
    if let Some(f) = table_file {
        f.commit()?;
    }
    let report = super::output::with_scenario(&echo, &summary)?;
    if a.output.json {
        super::output::emit(&format!("{}\n", serde_json::to_string_pretty(&report)?))
    } else {
        let mut brief = report;
        if let Some(o) = brief.as_object_mut() {
            o.remove("footsteps");
        }
        super::output::emit(&super::text::render(&brief, &["scenario"]))
    }
}

/// The box (lowest and highest corner, m) a walk's body is expected to cover: its command
/// and changes walked at human step times from the origin, a body's height tall; the
/// recording's 3D view frames it.
fn expected_path(opts: &Walk3dOptions) -> ([f64; 3], [f64; 3]) {
    let (mut p, mut heading) = ([0.0f64, 0.0], 0.0f64);
    let (mut low, mut high) = ([0.0, 0.0, 0.0], [0.0, 0.0, 1.8]);
    for step in 0..opts.steps {
        let c = opts.changes.iter().rev().find(|c| c.after_steps <= step).map_or(opts.command, |c| c.command);
        let dt = 60.0 / gaitlab::reduced::human_gait::human_cadence(c.speed.max(0.5));
        heading += c.turn_rate * dt;
        let (sn, cs) = heading.sin_cos();
        p = [p[0] + (c.speed * cs - c.sideways * sn) * dt, p[1] + (c.speed * sn + c.sideways * cs) * dt];
        for i in 0..2 {
            low[i] = f64::min(low[i], p[i]);
            high[i] = f64::max(high[i], p[i]);
        }
    }
    (low, high)
}
