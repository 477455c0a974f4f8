//! What a walk measures like a gait lab: speed, step length and cadence over its
//! steady steps, and how many separate ground contacts each foot makes per stance.
//!
//! Pure data from the walk's touchdowns and its feet's vertical loads; no engine.
//! A *stance* here is read from the loads alone, as a force plate would: a foot's
//! contacts (load above [`CONTACT_N`]) joined while the gaps between them are shorter
//! than [`SWING_MIN_S`] (a swing of human walking lasts 0.3–0.45 s). A touch-and-go
//! landing — the heel touching, lifting off and landing again — is two contacts in one
//! stance.

use serde::Serialize;

/// A foot is in contact while it carries more than this (N).
pub const CONTACT_N: f64 = 1.0;
/// Gaps shorter than this (s) are inside one stance; longer ones are a swing.
pub const SWING_MIN_S: f64 = 0.2;

/// Speed, step length and cadence over a run of steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepMetrics {
    /// Steps measured (touchdown to touchdown).
    pub steps: usize,
    pub mean_speed_mps: f64,
    /// Mean forward travel per step (m).
    pub step_length_m: f64,
    pub cadence_steps_per_min: f64,
}

/// Metrics over the last `last` steps of touchdowns `(time s, body x m)`, or over all
/// of them if there are fewer; `None` before two touchdowns.
pub fn last_steps(touchdowns: &[(f64, f64)], last: usize) -> Option<StepMetrics> {
    let n = touchdowns.len();
    if n < 2 || last == 0 {
        return None;
    }
    let steps = (n - 1).min(last);
    let (a, b) = (touchdowns[n - 1 - steps], touchdowns[n - 1]);
    let (dt, dx) = (b.0 - a.0, b.1 - a.1);
    (dt > 0.0).then(|| StepMetrics {
        steps,
        mean_speed_mps: dx / dt,
        step_length_m: dx / steps as f64,
        cadence_steps_per_min: 60.0 * steps as f64 / dt,
    })
}

/// Counts each foot's separate contacts per stance as the loads come in.
#[derive(Clone, Debug, Default)]
pub struct ContactCounter {
    feet: [FootContacts; 2],
}

#[derive(Clone, Copy, Debug, Default)]
struct FootContacts {
    in_contact: bool,
    /// When the foot last left the ground.
    left_at: Option<f64>,
    /// Contacts in the stance under way.
    this_stance: usize,
    /// Most contacts of any stance so far.
    most: usize,
    stances: usize,
}

impl ContactCounter {
    /// The vertical loads of both feet (N) at time `t` (s).
    pub fn update(&mut self, t: f64, loads: [f64; 2]) {
        for (f, load) in self.feet.iter_mut().zip(loads) {
            let touching = load > CONTACT_N;
            if touching && !f.in_contact {
                let same_stance = f.left_at.is_some_and(|off| t - off < SWING_MIN_S);
                if same_stance {
                    f.this_stance += 1;
                } else {
                    f.this_stance = 1;
                    f.stances += 1;
                }
                f.most = f.most.max(f.this_stance);
            } else if !touching && f.in_contact {
                f.left_at = Some(t);
            }
            f.in_contact = touching;
        }
    }

    /// Most separate contacts of one foot in one stance (1 for a clean landing; 0 before
    /// any contact).
    pub fn max_per_stance(&self) -> usize {
        self.feet.iter().map(|f| f.most).max().unwrap_or(0)
    }

    /// Stances begun, both feet together.
    pub fn stances(&self) -> usize {
        self.feet.iter().map(|f| f.stances).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_steps_give_speed_length_and_cadence() {
        // 0.6 m steps every 0.5 s after a slow first step.
        let td: Vec<(f64, f64)> = std::iter::once((0.0, -0.3)).chain((1..=11).map(|k| (0.4 + 0.5 * k as f64, 0.6 * k as f64))).collect();
        let m = last_steps(&td, 10).unwrap();
        assert_eq!(m.steps, 10);
        assert!((m.mean_speed_mps - 1.2).abs() < 1e-12 && (m.step_length_m - 0.6).abs() < 1e-12);
        assert!((m.cadence_steps_per_min - 120.0).abs() < 1e-9);
        assert!(last_steps(&td[..1], 10).is_none());
        assert_eq!(last_steps(&td[..3], 10).unwrap().steps, 2);
    }

    #[test]
    fn a_touch_and_go_landing_is_two_contacts_in_one_stance() {
        let mut c = ContactCounter::default();
        // Foot 0: lands at 0.10 s for 22 ms, off for 75 ms, lands again until 0.60 s, then
        // swings 0.4 s and lands cleanly. Foot 1 stays down.
        let load0 = |t: f64| {
            if (0.100..0.122).contains(&t) || (0.197..0.600).contains(&t) || t >= 1.0 { 300.0 } else { 0.0 }
        };
        for i in 0..1500 {
            let t = i as f64 * 1e-3;
            c.update(t, [load0(t), 500.0]);
        }
        assert_eq!(c.max_per_stance(), 2);
        // Foot 1's one long stance, foot 0's two.
        assert_eq!(c.stances(), 3);
        let mut clean = ContactCounter::default();
        for i in 0..1500 {
            let t = i as f64 * 1e-3;
            clean.update(t, [if (0.197..0.6).contains(&t) { 300.0 } else { 0.0 }, 0.0]);
        }
        assert_eq!(clean.max_per_stance(), 1);
    }
}
