//! Several humanoids in one world: each controller drives its own humanoid's joints (every
//! humanoid has the same joint names), so two humanoids side by side both stand quietly
//! with their weight on their own pads.

use gaitlab::sim::dim3::World;
use gaitlab::sim::{DEFAULT_DT, GRAVITY, GroundKind};
use gaitlab::stepping::{Humanoid, Stepper, load_humanoid, standing_joints};
use nalgebra::{Vector2, Vector3};

#[test]
fn two_humanoids_two_metres_apart_both_stand_on_their_own_pads() {
    let model = load_humanoid(None).unwrap();
    // Weight from the URDF link masses, summed here independently of the dynamics layer.
    let mg = model.bodies.iter().map(|b| b.inertia.mass).sum::<f64>() * GRAVITY;
    let mut world = World::new(DEFAULT_DT).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let mut crowd: Vec<(Humanoid, Stepper)> = [0.0, 2.0]
        .iter()
        .map(|&y| {
            let h = Humanoid::spawn_at(&mut world, &model, standing_joints(), Vector2::new(0.0, y)).unwrap();
            let (q, _) = h.state(&world).unwrap();
            let mut stepper = Stepper::new(&h, &q).unwrap();
            // Quiet standing on the stance controller alone.
            stepper.params.max_steps = 0;
            (h, stepper)
        })
        .collect();
    assert_eq!(crowd[0].0.actuated.len(), crowd[1].0.actuated.len());

    // 2 s: COM drift measured from 1 s on (after landing on the pads), pad loads averaged
    // over the last 0.5 s.
    let mut com_ref: [Option<Vector3<f64>>; 2] = [None, None];
    let mut drift = [0.0_f64; 2];
    let mut fz = [0.0; 2];
    let mut samples = 0usize;
    for k in 0..2000 {
        for (i, (h, s)) in crowd.iter_mut().enumerate() {
            let (tel, _, _) = s.control(&mut world, h).unwrap_or_else(|e| panic!("humanoid {i} at {} s: {e}", world.time()));
            if k >= 1000 {
                let c0 = *com_ref[i].get_or_insert(tel.com);
                drift[i] = drift[i].max((tel.com - c0).norm());
            }
        }
        world.step().unwrap();
        if k >= 1500 {
            for (i, (h, _)) in crowd.iter().enumerate() {
                fz[i] += h.total_pad_force(&world).z;
            }
            samples += 1;
        }
    }
    for (i, (h, _)) in crowd.iter().enumerate() {
        let load = fz[i] / samples as f64 / mg;
        eprintln!("humanoid {i}: COM drift {:.2} mm, pads/mg {load:.4}, steps {}", drift[i] * 1e3, crowd[i].1.steps.len());
        assert!((load - 1.0).abs() < 0.02, "humanoid {i}: its pads carry {load} of its weight");
        assert!(drift[i] < 2e-3, "humanoid {i}: COM moved {} m between 1 s and 2 s", drift[i]);
        // Each stands where it was spawned (2 m apart along y).
        let (q, _) = h.state(&world).unwrap();
        let c = h.dynamics.center_of_mass(&q).unwrap();
        assert!((c.y - 2.0 * i as f64).abs() < 0.05, "humanoid {i}: COM at y = {}", c.y);
    }
}
