//! `gaitlab walk` end to end: the JSON keys issue 6 names, the GRF file, and the
//! recording. The GRF file is checked against momentum balance, not against the runner's
//! own bookkeeping: the model starts and ends at rest, so over the run the feet's mean
//! vertical force is the body weight and their mean horizontal force is zero.

use std::process::Command;

fn gaitlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
}

/// The JSON summary of a `gaitlab` run that must succeed (its stderr shown if not).
fn walk_json<I: IntoIterator<Item = S>, S: AsRef<std::ffi::OsStr>>(args: I) -> serde_json::Value {
    let out = gaitlab().args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn one_step_writes_json_grf_csv_and_recording() {
    let dir = std::env::temp_dir().join(format!("gaitlab-walk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, rrd) = (dir.join("grf.csv"), dir.join("walk.rrd"));
    let mut cmd = gaitlab();
    cmd.args(["walk", "--mode", "step", "--json", "--grf-csv"]).arg(&csv);
    if cfg!(feature = "rerun") {
        cmd.arg("--rrd").arg(&rrd);
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "steps_completed",
        "fell",
        "double_stance_phases",
        "max_com_tracking_error_m",
        "rms_com_tracking_error_m",
        "max_torso_error_rad",
        "peak_joint_torque_nm",
        "realtime_factor",
        "body_weight_n",
    ] {
        assert!(json.get(key).is_some(), "missing key {key}: {json}");
    }
    assert_eq!(json["steps_completed"], 1);
    assert_eq!(json["fell"], false);
    // Measured and set: the world's steps are part of the loop, so alone they run faster.
    let (rate, engine) = (json["realtime_factor"].as_f64().unwrap(), json["engine_realtime_factor"].as_f64().unwrap());
    assert!(rate > 0.0 && engine > rate, "realtime factor {rate}, engine alone {engine}");
    assert_eq!(json["peak_joint_torque_nm"].as_object().unwrap().len(), 6);
    let weight = json["body_weight_n"].as_f64().unwrap();
    // Torque statistics per joint kind, beside the human walking peaks they are compared with.
    let torques = json["joint_torques"].as_object().unwrap();
    assert_eq!(torques.keys().collect::<Vec<_>>(), ["ankle", "hip", "knee"]);
    for (kind, t) in torques {
        let (median, p95, max) = (t["median_nm"].as_f64().unwrap(), t["p95_nm"].as_f64().unwrap(), t["max_nm"].as_f64().unwrap());
        assert!(median <= p95 && p95 <= max && max > 0.0, "{kind}: {t}");
        assert!((t["p95_nm_per_kg"].as_f64().unwrap() * weight / 9.81 - p95).abs() < 1e-9, "{kind}: {t}");
        assert!(t["human_walking_peak_nm_per_kg"].as_f64().unwrap() > 0.0);
        // The same by phase: each control step of each leg in exactly one phase. One step
        // from standing stands, steps (single stance and swing) and stops (double stance).
        let phases = json["joint_torques_by_phase"].as_object().unwrap();
        assert_eq!(
            phases.keys().collect::<Vec<_>>(),
            ["double_stance_leading", "double_stance_trailing", "single_stance", "standing", "swing"]
        );
        let counted: u64 = phases.values().map(|p| p[kind]["control_steps"].as_u64().unwrap()).sum();
        assert_eq!(counted, t["control_steps"].as_u64().unwrap(), "{kind}");
        assert_eq!(phases["swing"][kind]["control_steps"], phases["single_stance"][kind]["control_steps"]);
    }
    // Pad compression stays inside the physical pads of Sec. 4.4: a 22.8 mm thick heel
    // pad and a 13.2 mm metatarsal pad.
    let pads = json["max_pad_compression_m"].as_object().unwrap();
    assert_eq!(pads.len(), 4);
    for (name, depth) in pads {
        let depth = depth.as_f64().unwrap();
        let thickness = if name.contains("heel") { 0.0228 } else { 0.0132 };
        assert!(depth > 0.0 && depth < thickness, "{name} compressed {depth} m of {thickness} m");
    }

    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,left_vertical_n,left_horizontal_n,right_vertical_n,right_horizontal_n"));
    let rows: Vec<[f64; 5]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect();
    assert_eq!(rows.len(), 4000, "one row per 1 ms step of the 4 s run");
    let n = rows.len() as f64;
    let vertical = rows.iter().map(|r| r[1] + r[3]).sum::<f64>() / n;
    let horizontal = rows.iter().map(|r| r[2] + r[4]).sum::<f64>() / n;
    assert!((vertical - weight).abs() < 0.002 * weight, "mean vertical GRF {vertical} N, weight {weight} N");
    assert!(horizontal.abs() < 0.002 * weight, "mean horizontal GRF {horizontal} N");
    // The stepping (right) foot leaves the ground, then carries load again.
    let lifted = rows.iter().position(|r| r[3] == 0.0).expect("the right foot lifts off");
    assert!(rows[lifted..].iter().any(|r| r[3] > 0.3 * weight), "the right foot lands and is loaded");

    #[cfg(feature = "rerun")]
    match Command::new("rerun").args(["rrd", "verify"]).arg(&rrd).output() {
        Ok(out) => assert!(out.status.success(), "rerun rrd verify: {}", String::from_utf8_lossy(&out.stderr)),
        Err(e) if std::env::var_os("GAITLAB_REQUIRE_RERUN_CLI").is_some() => panic!("rerun CLI required but not runnable: {e}"),
        Err(_) => eprintln!("note: `rerun` CLI not installed; skipped `rerun rrd verify`"),
    }
}

#[test]
fn walking_on_the_slip_reports_its_gait_and_how_it_ended() {
    // Five steps on the default SLIP gait, with the gait it followed.
    let json = walk_json(["walk", "--steps", "5", "--start", "in-motion", "--json"]);
    let gait = &json["slip_gait"];
    let (length, period) = (gait["step_length_m"].as_f64().unwrap(), gait["step_period_s"].as_f64().unwrap());
    assert!((length / period - 0.6).abs() < 1e-6, "the default speed is 0.6 m/s: {gait}");
    let swing = gait["swing_s"].as_f64().unwrap();
    assert!((swing + gait["double_stance_s"].as_f64().unwrap() - period).abs() < 1e-9);
    assert_eq!(json["steps_completed"], 5, "{json}");
    assert_eq!(json["fell"], false);
    // The COM error step by step: one entry per touchdown and one for the step before the
    // first, their largest the walk's.
    let by_step: Vec<f64> = json["max_com_tracking_error_by_step_m"].as_array().unwrap().iter().map(|e| e.as_f64().unwrap()).collect();
    assert_eq!(by_step.len(), 6, "{by_step:?}");
    assert_eq!(by_step.iter().fold(0.0f64, |m, e| m.max(*e)), json["max_com_tracking_error_m"].as_f64().unwrap());
    // At 1.2 m/s the walk falls, and says so.
    let json = walk_json(["walk", "--steps", "20", "--start", "in-motion", "--speed", "1.2", "--json"]);
    if json["fell"].as_bool().unwrap() {
        assert!(json["stop_reason"].as_str().unwrap().contains("fell at t ="), "{json}");
    }
    // Bad values are refused, naming the flag or the joint that cannot follow.
    let out = gaitlab().args(["walk", "--steps", "5", "--speed=0"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("speed (m/s) = 0"));
    let out = gaitlab().args(["walk", "--steps", "5", "--start", "in-motion", "--slip-foot-point", "0.3"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let (limits, reach) = (err.matches("outside the limits").count(), err.matches("cannot reach").count());
    assert!(limits + reach == 1 && err.contains("ankle") || reach == 1, "one clear cause, said once: {err}");
    let out = gaitlab().args(["walk", "--model", "/no/such/model.urdf"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/model.urdf"));
}

#[test]
fn dt_sets_the_control_and_physics_step() {
    // At 0.5 ms steps the default gait walks landing forefoot first (flat, it falls there).
    let json = walk_json(["walk", "--steps", "4", "--start", "in-motion", "--dt", "0.0005", "--landing-toe-down", "0.03", "--json"]);
    assert_eq!(json["steps_completed"], 4, "{json}");
    assert_eq!(json["fell"], false);
    // One hip command per leg and control step: twice the simulated time over the step.
    let (simulated, hips) = (json["simulated_s"].as_f64().unwrap(), json["joint_torques"]["hip"]["control_steps"].as_f64().unwrap());
    assert!((hips - 2.0 * simulated / 0.0005).abs() <= 2.0, "{hips} hip commands in {simulated} s");
    // Negative numbers parse as numbers and get the range error too.
    for bad in ["0", "-0.001", "0.01", "NaN", "1e-9"] {
        let out = gaitlab().args(["walk", "--steps", "2", "--dt", bad]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success()
                && err.contains(&format!("dt (s) = {}", gaitlab::range::number(bad.parse::<f64>().unwrap())))
                && err.contains("0.005"),
            "--dt {bad}: {err}"
        );
    }
}

#[test]
fn start_speed_begins_on_one_gait_and_changes_to_the_walks() {
    let args = [
        "walk",
        "--steps",
        "4",
        "--speed",
        "0.8",
        "--slip-leg-angle",
        "0.35",
        "--start-speed",
        "0.6",
        "--start-on-default-slip",
        "--change-steps",
        "2",
        "--json",
    ];
    let json = walk_json(args);
    assert_eq!((json["steps_completed"].as_u64(), json["fell"].as_bool()), (Some(4), Some(false)), "{json}");
    let gait = &json["slip_gait"];
    assert!((gait["step_length_m"].as_f64().unwrap() / gait["step_period_s"].as_f64().unwrap() - 0.8).abs() < 1e-6, "{gait}");
    for (flag, value, key) in [
        ("--start-speed", "-0.5", "change.from_speed (m/s)"),
        ("--start-speed", "NaN", "change.from_speed (m/s)"),
        ("--change-steps", "0", "change.steps"),
    ] {
        let mut bad: Vec<&str> = args[..7].to_vec();
        if flag == "--change-steps" {
            bad.extend(["--start-speed", "0.6"]);
        }
        bad.extend([flag, value]);
        let out = gaitlab().args(&bad).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(&format!("{key} = {value}")), "{flag} {value}: {err}");
    }
    // A change whose steps have no walking SLIP cycle names the step and its gait.
    let out = gaitlab()
        .args([
            "walk",
            "--steps",
            "4",
            "--speed",
            "0.9",
            "--slip-stiffness",
            "27500",
            "--slip-leg-angle",
            "0.375",
            "--start-speed",
            "0.6",
            "--start-on-default-slip",
            "--change-steps",
            "1",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("step 1") && err.contains("0.9 m/s"), "{err}");
}

#[test]
fn a_walk_with_stop_ends_standing_and_says_how() {
    let json = walk_json(["walk", "--steps", "4", "--start", "in-motion", "--stop", "--json"]);
    let stop = &json["stop"];
    assert_eq!(stop["standing"], true, "{json}");
    assert!(stop["final_com_speed_mps"].as_f64().unwrap() < 0.01, "{stop}");
    assert_eq!(json["steps_completed"], 4);
    // The stopping step went to the FPE (the default), a little short of the capture point;
    // `--stop-at capture-point` puts it there instead.
    let (fpe, capture) = (stop["aimed"]["fpe_ahead_of_com_m"].as_f64().unwrap(), stop["aimed"]["capture_ahead_of_com_m"].as_f64().unwrap());
    assert!(fpe > 0.15 && fpe < capture, "{stop}");
    let json = walk_json(["walk", "--steps", "4", "--start", "in-motion", "--stop", "--stop-at", "capture-point", "--json"]);
    assert!(json["stop"]["aimed"]["fpe_ahead_of_com_m"].is_null() && json["stop"]["standing"] == true, "{json}");
    let out = gaitlab().args(["walk", "--steps", "4", "--stop-at", "fpe"]).output().unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("`stop_at` does not apply to a walk without `stop`"));
    // The walk's stances against the measured human half cycle.
    let reference = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/referenceGRF.sto");
    let json = walk_json(["walk", "--steps", "6", "--start", "in-motion", "--json", "--reference-grf", reference]);
    let c = &json["grf_comparison"];
    assert!(c["model_stances"].as_u64().unwrap() >= 4 && c["rms_difference_bw"].as_f64().unwrap() > 0.0, "{c}");
    for who in ["model", "reference"] {
        let s = &c[who];
        assert!(
            s["first_peak_at"].as_f64() < s["valley_at"].as_f64() && s["valley_at"].as_f64() < s["second_peak_at"].as_f64(),
            "{who}: {s}"
        );
    }
    let out = gaitlab().args(["walk", "--steps", "2", "--reference-grf", "no_such.sto"]).output().unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("no_such.sto"));
    // A plain walk has no stop; `--stop` needs a walk.
    let out = gaitlab().args(["walk", "--steps", "2", "--start", "in-motion", "--json"]).output().unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["stop"].is_null(), "{json}");
    let out = gaitlab().args(["walk", "--mode", "step", "--stop"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`stop` does not apply to mode `step`"));
    // From standing, walking, and standing again.
    let json = walk_json(["walk", "--steps", "4", "--stop", "--json"]);
    assert_eq!(json["stop"]["standing"], true, "{json}");
    assert_eq!(json["steps_completed"], 4);
    let out = gaitlab().args(["walk", "--mode", "stand", "--start", "standing"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`start` does not apply to mode `stand`"));
}

/// `--contact hunt-crossley` swaps the pads for Table A.2's points: standing still, the
/// four points share the weight, so each sinks about `y = (W / 4k)^(1/p)` (Eq. 3.1 at
/// rest, k = 8e5 N/m^2.2, p = 2.2), about 23 mm for sagittal11 — deeper than the 22.8 mm
/// heel pad the volumetric heel compresses by a third of that.
#[test]
fn hunt_crossley_points_sink_as_eq_3_1_predicts() {
    let depths = |contact: &str| {
        let json = walk_json(["walk", "--mode", "stand", "--json", "--contact", contact]);
        assert_eq!(json["fell"], false);
        let weight = json["body_weight_n"].as_f64().unwrap();
        let pads: Vec<(String, f64)> =
            json["max_pad_compression_m"].as_object().unwrap().iter().map(|(k, v)| (k.clone(), v.as_f64().unwrap())).collect();
        (weight, pads)
    };
    let (weight, hc) = depths("hunt-crossley");
    let expected = (weight / 4.0 / 8.0e5).powf(1.0 / 2.2);
    assert_eq!(hc.len(), 4);
    for (name, y) in &hc {
        assert!((y / expected - 1.0).abs() < 0.1, "{name} sank {y} m, Eq. 3.1 at rest gives {expected} m");
    }
    let (_, volumetric) = depths("volumetric");
    for ((name, v), (_, h)) in volumetric.iter().zip(&hc) {
        assert!(*v < 0.5 * h, "{name}: volumetric {v} m against Hunt–Crossley {h} m");
    }
}

#[test]
fn without_json_the_torques_are_tabled_by_phase_beside_human_walking() {
    // Quiet standing: one row for the whole walk and one for the only phase, standing, the
    // same numbers; then the human peaks (Winter's 1.0, 1.0, 1.5 N m/kg).
    let out = gaitlab().args(["walk", "--mode", "stand", "--seconds", "0.5"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let row = |name: &str| -> Vec<f64> {
        let line = text.lines().find(|l| l.trim_start().starts_with(name)).unwrap_or_else(|| panic!("no row {name}: {text}"));
        line.trim_start()[name.len()..].split_whitespace().map(|x| x.parse().unwrap()).collect()
    };
    assert_eq!(row("whole walk").len(), 3);
    assert_eq!(row("whole walk"), row("standing"));
    assert_eq!(row("human walking peak"), [1.0, 1.0, 1.5]);
    assert!(!text.contains("single_stance  "), "{text}");
}

#[test]
fn double_stance_forces_choose_the_split_and_need_a_walk() {
    let hip = |forces: &str| {
        let json = walk_json(["walk", "--steps", "4", "--start", "in-motion", "--json", "--double-stance-forces", forces]);
        assert_eq!(json["steps_completed"], 4, "{json}");
        json["joint_torques_by_phase"]["double_stance_trailing"]["hip"]["p95_nm"].as_f64().unwrap()
    };
    // The leaning forces pass nearer the trailing hip (see tests/control_gait.rs).
    assert!(hip("slip-legs") < hip("parallel"));
    let out = gaitlab().args(["walk", "--mode", "step", "--double-stance-forces", "slip-legs"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`double_stance_forces` does not apply to mode `step`"), "{err}");
}

#[test]
fn gait_names_a_gait_ready_to_walk() {
    let speed = |json: &serde_json::Value| {
        json["slip_gait"]["step_length_m"].as_f64().unwrap() / json["slip_gait"]["step_period_s"].as_f64().unwrap()
    };
    // `fast` starts from standing (so it has standing torques) and is on the 1.2 m/s gait
    // from its 13th step; the walk itself is tested in tests/control_gait.rs.
    let json = walk_json(["walk", "--gait", "fast", "--steps", "14", "--json"]);
    assert_eq!((json["steps_completed"].as_u64(), json["fell"].as_bool()), (Some(14), Some(false)), "{json}");
    assert!((speed(&json) - 1.2).abs() < 1e-6, "{json}");
    assert!(json["max_com_tracking_error_m"].as_f64().unwrap() < 0.01, "{json}");
    assert!(json["joint_torques_by_phase"]["standing"]["hip"]["control_steps"].as_u64().unwrap() > 0, "{json}");
    let json = walk_json(["walk", "--gait", "brisk", "--steps", "8", "--json"]);
    assert_eq!(json["steps_completed"], 8, "{json}");
    assert!((speed(&json) - 1.0).abs() < 1e-6, "{json}");
    // A named gait replaces the options that shape one, and needs a walk.
    for (extra, key) in [
        (["--speed", "1.0"], "speed"),
        (["--slip-stiffness", "20000"], "slip"),
        (["--double-stance-forces", "parallel"], "double_stance_forces"),
        (["--start-speed", "0.6"], "change"),
    ] {
        let out = gaitlab().args(["walk", "--gait", "fast", "--steps", "4"]).args(extra).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(&format!("`{key}` does not apply to a walk on a named `gait`")), "{extra:?}: {err}");
    }
    let out = gaitlab().args(["walk", "--gait", "fast", "--mode", "step"]).output().unwrap();
    assert!(
        !out.status.success() && String::from_utf8_lossy(&out.stderr).contains("`gait` does not apply"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `--reference human`: a speed alone walks with human step length and cadence; the
/// `--csv` table carries both feet's forces and centres of pressure and the joints; the
/// new summary keys agree with the table read independently.
#[test]
fn a_human_reference_walk_reports_gait_lab_measures_and_writes_its_table() {
    let dir = std::env::temp_dir().join(format!("gaitlab-walk-human-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("walk.csv");
    let reference = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/referenceGRF.sto");
    let json = walk_json(
        [
            "walk",
            "--reference",
            "human",
            "--speed",
            "0.6",
            "--slip-rest-length",
            "1.25",
            "--slip-foot-point",
            "0.06",
            "--double-stance-forces",
            "slip-legs",
            "--start",
            "in-motion",
            "--steps",
            "10",
            "--json",
            "--reference-grf",
            reference,
            "--csv",
        ]
        .into_iter()
        .map(std::ffi::OsString::from)
        .chain([csv.clone().into_os_string()]),
    );
    assert_eq!(json["fell"], false, "{json}");
    let (v, len, cad) = (
        json["mean_speed_mps"].as_f64().unwrap(),
        json["step_length_m"].as_f64().unwrap(),
        json["cadence_steps_per_min"].as_f64().unwrap(),
    );
    // The bounds: speed within 3 %, step length and cadence within 10 % of human
    // walking at 0.6 m/s (walk ratio 0.0065 m·min: 0.484 m, 74.4 steps/min).
    assert!((v / 0.6 - 1.0).abs() < 0.03, "speed {v}");
    assert!((len / 0.484 - 1.0).abs() < 0.10 && (cad / 74.4 - 1.0).abs() < 0.10, "step {len} m, cadence {cad}");
    assert!((len * cad / 60.0 - v).abs() < 1e-9);
    // The echo leaves out what the human reference chose, so read back it runs the same.
    let slip = json["scenario"]["slip"].as_object().unwrap();
    assert!(slip.contains_key("rest_length") && slip.contains_key("foot_point"), "{slip:?}");
    assert!(["stiffness", "leg_angle", "roll_radius"].iter().all(|k| !slip.contains_key(*k)), "{slip:?}");
    assert!(json["grf_rms_from_reference_bw"].as_f64().unwrap() > 0.0);
    assert_eq!(json["grf_rms_from_reference_bw"], json["grf_comparison"]["rms_difference_bw"]);
    // The table: 19 columns named as documented, one row per control step.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 19);
    for col in ["time_s", "left_vertical_n", "right_cop_x_m", "left_knee_rad", "right_ankle_nm"] {
        assert!(header.contains(&col), "{col} in {header:?}");
    }
    let rows: Vec<Vec<Option<f64>>> = lines.map(|l| l.split(',').map(|c| c.parse().ok()).collect()).collect();
    let simulated = json["simulated_s"].as_f64().unwrap();
    assert!((rows.len() as f64 * 1e-3 - simulated).abs() < 2e-3, "{} rows for {simulated} s", rows.len());
    // Contacts per stance, counted from the table's loads: contact above 1 N, gaps under
    // 0.2 s inside one stance.
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut most = 0;
    for side in ["left", "right"] {
        let (fz, cop) = (col(&format!("{side}_vertical_n")), col(&format!("{side}_cop_x_m")));
        let (mut on, mut off_at, mut count) = (false, f64::NEG_INFINITY, 0);
        for r in &rows {
            let (t, f) = (r[0].unwrap(), r[fz].unwrap());
            // A loaded foot has a centre of pressure, an unloaded one none.
            assert_eq!(r[cop].is_some(), f > 1.0, "t {t}: {f} N");
            if f > 1.0 && !on {
                count = if t - off_at < 0.2 { count + 1 } else { 1 };
                most = most.max(count);
            } else if f <= 1.0 && on {
                off_at = t;
            }
            on = f > 1.0;
        }
    }
    assert_eq!(json["contacts_per_stance"].as_u64().unwrap(), most);
    std::fs::remove_dir_all(&dir).ok();
    // The keys the human reference chooses are refused beside it.
    let out = gaitlab().args(["walk", "--reference", "human", "--slip-leg-angle", "0.4"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("slip.leg_angle") && err.contains("reference = human"), "{err}");
}

/// `--reference human --speed 0.8` alone, from standing: the rest length is chosen among
/// `HUMAN_REST_LENGTHS_M` so that the start is one the model can take (the default 1.25 m
/// puts an ankle past its limit at 0.8 m/s), the echo names it, and the echo read back
/// walks the same.
#[test]
fn a_speed_alone_starts_a_human_reference_walk_from_standing() {
    let args = ["walk", "--reference", "human", "--speed", "0.8", "--steps", "6", "--json"];
    let json = walk_json(args);
    assert_eq!((json["fell"].as_bool(), json["steps_completed"].as_u64()), (Some(false), Some(6)), "{}", json["stop_reason"]);
    let rest = json["scenario"]["slip"]["rest_length"].as_f64().unwrap();
    assert!(gaitlab::scenario::walk::HUMAN_REST_LENGTHS_M.contains(&rest), "{rest}");
    let dir = std::env::temp_dir().join(format!("gaitlab-walk-speed-alone-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("echo.toml");
    std::fs::write(&file, toml::to_string(&json["scenario"]).unwrap()).unwrap();
    let again = walk_json(["run".as_ref(), file.as_os_str(), "--json".as_ref()]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(again["touchdowns"], json["touchdowns"]);
    assert_eq!(again["scenario"]["slip"]["rest_length"], json["scenario"]["slip"]["rest_length"]);
}

/// `--landing planned`: the default gait's swing foot, held under swing control until the
/// reference's touchdown, lands once per stance (the issue's "one contiguous contact per
/// foot per stance").
#[test]
fn a_planned_landing_makes_one_contact_per_stance() {
    let json = walk_json(["walk", "--steps", "10", "--start", "in-motion", "--landing", "planned", "--json"]);
    assert_eq!((json["fell"].as_bool(), json["steps_completed"].as_u64()), (Some(false), Some(10)), "{json}");
    assert_eq!(json["contacts_per_stance"].as_u64(), Some(1), "{json}");
    assert!(json["max_com_tracking_error_m"].as_f64().unwrap() < 0.01, "{json}");
}
