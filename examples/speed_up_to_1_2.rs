//! From quiet standing to 1.2 m/s: the walk starts on the default 0.6 m/s gait, changes to
//! the 1.0 m/s gait (`GaitSpec::brisk`) over 5 steps, and at touchdown 8 is told to change
//! to the 1.2 m/s gait (`GaitSpec::fast`) over 4 (`Walker::change_gait`, as the Bevy
//! plugin's `ChangeGait` message does), its double stances split like the SLIP legs. This
//! is the walk `WalkOptions::fast_from_standing` plans in advance, told while walking. No
//! straight change from 0.6 to 1.2 m/s exists: the SLIPs between have no walking cycle (see
//! `control::walk`). Prints one line per touchdown: its time, the HAT's mean speed since the
//! touchdown before, and the largest COM tracking error in between.
//!
//! ```text
//! cargo run --release --example speed_up_to_1_2
//! ```

use gaitlab::control::gait::GaitSpec;
use gaitlab::control::phase::Phase;
use gaitlab::control::walk::{DoubleStanceForces, GaitChange, WalkOptions, Walker};

fn main() -> anyhow::Result<()> {
    let change = GaitChange { from: GaitSpec::default(), steps: 5 };
    let o = WalkOptions { gait_change: Some(change), double_stance_forces: DoubleStanceForces::SlipLegs, ..WalkOptions::default() }
        .walking(GaitSpec::brisk(), 60)?
        .starting_from_standing()?;
    let (mut walker, mut world) = Walker::new(&o)?;
    let (mut touchdowns, mut single, mut worst) = (0, false, 0.0f64);
    let mut last: Option<(f64, f64)> = None;
    println!("touchdown  time_s  speed_mps  max_com_error_mm");
    while touchdowns < 30 {
        let Some(x) = walker.control(&mut world)? else { break };
        worst = worst.max((x.com[0] - x.com_ref[0]).hypot(x.com[1] - x.com_ref[1]));
        let now = matches!(x.phase, Phase::Single { .. });
        if single && !now {
            touchdowns += 1;
            let speed = last.map_or(f64::NAN, |(t, c)| (x.com[0] - c) / (x.t - t));
            println!("{touchdowns:9}  {:6.3}  {speed:9.3}  {:16.1}", x.t, worst * 1e3);
            (last, worst) = (Some((x.t, x.com[0])), 0.0);
            if touchdowns == 8 {
                walker.change_gait(GaitSpec::fast(), 4)?;
            }
        }
        single = now;
        world.advance()?;
        walker.advanced();
    }
    let s = walker.summary();
    println!(
        "fell {}, {} touchdowns, COM within {:.1} mm, ends on {:?}",
        s.fell,
        s.steps_completed,
        s.max_com_tracking_error_m * 1e3,
        s.slip_gait
    );
    Ok(())
}
