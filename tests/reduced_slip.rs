//! SLIP and walking limit cycles (thesis Eqs. 5.1–5.7): conservation laws,
//! closed-form event times, return-map fixed points, symmetry, GRF shape.

use gaitlab::reduced::limit_cycle::{energy_level_multipliers, stride_jacobian};
use gaitlab::reduced::*;

fn thesis_cycle() -> LimitCycle {
    find_limit_cycle(&SlipParams::thesis(), CycleTarget::Speed(1.2)).expect("thesis limit cycle")
}

/// Simpson's rule over [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn slip_conserves_energy_over_several_steps() {
    let lc = thesis_cycle();
    let p = lc.params;
    let traj = simulate(&p, &lc.initial_state(), Stop::MidStances(6)).unwrap();
    let e0 = p.energy(&[lc.initial_state().x, lc.z[0], lc.z[1], lc.z[2], 0.0, 0.0], [true, false]);
    let (t0, t1) = (traj.t_start(), traj.t_end());
    let mut worst: f64 = 0.0;
    let mut y = [0.0; 6];
    for i in 0..=5000 {
        let t = t0 + (t1 - t0) * i as f64 / 5000.0;
        let ph = traj.state_at(t, &mut y);
        worst = worst.max(((p.energy(&y, ph.contact) - e0) / e0).abs());
    }
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn fixed_point_maps_onto_itself_and_hits_target_speed() {
    for (p, v) in [(SlipParams::thesis(), 1.2), (SlipParams::geyer2006(), 1.16)] {
        let lc = find_limit_cycle(&p, CycleTarget::Speed(v)).unwrap();
        // Apply the stride map independently of the solver's residual.
        let z2 = stride_map(&p, lc.z).unwrap();
        let err = (0..3).map(|i| (z2[i] - lc.z[i]).powi(2)).sum::<f64>().sqrt();
        assert!(err < 1e-8, "stride residual {err:e}");
        // Speed measured from a fresh simulation: distance over time of two strides.
        let traj = simulate(&p, &lc.initial_state(), Stop::MidStances(4)).unwrap();
        let s = traj.final_state();
        assert!((s.x / s.t - v).abs() < 1e-8, "speed {} vs {v}", s.x / s.t);
        assert!((s.t - 2.0 * lc.stride_period).abs() < 1e-8);
    }
}

#[test]
fn energy_target_gives_the_same_cycle_as_its_speed() {
    let p = SlipParams::thesis();
    let a = thesis_cycle();
    let b = find_limit_cycle(&p, CycleTarget::Energy(a.energy)).unwrap();
    assert!((b.speed - a.speed).abs() < 1e-6, "{} vs {}", b.speed, a.speed);
}

#[test]
fn left_and_right_steps_are_symmetric() {
    let lc = thesis_cycle();
    let traj = simulate(&lc.params, &lc.initial_state(), Stop::MidStances(6)).unwrap();
    let mids0 = traj.event_times(SlipEvent::MidStance(0));
    let mids1 = traj.event_times(SlipEvent::MidStance(1));
    let mut mids: Vec<f64> = [vec![0.0], mids0, mids1].concat();
    mids.sort_by(f64::total_cmp);
    assert_eq!(mids.len(), 7);
    let d: Vec<f64> = mids.windows(2).map(|w| w[1] - w[0]).collect();
    for w in d.windows(2) {
        assert!((w[1] - w[0]).abs() < 1e-8, "step durations {d:?}");
    }
    // Stance durations of each leg: touchdown to lift-off.
    let td1 = traj.event_times(SlipEvent::Touchdown(1));
    let lo1 = traj.event_times(SlipEvent::LiftOff(1));
    let td0 = traj.event_times(SlipEvent::Touchdown(0));
    let lo0 = traj.event_times(SlipEvent::LiftOff(0));
    // Leg 0 is in stance at t = 0, so its first lift-off belongs to no full stance.
    let st1 = lo1[0] - td1[0];
    let st0 = lo0[1] - td0[0];
    assert!((st1 - st0).abs() < 1e-8, "stance durations {st0} {st1}");
    // Foot spacing equals the step length on both sides.
    let feet: Vec<f64> =
        traj.phases.iter().filter(|p| p.contact == [true, true]).map(|p| p.segment.y_end[4] - p.segment.y_end[5]).collect();
    assert!(feet.len() >= 4);
    for f in &feet {
        assert!((f.abs() - lc.step_length).abs() < 1e-8);
    }
}

#[test]
fn mean_vertical_grf_over_a_stride_equals_weight() {
    // Momentum balance over a periodic stride: ∫(Fy - m g) dt = m Δvy = 0.
    let lc = thesis_cycle();
    let p = lc.params;
    let traj = simulate(&p, &lc.initial_state(), Stop::MidStances(2)).unwrap();
    let tp = traj.t_end();
    assert!((tp - lc.stride_period).abs() < 1e-9);
    // Piecewise Simpson between events, where the GRF has kinks.
    let mut knots = vec![0.0];
    knots.extend(traj.events.iter().map(|(t, _)| *t));
    let fy = |t: f64| traj.grf(t).iter().map(|g| g[1]).sum::<f64>();
    let fx = |t: f64| traj.grf(t).iter().map(|g| g[0]).sum::<f64>();
    let mut iy = 0.0;
    let mut ix = 0.0;
    for w in knots.windows(2) {
        iy += simpson(fy, w[0], w[1], 2000);
        ix += simpson(fx, w[0], w[1], 2000);
    }
    let ratio = iy / tp / (p.mass * p.gravity);
    assert!((ratio - 1.0).abs() < 1e-7, "mean Fy / mg = {ratio}");
    assert!((ix / tp).abs() < 1e-6 * p.mass * p.gravity, "mean Fx = {}", ix / tp);
}

#[test]
fn walking_vertical_grf_has_two_humps() {
    let lc = thesis_cycle();
    let traj = simulate(&lc.params, &lc.initial_state(), Stop::MidStances(2)).unwrap();
    let td = traj.event_times(SlipEvent::Touchdown(1))[0];
    let lo = traj.event_times(SlipEvent::LiftOff(1))[0];
    let n = 2000;
    let f: Vec<f64> = (0..=n).map(|i| traj.grf(td + (lo - td) * i as f64 / n as f64)[1][1]).collect();
    let humps = (1..n).filter(|&i| f[i] > f[i - 1] && f[i] >= f[i + 1]).count();
    assert_eq!(humps, 2);
    // The dip between the humps is below body weight, the humps above it.
    let w = lc.params.mass * lc.params.gravity;
    let fmax = f.iter().cloned().fold(0.0, f64::max);
    let mid = traj.grf(traj.event_times(SlipEvent::MidStance(1))[0])[1][1];
    assert!(fmax > w && mid < w, "max {fmax}, mid-stance {mid}, weight {w}");
}

#[test]
fn running_flight_events_match_ballistic_closed_form() {
    let attack = 68f64.to_radians();
    let p = SlipParams {
        mass: 80.0,
        stiffness: 20_000.0,
        rest_length: 1.0,
        gravity: 9.81,
        legs: 1,
        placement: LegPlacement::FixedAttack { attack },
        contact_velocity: 0.0,
        roll_radius: 0.0,
        ode: OdeOptions::default(),
    };
    let y0 = 1.05;
    let s0 = SlipState { t: 0.0, x: 0.0, y: y0, vx: 5.0, vy: 0.0, feet: [None, None], flight_ref_angle: 0.0 };
    let traj = simulate(&p, &s0, Stop::Touchdowns(2)).unwrap();
    let ytd = p.rest_length * attack.sin();
    let g = p.gravity;
    let td = traj.event_times(SlipEvent::Touchdown(0));
    assert!((td[0] - (2.0 * (y0 - ytd) / g).sqrt()).abs() < 1e-9, "first touchdown {}", td[0]);
    // From the lift-off state the flight is ballistic: apex and next touchdown in closed form.
    let lo = traj.event_times(SlipEvent::LiftOff(0))[0];
    let ph = traj.phases.iter().find(|p| p.end == Some(SlipEvent::LiftOff(0))).unwrap();
    let (ylo, vylo) = (ph.segment.y_end[1], ph.segment.y_end[3]);
    assert!(vylo > 0.0);
    let apex = traj.event_times(SlipEvent::Apex)[0];
    assert!((apex - (lo + vylo / g)).abs() < 1e-9, "apex {apex}");
    let t_next = lo + (vylo + (vylo * vylo + 2.0 * g * (ylo - ytd)).sqrt()) / g;
    assert!((td[1] - t_next).abs() < 1e-9, "second touchdown {} vs {t_next}", td[1]);
}

#[test]
fn vertical_hopper_stance_matches_harmonic_closed_form() {
    let p = SlipParams {
        mass: 70.0,
        stiffness: 15_000.0,
        rest_length: 1.0,
        gravity: 9.81,
        legs: 1,
        placement: LegPlacement::FixedAttack { attack: std::f64::consts::FRAC_PI_2 },
        contact_velocity: 0.0,
        roll_radius: 0.0,
        ode: OdeOptions::default(),
    };
    let h = 1.2;
    let s0 = SlipState { t: 0.0, x: 0.0, y: h, vx: 0.0, vy: 0.0, feet: [None, None], flight_ref_angle: 0.0 };
    let traj = simulate(&p, &s0, Stop::Apexes(1)).unwrap();
    let g = p.gravity;
    let t_td = (2.0 * (h - p.rest_length) / g).sqrt();
    let v = g * t_td;
    let w = (p.stiffness / p.mass).sqrt();
    let delta = p.mass * g / p.stiffness;
    let psi = (v / w).atan2(delta);
    let t_stance = (2.0 * std::f64::consts::PI - 2.0 * psi) / w;
    let td = traj.event_times(SlipEvent::Touchdown(0))[0];
    let lo = traj.event_times(SlipEvent::LiftOff(0))[0];
    assert!((td - t_td).abs() < 1e-9);
    assert!((lo - td - t_stance).abs() < 1e-9, "stance {} vs {t_stance}", lo - td);
    // Energy conserved: the hop returns to its drop height.
    assert!((traj.final_state().y - h).abs() < 1e-9);
}

#[test]
fn translating_contact_moves_at_its_velocity() {
    let lc = thesis_cycle();
    let mut p = lc.params;
    p.contact_velocity = 0.05;
    let traj = simulate(&p, &lc.initial_state(), Stop::Time(1.5)).unwrap();
    let td = traj.event_times(SlipEvent::Touchdown(1))[0];
    let lo = traj.event_times(SlipEvent::LiftOff(1)).first().copied().unwrap_or(traj.t_end());
    let c_td = traj.sample(td + 1e-9).contacts[1].unwrap()[0];
    let c_lo = traj.sample(lo - 1e-9).contacts[1].unwrap()[0];
    assert!(((c_lo - c_td) - 0.05 * (lo - td)).abs() < 1e-7);
}

#[test]
fn floquet_multipliers_agree_with_full_section_jacobian() {
    let lc = thesis_cycle();
    let j = stride_jacobian(&lc.params, lc.z).unwrap();
    let ev = j.complex_eigenvalues();
    // One multiplier is 1 (energy conservation); the others are those on the energy level.
    let near_one = ev.iter().filter(|c| (c.re - 1.0).hypot(c.im) < 1e-4).count();
    assert_eq!(near_one, 1, "eigenvalues {ev:?}");
    let restricted = energy_level_multipliers(&lc.params, lc.z).unwrap();
    for m in restricted {
        let best = ev.iter().map(|c| (c.re - m[0]).hypot(c.im - m[1])).fold(f64::INFINITY, f64::min);
        assert!(best < 1e-4, "multiplier {m:?} not among {ev:?}");
    }
    assert_eq!(lc.stable, lc.floquet.iter().all(|m| m[0].hypot(m[1]) < 1.0));
}

#[test]
fn reference_acceleration_matches_finite_difference_of_velocity() {
    let lc = thesis_cycle();
    let traj = simulate(&lc.params, &lc.initial_state(), Stop::MidStances(2)).unwrap();
    let h = 1e-5;
    for i in 1..40 {
        let t = traj.t_end() * i as f64 / 40.0;
        let s = traj.sample(t);
        let (a, b) = (traj.sample(t + h), traj.sample(t - h));
        if a.phase != s.phase || b.phase != s.phase {
            continue;
        }
        for k in 0..2 {
            let fd = (a.com_vel[k] - b.com_vel[k]) / (2.0 * h);
            assert!((fd - s.com_acc[k]).abs() < 1e-4 * (1.0 + s.com_acc[k].abs()), "t {t} k {k}: {fd} vs {}", s.com_acc[k]);
            let fdv = (a.com[k] - b.com[k]) / (2.0 * h);
            assert!((fdv - s.com_vel[k]).abs() < 1e-6);
        }
    }
}

#[test]
fn bad_input_is_an_error_naming_the_value() {
    let mut p = SlipParams::thesis();
    p.mass = -1.0;
    let e = find_limit_cycle(&p, CycleTarget::Speed(1.2)).unwrap_err();
    assert!(e.to_string().contains("mass"), "{e}");
    let p = SlipParams::thesis();
    let s = SlipState { t: 0.0, x: 0.0, y: f64::NAN, vx: 1.0, vy: 0.0, feet: [Some(0.0), None], flight_ref_angle: 0.0 };
    let e = simulate(&p, &s, Stop::Time(1.0)).unwrap_err();
    assert!(e.to_string().contains("NaN"), "{e}");
    assert!(find_limit_cycle(&p, CycleTarget::Speed(f64::NAN)).is_err());
    assert!(step_map(&p, [2.0 * p.rest_length, 1.0, 0.0]).is_err());
}
