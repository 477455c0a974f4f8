//! The generated models round-trip through the parser with the requested total mass,
//! the segment fractions of their tables (Winter via Table A.1, LifeMod Table A.1,
//! de Leva 1996) and every Table B.1 foot parameter; the checked-in files are current.

use gaitlab::model::anthropometry::{de_leva, strength, winter};
use gaitlab::model::*;
use nalgebra::Point3;

fn model(kind: ModelKind, h: f64, m: f64) -> Model {
    let text = generate(kind, h, m).unwrap();
    load_str(&text, &LoadOptions { source_name: Some(kind.name().into()), ..LoadOptions::default() }).unwrap_or_else(|e| panic!("{e}"))
}

fn body<'a>(m: &'a Model, name: &str) -> &'a Body {
    &m.bodies[m.body_index(name).unwrap_or_else(|| panic!("no body {name}"))]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-12)
}

#[test]
fn checked_in_files_are_current() {
    for kind in [ModelKind::Peasgood7, ModelKind::Sagittal11, ModelKind::Humanoid3d, ModelKind::Humanoid3dArms] {
        let (h, m) = kind.default_size();
        let path = format!("{}/urdf/{}.urdf", env!("CARGO_MANIFEST_DIR"), kind.name());
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert!(on_disk == generate(kind, h, m).unwrap(), "{path} is stale: regenerate it");
    }
}

#[test]
fn total_mass_and_dofs_for_any_person() {
    for (kind, dofs) in
        [(ModelKind::Peasgood7, 9), (ModelKind::Sagittal11, 11), (ModelKind::Humanoid3d, 23), (ModelKind::Humanoid3dArms, 25)]
    {
        for (h, m) in [kind.default_size(), (1.62, 58.5), (1.93, 101.0)] {
            let model = model(kind, h, m);
            assert!(close(model.total_mass(), m, 1e-9), "{kind:?} {h} {m}: {}", model.total_mass());
            assert_eq!(model.dofs(), dofs, "{kind:?}");
            assert!(model.warnings.is_empty(), "{:?}", model.warnings);
        }
    }
}

#[test]
fn planar_models_rotate_about_y_only() {
    for kind in [ModelKind::Peasgood7, ModelKind::Sagittal11] {
        let m = model(kind, 1.75, 70.0);
        let p = check_planar(&m, None).unwrap();
        assert!((p.normal.y - 1.0).abs() < 1e-15);
        for (b, j) in m.bodies.iter().zip(&p.joints) {
            match j {
                PlanarJoint::Revolute { sign } => assert_eq!(*sign, 1.0, "{}", b.name),
                PlanarJoint::Prismatic { .. } => assert!(b.name.starts_with("base_")),
                other => panic!("{}: {other:?}", b.name),
            }
        }
        // Standing at zero coordinates: the lowest pad point is on the ground.
        assert!(lowest_pad_z(&m).unwrap().abs() < 1e-9);
    }
    assert!(check_planar(&model(ModelKind::Humanoid3d, 1.8, 80.0), Some(nalgebra::Vector3::y_axis())).is_err());
}

#[test]
fn sagittal11_follows_winter_table_a1() {
    let (h, m) = (1.80, 80.0);
    let model = model(ModelKind::Sagittal11, h, m);
    let hat = body(&model, "hat");
    // Ch. 5.3: the HAT of the 1.80 m, 80 kg man is m = 54.2 kg, J = 3.6 kg m².
    assert!((hat.inertia.mass - 54.2).abs() < 0.05);
    assert!((hat.inertia.inertia_com[(1, 1)] - 3.6).abs() < 0.05);
    let hl = winter::HAT_LENGTH * h;
    assert!(close(hat.inertia.com.z, 0.66 * hl, 1e-9));
    let (tl, sl) = (0.245 * h, 0.246 * h);
    for side in ["l", "r"] {
        let thigh = body(&model, &format!("thigh_{side}"));
        let shank = body(&model, &format!("shank_{side}"));
        // Table A.1: 0.100 BM, COM 0.433 TL from the hip, J = m (0.323 TL)².
        assert!(close(thigh.inertia.mass, 0.100 * m, 1e-9));
        assert!(close(-thigh.inertia.com.z, 0.433 * tl, 1e-9));
        assert!(close(thigh.inertia.inertia_com[(1, 1)], 0.100 * m * (0.323 * tl).powi(2), 1e-8));
        assert!(close(shank.inertia.mass, 0.0465 * m, 1e-9));
        assert!(close(-shank.inertia.com.z, 0.433 * sl, 1e-9));
        assert!(close(shank.inertia.inertia_com[(1, 1)], 0.0465 * m * (0.302 * sl).powi(2), 1e-8));
        assert!(close(-shank.joint.origin.translation.z, tl, 1e-9));
        // Foot 0.0145 BM split equally (App. B).
        let hind = body(&model, &format!("hindfoot_{side}"));
        let fore = body(&model, &format!("forefoot_{side}"));
        assert!(close(hind.inertia.mass, 0.0145 * m / 2.0, 1e-9));
        assert!(close(fore.inertia.mass, 0.0145 * m / 2.0, 1e-9));
        // Table B.1 midfoot: k_T = 343 N m/rad, d_T = 1.03 N m s/rad, passive.
        assert_eq!(fore.joint.stiffness, 343.0);
        assert_eq!(fore.joint.damping, 1.03);
        assert_eq!(fore.joint.effort, Some(0.0));
        assert!(matches!(fore.joint.kind, JointKind::Revolute { .. }));
    }
    // Thigh length scales with height.
    let tall = model_len(ModelKind::Sagittal11, 1.95);
    assert!(close(tall, 0.245 * 1.95, 1e-9));
}

fn model_len(kind: ModelKind, h: f64) -> f64 {
    let m = model(kind, h, 75.0);
    -body(&m, "shank_l").joint.origin.translation.z
}

#[test]
fn sagittal11_feet_have_every_table_b1_parameter() {
    let model = model(ModelKind::Sagittal11, 1.80, 80.0);
    let poses = zero_poses(&model);
    for side in ["l", "r"] {
        let hi = model.body_index(&format!("hindfoot_{side}")).unwrap();
        let fi = model.body_index(&format!("forefoot_{side}")).unwrap();
        let ankle = poses[hi] * Point3::origin();
        let tarsal = poses[fi] * Point3::origin();
        let heel = &model.bodies[hi].pads[0];
        let fore = &model.bodies[fi].pads[0];
        let heel_w = poses[hi] * heel.center;
        let fore_w = poses[fi] * fore.center;
        // Positions w.r.t. the tarsal joint (x forward, z up), cm: r_A = (−5.08, 3.59),
        // r_H = (−5.74, 0), r_F = (9.28, −1.18).
        for (p, (x, z)) in [(ankle, (-0.0508, 0.0359)), (heel_w, (-0.0574, 0.0)), (fore_w, (0.0928, -0.0118))] {
            assert!((p.x - tarsal.x - x).abs() < 1e-9 && (p.z - tarsal.z - z).abs() < 1e-9, "{p} vs tarsal {tarsal}");
        }
        // Diameters 9.18 and 3.30 cm; stiffness, damping, friction.
        assert!((heel.radius - 0.0459).abs() < 1e-12 && (fore.radius - 0.0165).abs() < 1e-12);
        assert_eq!((heel.stiffness, heel.damping), (3.72e7, 0.0648));
        assert_eq!((fore.stiffness, fore.damping), (4.06e8, 4.12e-3));
        for p in [heel, fore] {
            assert_eq!((p.mu_static, p.mu_dynamic, p.v_static, p.v_dynamic), (0.6, 0.5, 0.005, 0.01));
            assert_eq!(p.law, PadLaw::Volumetric);
        }
        // Forefoot COM at the centre of r_F.
        let c = poses[fi] * model.bodies[fi].inertia.com;
        assert!((c.x - tarsal.x - 0.0464).abs() < 1e-9 && (c.z - tarsal.z + 0.0059).abs() < 1e-9);
        // Half-foot inertia, Winter's foot J split equally: with FM = 1 kg this is
        // Table B.1's 5.5e-3 kg m² (checked at the 69 kg body whose foot is 1 kg).
    }
    let m69 = model_mass_for_foot(1.0 / 0.0145);
    assert!((m69 - 5.5e-3).abs() / 5.5e-3 < 0.01, "{m69}");
}

fn model_mass_for_foot(body_mass: f64) -> f64 {
    let m = model(ModelKind::Sagittal11, 1.80, body_mass);
    body(&m, "hindfoot_l").inertia.inertia_com[(1, 1)]
}

#[test]
fn peasgood7_is_table_a1_lifemod() {
    let m = model(ModelKind::Peasgood7, 1.696, 64.74);
    assert!(close(m.total_mass(), 64.74, 1e-12));
    let hat = body(&m, "hat");
    assert_eq!((hat.inertia.mass, hat.inertia.inertia_com[(1, 1)], hat.inertia.com.z), (37.81, 2.19, 0.279));
    for side in ["l", "r"] {
        let t = body(&m, &format!("thigh_{side}"));
        let s = body(&m, &format!("shank_{side}"));
        let f = body(&m, &format!("foot_{side}"));
        assert_eq!((t.inertia.mass, t.inertia.inertia_com[(1, 1)], -t.inertia.com.z), (7.876, 0.149, 0.205));
        assert_eq!((s.inertia.mass, s.inertia.inertia_com[(1, 1)], -s.inertia.com.z), (3.537, 0.04, 0.166));
        assert_eq!((f.inertia.mass, f.inertia.inertia_com[(1, 1)]), (2.052, 0.01));
        // Thigh and shin lengths: p + d of Table A.1.
        assert!(close(-s.joint.origin.translation.z, 0.205 + 0.235, 1e-12));
        assert!(close(-f.joint.origin.translation.z, 0.166 + 0.210, 1e-12));
        // Heel and metatarsal Hunt–Crossley points with Table A.2 parameters.
        assert_eq!(f.pads.len(), 2);
        for p in &f.pads {
            assert_eq!(p.radius, 0.0);
            assert_eq!(p.law, PadLaw::HuntCrossley { k: 8.0e5, p: 2.2, c_max: 1000.0, y_max: 0.01 });
            assert_eq!((p.mu_static, p.mu_dynamic, p.v_static, p.v_dynamic), (0.8, 0.2, 0.05, 2.0));
        }
    }
}

#[test]
fn humanoid3d_follows_de_leva() {
    let (h, mass) = (1.80, 80.0);
    let text = generate(ModelKind::Humanoid3d, h, mass).unwrap();
    // Link masses read independently by urdf-rs (a standard URDF reader).
    let robot = urdf_rs::read_from_string(&text).unwrap();
    let lm = |n: &str| robot.links.iter().find(|l| l.name == n).unwrap().inertial.mass.value;
    let total: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!(close(total, mass, 1e-9));
    for (name, frac) in [
        ("pelvis", de_leva::LOWER_TRUNK.mass_fraction),
        ("torso", de_leva::MIDDLE_TRUNK.mass_fraction + de_leva::UPPER_TRUNK.mass_fraction),
        ("head", 0.0694),
        ("upper_arm_l", 0.0271),
        ("forearm_r", 0.0162),
        ("hand_l", 0.0061),
        ("thigh_r", 0.1416),
        ("shank_l", 0.0433),
    ] {
        assert!(close(lm(name), frac * mass, 1e-9), "{name}");
    }
    assert!(close(lm("hindfoot_l") + lm("forefoot_l"), 0.0137 * mass, 1e-9));
    // The three trunk parts add up to de Leva's whole trunk.
    assert!(close(lm("pelvis") + lm("torso"), de_leva::TRUNK.mass_fraction * mass, 1e-9));
    let m = load_str(&text, &LoadOptions::default()).unwrap();
    // Head and arms are welded to the torso.
    let torso = body(&m, "torso");
    let arms = 2.0 * (0.0271 + 0.0162 + 0.0061);
    assert!(close(torso.inertia.mass, (0.1633 + 0.1596 + 0.0694 + arms) * mass, 1e-9));
    assert_eq!(torso.merged_frames.len(), 7);
    // humanoid3d-arms: each arm swings at the shoulder, forearm and hand welded to it.
    let with_arms = load_str(&generate(ModelKind::Humanoid3dArms, h, mass).unwrap(), &LoadOptions::default()).unwrap();
    let torso = body(&with_arms, "torso");
    assert!(close(torso.inertia.mass, (0.1633 + 0.1596 + 0.0694) * mass, 1e-9));
    assert_eq!(torso.merged_frames.len(), 1);
    let arm = body(&with_arms, "upper_arm_l");
    assert!(close(arm.inertia.mass, (0.0271 + 0.0162 + 0.0061) * mass, 1e-9));
    assert_eq!(arm.merged_frames.len(), 2);
    assert!(matches!(arm.joint.kind, JointKind::Revolute { .. }));
    assert_eq!(arm.joint.effort, Some(strength::SHOULDER_PITCH * mass));
    // Thigh: HJC–KJC 422.2 mm at 1.741 m, COM 40.95 % from the hip, transverse radius 0.329.
    let thigh = body(&m, "thigh_l");
    let tl = 0.4222 * h / 1.741;
    assert!(close(-thigh.inertia.com.z, 0.4095 * tl, 1e-9));
    assert!(close(thigh.inertia.inertia_com[(1, 1)], 0.1416 * mass * (0.329 * tl).powi(2), 1e-8));
    // Three pads per foot (heel, medial and lateral forefoot), 3-dof hips, 2-dof ankles.
    let pads: usize = m.bodies.iter().map(|b| b.pads.len()).sum();
    assert_eq!(pads, 6);
    assert_eq!(m.bodies[0].joint.kind, JointKind::Floating);
    for j in ["hip_yaw_l", "hip_roll_l", "hip_pitch_l", "knee_l", "ankle_pitch_l", "ankle_roll_l", "midfoot_l", "lumbar_pitch"] {
        assert!(m.bodies.iter().any(|b| b.joint.name == j), "{j}");
    }
    // Effort limits scale with body mass (anthropometry::strength).
    let knee = m.bodies.iter().find(|b| b.joint.name == "knee_l").unwrap();
    assert_eq!(knee.joint.effort, Some(3.0 * mass));
}

#[test]
fn bad_parameters_are_errors() {
    for (h, m) in [(-1.0, 80.0), (1.8, f64::NAN), (1.8, 0.0), (f64::INFINITY, 80.0)] {
        assert!(matches!(generate(ModelKind::Sagittal11, h, m), Err(ModelError::BadParameter { .. })), "{h} {m}");
    }
    assert!("sagittal11".parse::<ModelKind>().is_ok());
    assert!("biped".parse::<ModelKind>().is_err());
}
