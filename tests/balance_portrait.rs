//! Fig. 7.5 phase portraits: simulated classes against the analytic regions, PNG output.

use gaitlab::balance::euler::{EulerParams, EulerState, energy, region2_alpha_dot_sq, region3_lower_alpha_dot_sq};
use gaitlab::balance::portrait::{CellClass, EulerPortraitOptions, PortraitSpec, euler_portrait, phase_portrait};

/// Planar analytic prediction without rolling resistance (Sec. 7.2): stable iff
/// α̇ ≥ 0: U below the peak (region 1); α̇ < 0: α̇² below 7.27/7.33 and, outside the foot,
/// above 7.32. Returns None within `tol` (relative in α̇²) of a boundary.
fn predict(p: &EulerParams, alpha: f64, ad: f64, tol: f64) -> Option<bool> {
    let ap = p.alpha_peak();
    let near = |a: f64, b: f64| (a - b).abs() <= tol * b.abs().max(1e-3);
    let u = energy(p, &EulerState { alpha, alpha_dot: ad, ..EulerState::default() });
    let peak = p.peak_potential();
    // Energy margin as an α̇² equivalent.
    let e_sq = 2.0 * (peak - u) / p.pivot_inertia() + ad * ad;
    if ad >= 0.0 {
        if near(ad * ad, e_sq) {
            return None;
        }
        return Some(alpha < ap && u < peak);
    }
    let ub = region2_alpha_dot_sq(p, alpha);
    if near(ad * ad, ub) {
        return None;
    }
    if alpha < ap {
        return Some(ad * ad < ub);
    }
    let lb = region3_lower_alpha_dot_sq(p, alpha);
    if near(ad * ad, lb) || (alpha - ap).abs() < 1e-3 {
        return None;
    }
    Some(ad * ad > lb && ad * ad < ub)
}

fn small_spec(theta_dot: f64, threads: usize) -> PortraitSpec {
    PortraitSpec {
        params: EulerParams::fig_7_5().frictionless(),
        n_alpha: 16,
        n_alpha_dot: 16,
        alpha_range: (0.0, 0.4),
        alpha_dot_range: (-1.2, 0.4),
        threads,
        ..PortraitSpec::fig_7_5(theta_dot)
    }
}

#[test]
fn simulated_classes_match_the_analytic_regions_without_turning() {
    let spec = small_spec(0.0, 2);
    let g = phase_portrait(&spec).unwrap();
    assert_eq!(g.cells.len(), 256);
    let mut checked = 0;
    for c in &g.cells {
        if let Some(stable) = predict(&spec.params, c.alpha, c.alpha_dot, 0.02) {
            let got = c.class == CellClass::Stable;
            assert_eq!(got, stable, "cell {c:?}");
            if !stable {
                assert_eq!(c.class, CellClass::Fallen, "cell {c:?}");
            }
            checked += 1;
        }
    }
    assert!(checked > 230, "{checked}");
    assert!(g.count(CellClass::Stable) > 10 && g.count(CellClass::Fallen) > 100);
    // The computation does not depend on how the grid is split over threads.
    let g1 = phase_portrait(&PortraitSpec { threads: 1, ..spec }).unwrap();
    assert_eq!(g1.cells, g.cells);
}

#[test]
fn spinning_shrinks_the_stable_set() {
    // Fig. 7.5: the regions of stability shrink as θ̇ grows.
    let p = EulerParams::fig_7_5();
    let g0 = phase_portrait(&PortraitSpec { params: p, ..small_spec(0.0, 2) }).unwrap();
    let g5 = phase_portrait(&PortraitSpec { params: p, ..small_spec(5.0, 2) }).unwrap();
    let ok = |g: &gaitlab::balance::PhaseGrid| g.count(CellClass::Stable) + g.count(CellClass::NotFallen);
    assert!(ok(&g5) < ok(&g0), "{} vs {}", ok(&g5), ok(&g0));
    assert_eq!(g5.count(CellClass::LiftOff), 0);
}

#[test]
fn portrait_png_and_summary() {
    let dir = std::env::temp_dir().join(format!("gaitlab_balance_portrait_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("fig_7_5.png");
    let opts = EulerPortraitOptions {
        spec: PortraitSpec { n_alpha: 10, n_alpha_dot: 8, threads: 2, ..PortraitSpec::fig_7_5(0.0) },
        theta_dots: vec![0.0, 5.0],
        panel_px: (200, 160),
    };
    let s = euler_portrait(&png, &opts).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    // Each 200 × 160 panel gets margins for its ticks and labels; a title above, a legend below.
    assert!(width > 400 && height > 160 + 60, "{width} × {height}");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let ink = |x0: u32, x1: u32, y0: u32, y1: u32| {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let i = (y * width + x) as usize * channels;
                buf[i] < 80 && buf[i + 1] < 80 && buf[i + 2] < 80
            })
            .count()
    };
    // Text is drawn: the title band, the first panel's left margin (tick labels, the α̇ label)
    // and the band under the panels (tick labels, the α label, the legend) hold black strokes.
    assert!(ink(0, width, 0, 30) > 100, "no title");
    assert!(ink(0, 60, 60, 220) > 100, "no α̇ ticks or label");
    assert!(ink(0, width, height - 60, height) > 200, "no legend");
    assert_eq!(s.panels.len(), 2);
    assert_eq!(s.grids.len(), 2);
    for (panel, g) in s.panels.iter().zip(&s.grids) {
        assert_eq!(panel.stable + panel.not_fallen + panel.fallen + panel.lift_off + panel.undecided, 80);
        assert_eq!(panel.fpe_line_points, g.fpe_line.len());
    }
    let v = serde_json::to_value(&s).unwrap();
    assert!(v.get("grids").is_none() && v["panels"].as_array().unwrap().len() == 2);
    std::fs::remove_dir_all(&dir).ok();
    // Bad path and bad grid are errors, not panics.
    assert!(euler_portrait(std::path::Path::new("/nonexistent/dir/x.png"), &opts).is_err());
    let bad = EulerPortraitOptions { spec: PortraitSpec { n_alpha: 0, ..opts.spec }, ..opts.clone() };
    assert!(euler_portrait(&png, &bad).is_err());
}
