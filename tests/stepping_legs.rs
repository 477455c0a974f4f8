//! A leg's joints are the actuated joints between its foot and the root, whatever else
//! the model actuates: a humanoid whose shoulders swing (`shoulder_l`, `shoulder_r`, named
//! like leg joints) still swings each foot with its hip, knee and ankle alone.

use gaitlab::sim::dim3::World;
use gaitlab::sim::{DEFAULT_DT, GroundKind};
use gaitlab::stepping::legs::Legs;
use gaitlab::stepping::{Humanoid, standing_joints};

#[test]
fn actuated_shoulders_are_not_taken_for_leg_joints() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/humanoid3d.urdf")).unwrap();
    let mut arms = text.clone();
    for side in ["l", "r"] {
        let fixed = format!(
            "<joint name=\"shoulder_{side}\" type=\"fixed\">\n    <parent link=\"torso\"/>\n    <child link=\"upper_arm_{side}\"/>"
        );
        assert!(arms.contains(&fixed), "the model's shoulder_{side}");
        arms = arms.replace(
            &fixed,
            &format!("<joint name=\"shoulder_{side}\" type=\"revolute\">\n    <parent link=\"torso\"/>\n    <child link=\"upper_arm_{side}\"/>\n    <axis xyz=\"0 -1 0\"/>\n    <limit lower=\"-1\" upper=\"1.5\" effort=\"80\" velocity=\"20\"/>"),
        );
    }
    let model = gaitlab::model::load_str(&arms, &gaitlab::model::LoadOptions::default()).unwrap();
    let mut world = World::new(DEFAULT_DT).unwrap();
    world.add_ground(GroundKind::HalfSpace);
    let h = Humanoid::spawn_at(&mut world, &model, standing_joints(), nalgebra::Vector2::zeros()).unwrap();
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
