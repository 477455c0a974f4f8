//! A walk on the human reference (`GaitSpec::human`), begun in motion at mid single
//! stance, traced: every EVERY control steps one line of phase, HAT COM against its
//! reference, torso angle, knee and ankle angles, each foot's load, centre of pressure and
//! `[heel, forefoot]` pad loads, and the commanded torques; at the end the steps walked,
//! why it stopped, and the summary's speed and knee torque. It walks until it falls or
//! STEPS steps are done. The traces behind
//! `docs/experiments/2026-12-24-human-reference-stance.md`.
//!
//! `cargo run --release --example walk_trace -- SPEED REST_LENGTH COP_TRAVEL FOOT_POINT
//! [EVERY [STEPS [URDF]]]` (EVERY 0: the end line only).
use std::io::Write;

use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{self, WalkOptions, Walker};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let f = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().expect("a number"));
    let (v, r0, travel, fp, every, steps) = (f(0, 1.2), f(1, 1.27), f(2, 0.13), f(3, 0.09), f(4, 20.0) as usize, f(5, 20.0) as usize);
    let base = WalkOptions { urdf: a.get(6).map_or(WalkOptions::default().urdf, Into::into), ..WalkOptions::default() };
    // The reference carries the model's own HAT mass.
    let hat_mass = match walk::load_model(&base) {
        Ok((_, _, map)) => map.hat_mass,
        Err(e) => return println!("no model: {e}"),
    };
    let o = match GaitSpec::human(v, hat_mass, r0, travel, fp)
        .map_err(|e| e.to_string())
        .and_then(|s| base.walking(s, steps).map_err(|e| e.to_string()))
    {
        Ok(o) => o,
        Err(e) => return println!("no walk: {e}"),
    };
    let (mut walker, mut world) = match Walker::new(&o) {
        Ok(w) => w,
        Err(e) => return println!("no start: {e}"),
    };
    let mut out = std::io::stdout().lock();
    let mut i = 0;
    while walker.summary().steps_completed < steps {
        let s = match walker.step(&mut world) {
            Ok(Some(s)) => s,
            Ok(None) => break,
            Err(e) => return println!("error: {e}"),
        };
        if every > 0 && i % every == 0 {
            let cop = s.cop.map(|c| c.map_or("-".to_string(), |x| format!("{x:.3}")));
            // A closed pipe (`| head`) ends the trace.
            let line = writeln!(
                out,
                "{:.3} {:?} x {:.3}/{:.3} z {:.3}/{:.3} torso {:.3} knee {:.2} {:.2} ankle {:.2} {:.2} load {:.0} {:.0} cop {} {} pads {:.0?} tau {:.0?}",
                s.t,
                s.phase,
                s.com[0],
                s.com_ref[0],
                s.com[1],
                s.com_ref[1],
                s.torso,
                s.joints[0][1],
                s.joints[1][1],
                s.joints[0][2],
                s.joints[1][2],
                s.loads[0],
                s.loads[1],
                cop[0],
                cop[1],
                s.pads,
                s.tau
            );
            if line.is_err() {
                return;
            }
        }
        i += 1;
    }
    let s = walker.summary();
    let knee = s.joint_torques.get("knee").map_or(f64::NAN, |t| t.p95_nm_per_kg);
    let _ = writeln!(
        out,
        "end: steps {} fell {} stop {:?} speed {:?} com error {:.4} m contacts {} knee p95 {:.2} N m/kg",
        s.steps_completed, s.fell, s.stop_reason, s.mean_speed_mps, s.max_com_tracking_error_m, s.contacts_per_stance, knee
    );
}
