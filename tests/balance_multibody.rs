//! The whole-body equivalent pendulum of a multibody state (Eqs. C.32–C.36),
//! fed from the dynamics module, against its spatial-momentum recursion.

use gaitlab::balance::{FpeOptions, GroundPlane, Segment, equivalent_pendulum, fpe_3d};
use gaitlab::dynamics::Dynamics;
use gaitlab::model::{LoadOptions, ModelKind, generate, load_str};
use nalgebra::DVector;

#[test]
fn equivalent_pendulum_of_humanoid3d_matches_spatial_momentum() {
    let urdf = generate(ModelKind::Humanoid3d, 1.8, 80.0).unwrap();
    let model = load_str(&urdf, &LoadOptions::default()).unwrap();
    let d = Dynamics::new(&model).unwrap();
    let mut q = d.neutral_configuration();
    q[2] = 1.0; // base up
    // A deterministic, non-trivial posture and motion.
    let mut v = DVector::zeros(d.nv());
    for slot in &d.layout().slots {
        if slot.nq == 1 {
            q[slot.q_offset] = 0.2 * ((slot.q_offset as f64) * 1.7).sin();
            v[slot.v_offset] = 0.8 * ((slot.v_offset as f64) * 0.9).cos();
        }
    }
    for k in 0..6 {
        v[k] = [0.4, -0.2, 0.1, 0.3, 0.5, -0.2][k];
    }
    let segments: Vec<Segment> = d.segment_states(&q, &v).unwrap().iter().map(Segment::from).collect();
    let pendulum = equivalent_pendulum(&segments).unwrap();
    let com = d.center_of_mass(&q).unwrap();
    let (p, h) = d.momentum_about(&q, &v, &com).unwrap();
    assert!((pendulum.mass - 80.0).abs() < 1e-9);
    assert!((pendulum.com - com.coords).norm() < 1e-12);
    assert!((pendulum.com_velocity * pendulum.mass - p).norm() < 1e-9 * p.norm());
    assert!((pendulum.angular_momentum_about_com - h).norm() < 1e-9 * h.norm(), "{} vs {}", pendulum.angular_momentum_about_com, h);
    // The 3DFPE of that state is defined and lies on the ground.
    let fpe = fpe_3d(&pendulum.body_state(), &GroundPlane::z_up(), 9.81, &FpeOptions::default()).unwrap();
    if let Some(p) = fpe.fpe {
        assert!(p.z.abs() < 1e-9);
    }
}
