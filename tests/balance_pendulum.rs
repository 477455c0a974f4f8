//! Whole-body equivalent pendulum (C.32–C.36, 6.3, 6.12–6.15) against sums over point masses.

use gaitlab::balance::pendulum::{
    Segment, angular_momentum_about, equivalent_pendulum, planar_average_angular_speed, planar_inertia_about_com, system_energy,
};
use gaitlab::balance::{BalanceError, M3, V3};
use nalgebra::{Rotation3, Unit};

/// A rigid cluster of point masses standing in for one segment.
struct Cluster {
    points: Vec<(f64, V3)>, // mass, world position
    v: V3,                  // velocity of its COM
    w: V3,                  // angular velocity
}

impl Cluster {
    fn com(&self) -> V3 {
        let m: f64 = self.points.iter().map(|p| p.0).sum();
        self.points.iter().map(|p| p.1 * p.0).sum::<V3>() / m
    }
    fn point_velocity(&self, r: &V3) -> V3 {
        self.v + self.w.cross(&(r - self.com()))
    }
    fn segment(&self) -> Segment {
        let c = self.com();
        let mut j = M3::zeros();
        for (m, r) in &self.points {
            let d = r - c;
            j += (M3::identity() * d.norm_squared() - d * d.transpose()) * *m;
        }
        Segment { mass: self.points.iter().map(|p| p.0).sum(), com: c, inertia: j, velocity: self.v, angular_velocity: self.w }
    }
}

fn clusters() -> Vec<Cluster> {
    let mut out = Vec::new();
    for i in 0..5 {
        let f = i as f64;
        let base = V3::new(0.1 * f, -0.2 + 0.07 * f * f, 0.3 * f);
        let pts = (0..4)
            .map(|k| {
                let kf = k as f64;
                (1.0 + 0.5 * kf + f, base + V3::new((kf * 1.3 + f).sin() * 0.2, (kf * 0.7).cos() * 0.1, 0.05 * kf))
            })
            .collect();
        out.push(Cluster { points: pts, v: V3::new(0.5 - 0.1 * f, 0.2 * f, -0.1), w: V3::new(0.3 * f, -1.0, 0.5 - f * 0.2) });
    }
    out
}

#[test]
fn matches_point_mass_sums() {
    let cl = clusters();
    let segs: Vec<Segment> = cl.iter().map(|c| c.segment()).collect();
    let e = equivalent_pendulum(&segs).unwrap();
    let all: Vec<(f64, V3, V3)> = cl.iter().flat_map(|c| c.points.iter().map(move |(m, r)| (*m, *r, c.point_velocity(r)))).collect();
    let m: f64 = all.iter().map(|p| p.0).sum();
    let com = all.iter().map(|p| p.1 * p.0).sum::<V3>() / m;
    let vcm = all.iter().map(|p| p.2 * p.0).sum::<V3>() / m;
    let mut j = M3::zeros();
    let mut h = V3::zeros();
    for (mi, r, v) in &all {
        let d = r - com;
        j += (M3::identity() * d.norm_squared() - d * d.transpose()) * *mi;
        h += d.cross(&(v * *mi));
    }
    assert!((e.mass - m).abs() < 1e-12);
    assert!((e.com - com).norm() < 1e-12);
    assert!((e.com_velocity - vcm).norm() < 1e-12);
    assert!((e.inertia_about_com - j).norm() < 1e-10, "{} vs {}", e.inertia_about_com, j);
    assert!((e.angular_momentum_about_com - h).norm() < 1e-10);
    // Eq. 6.12 about a fixed point, against the point-mass sum.
    let p = V3::new(0.4, -0.3, 0.0);
    let hp: V3 = all.iter().map(|(mi, r, v)| (r - p).cross(&(v * *mi))).sum();
    assert!((angular_momentum_about(&segs, &p) - hp).norm() < 1e-10);
    // Eq. 6.15: segment energies equal the point-mass kinetic energy (König) plus potential.
    let up = V3::z();
    let e_pts: f64 = all.iter().map(|(mi, r, v)| 0.5 * mi * v.norm_squared() + mi * 9.81 * r.z).sum();
    assert!((system_energy(&segs, 9.81, &up, &V3::zeros()) - e_pts).abs() < 1e-9);
}

#[test]
fn a_rigid_body_split_into_segments_has_its_own_angular_velocity() {
    let w = V3::new(0.7, -0.4, 1.1);
    let v0 = V3::new(0.3, 0.1, -0.2);
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(V3::new(1.0, 1.0, 0.2)), 0.8);
    let segs: Vec<Segment> = (0..6)
        .map(|i| {
            let f = i as f64;
            let com = V3::new(0.2 * f, (f * 0.9).sin() * 0.3, 0.1 * f * f);
            Segment::from_body_frame(
                2.0 + f,
                com,
                rot.matrix(),
                &M3::from_diagonal(&V3::new(0.1 + 0.02 * f, 0.2, 0.05 + 0.01 * f)),
                v0 + w.cross(&com),
                w,
            )
        })
        .collect();
    let e = equivalent_pendulum(&segs).unwrap();
    assert!((e.average_angular_velocity - w).norm() < 1e-12, "{}", e.average_angular_velocity);
    assert!((e.com_velocity - (v0 + w.cross(&e.com))).norm() < 1e-12);
    let bs = e.body_state();
    assert!((bs.angular_velocity() - w).norm() < 1e-12);
}

#[test]
fn planar_formulas_agree_with_the_3d_ones() {
    // Segments in the x-y plane rotating about z: Eq. 6.14 equals J_zz of C.35, and Eq. 6.3
    // is the weighted mean.
    let data = [(3.0, 0.2, [0.1, 0.9], 1.2), (5.0, 0.5, [0.0, 0.4], -0.3), (1.5, 0.05, [0.3, 0.1], 2.0)];
    let segs: Vec<Segment> = data
        .iter()
        .map(|(m, j, r, w)| Segment {
            mass: *m,
            com: V3::new(r[0], r[1], 0.0),
            inertia: M3::from_diagonal(&V3::new(0.1, 0.1, *j)),
            velocity: V3::zeros(),
            angular_velocity: V3::new(0.0, 0.0, *w),
        })
        .collect();
    let e = equivalent_pendulum(&segs).unwrap();
    let jp = planar_inertia_about_com(&data.map(|(m, j, r, _)| (m, j, r))).unwrap();
    assert!((jp - e.inertia_about_com[(2, 2)]).abs() < 1e-12);
    let avg = planar_average_angular_speed(&data.map(|(_, j, _, w)| (j, w))).unwrap();
    let expect = (0.2 * 1.2 + 0.5 * -0.3 + 0.05 * 2.0) / (0.2 + 0.5 + 0.05);
    assert!((avg - expect).abs() < 1e-15);
}

#[test]
fn bad_segments_are_named() {
    let mut segs: Vec<Segment> = clusters().iter().map(|c| c.segment()).collect();
    // Massless segments (URDF frames) are allowed and change nothing; negative mass is named.
    let with_all = equivalent_pendulum(&segs).unwrap();
    let mut massless = segs.clone();
    massless[1].mass = 0.0;
    let without = equivalent_pendulum(&massless).unwrap();
    assert!((with_all.mass - without.mass - segs[1].mass).abs() < 1e-12);
    segs[1].mass = -1.0;
    match equivalent_pendulum(&segs) {
        Err(BalanceError::Invalid(message)) => assert!(message.contains("segments[1].mass") && message.contains("-1"), "{message}"),
        other => panic!("{other:?}"),
    }
    segs[1].mass = 1.0;
    segs[2].velocity.y = f64::NAN;
    assert!(matches!(equivalent_pendulum(&segs), Err(BalanceError::NonFinite { name, .. }) if name == "segments[2].velocity[1]"));
    assert!(matches!(equivalent_pendulum(&[]), Err(BalanceError::Empty { .. })));
}
