use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{WalkOptions, Walker};
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let f = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (v, r0, travel, fp, hold) = (f(0, 0.8), f(1, 1.27), f(2, 0.13), f(3, 0.09), f(4, 0.0));

    let spec = GaitSpec::human(v, 54.24, r0, travel, fp).unwrap();
    let base = WalkOptions { urdf: std::env::var("URDF").map(Into::into).unwrap_or(WalkOptions::default().urdf), ..WalkOptions::default() };

    let mut o = base.walking(spec, 12).unwrap();
    o.single_stance_roll = std::env::var("ROLL").is_ok();
    let _ = hold;
    let every = f(5, 10.0) as usize;
    let (mut w, mut world) = Walker::new(&o).unwrap();
    let mut i = 0;
    while let Some(s) = w.step(&mut world).unwrap() {
        if i % every == 0 {
            println!("{:.3} {:?} x {:.3}/{:.3} z {:.3}/{:.3} th {:.3} knee {:.2} {:.2} ank {:.2} {:.2} L {:.0} {:.0} cop {:?} pads {:.0?} tau {:.0?}",
              s.t, s.phase, s.com[0], s.com_ref[0], s.com[1], s.com_ref[1], s.torso, s.joints[0][1], s.joints[1][1], s.joints[0][2], s.joints[1][2], s.loads[0], s.loads[1], s.cop.map(|c| c.map(|c| (c*1000.0).round()/1000.0)), s.pads, s.tau);
        }
        i += 1;
    }
    let su = w.summary();
    println!("END steps {} fell {} reason {:?} com {:.4} speed {:?} contacts {} knee p95 {:?}", su.steps_completed, su.fell, su.stop_reason, su.max_com_tracking_error_m, su.mean_speed_mps, su.contacts_per_stance, su.joint_torques.get("knee").map(|t| t.p95_nm_per_kg));
}
