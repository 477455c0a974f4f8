//! Joint trajectories as 5-term Fourier series (thesis Eq. 3.3):
//! `θ(t) = C₀ + Σₖ₌₁⁵ [Aₖ sin(2πkt/λ) + Bₖ cos(2πkt/λ)]`, and their least-squares fit to
//! sampled angles over one period.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Terms of the series besides `C₀`.
pub const TERMS: usize = 5;

/// One joint's trajectory: `c0`, `a1..a5` (sine), `b1..b5` (cosine), in radians.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fourier {
    pub c0: f64,
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub a4: f64,
    pub a5: f64,
    pub b1: f64,
    pub b2: f64,
    pub b3: f64,
    pub b4: f64,
    pub b5: f64,
}

impl Fourier {
    fn a(&self) -> [f64; TERMS] {
        [self.a1, self.a2, self.a3, self.a4, self.a5]
    }
    fn b(&self) -> [f64; TERMS] {
        [self.b1, self.b2, self.b3, self.b4, self.b5]
    }
    fn from_coefficients(c: &[f64]) -> Fourier {
        Fourier { c0: c[0], a1: c[1], a2: c[2], a3: c[3], a4: c[4], a5: c[5], b1: c[6], b2: c[7], b3: c[8], b4: c[9], b5: c[10] }
    }

    /// The angle at time `t` of a series of period `period` (Eq. 3.3).
    pub fn angle(&self, t: f64, period: f64) -> f64 {
        let w = std::f64::consts::TAU * t / period;
        let (a, b) = (self.a(), self.b());
        self.c0 + (0..TERMS).map(|k| ((k + 1) as f64 * w).sin() * a[k] + ((k + 1) as f64 * w).cos() * b[k]).sum::<f64>()
    }

    /// The angle's rate `dθ/dt` at `t`.
    pub fn rate(&self, t: f64, period: f64) -> f64 {
        let w0 = std::f64::consts::TAU / period;
        let w = w0 * t;
        let (a, b) = (self.a(), self.b());
        (0..TERMS)
            .map(|k| {
                let n = (k + 1) as f64;
                n * w0 * ((n * w).cos() * a[k] - (n * w).sin() * b[k])
            })
            .sum()
    }

    /// The least-squares series of `period` through the samples `(t, θ)`, and the RMS of
    /// its residuals (rad). Needs at least 11 samples spread over the period.
    pub fn fit(samples: &[(f64, f64)], period: f64) -> Option<(Fourier, f64)> {
        let n = 1 + 2 * TERMS;
        if samples.len() < n || !(period > 0.0) {
            return None;
        }
        let w0 = std::f64::consts::TAU / period;
        let mut basis = DMatrix::zeros(samples.len(), n);
        let mut y = DVector::zeros(samples.len());
        for (i, &(t, v)) in samples.iter().enumerate() {
            basis[(i, 0)] = 1.0;
            for k in 0..TERMS {
                let m = (k + 1) as f64 * w0 * t;
                basis[(i, 1 + k)] = m.sin();
                basis[(i, 1 + TERMS + k)] = m.cos();
            }
            y[i] = v;
        }
        let c = basis.clone().svd(true, true).solve(&y, 1e-12).ok()?;
        let f = Fourier::from_coefficients(c.as_slice());
        let rms = (samples.iter().map(|&(t, v)| (f.angle(t, period) - v).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
        Some((f, rms))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sampled_series_is_fitted_back_exactly_and_its_rate_is_its_derivative() {
        let truth = Fourier { c0: 0.1, a1: 0.3, a2: -0.05, a3: 0.01, b1: 0.2, b2: 0.04, b5: -0.002, ..Fourier::default() };
        let period = 1.1;
        let samples: Vec<(f64, f64)> = (0..200).map(|i| i as f64 * period / 200.0).map(|t| (t, truth.angle(t, period))).collect();
        let (fit, rms) = Fourier::fit(&samples, period).unwrap();
        assert!(rms < 1e-12, "{rms}");
        for (x, y) in [(fit.c0, truth.c0), (fit.a1, truth.a1), (fit.b2, truth.b2), (fit.b5, truth.b5), (fit.a4, 0.0)] {
            assert!((x - y).abs() < 1e-10, "{x} vs {y}");
        }
        // The rate against a central difference of the angle.
        for t in [0.0, 0.37, 0.9] {
            let h = 1e-6;
            let fd = (truth.angle(t + h, period) - truth.angle(t - h, period)) / (2.0 * h);
            assert!((truth.rate(t, period) - fd).abs() < 1e-7, "{t}");
        }
        // Periodic.
        assert!((truth.angle(0.2, period) - truth.angle(0.2 + period, period)).abs() < 1e-12);
    }
}
