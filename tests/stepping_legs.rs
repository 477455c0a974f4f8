//! A leg's joints are the actuated joints between its foot and the root, whatever else
//! the model actuates: humanoid3d-arms' shoulders swing (`shoulder_l`, `shoulder_r`, named
//! like leg joints), yet each foot swings with its hip, knee and ankle alone, and the
//! shoulders are the arms, on their own sides, turning forward about their pitch axes, as
//! each hip's pitch does; an actuated elbow below a shoulder is an arm joint held still.

use gaitlab::sim::dim3::World;
use gaitlab::sim::{DEFAULT_DT, GroundKind};
use gaitlab::stepping::legs::Legs;
use gaitlab::stepping::{Humanoid, Side, standing_joints};

fn humanoid3d(world: &mut World) -> Humanoid {
    let model = gaitlab::model::load_file(
        concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d-arms.urdf"),
        &gaitlab::model::LoadOptions::default(),
    )
    .unwrap();
    world.add_ground(GroundKind::HalfSpace);
    Humanoid::spawn_at(world, &model, standing_joints(), nalgebra::Vector2::zeros()).unwrap()
}

#[test]
fn actuated_shoulders_are_not_taken_for_leg_joints() {
    let mut world = World::new(DEFAULT_DT).unwrap();
    let h = humanoid3d(&mut world);
    assert!(h.actuated.iter().any(|a| a.name == "shoulder_l"), "the shoulders are actuated");
    let (q, _) = h.state(&world).unwrap();
    let legs = Legs::standing(&h, &q).unwrap();
    for (foot, side) in [(0, "l"), (1, "r")] {
        let names: Vec<&str> = legs.joints[foot].iter().map(|&j| h.actuated[j].name.as_str()).collect();
        let want: Vec<String> =
            ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"].iter().map(|j| format!("{j}_{side}")).collect();
        assert_eq!(names, want, "leg {side}");
    }
}

#[test]
fn the_shoulders_are_the_arms_on_their_sides_swinging_forward() {
    let mut world = World::new(DEFAULT_DT).unwrap();
    let h = humanoid3d(&mut world);
    let arms: Vec<(&str, Side, f64, bool)> =
        h.arms.iter().map(|a| (h.actuated[a.pitch.actuated].name.as_str(), a.side, a.pitch.forward, a.swings)).collect();
    assert_eq!(arms.len(), 2, "{arms:?}");
    for (name, side, forward, swings) in arms {
        let want = if name == "shoulder_l" { Side::Left } else { Side::Right };
        assert_eq!(side, want, "{name}");
        assert!(swings, "{name} swings");
        // URDF axis (0, −1, 0): a positive angle turns the hanging arm (−z) towards +x.
        assert!((forward - 1.0).abs() < 1e-9, "{name}: forward {forward}");
    }
    // Each leg's hip pitch: the hip's lateral axis, flexion forward (axis (0, −1, 0) too).
    for (foot, side) in [(0, "l"), (1, "r")] {
        let p = h.hip_pitch[foot].expect("a hip pitch");
        assert_eq!(h.actuated[p.actuated].name, format!("hip_pitch_{side}"));
        assert!((p.forward - 1.0).abs() < 1e-9);
    }
}

#[test]
fn an_elbow_below_a_swinging_shoulder_is_held_not_swung() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d-arms.urdf")).unwrap();
    let fixed = "<joint name=\"elbow_l\" type=\"fixed\">\n    <parent link=\"upper_arm_l\"/>\n    <child link=\"forearm_l\"/>";
    assert!(text.contains(fixed), "the model's elbow_l");
    let bent = text.replace(
        fixed,
        "<joint name=\"elbow_l\" type=\"revolute\">\n    <parent link=\"upper_arm_l\"/>\n    <child link=\"forearm_l\"/>\n    <axis xyz=\"0 -1 0\"/>\n    <limit lower=\"0\" upper=\"2.5\" effort=\"40\" velocity=\"20\"/>",
    );
    let model = gaitlab::model::load_str(&bent, &gaitlab::model::LoadOptions::default()).unwrap();
    let mut world = World::new(DEFAULT_DT).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let h = Humanoid::spawn_at(&mut world, &model, standing_joints(), nalgebra::Vector2::zeros()).unwrap();
    let arm = |name: &str| *h.arms.iter().find(|a| h.actuated[a.pitch.actuated].name == name).expect(name);
    assert!(arm("shoulder_l").swings && arm("shoulder_r").swings);
    let elbow = arm("elbow_l");
    assert!(!elbow.swings && elbow.side == Side::Left && (elbow.pitch.forward - 1.0).abs() < 1e-9, "{elbow:?}");
}
