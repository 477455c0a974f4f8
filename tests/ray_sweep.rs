//! `scripts/ray_sweep.py` on a local Ray instance started by the script: the same points,
//! the same lines and the same table as the local `gaitlab sweep`. Skipped when Python's
//! `ray` is missing, unless `GAITLAB_REQUIRE_RAY` is set (CI installs it).

use std::process::Command;

fn lines(dir: &std::path::Path) -> std::collections::BTreeMap<u64, serde_json::Value> {
    std::fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .map(|v| (v["index"].as_u64().unwrap(), v))
        .collect()
}

#[test]
fn a_ray_sweep_writes_what_a_local_sweep_writes() {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let has_ray = Command::new(&python).args(["-c", "import ray"]).output().is_ok_and(|o| o.status.success());
    if !has_ray {
        assert!(std::env::var_os("GAITLAB_REQUIRE_RAY").is_none(), "GAITLAB_REQUIRE_RAY is set but `{python} -c 'import ray'` fails");
        eprintln!("note: Python's ray is not installed; skipped");
        return;
    }
    let dir = std::env::temp_dir().join(format!("gaitlab-ray-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(&spec, "[base]\ncommand = \"heel-drop\"\n[[axes]]\nkey = \"damping\"\nvalues = [0.03, 0.05, 1e7]\n[[axes]]\nkey = \"body_mass\"\nvalues = [60.0, 80.0]\n")
        .unwrap();
    let (local, ray) = (dir.join("local"), dir.join("ray"));
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["sweep", &spec.display().to_string(), "--out", &local.display().to_string()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(&python)
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/ray_sweep.py"))
        .args([
            &spec.display().to_string(),
            "--out",
            &ray.display().to_string(),
            "--num-cpus",
            "2",
            "--gaitlab",
            env!("CARGO_BIN_EXE_gaitlab"),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "ray_sweep.py: {}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!((summary["points"].as_u64(), summary["ran"].as_u64(), summary["errors"].as_u64()), (Some(6), Some(6), Some(2)), "{summary}");
    let (a, b) = (lines(&local), lines(&ray));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (i, x) in &a {
        let y = &b[i];
        assert_eq!((&x["point"], &x["scenario"], &x["summary"]), (&y["point"], &y["scenario"], &y["summary"]), "point {i}");
        assert_eq!(x.get("error").is_some(), y.get("error").is_some(), "point {i}");
    }
    assert_eq!(std::fs::read_to_string(local.join("results.csv")).unwrap().lines().count(), 7);
    assert_eq!(std::fs::read_to_string(local.join("results.csv")).unwrap(), std::fs::read_to_string(ray.join("results.csv")).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}
