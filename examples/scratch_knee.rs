use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{WalkOptions, Walker};
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let f = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (v, r0, travel, fp, gain, every) = (f(0, 1.2), f(1, 1.27), f(2, 0.13), f(3, 0.09), f(4, 40.0), f(5, 0.0) as usize);
    let mut o = WalkOptions::walk(GaitSpec::human(v, 54.24, r0, travel, fp).unwrap(), 1000).unwrap();
    if gain > 0.0 { o.stance_knee_hold = Some(gain); }
    let (mut w, mut world) = Walker::new(&o).unwrap();
    let mut i = 0;
    while w.summary().steps_completed < 1000 {
        let Some(s) = w.step(&mut world).unwrap() else { break };
        if every > 0 && i % every == 0 { println!("{:.3} {:?} x {:.3}/{:.3} z {:.3}/{:.3} knee {:.2} {:.2} ankle {:.2} {:.2} pads {:.0?}", s.t, s.phase, s.com[0], s.com_ref[0], s.com[1], s.com_ref[1], s.joints[0][1], s.joints[1][1], s.joints[0][2], s.joints[1][2], s.pads); }
        i += 1;
    }
    let s = w.summary();
    println!("end: steps {} fell {} {:?} speed {:?} com {:.3} knee {:?}", s.steps_completed, s.fell, s.stop_reason, s.mean_speed_mps, s.max_com_tracking_error_m, s.joint_torques.get("knee").map(|t| t.p95_nm_per_kg));
}
