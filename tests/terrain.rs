//! Grounds that are not flat: the world's heightfield is the terrain's height function as
//! a walker sees it (by a ray cast), and the 3D walker walks on ground it was not tuned on.

use gaitlab::sim::DEFAULT_DT;
use gaitlab::sim::dim3::World;
use gaitlab::sim::terrain::{FLAT_START, Terrain};
use gaitlab::stepping::walk::WalkCommand;
use gaitlab::stepping::walk::run::{Walk3dOptions, run};

#[test]
fn the_world_shows_the_terrains_height() {
    for (t, tolerance) in
        [(Terrain::Slope { degrees: 5.0 }, 1e-4), (Terrain::Bumps { amplitude_m: 0.015, seed: 3 }, 2e-3), (Terrain::Flat, 1e-9)]
    {
        let mut world = World::new(DEFAULT_DT).expect("world");
        world.add_terrain(&t).expect("terrain");
        for k in 0..200 {
            let (x, y) = (-2.0 + k as f64 * 0.173, ((k * 37) % 80) as f64 * 0.05 - 2.0);
            let seen = world.ground_height(x, y).expect("ground");
            // f32 heights of up to 5 m: a few micrometres; bumps: triangles between 5 cm samples.
            assert!(
                (seen - t.height(x, y)).abs() < tolerance + 1e-6 * t.height(x, y).abs(),
                "{t:?} at ({x}, {y}): {seen} vs {}",
                t.height(x, y)
            );
        }
    }
    let mut world = World::new(DEFAULT_DT).expect("world");
    world.add_terrain(&Terrain::Slope { degrees: 5.0 }).expect("terrain");
    assert_eq!(world.ground_height(100.0, 0.0), None, "no ground beyond the region");
    assert!(world.ground_height(FLAT_START / 2.0, 0.0).expect("ground").abs() < 1e-9);
}

fn walk_on(ground: Terrain) -> gaitlab::stepping::walk::run::Walk3dSummary {
    let opts =
        Walk3dOptions { command: WalkCommand { speed: 0.8, ..WalkCommand::default() }, steps: 30, ground, ..Walk3dOptions::default() };
    run(&opts).expect("the walk runs")
}

#[test]
fn it_walks_thirty_steps_over_bumps_and_up_a_slope() {
    // Issue 20: a 5° slope and ±1.5 cm random bumps, 30 steps each (the walker sees the
    // ground under its swing target; it was tuned on flat ground).
    for ground in [Terrain::Bumps { amplitude_m: 0.015, seed: 1 }, Terrain::Slope { degrees: 5.0 }] {
        let s = walk_on(ground);
        assert!(!s.fell && s.steps_completed == 30, "{ground}: {} steps, {}", s.steps_completed, s.stop_reason);
        let speed = s.mean_speed_mps.expect("a speed");
        assert!((speed / 0.8 - 1.0).abs() < 0.05, "{ground}: {speed} m/s");
    }
}
