//! The anchor model of stiction (`contact::stiction`) against closed forms, stepped the way
//! the engine steps it: symplectic Euler at 1 ms on a light body.

use gaitlab::contact::stiction::{StickState, Stiction, slip_coefficient, stick};
use gaitlab::contact::{Friction, cubic_step};
use nalgebra::{Unit, Vector3};

const DT: f64 = 1e-3;
/// The hindfoot of humanoid3d (kg).
const MASS: f64 = 0.548;
const NORMAL: f64 = 500.0;

/// A block of `MASS` on one pad under `NORMAL`, pulled along x by `pull`, from rest.
/// Returns the velocity and position history and the final stick state.
fn slide(pull: f64, steps: usize) -> (Vec<f64>, Vec<f64>, StickState) {
    let params = Stiction::default();
    let fr = Friction::TABLE_B1;
    let n = Unit::new_normalize(Vector3::z());
    let (mut x, mut v) = (0.0, 0.0);
    let mut state = StickState::default();
    let (mut vs, mut xs) = (Vec::new(), Vec::new());
    for _ in 0..steps {
        let s = stick(&params, &fr, &n, NORMAL, &Vector3::new(v, 0.0, 0.0), 0.0, 0.0, &state, DT);
        state = s.state;
        v += (pull + s.force.x) / MASS * DT;
        x += v * DT;
        vs.push(v);
        xs.push(x);
    }
    (vs, xs, state)
}

/// Below μ_s N the pad sticks: the block comes to rest with the spring stretched by F/k
/// (no creep), on a 0.55 kg body at 1 ms.
#[test]
fn a_pull_below_static_friction_is_held_by_the_anchor_spring() {
    let pull = 0.6 * Friction::TABLE_B1.mu_static * NORMAL;
    let (vs, xs, state) = slide(pull, 1000);
    let k = Stiction::default().stiffness;
    let x = *xs.last().unwrap();
    assert!(state.sticking);
    assert!((x - pull / k).abs() < 1e-3 * pull / k, "rest stretch {x} vs F/k = {}", pull / k);
    let v_max = vs[900..].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    assert!(v_max < 1e-9, "still moving at {v_max} m/s after 0.9 s");
    // The stretch it reports is the spring's, so the force it holds is k s.
    assert!((state.stretch.x * k - pull).abs() < 1e-3 * pull);
}

/// Eq. 3.2's velocity-regularised law stepped the same way on the same body is unstable:
/// its slope μ_s N / v_s gives `dt c / m` ≈ 110, and the velocity flips sign every step.
/// (This is why the engine uses the anchor model; kept as a check of that finding.)
#[test]
fn the_velocity_regularised_law_chatters_on_a_light_body_at_one_millisecond() {
    let fr = Friction::TABLE_B1;
    let pull = 0.6 * fr.mu_static * NORMAL;
    let slope = fr.mu_static * NORMAL / fr.v_static;
    assert!(DT * slope / MASS > 100.0);
    let mut v: f64 = 0.0;
    let mut flips = 0;
    for k in 0..1000 {
        let f = -v.signum() * fr.coefficient(v.abs()) * NORMAL;
        let before = v;
        v += (pull + f) / MASS * DT;
        if k > 500 && before * v < 0.0 {
            flips += 1;
        }
    }
    assert!(flips > 100, "only {flips} sign flips in 499 steps");
}

/// Beyond μ_s N the pad slips; once faster than v_d the force is μ_d N (Eq. 3.2) and the
/// block accelerates at (F − μ_d N)/m exactly.
#[test]
fn a_pull_beyond_static_friction_slides_at_the_dynamic_coefficient() {
    let fr = Friction::TABLE_B1;
    let pull = 1.2 * fr.mu_static * NORMAL;
    let (vs, _, state) = slide(pull, 300);
    assert!(!state.sticking);
    let a = (vs[299] - vs[298]) / DT;
    let expected = (pull - fr.mu_dynamic * NORMAL) / MASS;
    assert!(vs[298] > fr.v_dynamic);
    assert!((a - expected).abs() < 1e-6 * expected, "a = {a}, (F − μ_d N)/m = {expected}");
}

/// The slip coefficient is μ_s up to v_s (the regularisation to zero is replaced by the
/// anchor) and Eq. 3.2's cubic step from μ_s to μ_d above.
#[test]
fn slip_coefficient_is_static_below_v_s_and_eq_3_2_above() {
    let fr = Friction::TABLE_B1;
    for v in [0.0, 1e-4, 0.5 * fr.v_static, fr.v_static] {
        assert_eq!(slip_coefficient(&fr, v), fr.mu_static);
    }
    for v in [0.006, 0.008, 0.02] {
        let expected = cubic_step(v, fr.v_static, fr.mu_static, fr.v_dynamic, fr.mu_dynamic);
        assert!((slip_coefficient(&fr, v) - expected).abs() < 1e-15);
    }
}

/// The spin couple: a twisting moment below μ_s N r is held at a twist of M / (k r²);
/// above it the pad spins against μ N r.
#[test]
fn spin_is_held_by_a_torsional_anchor_below_the_friction_couple() {
    let params = Stiction::default();
    let fr = Friction::TABLE_B1;
    let n = Unit::new_normalize(Vector3::z());
    let r = 0.015;
    let inertia = 1e-3;
    for (moment, holds) in [(0.5 * fr.mu_static * NORMAL * r, true), (1.5 * fr.mu_static * NORMAL * r, false)] {
        let (mut th, mut w) = (0.0, 0.0);
        let mut state = StickState::default();
        for _ in 0..2000 {
            let s = stick(&params, &fr, &n, NORMAL, &Vector3::zeros(), w, r, &state, DT);
            state = s.state;
            w += (moment + s.spin) / inertia * DT;
            th += w * DT;
        }
        if holds {
            let expected = moment / (params.stiffness * r * r);
            assert!(state.sticking || state.twist.abs() > 0.0);
            assert!((th - expected).abs() < 1e-3 * expected, "twist {th} vs M/(k r²) = {expected}");
            assert!(w.abs() < 1e-9);
        } else {
            assert!(w > 1.0, "{moment} N m beyond the couple did not spin the pad: ω = {w}");
        }
    }
}

/// A free stick oscillation rings down: the peak energy of each 10 ms window is below
/// the previous one's (symplectic Euler's energy wobbles within a period, so windows).
#[test]
fn a_released_stuck_pad_rings_down() {
    let params = Stiction::default();
    let fr = Friction::TABLE_B1;
    let n = Unit::new_normalize(Vector3::z());
    let k = params.stiffness;
    let v0 = 0.05;
    let mut v = v0;
    let mut state = StickState::default();
    let mut peaks = Vec::new();
    let mut peak: f64 = 0.0;
    for i in 0..100 {
        let s = stick(&params, &fr, &n, NORMAL, &Vector3::new(v, 0.0, 0.0), 0.0, 0.0, &state, DT);
        state = s.state;
        v += s.force.x / MASS * DT;
        peak = peak.max(0.5 * MASS * v * v + 0.5 * k * state.stretch.x * state.stretch.x);
        if i % 10 == 9 {
            peaks.push(peak);
            peak = 0.0;
        }
    }
    for w in peaks.windows(2) {
        assert!(w[1] < w[0], "window peak energy grew: {peaks:?}");
    }
    assert!(peaks.last().unwrap() / (0.5 * MASS * v0 * v0) < 1e-3, "{peaks:?}");
}
