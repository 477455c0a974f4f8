//! The human GRF reference (`tests/data/referenceGRF.sto`) and the stance profiles a
//! walk is compared with it by (`experiments::reference_grf`): the file read back against a
//! plain reading of its table here, the humps of an analytic stance recovered, and bad
//! files refused by name.

use gaitlab::experiments::reference_grf::{self, PROFILE_POINTS, StanceProfile};

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/referenceGRF.sto");

/// `(time, left vy, right vy)` rows of the file, read without the library.
fn table() -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(FILE).unwrap();
    let mut lines = text.lines().skip_while(|l| l.trim() != "endheader").skip(1);
    let header: Vec<&str> = lines.next().unwrap().split('\t').map(str::trim).collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, l, r) = (col("time"), col("ground_force_l_vy"), col("ground_force_r_vy"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let cells: Vec<f64> = line.split('\t').filter(|c| !c.trim().is_empty()).map(|c| c.trim().parse().unwrap()).collect();
            [cells[t], cells[l], cells[r]]
        })
        .collect()
}

#[test]
fn the_measured_half_cycle_is_one_stance_with_two_humps() {
    let rows = table();
    let grf = reference_grf::read_sto(FILE.as_ref()).unwrap();
    assert_eq!(grf.time.len(), rows.len());
    // The body weight: the mean total vertical force; the plain sample mean agrees with the
    // trapezoidal one to a fraction of a percent on this 10 ms table.
    let w = grf.weight();
    let sample_mean = rows.iter().map(|r| r[1] + r[2]).sum::<f64>() / rows.len() as f64;
    assert!((w / sample_mean - 1.0).abs() < 0.01, "weight {w} N, sample mean {sample_mean} N");
    // The right foot lands at the start and the left leaves: the stance is the right foot's
    // half cycle and then the left foot's unloading, until it is under 3 % of the weight.
    assert!(rows[1][2] > rows[0][2] && rows[1][1] < rows[0][1]);
    let off = rows.iter().position(|r| r[1] < 0.03 * w).unwrap();
    let stance = grf.half_cycle_stance().unwrap();
    let end = rows[rows.len() - 1][0];
    assert!((stance.duration_s - (end + rows[off][0] - rows[0][0])).abs() < 1e-9, "stance {} s", stance.duration_s);
    assert_eq!(stance.force_bw.len(), PROFILE_POINTS);
    assert!((stance.force_bw[0] - rows[0][2] / w).abs() < 1e-9);
    // Its humps: the largest right-foot force (the loading peak, 1138 N at 58 ms) and, late
    // in stance, the push-off hump; the resampled profile meets each within 2 %.
    let s = reference_grf::shape(&stance);
    let (i1, peak1) = rows.iter().enumerate().map(|(i, r)| (i, r[2])).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!((s.first_peak_bw / (peak1 / w) - 1.0).abs() < 0.02, "{s:?}, peak {peak1} N");
    assert!((s.first_peak_at - rows[i1][0] / stance.duration_s).abs() < 0.02, "{s:?}");
    let late = rows.iter().filter(|r| r[0] > 0.5 * stance.duration_s).map(|r| r[2]).fold(0.0, f64::max);
    assert!((s.second_peak_bw / (late / w) - 1.0).abs() < 0.02, "{s:?}, late peak {late} N");
    assert!(s.first_peak_at < s.valley_at && s.valley_at < s.second_peak_at);
    assert!(s.valley_bw < s.first_peak_bw && s.valley_bw < s.second_peak_bw, "{s:?}");
}

/// Two stances of `f(s) = W (sin πs + 0.3 sin 3πs)` (humps near s = 0.23 and 0.77, a
/// 0.7 W valley at s = 0.5) in a 1 kHz series, with flight between them.
fn analytic_walk(w: f64) -> (Vec<f64>, Vec<f64>) {
    let bump = |s: f64| (std::f64::consts::PI * s).sin() + 0.3 * (3.0 * std::f64::consts::PI * s).sin();
    let t: Vec<f64> = (0..3000).map(|i| i as f64 * 1e-3).collect();
    let f = t
        .iter()
        .map(|&t| {
            let stance = |t0: f64| ((t - t0) / 0.7).clamp(0.0, 1.0);
            if (0.5..1.2).contains(&t) {
                w * bump(stance(0.5))
            } else if (1.9..2.6).contains(&t) {
                w * bump(stance(1.9))
            } else {
                0.0
            }
        })
        .collect();
    (t, f)
}

#[test]
fn a_stance_profile_recovers_the_humps_of_an_analytic_stance() {
    let w = 800.0;
    let (t, f) = analytic_walk(w);
    let found = reference_grf::stances(&t, &f, w, 0.2);
    assert_eq!(found.len(), 2);
    // Each stance starts where the force first passes 3 % of the weight: a few ms into the
    // analytic stance, so its duration is short by that much at each end.
    let bump = |s: f64| (std::f64::consts::PI * s).sin() + 0.3 * (3.0 * std::f64::consts::PI * s).sin();
    let (mut best, mut at) = (0.0, 0.0);
    for i in 0..=5000 {
        let s = i as f64 / 10_000.0;
        if bump(s) > best {
            (best, at) = (bump(s), s);
        }
    }
    for p in &found {
        assert!((p.duration_s - 0.7).abs() < 0.02, "duration {}", p.duration_s);
        let s = reference_grf::shape(p);
        assert!((s.first_peak_bw - best).abs() < 2e-3 && (s.second_peak_bw - best).abs() < 2e-3, "{s:?}, analytic peak {best}");
        assert!((s.first_peak_at - at).abs() < 0.02 && (s.second_peak_at - (1.0 - at)).abs() < 0.02, "{s:?}, analytic peak at {at}");
        assert!((s.valley_bw - 0.7).abs() < 2e-3 && (s.valley_at - 0.5).abs() < 0.02, "{s:?}");
    }
    // The mean of identical stances is that stance, and a 10 % stronger one differs by 10 %
    // of its RMS.
    let mean = reference_grf::mean_profile(&found).unwrap();
    assert!(reference_grf::rms_difference(&mean, &found[0]) < 1e-3);
    let stronger = StanceProfile { duration_s: mean.duration_s, force_bw: mean.force_bw.iter().map(|x| 1.1 * x).collect() };
    let rms = (mean.force_bw.iter().map(|x| x * x).sum::<f64>() / PROFILE_POINTS as f64).sqrt();
    assert!((reference_grf::rms_difference(&stronger, &mean) - 0.1 * rms).abs() < 1e-12);
    // Compared with the measured file, the walk's stances (two per foot, both feet given
    // the same loads) are found and averaged; a walk without a complete stance is refused.
    let reference = reference_grf::read_sto(FILE.as_ref()).unwrap();
    let c = reference_grf::compare(&reference, &t, [&f, &f], w, 0.01).unwrap();
    assert_eq!(c.model_stances, 4);
    assert!((c.model.valley_bw - 0.7).abs() < 0.01, "{c:?}");
    let flat = vec![0.0; t.len()];
    let e = reference_grf::compare(&reference, &t, [&flat, &flat], w, 0.01).unwrap_err().to_string();
    assert!(e.contains("no complete stance"), "{e}");
}

#[test]
fn bad_grf_files_are_refused_by_name_line_and_column() {
    let dir = std::env::temp_dir().join(format!("gaitlab_grf_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let header = "version=1\nendheader\ntime\tground_force_r_vy\tground_force_l_vy\n";
    let cases = [
        ("no_header.sto", "time\tground_force_r_vy\n0\t1\n".to_string(), vec!["no_header.sto", "endheader"]),
        ("no_column.sto", "endheader\ntime\tground_force_r_vy\n0\t1\n".to_string(), vec!["no_column.sto", "ground_force_l_vy"]),
        (
            "bad_number.sto",
            format!("{header}0\t1\t2\n0.01\tx\t2\n0.02\t1\t2\n"),
            vec!["bad_number.sto", "line 5", "ground_force_r_vy", "`x`"],
        ),
        ("backwards.sto", format!("{header}0\t1\t2\n0.02\t1\t2\n0.01\t1\t2\n"), vec!["backwards.sto", "line 6", "does not increase"]),
    ];
    for (name, text, expect) in cases {
        let e = reference_grf::read_sto(&write(name, &text)).unwrap_err().to_string();
        for want in expect {
            assert!(e.contains(want), "{name}: `{e}` should mention `{want}`");
        }
    }
    // Read, but not a half cycle from a heel strike: both feet loaded and still.
    let still = write("still.sto", &format!("{header}0\t400\t400\n0.01\t400\t400\n0.02\t400\t400\n"));
    let e = reference_grf::read_sto(&still).unwrap().half_cycle_stance().unwrap_err().to_string();
    assert!(e.contains("still.sto") && e.contains("heel strike"), "{e}");
    let e = reference_grf::read_sto(&dir.join("missing.sto")).unwrap_err().to_string();
    assert!(e.contains("missing.sto") && e.contains("cannot read"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
