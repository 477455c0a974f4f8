//! `gaitlab walk --dim 3`: the 3D walker from the command line, its JSON and recording, and
//! the sagittal walker's flags refused by name.

use std::process::Command;

fn gaitlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
}

#[test]
fn walk_dim_3_walks_the_humanoid_and_reports_its_gait() {
    let dir = std::env::temp_dir().join(format!("gaitlab-walk3d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (rrd, csv) = (dir.join("walk3d.rrd"), dir.join("walk3d.csv"));
    let mut cmd = gaitlab();
    cmd.args(["walk", "--dim", "3", "--speed", "0.8", "--steps", "8", "--stop", "--ground", "bumps:0.01", "--json", "--csv"]).arg(&csv);
    if cfg!(feature = "rerun") {
        cmd.arg("--rrd").arg(&rrd);
    }
    let out = cmd.output().expect("gaitlab runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["scenario"]["dim"], 3);
    assert_eq!(v["scenario"]["ground"], "bumps:0.01");
    assert_eq!(v["fell"], false);
    assert_eq!(v["stop_reason"], "stopped");
    assert!(v["steps_completed"].as_u64().expect("steps") >= 8);
    let speed = v["mean_speed_mps"].as_f64().expect("a speed");
    assert!((speed / 0.8 - 1.0).abs() < 0.05, "{speed}");
    for key in [
        "step_length_m",
        "cadence_steps_per_min",
        "heading_change_deg",
        "max_com_height_drop_m",
        "realtime_factor",
        "peak_joint_torque_nm",
        "contacts_per_stance",
        "stance_grf",
        "footsteps",
    ] {
        assert!(!v[key].is_null(), "no {key}");
    }
    check_csv(&std::fs::read_to_string(&csv).expect("the CSV"));
    if cfg!(feature = "rerun") {
        assert!(std::fs::metadata(&rrd).expect("the recording").len() > 1000);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The CSV of a walk from standing to standing: a header naming each foot's force and
/// every joint of the model, rows as long as it, and the feet's vertical forces averaging
/// the body's weight (its vertical momentum is the same at both ends).
fn check_csv(text: &str) {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    for col in ["time_s", "left_fz_n", "right_cop_x_m", "knee_l_rad", "knee_l_nm", "hip_yaw_r_nm", "heading_rad"] {
        assert!(header.contains(&col), "no column {col} in {header:?}");
    }
    let (fl, fr) = (header.iter().position(|c| *c == "left_fz_n").unwrap(), header.iter().position(|c| *c == "right_fz_n").unwrap());
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 3000, "{} rows", rows.len());
    let mut vertical = 0.0;
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {i}");
        vertical += r[fl].parse::<f64>().unwrap() + r[fr].parse::<f64>().unwrap();
    }
    let urdf = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d.urdf")).expect("the model");
    let mass: f64 = urdf.split("<mass value=\"").skip(1).map(|s| s.split('"').next().unwrap().parse::<f64>().unwrap()).sum();
    let mean = vertical / rows.len() as f64;
    assert!((mean / (mass * 9.81) - 1.0).abs() < 0.02, "mean vertical force {mean} N, weight {} N", mass * 9.81);
}

#[test]
fn walk_dim_3_refuses_the_sagittal_walkers_flags_by_name() {
    for (args, flag) in
        [(vec!["--gait", "fast"], "--gait"), (vec!["--slip-stiffness", "20000"], "--slip-stiffness"), (vec!["--dt", "0.01"], "time step")]
    {
        let out = gaitlab().args(["walk", "--dim", "3"]).args(&args).output().expect("gaitlab runs");
        assert!(!out.status.success());
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains(flag), "{e}");
    }
    let out = gaitlab().args(["walk", "--dim", "3", "--ground", "hills"]).output().expect("gaitlab runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("expected flat, slope:DEG or bumps:M"));
    let out = gaitlab().args(["walk", "--turn-rate", "10"]).output().expect("gaitlab runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--dim 3"));
    for (then, what) in [("x:1.0", "step count 'x'"), ("5:3", "walk speed"), ("5", "STEPS:SPEED"), ("5:1.0:y", "turning rate 'y'")] {
        let out = gaitlab().args(["walk", "--dim", "3", &format!("--then={then}")]).output().expect("gaitlab runs");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && e.contains(then) && e.contains(what), "{e}");
    }
    for (push, what) in [("24@x@5", "direction 'x'"), ("24@5", "NS@DEG@S"), ("-3@0@5", "push impulse")] {
        let out = gaitlab().args(["walk", "--dim", "3", &format!("--push={push}")]).output().expect("gaitlab runs");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && e.contains(push) && e.contains(what), "{e}");
    }
}
