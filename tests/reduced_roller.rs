//! The roller-foot SLIP (Whittington & Thelen 2009) and the gait chosen from speed:
//! its force against the gradient of its potential with the rolling constraint solved
//! independently, rolling without slipping, energy conservation, and human step length
//! and cadence (Grieve 1968's walk ratio) from 0.6 to 1.6 m/s.

use gaitlab::reduced::human_gait::{self, choose, human_cadence, human_step_length};
use gaitlab::reduced::*;

fn roller(radius: f64) -> SlipParams {
    let mut p = SlipParams::thesis();
    p.mass = 54.24;
    p.rest_length = 1.30;
    p.stiffness = 17_000.0;
    p.roll_radius = radius;
    p.placement = LegPlacement::RelativeToStance { phi: 0.54 };
    p
}

/// The leg's angle from vertical for a mass at (x, y) on an arc whose contact was at
/// `origin` when the leg was vertical: the root of `(x − origin − R ψ) cos ψ = (y − R) sin ψ`
/// (the centre `R ψ` along from `origin`, the leg from the centre to the mass), by
/// bisection. Independent of the library's rolling rate.
fn rolled_angle(x: f64, y: f64, origin: f64, r: f64) -> f64 {
    let f = |psi: f64| (x - origin - r * psi) * psi.cos() - (y - r) * psi.sin();
    let (mut a, mut b) = (-1.2, 1.2);
    assert!(f(a) * f(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(a) * f(m) <= 0.0 { b = m } else { a = m }
    }
    0.5 * (a + b)
}

/// Spring energy of a stance leg rolled on the arc from `origin`.
fn spring_energy(p: &SlipParams, x: f64, y: f64, origin: f64) -> f64 {
    let r = p.roll_radius;
    let psi = rolled_angle(x, y, origin, r);
    let l = (x - origin - r * psi).hypot(y - r);
    0.5 * p.stiffness * (l - (p.rest_length - r)).powi(2)
}

#[test]
fn roller_force_is_the_gradient_of_the_spring_energy_with_the_foot_rolling() {
    let p = roller(0.25);
    for (x, y) in [(-0.2, 1.22), (0.0, 1.25), (0.15, 1.24), (0.3, 1.18)] {
        // The contact the library holds for this pose is where the arc touches.
        let psi = rolled_angle(x, y, 0.0, p.roll_radius);
        let c = p.roll_radius * psi;
        let h = 1e-6;
        let fx = -(spring_energy(&p, x + h, y, 0.0) - spring_energy(&p, x - h, y, 0.0)) / (2.0 * h);
        let fy = -(spring_energy(&p, x, y + h, 0.0) - spring_energy(&p, x, y - h, 0.0)) / (2.0 * h);
        let f = p.leg_force(x, y, c);
        let scale = fx.hypot(fy).max(1.0);
        assert!((f[0] - fx).abs() < 1e-4 * scale && (f[1] - fy).abs() < 1e-4 * scale, "({x}, {y}): {f:?} against ({fx}, {fy})");
        // And it points from the contact point at the mass.
        assert!((f[0] * y - f[1] * (x - c)).abs() < 1e-9 * scale, "({x}, {y})");
    }
    // A point foot is Eq. 5.5: k (r0 − r) along the leg.
    let p0 = roller(0.0);
    let f = p0.leg_force(0.3, 1.2, 0.0);
    let r = 0.3f64.hypot(1.2);
    let k = p0.stiffness * (p0.rest_length - r) / r;
    assert!((f[0] - k * 0.3).abs() < 1e-9 && (f[1] - k * 1.2).abs() < 1e-9);
}

#[test]
fn the_contact_point_rolls_without_slipping_and_energy_is_kept() {
    let p = roller(0.25);
    // From the section of a walking cycle: leg 0 vertical, its contact at x = 0.
    let lc = find_limit_cycle(&p, CycleTarget::Speed(1.2)).expect("a roller-foot cycle at 1.2 m/s");
    let traj = simulate(&p, &lc.initial_state(), Stop::MidStances(4)).unwrap();
    let mut y = [0.0; 6];
    let e0 = p.energy(&[0.0, lc.z[0], lc.z[1], lc.z[2], 0.0, 0.0], [true, false]);
    let (mut worst_e, mut worst_roll, mut moved) = (0.0f64, 0.0f64, 0.0f64);
    let lift = traj.event_times(SlipEvent::LiftOff(0))[0];
    for i in 0..=2000 {
        let t = traj.t_end() * i as f64 / 2000.0;
        let ph = traj.state_at(t, &mut y);
        worst_e = worst_e.max(((p.energy(&y, ph.contact) - e0) / e0).abs());
        if t < lift - 1e-6 {
            // Leg 0 from its vertical: the contact has moved R ψ, ψ read from the pose.
            let psi = rolled_angle(y[0], y[1], 0.0, p.roll_radius);
            worst_roll = worst_roll.max((y[4] - p.roll_radius * psi).abs());
            moved = moved.max(y[4]);
        }
    }
    assert!(worst_e < 1e-8, "relative energy drift {worst_e:e}");
    assert!(moved > 0.03, "the contact moves forward ({moved} m)");
    assert!(worst_roll < 1e-7, "contact off the rolled arc by {worst_roll} m");
}

#[test]
fn a_speed_alone_chooses_a_gait_with_human_step_length_and_cadence() {
    let mut base = SlipParams::thesis();
    base.mass = 54.24;
    base.rest_length = 1.30;
    let speeds = [0.6, 0.8, 1.0, 1.2, 1.4, 1.6];
    // Each choice is a continuation from 1.0 m/s; two at a time.
    let chosen: Vec<_> = std::thread::scope(|s| {
        let jobs: Vec<_> =
            speeds.chunks(3).map(|vs| s.spawn(move || vs.iter().map(|&v| choose(&base, v, 0.15)).collect::<Vec<_>>())).collect();
        jobs.into_iter().flat_map(|j| j.join().unwrap()).collect()
    });
    for (v, g) in speeds.into_iter().zip(chosen) {
        let g = g.unwrap_or_else(|e| panic!("{v} m/s: {e}"));
        // A fixed point of the stride map at the speed asked.
        assert!(g.cycle.residual < 1e-6 && (g.cycle.speed - v).abs() < 1e-6, "{v} m/s: {:?}", g.cycle);
        let (len, cad) = (g.cycle.step_length, g.cadence());
        assert!((len / human_step_length(v) - 1.0).abs() < 0.10, "{v} m/s: step {len} m");
        assert!((cad / human_cadence(v) - 1.0).abs() < 0.10, "{v} m/s: cadence {cad}");
        assert!((g.cop_travel - 0.15).abs() < 1e-3 && g.params.roll_radius > 0.0, "{v} m/s: {g:?}");
        if v == 1.2 {
            // The two humps and the valley of human walking at this speed (the bounds).
            assert!((1.05..=1.35).contains(&g.peak_bw) && (0.55..=0.9).contains(&g.valley_bw), "{g:?}");
        }
    }
    // Grieve's walk ratio: the numbers the literature quotes.
    for (v, len, cad) in [(1.0, 0.62, 96.0), (1.2, 0.68, 105.0), (1.6, 0.79, 122.0)] {
        assert!((human_step_length(v) - len).abs() < 0.01 && (human_cadence(v) - cad).abs() < 1.0, "{v}");
    }
    assert!(choose(&base, f64::NAN, 0.15).is_err() && choose(&base, 1.0, -0.1).is_err());
    assert!(human_gait::human_valley_bw(0.6) > human_gait::human_valley_bw(1.6));
}
