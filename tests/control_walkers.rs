//! Walkers spawned into a caller's world (`Walker::spawn`, `walk::step_all`): several in
//! one world each walk as they would alone (robots touch the ground, not each other), and
//! a world that does not fit the options is refused.

use gaitlab::control::gait::GaitSpec;
use gaitlab::control::walk::{self, WalkOptions, WalkSummary, Walker};
use gaitlab::sim::GroundKind;
use gaitlab::sim::dim2::World;

/// A walk begun in motion, and one from standing that stops and stands.
fn two_walks() -> [WalkOptions; 2] {
    let moving = WalkOptions::walk(GaitSpec::default(), 6).unwrap();
    let stopping = WalkOptions::walk_and_stop(GaitSpec::default(), 4).unwrap().starting_from_standing().unwrap();
    [moving, stopping]
}

fn alone(o: &WalkOptions) -> WalkSummary {
    let (mut walker, mut world) = Walker::new(o).unwrap();
    let n = (o.duration_s / o.dt).round() as usize;
    for _ in 0..n {
        if walker.step(&mut world).unwrap().is_none() {
            break;
        }
    }
    walker.summary()
}

#[test]
fn walkers_sharing_a_world_walk_as_they_do_alone() {
    let walks = two_walks();
    let mut world = World::new(walks[0].dt).unwrap();
    world.stiction = walks[0].stiction;
    world.add_ground(GroundKind::HalfSpace);
    let mut walkers: Vec<Walker> = walks.iter().map(|o| Walker::spawn(o, &mut world).unwrap()).collect();
    let n = walks.iter().map(|o| (o.duration_s / o.dt).round() as usize).max().unwrap();
    for _ in 0..n {
        walk::step_all(&mut walkers, &mut world).unwrap();
    }
    for (o, w) in walks.iter().zip(&walkers) {
        let (shared, lone) = (w.summary(), alone(o));
        assert!(!shared.fell && shared.stop_reason.is_none(), "{:?}", shared.stop_reason);
        // (The shared world runs as long as the longer walk: the shorter walks on.)
        assert!(lone.steps_completed >= 4 && shared.steps_completed >= lone.steps_completed);
        // Each touchdown within one control step and 1 mm of the walker's own alone, and
        // each step's COM error within 0.1 mm.
        for (a, b) in shared.touchdowns.iter().zip(&lone.touchdowns) {
            assert!((a.time_s - b.time_s).abs() <= o.dt + 1e-12, "{a:?} {b:?}");
            assert!((a.hat_com_x_m - b.hat_com_x_m).abs() < 1e-3, "{a:?} {b:?}");
        }
        let steps = lone.steps_completed;
        for (a, b) in shared.max_com_tracking_error_by_step_m[..steps].iter().zip(&lone.max_com_tracking_error_by_step_m[..steps]) {
            assert!((a - b).abs() < 1e-4, "{a} {b}");
        }
    }
    // The walker that stopped stands, as it does alone.
    let stop = walkers[1].summary().stop.expect("the second walk stops");
    assert!(stop.standing, "{stop:?}");
}

#[test]
fn a_world_stepping_at_another_dt_is_refused() {
    let o = WalkOptions::walk(GaitSpec::default(), 2).unwrap();
    let mut world = World::new(2.0 * o.dt).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let e = Walker::spawn(&o, &mut world).err().expect("a 2 ms world for a 1 ms walk").to_string();
    assert!(e.contains("0.002") && e.contains("dt = 0.001"), "{e}");
}
