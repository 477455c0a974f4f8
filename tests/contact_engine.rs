//! The Rapier glue, in the plane and in space, against closed forms and
//! conservation laws. Every test body runs once per dimension.

use gaitlab::contact::{ContactLaw, Friction, VolumetricPad, sphere_cap};
use gaitlab::experiments::drop::{self, ContactKind, DropParams};
use gaitlab::sim::GroundKind;

#[test]
fn rest_depth_is_the_root_of_k_v_equals_m_g_on_every_ground() {
    for dim in [2, 3] {
        for ground in GroundKind::ALL {
            // Damping only speeds up settling; the rest depth does not depend on it.
            let p = DropParams { dim, ground, damping: 3.0, max_time: 10.0, ..DropParams::default() };
            let s = drop::run(&p).unwrap();
            let pad = p.law().unwrap();
            let ContactLaw::Volumetric(pad) = pad else { unreachable!() };
            let expected = pad.static_depth(p.mass * 9.81).unwrap();
            assert!(s.settled, "dim {dim} {ground}: did not settle");
            let err = (s.static_penetration_m - expected).abs();
            assert!(err < 1e-6, "dim {dim} {ground}: rest depth {} vs root {expected}", s.static_penetration_m);
            assert_eq!(s.max_rigid_impulse, 0.0, "dim {dim} {ground}: Rapier pushed a pad");
        }
    }
}

#[test]
fn rigid_contact_baseline_does_push_and_hunt_crossley_rests_at_its_root() {
    let rigid = drop::run(&DropParams { contact: ContactKind::Rigid, max_time: 5.0, ..DropParams::default() }).unwrap();
    assert!(rigid.max_rigid_impulse > 0.0);
    let p = DropParams { contact: ContactKind::HuntCrossley, max_time: 10.0, ..DropParams::default() };
    let hc = drop::run(&p).unwrap();
    // Eq. 3.1 at rest: k yᵖ = m g.
    let y = (p.mass * 9.81 / 8.0e5_f64).powf(1.0 / 2.2);
    assert!((hc.static_penetration_m - y).abs() < 2e-5, "{} vs {y}", hc.static_penetration_m);
}

macro_rules! in_both_dims {
    ($($name:ident $body:block)*) => {
        mod planar { use gaitlab::sim::dim2 as sim; #[allow(unused_imports)] use super::*; $( #[test] fn $name() $body )* }
        mod spatial { use gaitlab::sim::dim3 as sim; #[allow(unused_imports)] use super::*; $( #[test] fn $name() $body )* }
    };
}

/// Apex of the first rebound of a pad dropped 2 cm, as a fraction of the drop.
fn rebound_energy_fraction(dim: u8, damping: f64) -> f64 {
    let p = DropParams { dim, damping, height: 0.02, max_time: 1.0, ..DropParams::default() };
    // 0: falling, 1: first contact, 2: in flight after it, 3: landed again.
    let (mut phase, mut apex) = (0, f64::NEG_INFINITY);
    let mut observe = |w: &dyn gaitlab::sim::SimWorld| -> Result<(), gaitlab::sim::SimError> {
        let s = w.snapshot();
        let touching = s.pad_forces[0].depth > 0.0;
        phase = match (phase, touching) {
            (0, true) => 1,
            (1, false) => 2,
            (2, true) => 3,
            (p, _) => p,
        };
        if phase == 2 {
            apex = apex.max(s.bodies[0].com.z - p.radius);
        }
        Ok(())
    };
    drop::run_observed(&p, &mut observe).unwrap();
    assert!(phase >= 2, "the pad must rebound");
    apex / p.height
}

in_both_dims! {
    elastic_pad_returns_its_drop_energy {
        let dim = sim::DIM as u8;
        let fraction = rebound_energy_fraction(dim, 0.0);
        assert!((fraction - 1.0).abs() < 2e-3, "rebound kept {fraction} of the drop energy");
    }

    energy_loss_grows_with_damping {
        let dim = sim::DIM as u8;
        let mut last = 1.1;
        for a in [0.0, 0.05, 0.2, 0.8] {
            let f = rebound_energy_fraction(dim, a);
            assert!(f < last, "rebound {f} at a = {a} must be below {last}");
            last = f;
        }
    }

    block_on_incline_slides_iff_tan_exceeds_mu_static {
        // A 10 kg block on four heel pads; tilting gravity tilts the ground.
        for (tan, slides) in [(0.5, false), (0.7, true)] {
            let theta: f64 = f64::atan(tan);
            let mut world = sim::World::new(1e-3).unwrap();
            world.add_ground(GroundKind::HalfSpace);
            let g = 9.81;
            let pad = VolumetricPad { damping: 1.0, ..VolumetricPad::HEEL };
            let gravity = nalgebra::Vector3::new(g * theta.sin(), 0.0, -g * theta.cos());
            world.set_gravity(gravity);
            let start = nalgebra::Point3::new(0.0, 0.0, pad.radius - pad.static_depth(24.5 * theta.cos()).unwrap());
            let body = world.add_dynamic_body("block", start, 10.0, nalgebra::Vector3::repeat(0.1)).unwrap();
            for (i, (x, y)) in [(0.1, 0.1), (0.1, -0.1), (-0.1, 0.1), (-0.1, -0.1)].into_iter().enumerate() {
                world.add_pad(&format!("pad{i}"), body, nalgebra::Point3::new(x, y, 0.0), ContactLaw::Volumetric(pad), false).unwrap();
            }
            let speed_at = |w: &sim::World| w.body_velocity(body).0.norm();
            for _ in 0..500 { world.step().unwrap(); }
            let v_half = speed_at(&world);
            for _ in 0..500 { world.step().unwrap(); }
            let v_end = speed_at(&world);
            if slides {
                // Sliding: a = g (sin θ − μ_d cos θ).
                let a = g * (theta.sin() - Friction::TABLE_B1.mu_dynamic * theta.cos());
                let measured = (v_end - v_half) / 0.5;
                eprintln!("dim {}: slide acceleration {measured:.4} m/s² vs g(sin θ − μ_d cos θ) = {a:.4}", sim::DIM);
                assert!(((measured - a) / a).abs() < 0.05, "slide acceleration {measured} vs {a}");
            } else {
                eprintln!("dim {}: held block creeps at {v_end:.2e} m/s", sim::DIM);
                assert!(v_end < Friction::TABLE_B1.v_static, "held block creeps at {v_end} m/s");
            }
        }
    }

    rolling_resistance_decays_rolling_as_predicted {
        // A heel-pad ball rolling without slip decays as ω̇ = −k a J_t ω / (I + m z̄²), Eq. 4.2.
        let pad = VolumetricPad { damping: 1.0, ..VolumetricPad::HEEL };
        let (m, r) = (10.0, pad.radius);
        let inertia = 0.4 * m * r * r;
        let depth = pad.static_depth(m * 9.81).unwrap();
        let cap = sphere_cap(r, depth);
        let zbar = cap.centroid_from_center;
        let rate = pad.stiffness * pad.damping * cap.j_transverse / (inertia + m * zbar * zbar);
        let mut world = sim::World::new(1e-3).unwrap();
        world.add_ground(GroundKind::HalfSpace);
        let w0 = 20.0;
        let body = world.add_dynamic_body("ball", nalgebra::Point3::new(0.0, 0.0, r - depth), m, nalgebra::Vector3::repeat(inertia)).unwrap();
        world.add_pad("ball", body, nalgebra::Point3::origin(), ContactLaw::Volumetric(pad), false).unwrap();
        // Rolling forward along +x spins about +y.
        world.set_body_velocity(body, nalgebra::Vector3::new(w0 * zbar, 0.0, 0.0), nalgebra::Vector3::new(0.0, w0, 0.0)).unwrap();
        for _ in 0..200 { world.step().unwrap(); }
        let (v1, t1) = (world.body_velocity(body).0.norm(), world.time());
        for _ in 0..1500 { world.step().unwrap(); }
        let (v2, t2) = (world.body_velocity(body).0.norm(), world.time());
        let measured = (v1 / v2).ln() / (t2 - t1);
        eprintln!("dim {}: rolling decay rate {measured:.4} /s vs predicted {rate:.4} /s", sim::DIM);
        assert!(((measured - rate) / rate).abs() < 0.1, "decay rate {measured} vs predicted {rate}");
    }

    two_segment_foot_pads_balance_gravity_and_momentum {
        // Impulse–momentum over the whole drop: Σ f_N dt − M g T = ΔP_z. Joint
        // forces are internal, pad friction is horizontal.
        let (mut world, h) = sim::foot_drop_scene(0.01, false).unwrap();
        let momentum = |w: &sim::World| 0.5 * w.body_velocity(h.hind).0.z + 0.5 * w.body_velocity(h.fore).0.z;
        let p0 = momentum(&world);
        let mut impulse = 0.0;
        for _ in 0..3000 {
            world.step().unwrap();
            impulse += world.pad_forces().iter().map(|f| f.normal_force.z).sum::<f64>() * world.dt();
        }
        let gravity = 1.0 * 9.81 * world.time();
        let dp = momentum(&world) - p0;
        assert!(impulse > 0.9 * gravity, "the pads must carry the foot");
        assert!((impulse - gravity - dp).abs() < 1e-3, "pad impulse {impulse} − weight {gravity} ≠ ΔP {dp}");
    }

    damped_two_segment_foot_comes_to_rest_on_both_pads_carrying_its_weight {
        let mut foot = gaitlab::model::foot::TwoSegmentFoot::table_b1();
        foot.heel_pad.damping = 2.0;
        foot.forefoot_pad.damping = 2.0;
        let mut world = sim::World::new(1e-3).unwrap();
        world.add_ground(GroundKind::HalfSpace);
        let tarsal = nalgebra::Point3::new(0.0, 0.0, 0.005 + foot.heel_pad.radius - foot.heel.z);
        sim::add_two_segment_foot(&mut world, &foot, tarsal, false).unwrap();
        for _ in 0..4000 { world.step().unwrap(); }
        let total: f64 = world.pad_forces().iter().map(|f| f.normal_force.z).sum();
        assert!((total - 9.81).abs() < 0.01 * 9.81, "pads carry {total} N of a 9.81 N foot");
        assert!(world.pad_forces().iter().all(|f| f.depth > 0.0), "both pads touch");
    }

    same_scene_gives_bit_identical_telemetry {
        let run = || {
            let (mut world, _) = sim::foot_drop_scene(0.02, false).unwrap();
            let mut out = Vec::new();
            for _ in 0..400 { world.step().unwrap(); out.extend_from_slice(world.pad_forces()); }
            out
        };
        assert_eq!(run(), run());
    }

    blow_up_stops_and_names_the_body {
        let p = DropParams { stiffness: 1e16, height: 0.5, ..DropParams::default() };
        let mut world = sim::drop_scene(p.ground, p.mass, p.height, p.law().unwrap(), false).unwrap();
        let err = (0..2000).find_map(|_| world.step().err()).expect("a 1e16 N/m³ pad must blow up at 1 kHz");
        let msg = err.to_string();
        assert!(msg.contains("pad body") && msg.contains("step"), "{msg}");
    }
}

#[test]
fn bad_inputs_are_named() {
    let e = drop::run(&DropParams { radius: -0.1, ..DropParams::default() }).unwrap_err().to_string();
    assert!(e.contains("radius") && e.contains("-0.1"), "{e}");
    let e = drop::run(&DropParams { mass: 0.0, ..DropParams::default() }).unwrap_err().to_string();
    assert!(e.contains("mass"), "{e}");
    let e = drop::run(&DropParams { height: f64::NAN, ..DropParams::default() }).unwrap_err().to_string();
    assert!(e.contains("height") && e.contains("NaN"), "{e}");
    let e = "lava".parse::<GroundKind>().unwrap_err().to_string();
    assert!(e.contains("lava"), "{e}");
    let e = drop::run(&DropParams { dim: 4, ..DropParams::default() }).unwrap_err().to_string();
    assert!(e.contains('4'), "{e}");
}
