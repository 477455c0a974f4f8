//! A 3D walk from the command line of this example, printed step by step:
//! `cargo run --release --example walk3d -- SPEED [STEPS [TURN_DEG_S [SIDEWAYS [STOP]]]]`.
//! Gains and options from the environment (see below); `TURN_AT=N` walks straight and
//! turns from the N-th step for `TURN_LEN` steps; `MODEL=FILE` another URDF; `TRACE=1`
//! prints the state every `EVERY` control steps (20), with each pad's load and the legs'
//! and trunk's angular momentum about the vertical; `ARMS` the arm swing, `ARMKP` the arms'
//! stiffness (critically damped for a 0.36 kg m² arm).

use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{Walk3dOptions, run_with};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = |i: usize, d: f64| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let opts = Walk3dOptions {
        command: WalkCommand { speed: arg(1, 0.5), turn_rate: arg(3, 0.0).to_radians(), sideways: arg(4, 0.0) },
        steps: arg(2, 10.0) as usize,
        stop: arg(5, 0.0) > 0.0,
        ..Walk3dOptions::default()
    };
    let mut opts = opts;
    let env = |k: &str| std::env::var(k).ok().and_then(|s| s.parse::<f64>().ok());
    let w = &mut opts.params;
    if let Some(x) = env("IK") {
        w.swing.ik_damping = x;
    }
    if let Some(x) = env("KR") {
        w.swing.foot_kr = x;
        w.swing.foot_dr = 2.0 * x.sqrt();
    }
    if let Some(x) = env("KP") {
        w.swing.foot_kp = x;
        w.swing.foot_kd = 2.0 * x.sqrt();
    }
    if let Some(x) = env("GAIN") {
        w.cop_gain = x;
    }
    if let Some(x) = env("EARLY") {
        w.early_step = x;
    }
    if let Some(x) = env("REACH") {
        w.swing.max_reach = x;
    }
    if let Some(x) = env("FGAIN") {
        w.cop_gain_forward = x;
    }
    if let Some(x) = env("MARGIN") {
        w.cop_margin = x;
    }
    if let Some(x) = env("LOWER") {
        w.lower = x;
    }
    if let Some(x) = env("CLEAR") {
        w.swing.clearance = x;
    }
    if let Some(x) = env("DS") {
        w.double_fraction = x;
    }
    if let Some(x) = env("WIDTH") {
        w.width = x;
    }
    if let Some(x) = env("YAWD") {
        w.stance.yaw_momentum_damping = x;
    }
    if let Some(x) = env("SPIN") {
        w.stance.spin_radius = x;
    }
    if let Some(x) = env("TKP") {
        w.stance.trunk_kp = x;
        w.stance.trunk_kd = x / 5.0;
    }
    if let Some(x) = env("COMKPZ") {
        w.stance.com_kp.z = x;
    }
    if let Some(x) = env("COMKDZ") {
        w.stance.com_kd.z = x;
    }
    if let Some(x) = env("ARMS") {
        w.arm_swing = x;
    }
    if let Some(x) = env("ARMKP") {
        w.stance.arm_kp = x;
        w.stance.arm_kd = 2.0 * (0.36 * x).sqrt();
    }
    if let Some(x) = env("JD") {
        w.stance.joint_damping = x;
    }
    if let Ok(m) = std::env::var("MODEL") {
        opts.model = Some(m.into());
    }
    if let Some(x) = env("ACC") {
        w.acceleration = x;
    }
    // TURN_AT=N: walk straight, turn at the command's rate from step N for TURN_LEN steps (10).
    if let Some(at) = env("TURN_AT") {
        let straight = WalkCommand { turn_rate: 0.0, ..opts.command };
        let turning = opts.command;
        opts.command = straight;
        opts.changes = vec![
            gaitlab::stepping::walk::run::CommandChange { after_steps: at as usize, command: turning },
            gaitlab::stepping::walk::run::CommandChange {
                after_steps: at as usize + env("TURN_LEN").unwrap_or(10.0) as usize,
                command: straight,
            },
        ];
    }
    if let Some(x) = env("DT") {
        opts.dt = x;
    }
    if let Ok(g) = std::env::var("GROUND") {
        opts.ground = g.parse()?;
    }
    let trace = std::env::var("TRACE").is_ok();
    let mut n = 0usize;
    let s = run_with(&opts, |world, h, w| {
        n += 1;
        if trace && n.is_multiple_of(std::env::var("EVERY").ok().and_then(|s| s.parse().ok()).unwrap_or(20)) {
            let (q, _) = h.state(world).unwrap();
            let k = h.dynamics.kinematics(&q, None).unwrap();
            let c = |i: usize| {
                let p = h.pad_centers(&k, i);
                let n = p.len() as f64;
                (p.iter().map(|p| p.x).sum::<f64>() / n, p.iter().map(|p| p.y).sum::<f64>() / n, p.iter().map(|p| p.z).sum::<f64>() / n)
            };
            let (l, r) = (c(0), c(1));
            let forces = world.pad_forces();
            let moment = |i: usize| {
                let pads: Vec<_> = h.feet[i].pads.iter().filter_map(|p| forces.get(p.world_pad)).collect();
                let n: f64 = pads.iter().map(|f| f.normal_force.z).sum();
                if n < 1.0 {
                    return (0.0, 0.0, 0.0);
                }
                let c = pads.iter().fold(nalgebra::Vector3::zeros(), |a, f| a + f.cop.coords * f.normal_force.z) / n;
                let mz: f64 = pads.iter().map(|f| (f.cop.coords - c).cross(&f.force()).z + f.couple().z).sum();
                let cap: f64 = pads.iter().map(|f| 0.5 * f.normal_force.z * ((f.cop.x - c.x).hypot(f.cop.y - c.y))).sum();
                let fh: f64 = pads.iter().map(|f| f.friction_force.norm()).sum();
                (mz, cap, fh)
            };
            let (ml, mr) = (moment(0), moment(1));
            let loads = |i: usize| -> Vec<String> {
                h.feet[i].pads.iter().filter_map(|p| forces.get(p.world_pad)).map(|f| format!("{:4.0}", f.normal_force.z)).collect()
            };
            println!("   pads L {} R {}", loads(0).join(" "), loads(1).join(" "));
            let lz = yaw_momentum(world, h);
            println!("   Lz legL {:6.2} legR {:6.2} trunk {:6.2}", lz[0], lz[1], lz[2]);
            println!(
                "   yaw moment L {:6.1} (cap {:5.1}, friction {:5.0} N) R {:6.1} (cap {:5.1}, friction {:5.0} N)",
                ml.0, ml.1, ml.2, mr.0, mr.1, mr.2
            );
            let yaw = |i: usize| k.poses()[h.feet[i].body].rotation.euler_angles();
            let (yl, yr) = (yaw(0), yaw(1));
            let pelvis = k.poses()[0].rotation.euler_angles();
            let joints: Vec<String> = h
                .actuated
                .iter()
                .zip(&w.last_torques)
                .filter(|(a, _)| a.name.starts_with("hip_yaw") || a.name.starts_with("ankle_roll") || a.name.starts_with("hip_roll"))
                .map(|(a, t)| format!("{} {:5.2} ({:5.0})", a.name, q[a.q_index], t))
                .collect();
            println!("   pelvis rpy ({:6.3},{:6.3},{:6.3}) {}", pelvis.0, pelvis.1, pelvis.2, joints.join(" "));
            println!("   foot rpy L ({:6.3},{:6.3},{:6.3}) R ({:6.3},{:6.3},{:6.3})", yl.0, yl.1, yl.2, yr.0, yr.1, yr.2);
            println!(
                "   feet L ({:6.3},{:6.3},{:6.3}) {:5.0} N  R ({:6.3},{:6.3},{:6.3}) {:5.0} N",
                l.0,
                l.1,
                l.2,
                h.foot_load(world, 0),
                r.0,
                r.1,
                r.2,
                h.foot_load(world, 1)
            );
            let t = &w.telemetry;
            println!(
                "{:6.3} {} com ({:6.3},{:6.3},{:6.3}) v ({:6.3},{:6.3}) xi ({:6.3},{:6.3}) cop ({:6.3},{:6.3}) wanted ({:6.3},{:6.3}) planned ({:6.3},{:6.3}) ref ({:6.3},{:6.3})",
                world.time(),
                format!("{:?}", w.phase()).split_whitespace().next().unwrap_or(""),
                t.com[0],
                t.com[1],
                t.com[2],
                t.com_velocity[0],
                t.com_velocity[1],
                t.capture_point[0],
                t.capture_point[1],
                t.cop[0],
                t.cop[1],
                t.cop_wanted[0],
                t.cop_wanted[1],
                t.cop_planned[0],
                t.cop_planned[1],
                t.capture_reference[0],
                t.capture_reference[1]
            );
        }
    })?;
    for f in &s.footsteps {
        println!(
            "t {:6.3} foot {} target ({:6.3},{:6.3}) placed ({:6.3},{:6.3}) com ({:6.3},{:6.3}) heading {:5.1}",
            f.time,
            f.foot,
            f.target[0],
            f.target[1],
            f.placed[0],
            f.placed[1],
            f.com[0],
            f.com[1],
            f.heading.to_degrees()
        );
    }
    let mut v = serde_json::to_value(&s)?;
    v.as_object_mut().map(|o| o.remove("footsteps"));
    println!("{}", serde_json::to_string_pretty(&v)?);
    Ok(())
}

/// Angular momentum about the vertical through the whole-body COM (kg m²/s) of the left
/// leg, the right leg and the rest of the body (pelvis, trunk, head and arms).
fn yaw_momentum(world: &gaitlab::sim::dim3::World, h: &gaitlab::stepping::Humanoid) -> [f64; 3] {
    let (q, v) = h.state(world).unwrap();
    let k = h.dynamics.kinematics(&q, Some(&v)).unwrap();
    let c = k.center_of_mass().unwrap();
    let mut lz = [0.0; 3];
    for (s, body) in k.segment_states().iter().zip(&h.model.bodies) {
        let l = (s.inertia * s.angular_velocity + (s.com - c).cross(&(s.velocity * s.mass))).z;
        let leg = ["thigh", "shank", "talus", "hindfoot", "forefoot", "hip_"].iter().any(|k| body.name.contains(k));
        lz[if !leg {
            2
        } else if body.name.ends_with("_l") {
            0
        } else {
            1
        }] += l;
    }
    lz
}
