//! The thesis's Ch. 3 joint-trajectory walker (`control::trajectory`): its designed gait
//! against human walking and its own kinematics, and the walk the thesis ran ten steps of.

use gaitlab::control::trajectory::{self, FootContact, TrajectoryOptions, designed_gait, human_step_length};
use gaitlab::dynamics::Dynamics;
use gaitlab::model::{LoadOptions, load_file};

fn peasgood7() -> gaitlab::model::Model {
    load_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/peasgood7.urdf"), &LoadOptions::default()).unwrap()
}

/// Grieve's walk ratio (via Kuo 2001, the sagittal walking issue's figures): 0.62 m and
/// 96 steps/min at 1.0 m/s, 0.68 m and 105 at 1.2, 0.79 m and 122 at 1.6.
#[test]
fn the_designed_step_is_a_humans() {
    for (speed, length, cadence) in [(1.0, 0.62, 96.0), (1.2, 0.68, 105.0), (1.6, 0.79, 122.0)] {
        let l = human_step_length(speed);
        assert!((l - length).abs() < 0.03 * length, "{speed} m/s: {l} m against {length}");
        assert!((60.0 * speed / l - cadence).abs() < 0.03 * cadence, "{speed} m/s: {} steps/min", 60.0 * speed / l);
        let g = designed_gait(&peasgood7(), speed).unwrap();
        assert!((g.period_s - 2.0 * l / speed).abs() < 1e-12, "a stride is two steps");
    }
}

/// The fitted series, run through the model's own forward kinematics: in mid stance the
/// foot is flat on its two points and moves back under the hip at the walking speed.
#[test]
fn the_designed_stance_foot_is_flat_and_moves_at_the_walking_speed() {
    let model = peasgood7();
    let d = Dynamics::new(&model).unwrap();
    let speed = 0.8;
    let g = designed_gait(&model, speed).unwrap();
    let points = |t: f64| {
        let mut q = d.neutral_configuration();
        for (joint, f) in [("hip_l", g.legs.hip), ("knee_l", g.legs.knee), ("ankle_l", g.legs.ankle)] {
            q[d.layout().joint(joint).unwrap().q_offset] = f.angle(t, g.period_s);
        }
        let poses = d.forward_kinematics(&q).unwrap();
        let mut low: Vec<nalgebra::Point3<f64>> = model
            .bodies
            .iter()
            .zip(&poses)
            .flat_map(|(b, p)| {
                b.pads.iter().filter(|pad| pad.name.contains("_l_")).map(move |pad| p * pad.center - nalgebra::Vector3::z() * pad.radius)
            })
            .collect();
        low.sort_by(|a, b| a.x.total_cmp(&b.x));
        (low[0], *low.last().unwrap())
    };
    // Stance is 60 % of the stride; the foot is flat from touchdown to 70 % of it.
    let stance = 0.6 * g.period_s;
    let (t0, t1) = (0.15 * stance, 0.55 * stance);
    for t in [t0, 0.5 * (t0 + t1), t1] {
        let (heel, toe) = points(t);
        assert!((heel.z - toe.z).abs() < 0.01, "t = {t:.3} s: heel {:.4} m, toe {:.4} m", heel.z, toe.z);
    }
    let v = (points(t1).0.x - points(t0).0.x) / (t1 - t0);
    assert!((v + speed).abs() < 0.1 * speed, "the stance foot moves at {v} m/s under the hip, not −{speed}");
}

/// Ten steps on the model's two Hunt–Crossley points per foot, as each evaluation of the
/// thesis's search (Sec. 3.5), with its points sinking far past a real heel pad's depth
/// (the thesis reports compressions over 40 mm, Sec. 3.6).
#[test]
fn the_ch3_walker_walks_ten_steps_on_its_points() {
    let s = trajectory::run(&TrajectoryOptions::default()).unwrap();
    assert!(!s.fell && s.steps_completed == 10, "{s:?}");
    assert!(s.mean_speed_mps > 0.3 && s.cost.is_finite() && s.cost > 0.0, "{s:?}");
    let deepest = s.peak_compression_mm.values().copied().fold(0.0, f64::max);
    assert!(deepest > 20.0, "Hunt–Crossley points sink {deepest} mm");
    // On volumetric spheres in the points' places the same trajectories land a step.
    let o = TrajectoryOptions { contact: FootContact::Volumetric, steps: 1, ..Default::default() };
    let s = trajectory::run(&o).unwrap();
    assert!(!s.fell && s.steps_completed == 1, "{s:?}");
}
