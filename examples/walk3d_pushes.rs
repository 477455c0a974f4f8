//! Pushes while the 3D humanoid walks (issue 20): 0.1 s pushes at the pelvis from eight
//! directions at four phases of the stride, and the largest push recovered per direction.
//!
//! `cargo run --release --example walk3d_pushes -- [SPEED [DV]]` (defaults 1.0 m/s and
//! the Δv = 0.3 m/s; `MODEL=FILE` another URDF). Each push begins after eight
//! steps, at a phase of the stride read from an unpushed walk; "recovered" is three more
//! steps without falling.

use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{Walk3dOptions, WalkPush, run};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = |i: usize, d: f64| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (speed, dv) = (arg(1, 1.0), arg(2, 0.3));
    let dt = std::env::var("DT").ok().and_then(|s| s.parse().ok()).unwrap_or(gaitlab::sim::DEFAULT_DT);
    let model = std::env::var("MODEL").ok().map(Into::into);
    let base = Walk3dOptions { model, command: WalkCommand { speed, ..WalkCommand::default() }, steps: 14, dt, ..Walk3dOptions::default() };
    let plain = run(&base)?;
    if plain.fell {
        return Err(format!("the unpushed walk at {speed} m/s falls").into());
    }
    let mass = 80.0;
    let (t8, t10) = (plain.footsteps[7].time - base.settle_s, plain.footsteps[9].time - base.settle_s);
    let stride = t10 - t8;
    let pushed = |ns: f64, deg: f64, phase: f64| -> Result<bool, Box<dyn std::error::Error>> {
        let push = WalkPush { impulse_ns: ns, direction_deg: deg, at_s: t8 + phase * stride, duration_s: WalkPush::DURATION_S };
        let s = run(&Walk3dOptions { pushes: vec![push], ..base.clone() })?;
        Ok(s.pushes[0].recovered)
    };
    println!("{speed} m/s, pushes of {dv} m/s ({:.0} N s) over 0.1 s at the pelvis, after 8 steps:", dv * mass);
    let mut recovered = 0;
    for k in 0..8 {
        let deg = 45.0 * k as f64;
        let row: Vec<bool> = (0..4).map(|p| pushed(dv * mass, deg, p as f64 / 4.0)).collect::<Result<_, _>>()?;
        recovered += row.iter().filter(|r| **r).count();
        println!("  {deg:5.0}°  phases 0, ¼, ½, ¾: {}", row.iter().map(|r| if *r { "ok " } else { "fell" }).collect::<Vec<_>>().join(" "));
    }
    println!("recovered {recovered} of 32");
    println!("largest Δv recovered at phase 0 (bisection, 0.02 m/s):");
    for k in 0..8 {
        let deg = 45.0 * k as f64;
        let (mut lo, mut hi) = (0.0, 1.5);
        while hi - lo > 0.02 {
            let mid = (lo + hi) / 2.0;
            if pushed(mid * mass, deg, 0.0)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        println!("  {deg:5.0}°  {lo:.2} m/s");
    }
    Ok(())
}
