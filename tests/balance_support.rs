//! Support polygon, inclusion, distances and the Sec. 8.2 instability measure.

use gaitlab::balance::fpe::FpeOptions;
use gaitlab::balance::fpe3d::{BodyState, GroundPlane, fpe_3d};
use gaitlab::balance::support::{SupportPolygon, balance_state};
use gaitlab::balance::{M3, V3};
use nalgebra::{Rotation3, Unit};

fn square_contacts(rot: &Rotation3<f64>, origin: V3) -> Vec<V3> {
    // Corners of a 0.3 × 0.2 rectangle plus interior points, slightly above the plane.
    let mut pts = [[0.0, 0.0], [0.3, 0.0], [0.3, 0.2], [0.0, 0.2], [0.1, 0.1], [0.2, 0.05], [0.15, 0.2]];
    pts.reverse();
    pts.iter().map(|p| origin + rot * V3::new(p[0], p[1], 0.01)).collect()
}

#[test]
fn hull_area_inclusion_and_distances_on_any_plane() {
    for (axis, angle) in [(V3::z(), 0.0), (V3::new(1.0, -2.0, 0.5), 0.6)] {
        let rot = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
        let origin = V3::new(0.5, -0.2, 0.1);
        let ground = GroundPlane::new(origin, rot * V3::z()).unwrap();
        let poly = SupportPolygon::new(&square_contacts(&rot, origin), &ground).unwrap();
        assert_eq!(poly.vertices.len(), 4);
        assert!((poly.area() - 0.06).abs() < 1e-12);
        let at = |x: f64, y: f64| origin + rot * V3::new(x, y, 0.5);
        assert!(poly.contains(&at(0.1, 0.1)));
        assert!((poly.signed_distance(&at(0.1, 0.1)) + 0.1).abs() < 1e-12);
        // Outside beyond an edge and beyond a corner (closed forms).
        assert!((poly.signed_distance(&at(0.5, 0.1)) - 0.2).abs() < 1e-12);
        assert!((poly.signed_distance(&at(0.6, 0.6)) - (0.09f64 + 0.16).sqrt()).abs() < 1e-12);
        assert!(!poly.contains(&at(-0.01, 0.1)));
    }
}

#[test]
fn every_contact_is_inside_its_hull() {
    let ground = GroundPlane::z_up();
    let pts: Vec<V3> = (0..50)
        .map(|i| {
            let f = i as f64;
            V3::new((f * 1.7).sin() * 0.3, (f * 2.3).cos() * 0.2, 0.0)
        })
        .collect();
    let poly = SupportPolygon::new(&pts, &ground).unwrap();
    for p in &pts {
        assert!(poly.signed_distance(p) <= 1e-12);
    }
    assert!(poly.area() > 0.0); // counter-clockwise from above
}

#[test]
fn instability_is_distance_over_leg_length() {
    let ground = GroundPlane::z_up();
    let feet = vec![V3::new(-0.1, -0.05, 0.0), V3::new(0.1, -0.05, 0.0), V3::new(0.1, 0.05, 0.0), V3::new(-0.1, 0.05, 0.0)];
    // Walking forward along x from above the polygon centre: the FPE is ahead of the foot.
    let state = BodyState {
        mass: 75.0,
        com: V3::new(0.0, 0.0, 1.0),
        com_velocity: V3::new(1.0, 0.0, 0.0),
        inertia_about_com: M3::from_diagonal(&V3::new(12.0, 13.0, 3.0)),
        angular_momentum_about_com: V3::zeros(),
    };
    let r = fpe_3d(&state, &ground, 9.81, &FpeOptions::default()).unwrap();
    let b = balance_state(&feet, &ground, &r).unwrap();
    let f = r.fpe.unwrap();
    let d = f.x - 0.1; // straight ahead of the front edge
    assert!(d > 0.0);
    assert!((b.fpe_distance.unwrap() - d).abs() < 1e-12);
    let leg = (state.com - f).norm();
    assert!((b.instability.unwrap() - d / leg).abs() < 1e-12);
    assert_eq!(b.fpe_inside, Some(false));
    assert!(!b.balanced);
    // Standing still: FPE and capture point under the COM, inside, instability 0.
    let still = BodyState { com_velocity: V3::zeros(), ..state };
    let r = fpe_3d(&still, &ground, 9.81, &FpeOptions::default()).unwrap();
    let b = balance_state(&feet, &ground, &r).unwrap();
    assert!(b.balanced);
    assert_eq!(b.instability, Some(0.0));
    assert!(balance_state(&[], &ground, &r).is_err());
}
