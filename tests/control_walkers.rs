//! Walkers spawned into a caller's world (`Walker::spawn`, `walk::step_all`): several in
//! one world each walk as they would alone (robots touch the ground, not each other), a
//! world that does not fit the options is refused, and a push (`Walker::push`) delivers
//! its impulse.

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

/// Horizontal momentum of every body of the world's robots (N s).
fn horizontal_momentum(world: &World) -> f64 {
    world.robots.iter().flat_map(|r| &r.bodies).map(|&h| world.physics.bodies[h].mass() as f64 * world.body_velocity(h).0.x).sum()
}

#[test]
fn a_push_delivers_its_impulse() {
    // In a world with no ground the only horizontal force on the body is the push (the
    // joint torques are internal, gravity vertical), so its horizontal momentum grows by
    // the impulse at the push's rate: half of 20 N s after half of its 0.1 s, all of it at
    // the end (within the integrator's drift with the legs moving: measured 0.04 N s).
    let o = WalkOptions::default();
    let mut world = World::new(o.dt).unwrap();
    let mut walker = Walker::spawn(&o, &mut world).unwrap();
    let before = horizontal_momentum(&world);
    walker.push(20.0, 0.1).unwrap();
    let mut at = Vec::new();
    for _ in 0..2 {
        for _ in 0..50 {
            walker.step(&mut world).unwrap().expect("still up");
        }
        at.push(horizontal_momentum(&world) - before);
    }
    assert!((at[0] - 10.0).abs() < 0.1 && (at[1] - 20.0).abs() < 0.1, "{at:?} N s after 0.05 and 0.1 s");
    // Out of range: named.
    let e = walker.push(f64::NAN, 0.1).unwrap_err().to_string();
    assert!(e.contains("push impulse"), "{e}");
    let e = walker.push(10.0, 2.0).unwrap_err().to_string();
    assert!(e.contains("push duration"), "{e}");
}
