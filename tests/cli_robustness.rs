//! The command line under hostile use: closed and full outputs, absent viewers, values out
//! of range, failures that leave no files behind, and runs that repeat bit for bit.

use std::io::Read;
use std::process::{Command, Stdio};

fn gaitlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitlab"))
}

fn failed_with(args: &[&str], needle: &str) -> String {
    let out = gaitlab().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-robust-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_reader_that_stops_reading_is_not_an_error_but_a_full_disk_is() {
    let mut child =
        gaitlab().args(["inspect", "urdf/humanoid3d.urdf", "--json"]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    // Read one byte, then close the pipe, as `| head -c 1` does.
    let mut out = child.stdout.take().unwrap();
    let mut one = [0u8; 1];
    out.read_exact(&mut one).unwrap();
    drop(out);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert!(status.success() && err.is_empty(), "{status}: {err}");
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out = gaitlab().args(["inspect", "urdf/humanoid3d.urdf", "--json"]).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("standard output"), "{err}");
    }
}

#[test]
fn an_absent_viewer_is_told_at_once() {
    if !cfg!(feature = "rerun") {
        return;
    }
    failed_with(
        &["walk", "--steps", "2", "--connect", "rerun+http://127.0.0.1:1/proxy"],
        "no Rerun viewer at rerun+http://127.0.0.1:1/proxy",
    );
}

#[test]
fn numbers_out_of_their_ranges_are_refused_with_the_range() {
    failed_with(&["heel-drop", "--damping", "1e308"], "pad damping (s/m) = 1e308");
    failed_with(&["drop", "--mass", "1e308"], "mass (kg) = 1e308");
    failed_with(&["drop", "--max-time", "nan"], "max time (s) = NaN");
    failed_with(&["walk", "--steps", "2", "--dt", "1e-9"], "dt (s) = 1e-9");
    failed_with(&["slip", "--steps", "1000000"], "steps = 1e6: must be from 1 to 1000");
    failed_with(&["push", "--impulse", "10", "--direction", "400"], "push direction (degrees) = 400");
    // A negative number is a number, given its range error rather than a parse error.
    failed_with(&["walk", "--dt", "-0.001"], "dt (s) = -0.001");
    let out = gaitlab()
        .args(["push", "--impulse", "10", "--direction", "-45", "--settle", "0.1", "--seconds", "0.2", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_run_that_fails_leaves_no_output_files() {
    let dir = scratch("stubs");
    let (rrd, csv) = (dir.join("d.rrd"), dir.join("d.csv"));
    let mut args: Vec<String> = ["walk", "--steps", "20", "--speed", "3", "--grf-csv"].map(String::from).to_vec();
    args.push(csv.display().to_string());
    if cfg!(feature = "rerun") {
        args.extend(["--rrd".to_string(), rrd.display().to_string()]);
    }
    let out = gaitlab().args(&args).output().unwrap();
    assert!(!out.status.success());
    let bad_sto = ["walk", "--steps", "2", "--reference-grf", "/nonexistent.sto", "--grf-csv", &csv.display().to_string()];
    failed_with(&bad_sto, "/nonexistent.sto");
    failed_with(&["push", "--impulse", "10", "--model", "/nonexistent.urdf"], "/nonexistent.urdf");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    // An unwritable destination fails before any work.
    failed_with(&["euler-pendulum", "--portrait", "/nonexistent/x.png"], "cannot write /nonexistent/x.png");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hostile_files_fail_fast_naming_the_file() {
    let dir = scratch("files");
    let deep = dir.join("deep.urdf");
    std::fs::write(&deep, format!("<robot>{}{}</robot>", "<a>".repeat(150_000), "</a>".repeat(150_000))).unwrap();
    failed_with(&["inspect", &deep.display().to_string()], "deep.urdf: malformed XML: elements nested deeper than 100 levels");
    let heavy = dir.join("heavy.urdf");
    std::fs::write(
        &heavy,
        r#"<robot name="r"><link name="a"><inertial><mass value="1e308"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link></robot>"#,
    )
    .unwrap();
    failed_with(&["stand", "--model", &heavy.display().to_string()], "heavy.urdf: link 'a' > inertial > mass: value=\"1e308\"");
    // A chain of 2,000 links loads for `inspect` but is too many degrees of freedom to spawn.
    let mut chain = String::from(
        r#"<robot name="chain"><link name="l0"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>"#,
    );
    for i in 1..2000 {
        chain += &format!(
            r#"<link name="l{i}"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
            i - 1
        );
    }
    chain += "</robot>";
    let path = dir.join("chain.urdf");
    std::fs::write(&path, chain).unwrap();
    let out = gaitlab().args(["inspect", &path.display().to_string(), "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    failed_with(&["inspect", &path.display().to_string(), "--dim", "3"], "chain.urdf: 2005 degrees of freedom are more than the 1024");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The JSON of a run with its wall-clock fields removed.
fn json_without_clock(args: &[&str]) -> serde_json::Value {
    let out = gaitlab().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["realtime_factor", "engine_realtime_factor"] {
        v.as_object_mut().unwrap().remove(key);
    }
    v
}

#[test]
fn walks_and_pushes_repeat_bit_for_bit() {
    for args in [
        &["walk", "--steps", "4", "--json"][..],
        &["push", "--impulse", "30", "--direction", "60", "--settle", "0.3", "--seconds", "1.5", "--json"][..],
    ] {
        let (a, b) = (json_without_clock(args), json_without_clock(args));
        assert_eq!(a, b, "{args:?} differs between two runs");
    }
}

/// SIGTERM during a recorded walk: the process exits 130, and the recording up to then is
/// in place and whole (Rerun's chunk store reads it; `rerun rrd verify` passes).
#[cfg(all(feature = "rerun", unix))]
#[test]
fn an_interrupted_recording_is_closed_and_kept() {
    let dir = scratch("interrupt");
    let file = dir.join("walk.rrd");
    let mut child = gaitlab()
        .args(["walk", "--steps", "200", "--json", "--rrd"])
        .arg(&file)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Long enough to be walking and recording.
    std::thread::sleep(std::time::Duration::from_millis(2500));
    assert!(child.try_wait().unwrap().is_none(), "the walk ended before the signal");
    let killed = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted") && err.contains("walk.rrd"), "{err}");
    let mut f = std::fs::File::open(&file).unwrap_or_else(|e| panic!("no recording after the interrupt: {e}; {err}"));
    let stores = rerun::ChunkStore::from_rrd_reader(&rerun::ChunkStoreConfig::COMPACTION_DISABLED, &mut f).unwrap();
    assert!(stores.values().any(|s| s.iter_physical_chunks().any(|c| c.entity_path().to_string().starts_with("/walk/grf"))));
    match Command::new("rerun").args(["rrd", "verify"]).arg(&file).output() {
        Ok(out) => assert!(out.status.success(), "rerun rrd verify: {}", String::from_utf8_lossy(&out.stderr)),
        Err(e) if std::env::var_os("GAITLAB_REQUIRE_RERUN_CLI").is_some() => panic!("rerun CLI required but not runnable: {e}"),
        Err(_) => eprintln!("note: `rerun` CLI not installed; skipped `rerun rrd verify`"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
