//! The CLI run function: JSON keys and the physical checks it reports.

use gaitlab::reduced::*;

#[test]
fn run_summary_has_exactly_the_cli_keys() {
    let r = run_gait(ModelKind::Slip, 4).unwrap();
    let v = serde_json::to_value(&r).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|s| s.as_str()).collect();
    keys.sort();
    let mut want = vec![
        "steps_completed",
        "limit_cycle_residual",
        "energy_drift_rel",
        "vertical_grf_humps",
        "mean_vertical_grf_over_weight",
        "max_com_error_m",
        "max_torso_error_rad",
        "step_length_m",
        "period_s",
        "speed_mps",
        "floquet_multipliers",
    ];
    want.sort();
    assert_eq!(keys, want);
    assert_eq!(r.steps_completed, 4);
    assert!(r.energy_drift_rel < 1e-9);
    assert_eq!(r.vertical_grf_humps, 2);
    assert!((r.mean_vertical_grf_over_weight - 1.0).abs() < 1e-6);
    assert!((r.speed_mps - 1.2).abs() < 1e-8);
    assert!(r.max_com_error_m.is_none());
    // Samples cover the run and the speed is distance over time.
    let last = r.samples.last().unwrap();
    assert!((last.com[0] / last.t - 1.2).abs() < 1e-6);
}

#[test]
fn aslip_and_laslip_runs_track_the_slip() {
    for m in [ModelKind::Aslip, ModelKind::Laslip] {
        let r = run_gait(m, 4).unwrap();
        assert_eq!(r.steps_completed, 4);
        assert!(r.max_com_error_m.unwrap() < 1e-9, "{m:?}");
        assert!(r.max_torso_error_rad.unwrap() < 1e-12, "{m:?}");
        assert!((r.mean_vertical_grf_over_weight - 1.0).abs() < 1e-6, "{m:?}");
        assert!(r.samples.iter().all(|s| s.grf.iter().flatten().all(|v| v.is_finite())));
    }
}

#[test]
fn zero_steps_is_an_error() {
    assert!(run_gait(ModelKind::Slip, 0).unwrap_err().to_string().contains("steps"));
}
