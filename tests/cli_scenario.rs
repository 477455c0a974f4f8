//! Runs as files: every shipped preset is valid, a run replays from the scenario its own
//! JSON echoes, and a scenario that says something wrong is told where.

use std::process::Command;

fn gaitlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-scenario-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = gaitlab().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn failure(args: &[&str]) -> String {
    let out = gaitlab().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The summary without its wall-clock fields.
fn timeless(mut v: serde_json::Value) -> serde_json::Value {
    for key in ["realtime_factor", "engine_realtime_factor"] {
        v.as_object_mut().unwrap().remove(key);
    }
    v
}

#[test]
fn every_shipped_scenario_and_sweep_is_valid() {
    let mut scenarios = 0;
    for entry in std::fs::read_dir("scenarios").unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        if name.contains("pattern") {
            let p = gaitlab::sweep::pattern::Pattern::read(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(p.start().unwrap().len(), p.spec.parameters.len(), "{name}");
        } else if name.contains("sweep") {
            let sweep = gaitlab::sweep::Sweep::read(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(sweep.points().unwrap().len() >= 4, "{name}: fewer than 4 points");
            gaitlab::scenario::check_text(&sweep.base_text, &sweep.base_name).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else {
            gaitlab::scenario::check_text(&text, &name).unwrap_or_else(|e| panic!("{name}: {e}"));
            scenarios += 1;
        }
    }
    assert!(scenarios >= 5, "{scenarios} presets");
}

/// Each command's JSON carries its effective scenario; written as TOML and run again, it
/// gives the same summary.
#[test]
fn a_run_replays_from_the_scenario_its_json_echoes() {
    let dir = scratch("replay");
    let state = dir.join("state.json");
    std::fs::write(
        &state,
        r#"{ "mass": 75.0, "gravity": 9.81, "com": [0.1, 0.2, 1.0], "com_velocity": [0.6, 0.2, -0.05],
        "inertia_about_com": [[12, 0.5, 0], [0.5, 13, 0], [0, 0, 3]], "angular_velocity": [0.05, 0.2, 0.01],
        "ground_point": [0, 0, 0], "ground_normal": [0, 0, 1] }"#,
    )
    .unwrap();
    let state = state.display().to_string();
    let runs: Vec<Vec<&str>> = vec![
        vec!["heel-drop", "--damping", "0.1", "--json"],
        vec!["slip", "--model", "aslip", "--steps", "3", "--json"],
        vec!["drop", "--dim", "2", "--contact", "hunt-crossley", "--max-time", "0.5", "--json"],
        vec!["fpe", "--state", &state, "--plane-spin", "com-momentum", "--json"],
        vec!["walk", "--mode", "stand", "--seconds", "0.4", "--json"],
        vec!["walk", "--steps", "3", "--start", "in-motion", "--set", "slip.stiffness=36000", "--json"],
        vec!["push", "--impulse", "15", "--direction", "-30", "--settle", "0.2", "--seconds", "0.5", "--json"],
        vec!["trajectory-walk", "--steps", "3", "--json"],
    ];
    for (k, args) in runs.iter().enumerate() {
        let first = json(args);
        let scenario = first["scenario"].clone();
        let toml_text = toml::to_string(&scenario).unwrap();
        let file = dir.join(format!("s{k}.toml"));
        std::fs::write(&file, &toml_text).unwrap();
        let again = json(&["run", &file.display().to_string(), "--json"]);
        assert_eq!(again["scenario"], scenario, "{args:?}: the echo of the replay differs");
        assert_eq!(timeless(again), timeless(first), "{args:?} replayed from\n{toml_text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn what_a_scenario_gets_wrong_is_named_where_it_is() {
    let dir = scratch("errors");
    let file = dir.join("walk.toml");
    std::fs::write(&file, "command = \"walk\"\nsteps = 4\nspede = 0.8\n").unwrap();
    let err = failure(&["walk", "--config", &file.display().to_string()]);
    assert!(err.contains("walk.toml") && err.contains("line 3") && err.contains("unknown field `spede`"), "{err}");
    let err = failure(&["walk", "--set", "slip.stifness=3"]);
    assert!(err.contains("--set slip.stifness=3") && err.contains("stifness"), "{err}");
    let err = failure(&["walk", "--set", "steps=abc"]);
    assert!(err.contains("steps"), "{err}");
    // A key that shapes a walk does not apply to standing: an error, not ignored.
    let err = failure(&["walk", "--mode", "stand", "--speed", "1.0"]);
    assert!(err.contains("`speed` does not apply to mode `stand`"), "{err}");
    let err = failure(&["walk", "--gait", "brisk", "--slip-stiffness", "30000"]);
    assert!(err.contains("`slip` does not apply to a walk on a named `gait`"), "{err}");
    let err = failure(&["walk", "--steps", "1"]);
    assert!(err.contains("mode `step`"), "{err}");
    // A file for another command.
    std::fs::write(&file, "command = \"push\"\nimpulse = 10.0\n").unwrap();
    let err = failure(&["walk", "--config", &file.display().to_string()]);
    assert!(err.contains("`command = \"push\"`, but this is `gaitlab walk`"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_text_output_is_short_with_units_and_three_figures() {
    let out = gaitlab().args(["heel-drop"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains("peak compression (mm): ") && text.contains("energy loss (%): "), "{text}");
    // No 17-digit floats, no JSON pasted in.
    assert!(!text.contains('{') && text.split(|c: char| !c.is_ascii_digit()).all(|run| run.len() < 8), "{text}");
}
