//! The pure contact laws against closed forms and independent quadrature.

use gaitlab::contact::*;
use gaitlab::experiments::heel_drop::HeelDropParams;
use nalgebra::{Point3, Vector3};
use std::f64::consts::PI;

/// Composite Simpson rule on [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Moments of the cap by cylindrical quadrature about the sphere centre:
/// z runs along the inward normal from the plane z = R − h to R, and each
/// slice is integrated numerically in r (an independent route from the
/// polynomial closed forms in `cap`).
fn quadrature(r: f64, h: f64) -> (f64, f64, f64, f64) {
    let c = r - h;
    let n = 400;
    let slice = |z: f64, g: &dyn Fn(f64) -> f64| {
        let rho = (r * r - z * z).max(0.0).sqrt();
        simpson(g, 0.0, rho, 200)
    };
    let v = simpson(|z| slice(z, &|x| 2.0 * PI * x), c, r, n);
    let zm = simpson(|z| z * slice(z, &|x| 2.0 * PI * x), c, r, n) / v;
    let szz = simpson(|z| (z - zm).powi(2) * slice(z, &|x| 2.0 * PI * x), c, r, n);
    // ∫ x² over a ring of radius x is π x³ dx
    let sxx = simpson(|z| slice(z, &|x| PI * x * x * x), c, r, n);
    (v, zm, sxx, szz)
}

#[test]
fn cap_moments_match_quadrature() {
    for &(r, h) in &[(0.0459, 0.012), (0.0165, 0.004), (0.05, 0.05), (0.05, 0.08), (0.03, 1e-4)] {
        let cap = sphere_cap(r, h);
        let (v, zm, sxx, szz) = quadrature(r, h);
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(cap.volume, v) < 1e-6, "V {} vs {}", cap.volume, v);
        assert!(rel(cap.centroid_from_center, zm) < 1e-6, "z̄ {} vs {}", cap.centroid_from_center, zm);
        assert!(rel(cap.j_axial, 2.0 * sxx) < 1e-5, "J_axial {} vs {}", cap.j_axial, 2.0 * sxx);
        assert!(rel(cap.j_transverse, sxx + szz) < 1e-5, "J_t {} vs {}", cap.j_transverse, sxx + szz);
    }
}

#[test]
fn cap_matches_textbook_closed_forms() {
    let r = 0.04;
    for &h in &[0.001, 0.01, 0.03, 0.05, 0.079] {
        let cap = sphere_cap(r, h);
        let v = PI * h * h * (3.0 * r - h) / 3.0;
        let zbar = 3.0 * (2.0 * r - h).powi(2) / (4.0 * (3.0 * r - h));
        assert!(((cap.volume - v) / v).abs() < 1e-12);
        assert!((cap.centroid_from_center - zbar).abs() < 1e-12);
        assert!((cap.patch_radius - (r * r - (r - h).powi(2)).sqrt()).abs() < 1e-12);
    }
    // The whole sphere: V = 4/3 π R³ and every second moment is 2/5 R² V.
    let full = sphere_cap(r, 2.0 * r);
    let v = 4.0 / 3.0 * PI * r.powi(3);
    assert!(((full.volume - v) / v).abs() < 1e-12);
    assert!(full.centroid_from_center.abs() < 1e-12);
    assert!(((full.j_axial - 0.4 * r * r * v) / full.j_axial).abs() < 1e-12);
    assert!(((full.j_transverse - 0.4 * r * r * v) / full.j_transverse).abs() < 1e-12);
    // Deeper than the sphere clamps to it; negative depth is no contact.
    assert_eq!(sphere_cap(r, 3.0 * r).volume, full.volume);
    assert_eq!(sphere_cap(r, -0.01).volume, 0.0);
}

#[test]
fn spin_radius_matches_quadrature() {
    let r: f64 = 0.0459;
    for &h in &[0.002f64, 0.012, 0.03] {
        let c = r - h;
        let a = (h * (2.0 * r - h)).sqrt();
        let delta = |x: f64| (r * r - x * x).sqrt() - c;
        let num = simpson(|x| x * delta(x) * 2.0 * PI * x, 0.0, a, 20000);
        let den = simpson(|x| delta(x) * 2.0 * PI * x, 0.0, a, 20000);
        let cap = sphere_cap(r, h);
        assert!(((cap.spin_radius - num / den) / (num / den)).abs() < 1e-6);
        // Winkler pressure integrates to k V (Eq. 4.1 at rest).
        assert!(((den - cap.volume) / cap.volume).abs() < 1e-6);
    }
}

fn resting(depth: f64, velocity: Vector3<f64>, angular_velocity: Vector3<f64>) -> ContactPoint {
    ContactPoint {
        center: Point3::new(0.0, 0.0, VolumetricPad::HEEL.radius - depth),
        normal: Vector3::z_axis(),
        depth,
        velocity,
        angular_velocity,
    }
}

#[test]
fn volumetric_force_is_zero_and_continuous_at_zero_depth() {
    let law = ContactLaw::Volumetric(VolumetricPad::HEEL);
    let v = Vector3::new(0.3, 0.0, -0.5);
    let w = Vector3::new(1.0, 2.0, 3.0);
    let at0 = evaluate(&law, &resting(0.0, v, w));
    assert_eq!(at0.force(), Vector3::zeros());
    assert_eq!(at0.couple(), Vector3::zeros());
    let mut last = f64::INFINITY;
    for k in 1..8 {
        let d = 10f64.powi(-k);
        let f = evaluate(&law, &resting(d, v, w));
        let size = f.force().norm() + f.couple().norm();
        assert!(size < last, "force must shrink towards zero depth");
        last = size;
    }
    assert!(last < 1e-6);
}

#[test]
fn volumetric_normal_force_is_eq_4_1_and_never_pulls() {
    let pad = VolumetricPad::HEEL;
    let law = ContactLaw::Volumetric(pad);
    let d = 0.01;
    let cap = sphere_cap(pad.radius, d);
    let down = Vector3::new(0.0, 0.0, -0.4);
    let f = evaluate(&law, &resting(d, down, Vector3::zeros()));
    let expected = pad.stiffness * cap.volume * (1.0 + pad.damping * 0.4);
    assert!((f.normal_force.z - expected).abs() < 1e-9 * expected);
    assert!((f.point.z - (pad.radius - d - cap.centroid_from_center)).abs() < 1e-12);
    // Leaving faster than 1/a: the damping term would pull; the law clamps at zero.
    let up = Vector3::new(0.0, 0.0, 2.0 / pad.damping);
    assert_eq!(evaluate(&law, &resting(d, up, Vector3::zeros())).normal_force.norm(), 0.0);
}

#[test]
fn rolling_resistance_is_eq_4_2_and_spin_friction_opposes_spin() {
    let pad = VolumetricPad::HEEL;
    let law = ContactLaw::Volumetric(pad);
    let d = 0.008;
    let cap = sphere_cap(pad.radius, d);
    let w = Vector3::new(2.0, -1.0, 5.0);
    let f = evaluate(&law, &resting(d, Vector3::zeros(), w));
    let w_t = Vector3::new(2.0, -1.0, 0.0);
    let expected = -pad.stiffness * pad.damping * cap.j_transverse * w_t;
    assert!((f.rolling_torque - expected).norm() < 1e-12 * expected.norm());
    // Spinning fast (well past v_d at the spin radius): μ_d f_N r_spin against the spin.
    let fn_mag = f.normal_force.norm();
    let spin = pad.friction.mu_dynamic * fn_mag * cap.spin_radius;
    assert!((f.spin_torque.z + spin).abs() < 1e-9 * spin);
    assert_eq!(f.spin_torque.x, 0.0);
}

#[test]
fn friction_coefficient_follows_fig_3_2() {
    let fr = Friction::TABLE_B1;
    assert_eq!(fr.coefficient(0.0), 0.0);
    assert!((fr.coefficient(fr.v_static) - fr.mu_static).abs() < 1e-15);
    assert!((fr.coefficient(fr.v_dynamic) - fr.mu_dynamic).abs() < 1e-15);
    assert_eq!(fr.coefficient(1.0), fr.mu_dynamic);
    // C¹: the slope vanishes at both ends of each cubic step.
    let h = 1e-9;
    for &v in &[fr.v_static, fr.v_dynamic] {
        let left = (fr.coefficient(v) - fr.coefficient(v - h)) / h;
        let right = (fr.coefficient(v + h) - fr.coefficient(v)) / h;
        assert!(left.abs() < 1e-3 && right.abs() < 1e-3);
    }
    // Friction force opposes slip with magnitude μ f_N.
    let law = ContactLaw::Volumetric(VolumetricPad::HEEL);
    let f = evaluate(&law, &resting(0.01, Vector3::new(0.5, 0.0, 0.0), Vector3::zeros()));
    let expected = fr.mu_dynamic * f.normal_force.norm();
    assert!((f.friction_force.x + expected).abs() < 1e-9 * expected);
    assert!(Friction { v_static: 0.02, ..fr }.validated().is_err());
}

#[test]
fn hunt_crossley_is_eq_3_1() {
    let hc = HuntCrossley::TABLE_A2;
    let y: f64 = 0.004;
    assert!((hc.normal_force(y, 0.0) - 8.0e5 * y.powf(2.2)).abs() < 1e-9);
    // Damping ramps in with depth: none at the surface, c_max from y₁ on.
    assert_eq!(hc.normal_force(0.0, 1.0), 0.0);
    let deep: f64 = 0.02;
    assert!((hc.normal_force(deep, 0.1) - (8.0e5 * deep.powf(2.2) + 100.0)).abs() < 1e-9);
    assert_eq!(hc.normal_force(y, -100.0), 0.0);
}

#[test]
fn static_depth_solves_k_v_equals_load() {
    let pad = VolumetricPad::HEEL;
    let load = 10.0 * 9.81;
    let d = pad.static_depth(load).unwrap();
    assert!((pad.stiffness * sphere_cap(pad.radius, d).volume - load).abs() < 1e-9 * load);
    assert!(pad.static_depth(1e12).is_none());
}

#[test]
fn bad_pad_parameters_are_named() {
    let bad = VolumetricPad { radius: -0.01, ..VolumetricPad::HEEL };
    let e = bad.validated().unwrap_err().to_string();
    assert!(e.contains("radius") && e.contains("-0.01"), "{e}");
    let nan = VolumetricPad { stiffness: f64::NAN, ..VolumetricPad::HEEL };
    assert!(nan.validated().unwrap_err().to_string().contains("stiffness"));
}

#[test]
fn heel_drop_loss_vanishes_without_damping_and_grows_with_it() {
    let base = HeelDropParams::default();
    let at = |a: f64| HeelDropParams { pad: VolumetricPad { damping: a, ..base.pad }, ..base }.energy_loss().unwrap();
    assert!(at(0.0).abs() < 1e-9, "an elastic pad loses nothing: {}", at(0.0));
    let mut last = 0.0;
    for a in [0.01, 0.0648, 0.3, 1.0, 3.0] {
        let loss = at(a);
        assert!(loss > last, "loss must grow with a");
        last = loss;
    }
    // Ch. 4: the heel pad compresses about 12 mm under one body weight.
    let (summary, _) = base.run(None).unwrap();
    assert!((10.0..14.0).contains(&summary.peak_compression_mm), "{}", summary.peak_compression_mm);
    // Fitting recovers the requested loss.
    let a = base.fit_damping(0.29).unwrap();
    assert!((at(a) - 0.29).abs() < 1e-6);
}
