//! The sagittal walker on the human reference (the roller-foot SLIP chosen from a speed,
//! `GaitSpec::human`), begun in motion, one line of results per run: the scan behind
//! `docs/experiments/2026-12-24-human-reference.md`.
//!
//! `cargo run --release --example human_reference_walk -- SPEED REST_LENGTH COP_TRAVEL
//! FOOT_POINT [STEPS [FROM_STANDING [SLIP_LEG_FORCES]]]` (the flags 0 or 1).
use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{self, WalkOptions};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let f = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (v, r0, travel, fp, steps, standing) = (f(0, 1.2), f(1, 1.30), f(2, 0.13), f(3, 0.059), f(4, 20.0) as usize, f(5, 0.0) > 0.5);
    let spec = match GaitSpec::human(v, 54.24, r0, travel, fp) {
        Ok(s) => s,
        Err(e) => return println!("no gait: {e}"),
    };
    println!("spec {spec:?}");
    let Ok(mut o) = WalkOptions::walk(spec, steps) else { return println!("no options") };
    if f(6, 0.0) > 0.5 {
        o.double_stance_forces = walk::DoubleStanceForces::SlipLegs;
    }
    if standing {
        o = match o.starting_from_standing() {
            Ok(o) => o,
            Err(e) => return println!("no start: {e}"),
        };
    }
    let s = match walk::run(&o) {
        Ok(s) => s,
        Err(e) => return println!("error: {e}"),
    };
    let jt = |k: &str| s.joint_torques.get(k).map(|t| format!("{:.2}", t.p95_nm_per_kg)).unwrap_or_default();
    println!(
        "speed {:.3?} len {:.3?} cad {:.1?} contacts {} steps {} fell {} com {:.4} torso {:.4} p95/kg {:?}",
        s.mean_speed_mps,
        s.step_length_m,
        s.cadence_steps_per_min,
        s.contacts_per_stance,
        s.steps_completed,
        s.fell,
        s.max_com_tracking_error_m,
        s.max_torso_error_rad,
        ["hip", "knee", "ankle"].map(jt)
    );
}
