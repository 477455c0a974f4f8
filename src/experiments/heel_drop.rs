//! `gaitlab heel-drop`: the heel pad driven through an in vivo style load cycle
//! (Fig. 4.3), and the energy its compression loop dissipates.
//!
//! The pad is pressed into the ground along the normal with the compression
//! `d(t) = D (1 − cos 2πt/T) / 2`, `D` the depth at which it statically carries
//! one body weight and `T` chosen so the peak normal speed `πD/T` equals the
//! load rate. The force is Eq. 4.1. Energy loss is the loop area over the
//! loading work.

use crate::contact::{ContactError, VolumetricPad, sphere_cap};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeelDropParams {
    pub pad: VolumetricPad,
    /// Peak load (N): one body weight.
    pub body_weight: f64,
    /// Peak normal compression speed (m/s).
    pub load_rate: f64,
}

impl Default for HeelDropParams {
    /// Table B.1's heel pad, an 80 kg body, 0.2 m/s peak compression speed
    /// (heel-strike speeds of walking are of that order; the thesis does not
    /// tabulate its load rates).
    fn default() -> Self {
        HeelDropParams { pad: VolumetricPad::HEEL, body_weight: 80.0 * crate::sim::GRAVITY, load_rate: 0.2 }
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HeelDropSummary {
    pub peak_compression_mm: f64,
    pub peak_force_n: f64,
    pub energy_loss_percent: f64,
    pub damping: f64,
    pub max_velocity_mps: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitted_damping: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitted_energy_loss_percent: Option<f64>,
}

/// Samples of one load cycle: time, compression, compression rate, force.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadCycle {
    pub time: Vec<f64>,
    pub compression: Vec<f64>,
    pub rate: Vec<f64>,
    pub force: Vec<f64>,
}

const SAMPLES: usize = 4000;

impl HeelDropParams {
    /// Every number within its documented range (the pad's beside Table B.1's heel).
    fn validated(&self) -> Result<(), ContactError> {
        use crate::range::{above, within};
        self.pad.validated()?;
        above("pad radius (m)", self.pad.radius, 0.0, 1.0)?;
        above("pad stiffness (N/m³)", self.pad.stiffness, 0.0, 1e12)?;
        // The damping fit searches up to 1e4 s/m.
        within("pad damping (s/m)", self.pad.damping, 0.0, 1e4)?;
        above("body weight (N)", self.body_weight, 0.0, 1e5)?;
        above("load rate (m/s)", self.load_rate, 0.0, 100.0)?;
        Ok(())
    }

    /// Compression amplitude `D` and period `T` of the cycle.
    fn amplitude_period(&self) -> Result<(f64, f64), ContactError> {
        self.validated()?;
        let depth = self
            .pad
            .static_depth(self.body_weight)
            .ok_or(ContactError::NotPositive { what: "pad capacity above body weight", value: self.body_weight })?;
        Ok((depth, std::f64::consts::PI * depth / self.load_rate))
    }

    pub fn cycle(&self) -> Result<LoadCycle, ContactError> {
        let (depth, period) = self.amplitude_period()?;
        let omega = 2.0 * std::f64::consts::PI / period;
        let mut c = LoadCycle::default();
        for i in 0..=SAMPLES {
            let t = period * i as f64 / SAMPLES as f64;
            let d = 0.5 * depth * (1.0 - (omega * t).cos());
            let v = 0.5 * depth * omega * (omega * t).sin();
            c.time.push(t);
            c.compression.push(d);
            c.rate.push(v);
            c.force.push(self.pad.normal_force(sphere_cap(self.pad.radius, d).volume, v));
        }
        Ok(c)
    }

    /// Loop area over loading work, `1 − W_unload / W_load`, by the trapezoid
    /// rule on `∫ F dd` over each half of the cycle.
    pub fn energy_loss(&self) -> Result<f64, ContactError> {
        let c = self.cycle()?;
        let (mut load, mut unload) = (0.0, 0.0);
        for i in 1..c.time.len() {
            let work = 0.5 * (c.force[i] + c.force[i - 1]) * (c.compression[i] - c.compression[i - 1]);
            if i <= SAMPLES / 2 { load += work } else { unload -= work }
        }
        Ok(1.0 - unload / load)
    }

    /// The constant damping `a` that makes this cycle lose `fraction` of its
    /// loading work, by bisection (the loss grows monotonically with `a`).
    pub fn fit_damping(&self, fraction: f64) -> Result<f64, ContactError> {
        if !(fraction > 0.0 && fraction < 1.0) {
            return Err(ContactError::NotPositive { what: "energy loss fraction in (0, 1)", value: fraction });
        }
        let loss = |a: f64| HeelDropParams { pad: VolumetricPad { damping: a, ..self.pad }, ..*self }.energy_loss();
        let (mut lo, mut hi) = (0.0, 1.0);
        while loss(hi)? < fraction {
            hi *= 2.0;
            if hi > 1.0e4 {
                return Err(ContactError::NotPositive { what: "reachable energy loss fraction", value: fraction });
            }
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if loss(mid)? < fraction { lo = mid } else { hi = mid }
        }
        Ok(0.5 * (lo + hi))
    }

    pub fn run(&self, fit_percent: Option<f64>) -> Result<(HeelDropSummary, LoadCycle), ContactError> {
        let cycle = self.cycle()?;
        let fitted = fit_percent.map(|p| self.fit_damping(p / 100.0)).transpose()?;
        let fitted_loss =
            fitted.map(|a| HeelDropParams { pad: VolumetricPad { damping: a, ..self.pad }, ..*self }.energy_loss()).transpose()?;
        let summary = HeelDropSummary {
            peak_compression_mm: cycle.compression.iter().cloned().fold(0.0, f64::max) * 1e3,
            peak_force_n: cycle.force.iter().cloned().fold(0.0, f64::max),
            energy_loss_percent: 100.0 * self.energy_loss()?,
            damping: self.pad.damping,
            max_velocity_mps: cycle.rate.iter().cloned().fold(0.0, f64::max),
            fitted_damping: fitted,
            fitted_energy_loss_percent: fitted_loss.map(|l| 100.0 * l),
        };
        Ok((summary, cycle))
    }
}
