//! Feedback linearisation of the torso on the control model (thesis Eqs.
//! 5.44–5.70): the torques from `feedback::solve`, applied to the constrained
//! model integrated independently here (its own KKT system built from the
//! dynamics module), give the commanded torso accelerations.

use gaitlab::control::feedback::{self, LegTask, Sharing};
use gaitlab::control::walk::{self, WalkOptions};
use gaitlab::dynamics::Dynamics;
use nalgebra::{DMatrix, DVector, Point3};

/// A busy, non-symmetric state near standing.
fn state(d: &Dynamics) -> (DVector<f64>, DVector<f64>) {
    let mut q = d.neutral_configuration();
    let mut v = DVector::zeros(d.nv());
    for (i, s) in d.layout().slots.iter().enumerate() {
        let x = ((i as f64 + 1.0) * 1.3).sin();
        q[s.q_offset] = match s.name.as_str() {
            "base_x" => 0.02 * x,
            "base_z" => -0.02,
            n if n.starts_with("knee") => -0.4 + 0.1 * x,
            _ => 0.1 * x,
        };
        v[s.v_offset] = 0.3 * ((i as f64 + 2.0) * 0.7).cos();
    }
    (q, v)
}

/// Forward dynamics of the control model with point pins `(body, local
/// point)` and locked joints (`v` indices): solves
/// [M −Jᵀ; J 0] [a; λ] = [τ + τ_passive − C; −J̇v].
fn constrained_forward(
    d: &Dynamics,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    pins: &[(usize, Point3<f64>)],
    locked: &[usize],
) -> DVector<f64> {
    let nv = d.nv();
    let mut rows: Vec<(DVector<f64>, f64)> = Vec::new();
    for (body, p) in pins {
        let j = d.point_jacobian(q, *body, p).unwrap();
        let jdv = d.point_jacobian_dot_times_v(q, v, *body, p).unwrap();
        for ax in [0, 2] {
            rows.push((j.row(ax).transpose().into_owned(), -jdv[ax]));
        }
    }
    for &i in locked {
        let mut e = DVector::zeros(nv);
        e[i] = 1.0;
        rows.push((e, 0.0));
    }
    let nc = rows.len();
    let mut k = DMatrix::zeros(nv + nc, nv + nc);
    let mut rhs = DVector::zeros(nv + nc);
    k.view_mut((0, 0), (nv, nv)).copy_from(&d.mass_matrix(q).unwrap());
    rhs.rows_mut(0, nv).copy_from(&(tau + d.passive_forces(q, v).unwrap() - d.bias_forces(q, v).unwrap()));
    for (r, (jr, b)) in rows.iter().enumerate() {
        for i in 0..nv {
            k[(i, nv + r)] = -jr[i];
            k[(nv + r, i)] = jr[i];
        }
        rhs[nv + r] = *b;
    }
    k.lu().solve(&rhs).unwrap().rows(0, nv).into_owned()
}

fn torso_acc(d: &Dynamics, hat: usize, com: &Point3<f64>, q: &DVector<f64>, v: &DVector<f64>, a: &DVector<f64>) -> [f64; 3] {
    let j = d.frame_jacobian(q, hat, com).unwrap();
    let acc = &j * a + d.frame_jacobian_dot_times_v(q, v, hat, com).unwrap();
    [acc[0], acc[2], -acc[4]]
}

fn check(legs: [LegTask; 2], sharing: Sharing) {
    let (model, d, map) = walk::load_model(&WalkOptions::default()).unwrap();
    let (q, v) = state(&d);
    let cmd = [0.3, -0.2, 0.5];
    let sol = feedback::solve(&d, &map, &q, &v, cmd, &legs, sharing).unwrap();
    let mut tau = DVector::zeros(d.nv());
    for k in 0..2 {
        for j in 0..3 {
            tau[map.legs[k].v[j]] = sol.tau[k][j];
        }
    }
    let mut feet = Vec::new();
    let mut pins = Vec::new();
    let mut locked = Vec::new();
    for k in 0..2 {
        if let LegTask::Stance { cop, flat, .. } = legs[k] {
            let lm = &map.legs[k];
            feet.push(k);
            if flat {
                // Pad bottoms, computed here from the model's pads.
                for name in ["hindfoot", "forefoot"] {
                    let b = d.body_index(&format!("{name}_{}", ["l", "r"][k])).unwrap();
                    let pad = &model.bodies[b].pads[0];
                    let pose = d.body_pose(&q, b).unwrap();
                    let bottom = pose * pad.center - nalgebra::Vector3::z() * pad.radius;
                    pins.push((b, pose.inverse() * bottom));
                }
            } else {
                pins.push((lm.hindfoot, d.body_pose(&q, lm.hindfoot).unwrap().inverse() * Point3::new(cop[0], 0.0, cop[1])));
                locked.push(lm.v[3]);
            }
        }
    }
    let a = constrained_forward(&d, &q, &v, &tau, &pins, &locked);
    let got = torso_acc(&d, map.hat, &map.hat_com, &q, &v, &a);
    for i in 0..3 {
        assert!((got[i] - cmd[i]).abs() < 1e-8, "torso acc {got:?} vs commanded {cmd:?}");
    }
    for k in 0..2 {
        if let LegTask::Swing { qdd } = legs[k] {
            for j in 0..3 {
                assert!((a[map.legs[k].v[j]] - qdd[j]).abs() < 1e-8);
            }
        }
    }
    // Double stance: the legs share in the requested ratio; total ground force
    // equals the whole-body momentum rate (Newton on the whole body, via the COM Jacobian).
    if sharing == Sharing::HipWrench && feet.len() == 2 {
        let (w0, w1) = match (legs[0], legs[1]) {
            (LegTask::Stance { load: a, .. }, LegTask::Stance { load: b, .. }) => (a, b),
            _ => unreachable!(),
        };
        let (f0, f1) = (sol.hip_force[0], sol.hip_force[1]);
        for ax in 0..2 {
            assert!((w1 * f0[ax] - w0 * f1[ax]).abs() < 1e-6 * (f0[ax].abs() + f1[ax].abs()).max(1.0), "{f0:?} {f1:?}");
        }
        assert!((w1 * sol.tau[0][0] - w0 * sol.tau[1][0]).abs() < 1e-6);
    }
    // SLIP-leg sharing: vertical ground forces in the loads' ratio, and each foot's
    // horizontal force beyond its slope's share of its vertical force in that ratio too.
    if let (Sharing::SlipLegs { slope }, 2) = (sharing, feet.len()) {
        let (w0, w1) = match (legs[0], legs[1]) {
            (LegTask::Stance { load: a, .. }, LegTask::Stance { load: b, .. }) => (a, b),
            _ => unreachable!(),
        };
        let (g0, g1) = (sol.ground[0].unwrap(), sol.ground[1].unwrap());
        assert!((w1 * g0[1] - w0 * g1[1]).abs() < 1e-6 * (g0[1].abs() + g1[1].abs()), "{g0:?} {g1:?}");
        let beyond = [g0[0] - slope[0] * g0[1], g1[0] - slope[1] * g1[1]];
        assert!((w1 * beyond[0] - w0 * beyond[1]).abs() < 1e-6 * (g0[0].abs() + g1[0].abs()).max(1.0), "{g0:?} {g1:?}");
    }
    // Ground-wrench and SLIP-leg sharing: both stance feet have their COP the same
    // distance from their centre (the middle of the two pad bottoms).
    if matches!(sharing, Sharing::GroundWrench | Sharing::SlipLegs { .. }) && feet.len() == 2 {
        let centre = |k: usize| {
            let xs: Vec<f64> = ["hindfoot", "forefoot"]
                .iter()
                .map(|name| {
                    let b = d.body_index(&format!("{name}_{}", ["l", "r"][k])).unwrap();
                    let pad = &model.bodies[b].pads[0];
                    (d.body_pose(&q, b).unwrap() * pad.center).x
                })
                .collect();
            0.5 * (xs[0] + xs[1])
        };
        let (c0, c1) = (sol.cop[0].unwrap(), sol.cop[1].unwrap());
        assert!(((c0 - centre(0)) - (c1 - centre(1))).abs() < 1e-9, "COP offsets {} {}", c0 - centre(0), c1 - centre(1));
    }
    if feet.len() == 2 {
        let jc = d.com_jacobian(&q).unwrap();
        // COM acceleration by finite difference of the COM velocity along the motion.
        let h = 1e-6;
        let q2 = d.integrate(&q, &v, h).unwrap();
        let v2 = &v + &a * h;
        let acom = (d.com_jacobian(&q2).unwrap() * &v2 - &jc * &v) / h;
        let m = d.total_mass();
        let g0 = sol.ground[0].unwrap();
        let g1 = sol.ground[1].unwrap();
        assert!((g0[0] + g1[0] - m * acom[0]).abs() < 1e-2 * m, "x: {} vs {}", g0[0] + g1[0], m * acom[0]);
        assert!((g0[1] + g1[1] - m * (acom[2] + 9.81)).abs() < 1e-2 * m, "z: {} vs {}", g0[1] + g1[1], m * (acom[2] + 9.81));
    }
}

#[test]
fn single_stance_pinned_at_cop_with_swing_leg() {
    check([LegTask::Stance { cop: [0.03, 0.0], load: 700.0, flat: false }, LegTask::Swing { qdd: [1.0, -2.0, 0.5] }], Sharing::HipWrench);
}

#[test]
fn single_stance_flat_foot() {
    check([LegTask::Swing { qdd: [-1.0, 2.0, 0.0] }, LegTask::Stance { cop: [-0.01, 0.0], load: 700.0, flat: true }], Sharing::HipWrench);
}

#[test]
fn double_stance_load_sharing() {
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: false }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        Sharing::HipWrench,
    );
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: true }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        Sharing::GroundForce,
    );
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: true }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        Sharing::GroundWrench,
    );
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: false }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        Sharing::GroundWrench,
    );
    // The leading foot's leg leaning back toward the mass, the trailing one forward.
    let slope = Sharing::SlipLegs { slope: [-0.15, 0.2] };
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: true }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        slope,
    );
    check(
        [LegTask::Stance { cop: [0.05, 0.0], load: 300.0, flat: false }, LegTask::Stance { cop: [-0.02, 0.0], load: 500.0, flat: true }],
        slope,
    );
}

/// SLIP-leg sharing against parallel forces at the same state and command: the net
/// ground force is the body's (the same whole-body momentum rate), and each foot's force
/// now leans at its slope where parallel forces had none of it.
#[test]
fn slip_leg_forces_lean_at_their_slopes_with_the_same_net_force() {
    let (_, d, map) = walk::load_model(&WalkOptions::default()).unwrap();
    let (q, v) = state(&d);
    let legs =
        [LegTask::Stance { cop: [0.05, 0.0], load: 400.0, flat: true }, LegTask::Stance { cop: [-0.02, 0.0], load: 400.0, flat: true }];
    let cmd = [0.0, 0.0, 0.0];
    let parallel = feedback::solve(&d, &map, &q, &v, cmd, &legs, Sharing::GroundWrench).unwrap();
    let slope = [-0.25, 0.25];
    let leaning = feedback::solve(&d, &map, &q, &v, cmd, &legs, Sharing::SlipLegs { slope }).unwrap();
    let net = |s: &feedback::Solution| [0, 1].map(|a| s.ground[0].unwrap()[a] + s.ground[1].unwrap()[a]);
    let (n0, n1) = (net(&parallel), net(&leaning));
    // The net force follows from the torso command and the legs' motion, which the
    // sharing changes only through the legs' accelerations: within 1 % of the weight.
    for a in 0..2 {
        assert!((n0[a] - n1[a]).abs() < 0.01 * n0[1].abs(), "net {n0:?} against {n1:?}");
    }
    // Equal loads: parallel forces split the net force in halves; leaning ones add
    // ∓ slope × vertical to them.
    for k in 0..2 {
        let (p, l) = (parallel.ground[k].unwrap(), leaning.ground[k].unwrap());
        assert!((p[0] - 0.5 * n0[0]).abs() < 1e-6 * n0[1], "parallel foot {k}: {p:?}");
        assert!(
            (l[0]
                - (0.5 * n1[0] + slope[k] * l[1]
                    - 0.5 * (slope[0] * leaning.ground[0].unwrap()[1] + slope[1] * leaning.ground[1].unwrap()[1])))
                .abs()
                < 1e-6 * n1[1],
            "leaning foot {k}: {l:?}"
        );
        assert!(l[0] * slope[k] > 0.0 && l[0].abs() > 0.1 * l[1], "foot {k} leans at {slope:?}: {l:?}");
    }
}

/// Static double stance at the standing start with flat feet (each pinned at
/// its two pads, so the model is a static structure): the pin forces carry the
/// whole body weight, each hip carries half the HAT weight and nothing
/// sideways. (A foot pinned at one point is free to turn, so that model is not
/// static; its Newton balance is checked in `check` above.)
#[test]
fn static_double_stance_carries_the_weight() {
    let o = WalkOptions::default();
    let (model, d, map) = walk::load_model(&o).unwrap();
    let start = walk::standing_start(&model, &d, 0.06, -0.3).unwrap();
    let mut q = d.neutral_configuration();
    for s in &d.layout().slots {
        if let Some(x) = start.joints.get(&s.name) {
            q[s.q_offset] = *x;
        }
    }
    let v = DVector::zeros(d.nv());
    let weight = model.total_mass() * 9.81;
    let hat = model.bodies[map.hat].inertia.mass * 9.81;
    for flat in [true] {
        let legs = [LegTask::Stance { cop: [0.0, 0.0], load: 1.0, flat }, LegTask::Stance { cop: [0.0, 0.0], load: 1.0, flat }];
        let sol = feedback::solve(&d, &map, &q, &v, [0.0, 0.0, 0.0], &legs, Sharing::HipWrench).unwrap();
        let (g0, g1) = (sol.ground[0].unwrap(), sol.ground[1].unwrap());
        assert!((g0[1] + g1[1] - weight).abs() < 1e-6 * weight, "{g0:?} {g1:?}");
        assert!((g0[0] + g1[0]).abs() < 1e-6 * weight);
        for k in 0..2 {
            assert!((sol.hip_force[k][1] - 0.5 * hat).abs() < 1e-6 * hat, "{:?}", sol.hip_force);
            assert!(sol.hip_force[k][0].abs() < 1e-6 * hat);
            // Torques of human standing magnitude (tens of N m at most).
            assert!(sol.tau[k].iter().all(|t| t.abs() < 60.0), "{:?}", sol.tau);
        }
    }
}
