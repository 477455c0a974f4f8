//! Joint torque statistics over a run: how the commanded torques of each kind of joint
//! (hip, knee, ankle; both legs together) compare with the joints' effort limits and with
//! human walking, which is what the "bounded joint torques of human magnitude"
//! asks to be checked. Kept as a histogram (1 N m bins), so a run of any length costs
//! the same memory.

use std::collections::BTreeMap;

use serde::Serialize;

use super::phase::Phase;

/// Width of a histogram bin (N m).
const BIN_NM: f64 = 1.0;
/// Bins kept; larger torques share the last one (their quantiles then read the maximum).
const BINS: usize = 4000;

/// Approximate peak joint moments of human walking at natural cadence, magnitudes in
/// N m per kg of body mass (Winter 1991, the thesis's ref. 109; the thesis compares
/// with the same data in Figs. 5.6 and 5.10): hip, knee, ankle.
pub const HUMAN_WALKING_PEAK_NM_PER_KG: [f64; 3] = [1.0, 1.0, 1.5];

/// Names of the three joint kinds, in the order of a leg's `[hip, knee, ankle]`.
pub const JOINT_KINDS: [&str; 3] = ["hip", "knee", "ankle"];

/// The commanded torque magnitudes of one joint kind, as they come.
#[derive(Clone, Debug)]
pub struct TorqueTally {
    bins: Vec<u32>,
    count: u64,
    over_limit: u64,
    max: f64,
}

impl Default for TorqueTally {
    fn default() -> Self {
        TorqueTally { bins: vec![0; BINS], count: 0, over_limit: 0, max: 0.0 }
    }
}

impl TorqueTally {
    /// Adds one commanded torque `tau` (N m) and what the joint applied of it, `applied`
    /// (less where the command was over the effort limit).
    pub fn add(&mut self, tau: f64, applied: f64) {
        let m = tau.abs();
        if !m.is_finite() {
            return;
        }
        self.bins[((m / BIN_NM) as usize).min(BINS - 1)] += 1;
        self.count += 1;
        self.over_limit += (applied.abs() < m) as u64;
        self.max = self.max.max(m);
    }

    /// The `p`-quantile of |τ| (nearest rank, `0 < p ≤ 1`) to the bin: the upper edge of the
    /// bin holding the ⌈p n⌉-th smallest value or the maximum if smaller, so at most
    /// one bin (1 N m) above that value and never below it (the maximum when the value lies
    /// past the last bin). 0 before any torque is added.
    pub fn quantile(&self, p: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((p.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, &n) in self.bins.iter().enumerate() {
            seen += n as u64;
            if seen >= rank {
                return if i == BINS - 1 { self.max } else { ((i + 1) as f64 * BIN_NM).min(self.max) };
            }
        }
        self.max
    }

    /// The statistics, per kg of `body_mass` too, beside the human peak `human_peak`
    /// (N m/kg).
    pub fn stats(&self, body_mass: f64, human_peak: f64) -> TorqueStats {
        let per_kg = |x: f64| if body_mass > 0.0 { x / body_mass } else { f64::NAN };
        let (median, p95) = (self.quantile(0.5), self.quantile(0.95));
        TorqueStats {
            control_steps: self.count,
            median_nm: median,
            p95_nm: p95,
            max_nm: self.max,
            over_limit_fraction: if self.count > 0 { self.over_limit as f64 / self.count as f64 } else { 0.0 },
            median_nm_per_kg: per_kg(median),
            p95_nm_per_kg: per_kg(p95),
            max_nm_per_kg: per_kg(self.max),
            human_walking_peak_nm_per_kg: human_peak,
        }
    }
}

/// What one leg is doing in a control step, for torque statistics by phase: which part
/// of the gait a torque comes from (the human comparison is per phase of
/// gait, and the phases differ by an order of magnitude).
/// In the order of [`LegPhase::ALL`], which indexes the tallies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegPhase {
    /// Both feet loaded with no step under way: quiet standing (the phase machine's
    /// double stance with no leading leg; a walk also counts its start before it sets off
    /// and its stop from the touchdown on).
    Standing,
    /// The only loaded leg.
    SingleStance,
    /// The unloaded leg of a single stance.
    Swing,
    /// Double stance, the leg that touched down last.
    DoubleStanceLeading,
    /// Double stance, the leg about to lift off.
    DoubleStanceTrailing,
}

impl LegPhase {
    pub const ALL: [LegPhase; 5] =
        [LegPhase::Standing, LegPhase::SingleStance, LegPhase::Swing, LegPhase::DoubleStanceLeading, LegPhase::DoubleStanceTrailing];

    /// Leg `leg`'s part in the stance phase `phase`.
    pub fn of(phase: Phase, leg: usize) -> LegPhase {
        match phase {
            Phase::Single { stance } if stance == leg => LegPhase::SingleStance,
            Phase::Single { .. } => LegPhase::Swing,
            Phase::Double { leading: None } => LegPhase::Standing,
            Phase::Double { leading: Some(l) } if l == leg => LegPhase::DoubleStanceLeading,
            Phase::Double { .. } => LegPhase::DoubleStanceTrailing,
        }
    }

    /// The summary's key.
    pub fn name(self) -> &'static str {
        match self {
            LegPhase::Standing => "standing",
            LegPhase::SingleStance => "single_stance",
            LegPhase::Swing => "swing",
            LegPhase::DoubleStanceLeading => "double_stance_leading",
            LegPhase::DoubleStanceTrailing => "double_stance_trailing",
        }
    }
}

/// The tallies of a run: each joint kind over the whole run and in each [`LegPhase`].
#[derive(Clone, Debug, Default)]
pub struct RunTorques {
    all: [TorqueTally; 3],
    by_phase: [[TorqueTally; 3]; 5],
}

impl RunTorques {
    /// Adds joint kind `kind`'s (0 hip, 1 knee, 2 ankle) command `tau` and the `applied`
    /// torque of a leg in `phase`.
    pub fn add(&mut self, phase: LegPhase, kind: usize, tau: f64, applied: f64) {
        self.all[kind].add(tau, applied);
        self.by_phase[phase as usize][kind].add(tau, applied);
    }

    /// Statistics by joint kind (`hip`, `knee`, `ankle`) for a body of `body_mass` kg.
    pub fn stats(&self, body_mass: f64) -> BTreeMap<String, TorqueStats> {
        Self::kinds(&self.all, body_mass)
    }

    /// [`RunTorques::stats`] in each phase that had any control step, by phase name.
    pub fn stats_by_phase(&self, body_mass: f64) -> BTreeMap<String, BTreeMap<String, TorqueStats>> {
        LegPhase::ALL
            .iter()
            .zip(&self.by_phase)
            .filter(|(_, t)| t.iter().any(|k| k.count > 0))
            .map(|(p, t)| (p.name().to_string(), Self::kinds(t, body_mass)))
            .collect()
    }

    fn kinds(t: &[TorqueTally; 3], body_mass: f64) -> BTreeMap<String, TorqueStats> {
        (0..3).map(|j| (JOINT_KINDS[j].to_string(), t[j].stats(body_mass, HUMAN_WALKING_PEAK_NM_PER_KG[j]))).collect()
    }
}

/// Commanded torque magnitudes of one joint kind over a run (both legs, every control
/// step): quantiles to 1 N m, the largest, and how often the command exceeded the
/// joint's effort limit (the world then applied the limit).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TorqueStats {
    /// Torques counted (control steps × legs).
    pub control_steps: u64,
    pub median_nm: f64,
    /// 95th percentile.
    pub p95_nm: f64,
    pub max_nm: f64,
    /// Share of the commands over the effort limit.
    pub over_limit_fraction: f64,
    pub median_nm_per_kg: f64,
    pub p95_nm_per_kg: f64,
    pub max_nm_per_kg: f64,
    /// [`HUMAN_WALKING_PEAK_NM_PER_KG`] for this joint kind, for comparison.
    pub human_walking_peak_nm_per_kg: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The histogram's quantiles against a sort of the same values (nearest rank): never
    /// below, under one bin above; past the last bin, the maximum.
    #[test]
    fn quantiles_match_a_sort_to_the_bin() {
        let mut tally = TorqueTally::default();
        let mut values = Vec::new();
        let mut seed = 12345u64;
        for _ in 0..10_000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let tau = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 700.0;
            tally.add(tau, tau.clamp(-240.0, 240.0));
            values.push(tau.abs());
        }
        values.sort_by(f64::total_cmp);
        for p in [0.01, 0.5, 0.95, 1.0] {
            let want = values[(p * values.len() as f64).ceil() as usize - 1];
            let got = tally.quantile(p);
            assert!(got >= want && got < want + BIN_NM, "{p}: {got} against {want}");
        }
        let over = values.iter().filter(|&&x| x > 240.0).count() as f64 / values.len() as f64;
        let stats = tally.stats(80.0, 1.0);
        assert!((stats.over_limit_fraction - over).abs() < 1e-12 && over > 0.2);
        assert_eq!(stats.max_nm, values[values.len() - 1]);
        assert_eq!(stats.p95_nm_per_kg, stats.p95_nm / 80.0);

        let mut huge = TorqueTally::default();
        for tau in [5000.0, 6000.0, 7000.0] {
            huge.add(tau, 240.0);
        }
        assert_eq!(huge.quantile(0.5), 7000.0);
        assert_eq!(TorqueTally::default().quantile(0.5), 0.0);
    }

    /// Each leg's phase from the stance phase, and the run's tallies: every torque in the
    /// whole-run statistics and in exactly one phase's, phases never entered left out.
    #[test]
    fn torques_are_counted_in_their_leg_phase() {
        let single = Phase::Single { stance: 1 };
        assert_eq!([0, 1].map(|k| LegPhase::of(single, k)), [LegPhase::Swing, LegPhase::SingleStance]);
        let double = Phase::Double { leading: Some(0) };
        assert_eq!([0, 1].map(|k| LegPhase::of(double, k)), [LegPhase::DoubleStanceLeading, LegPhase::DoubleStanceTrailing]);
        assert_eq!(LegPhase::of(Phase::Double { leading: None }, 1), LegPhase::Standing);
        for (i, p) in LegPhase::ALL.into_iter().enumerate() {
            assert_eq!(p as usize, i, "{p:?} indexes its tallies");
        }

        let mut run = RunTorques::default();
        for step in 0..30 {
            let phase = if step < 20 { single } else { double };
            for k in 0..2 {
                run.add(LegPhase::of(phase, k), 1, (step * 10 + k) as f64, 240.0);
            }
        }
        let (all, by_phase) = (run.stats(80.0), run.stats_by_phase(80.0));
        assert_eq!(by_phase.keys().collect::<Vec<_>>(), ["double_stance_leading", "double_stance_trailing", "single_stance", "swing"]);
        assert_eq!(all["knee"].control_steps, 60);
        assert_eq!(by_phase.values().map(|p| p["knee"].control_steps).sum::<u64>(), 60);
        assert_eq!(by_phase["swing"]["knee"].control_steps, 20);
        // Leg 0 swung through steps 0–19 (0, 10, …, 190 N m) and led steps 20–29.
        assert_eq!(by_phase["swing"]["knee"].max_nm, 190.0);
        assert_eq!(by_phase["double_stance_trailing"]["knee"].max_nm, 291.0);
        assert_eq!(all["knee"].max_nm, 291.0);
        assert_eq!(by_phase["double_stance_trailing"]["knee"].over_limit_fraction, 0.6);
        assert_eq!(all["hip"].control_steps, 0);
    }
}
