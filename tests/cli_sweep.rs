//! `gaitlab sweep`: the points of a spec run once each, in slices or all at once, resumed
//! without running a finished point again, and tabled.

use std::process::Command;

fn gaitlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(args: &[&str]) -> serde_json::Value {
    let out = gaitlab().arg("sweep").args(args).arg("--json").output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The whole lines of `points.jsonl` by index (a line cut by an interruption is not one),
/// without wall-clock fields.
fn lines(dir: &std::path::Path) -> std::collections::BTreeMap<u64, serde_json::Value> {
    std::fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .map(|mut v| {
            if let Some(s) = v["summary"].as_object_mut() {
                s.remove("realtime_factor");
            }
            (v["index"].as_u64().unwrap(), v)
        })
        .collect()
}

const SPEC: &str = r#"
combine = "grid"
[base]
command = "heel-drop"
body_mass = 70.0
[[axes]]
key = "damping"
values = [0.03, 0.0648, 0.1]
[[axes]]
key = "load_rate"
range = { from = 0.1, to = 0.3, steps = 2 }
[[axes]]
key = "radius"
random = { min = 0.04, max = 0.05, count = 2, seed = 3 }
"#;

#[test]
fn slices_and_a_resumed_run_give_what_one_run_gives() {
    let dir = scratch("slices");
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let (whole, parts) = (dir.join("whole"), dir.join("parts"));
    let s = sweep(&[&spec.display().to_string(), "--out", &whole.display().to_string()]);
    assert_eq!((s["points"].as_u64(), s["ran"].as_u64(), s["errors"].as_u64()), (Some(12), Some(12), Some(0)), "{s}");
    // One slice, then the rest: the second run resumes and runs only what is left.
    let half = sweep(&[&spec.display().to_string(), "--out", &parts.display().to_string(), "--shard", "1/2"]);
    assert_eq!(half["ran"], 6);
    let rest = sweep(&[&spec.display().to_string(), "--out", &parts.display().to_string()]);
    assert_eq!((rest["ran"].as_u64(), rest["resumed"].as_u64()), (Some(6), Some(6)), "{rest}");
    assert_eq!(lines(&whole), lines(&parts));
    // Run again: nothing is left to do.
    assert_eq!(sweep(&[&spec.display().to_string(), "--out", &parts.display().to_string()])["ran"], 0);
    // Every point is its own heel drop: the table's energy loss is that run's.
    let csv = std::fs::read_to_string(whole.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 13, "{csv}");
    let header: Vec<&str> = rows[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}: {}", rows[0]));
    let first: Vec<&str> = rows[1].split(',').collect();
    let (damping, rate, radius) = (first[col("damping")], first[col("load_rate")], first[col("radius")]);
    let out = gaitlab()
        .args(["heel-drop", "--body-mass", "70", "--damping", damping, "--load-rate", rate, "--radius", radius, "--json"])
        .output()
        .unwrap();
    let alone: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let loss: f64 = first[col("energy_loss_percent")].parse().unwrap();
    assert!((alone["energy_loss_percent"].as_f64().unwrap() - loss).abs() < 1e-9, "{loss} vs {alone}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_line_is_run_again_and_a_failing_point_is_recorded() {
    let dir = scratch("resume");
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, "[base]\ncommand = \"heel-drop\"\n[[axes]]\nkey = \"damping\"\nvalues = [0.05, 0.06, 1e7, 0.07]\n").unwrap();
    let out = dir.join("out");
    sweep(&[&spec.display().to_string(), "--out", &out.display().to_string()]);
    // Cut the file inside its last line, as a kill would.
    let jsonl = out.join("points.jsonl");
    let text = std::fs::read_to_string(&jsonl).unwrap();
    std::fs::write(&jsonl, &text[..text.len() - 20]).unwrap();
    let again = sweep(&[&spec.display().to_string(), "--out", &out.display().to_string()]);
    assert_eq!((again["ran"].as_u64(), again["errors"].as_u64()), (Some(1), Some(1)), "{again}");
    let all = lines(&out);
    assert_eq!(all.len(), 4);
    let failed = &all[&2];
    assert!(failed["error"].as_str().unwrap().contains("1e7"), "{failed}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_spec_is_named() {
    let dir = scratch("bad");
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, "[base]\ncommand = \"heel-drop\"\n[[axes]]\nkey = \"damping\"\nrange = { from = 0.0, to = 1.0, steps = 1 }\n")
        .unwrap();
    let out = gaitlab().args(["sweep", &spec.display().to_string()]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("spec.toml") && err.contains("axis `damping`"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `gaitlab pattern-search`: within its budget, never worse than its start, every
/// evaluation logged, and its best scenario replays to its best cost.
#[test]
fn a_pattern_search_improves_within_its_budget_and_its_best_replays() {
    let dir = scratch("pattern");
    let spec = dir.join("pattern.toml");
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/trajectory-walk.toml");
    std::fs::write(
        &spec,
        format!(
            "base_file = {:?}\ncost = \"cost\"\nevaluations = 9\n\
             [[parameters]]\nkey = \"gait.legs.ankle.c0\"\nstep = 0.02\nmin_step = 0.005\n\
             [[parameters]]\nkey = \"gains.hip.k\"\nstep = 200.0\nmin_step = 50.0\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let run =
        gaitlab().args(["pattern-search", &spec.display().to_string(), "--out", &out.display().to_string(), "--json"]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let s: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let evaluations = s["evaluations"].as_u64().unwrap();
    assert!((3..=9).contains(&evaluations), "{s}");
    assert!(s["best_cost"].as_f64().unwrap() <= s["initial_cost"].as_f64().unwrap(), "{s}");
    let log = std::fs::read_to_string(out.join("evaluations.jsonl")).unwrap();
    assert_eq!(log.lines().count() as u64, evaluations);
    let falls = log.lines().filter(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["fell"] == true).count();
    assert_eq!(falls as u64, s["falls"].as_u64().unwrap());
    let replay = gaitlab().args(["run", &out.join("best.toml").display().to_string(), "--json"]).output().unwrap();
    assert!(replay.status.success(), "{}", String::from_utf8_lossy(&replay.stderr));
    let r: serde_json::Value = serde_json::from_slice(&replay.stdout).unwrap();
    assert_eq!(r["cost"], s["best_cost"], "best.toml replays to another cost");
    assert_eq!(r["fell"], false);
    // A parameter that is not a number of the scenario is named.
    std::fs::write(&spec, format!("base_file = {:?}\ncost = \"cost\"\nevaluations = 9\n[[parameters]]\nkey = \"gait.legs.elbow.c0\"\nstep = 0.1\nmin_step = 0.1\n", base.display().to_string())).unwrap();
    let bad = gaitlab().args(["pattern-search", &spec.display().to_string(), "--out", &out.display().to_string()]).output().unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && err.contains("gait.legs.elbow.c0"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
