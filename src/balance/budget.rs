//! How much to trust the answer: assumption-error budget (Eqs. 7.56–7.60), the change
//! measures of Eq. 6.16, orbital energy (7.61–7.62) and apparent leg stiffness (7.54–7.55).

use super::fpe::Sensitivities;
use super::{BalanceError, Result, V3, check_finite, check_positive, unit};

/// Observed changes over a stance of the quantities the FPE assumes constant.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct AssumptionChanges {
    /// `ΔL` \[m\].
    pub leg_length: f64,
    /// `ΔJ_COM` \[kg m²\].
    pub inertia: f64,
    /// `Δ(T+V)` \[J\].
    pub energy: f64,
    /// `Δ(H_p · (î + ĵ))`, change of the horizontal angular momentum about the contact
    /// point \[kg m²/s\].
    pub angular_momentum: f64,
}

/// Assumption-error terms \[m\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ErrorBudget {
    /// `A_L`, Eq. 7.56.
    pub a_l: f64,
    /// `A_J`, Eq. 7.57.
    pub a_j: f64,
    /// `A_T+V`, Eq. 7.58.
    pub a_tv: f64,
    /// `A_Hp`, Eq. 7.59.
    pub a_hp: f64,
    /// `A_MSE = √(A_L² + A_J² + A_T+V² + A_Hp²)`, Eq. 7.60.
    pub a_mse: f64,
}

/// Eqs. 7.56–7.60: products of sensitivities and observed changes.
pub fn error_budget(s: &Sensitivities, d: &AssumptionChanges) -> Result<ErrorBudget> {
    for (n, x) in [
        ("changes.leg_length", d.leg_length),
        ("changes.inertia", d.inertia),
        ("changes.energy", d.energy),
        ("changes.angular_momentum", d.angular_momentum),
    ] {
        check_finite(n, x)?;
    }
    let a_l = s.leg_length * d.leg_length;
    let a_j = s.inertia * d.inertia;
    let a_tv = s.energy * d.energy;
    let a_hp = s.angular_momentum * d.angular_momentum;
    Ok(ErrorBudget { a_l, a_j, a_tv, a_hp, a_mse: (a_l * a_l + a_j * a_j + a_tv * a_tv + a_hp * a_hp).sqrt() })
}

fn check_series(name: &str, samples: &[f64]) -> Result<()> {
    if samples.is_empty() {
        return Err(BalanceError::Empty { name: name.into() });
    }
    for (i, x) in samples.iter().enumerate() {
        check_finite(&format!("{name}[{i}]"), *x)?;
    }
    Ok(())
}

/// Eq. 6.16: `ΔA = max A(t) − min A(t)` over a stance.
pub fn range_change(samples: &[f64]) -> Result<f64> {
    check_series("samples", samples)?;
    let max = samples.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = samples.iter().cloned().fold(f64::INFINITY, f64::min);
    Ok(max - min)
}

/// The angular-momentum change of Sec. 6.2.2: the signed largest deviation from the value at
/// contact onset (`samples[0]`).
pub fn change_from_onset(samples: &[f64]) -> Result<f64> {
    check_series("samples", samples)?;
    let h0 = samples[0];
    Ok(samples.iter().map(|x| x - h0).fold(0.0, |best, d| if d.abs() > best.abs() { d } else { best }))
}

/// Orbital energy of the linear inverted pendulum, Eq. 7.61:
/// `E = ½ |v_h|² − g/(2 z) |r_s,h|²`, with `r_s = r_COM − r_COP` (7.54) split along the unit
/// `up` into height `z` and horizontal part `r_s,h`; `v_h` is the horizontal COM velocity.
/// Pass `direction = Some(û)` to use only the components along `û` (the projection plane).
pub fn orbital_energy(com: &V3, com_velocity: &V3, cop: &V3, up: &V3, gravity: f64, direction: Option<&V3>) -> Result<f64> {
    check_positive("gravity", gravity)?;
    let k = unit("up", up)?;
    let rs = com - cop;
    let z = rs.dot(&k);
    check_positive("COM height above the COP", z)?;
    let rh = rs - k * z;
    let vh = com_velocity - k * com_velocity.dot(&k);
    let (v2, x2) = match direction {
        Some(d) => {
            let d = unit("direction", &(d - k * d.dot(&k)))?;
            (vh.dot(&d).powi(2), rh.dot(&d).powi(2))
        }
        None => (vh.norm_squared(), rh.norm_squared()),
    };
    Ok(0.5 * v2 - gravity / (2.0 * z) * x2)
}

/// Eq. 7.62: relative change of orbital energy from heel strike to mid-step.
pub fn orbital_energy_change(e_heel_strike: f64, e_mid_step: f64) -> Result<f64> {
    check_finite("E_orb at heel strike", e_heel_strike)?;
    check_finite("E_orb at mid-step", e_mid_step)?;
    if e_heel_strike == 0.0 {
        return Err(BalanceError::ZeroDenominator { name: "E_orb at heel strike".into() });
    }
    Ok((e_mid_step - e_heel_strike) / e_heel_strike)
}

/// One sample of a stance for the leg-stiffness estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSample {
    /// Whole-body COM \[m\].
    pub com: V3,
    /// Centre of pressure \[m\].
    pub cop: V3,
    /// Ground reaction force \[N\].
    pub grf: V3,
}

/// Apparent leg stiffness over a stance (Eqs. 7.54–7.55).
#[derive(Debug, Clone, PartialEq)]
pub struct LegStiffness {
    /// Unloaded length `L_0`, the maximum `|r_s|` over the samples \[m\].
    pub rest_length: f64,
    /// `k(t)` per sample; `None` where the leg is at its rest length (no compression).
    pub stiffness: Vec<Option<f64>>,
    /// Mean of the defined `k` \[N/m\].
    pub mean: f64,
    /// Standard deviation of the defined `k` \[N/m\].
    pub std_dev: f64,
}

/// Eq. 7.55 for one sample given the rest length: `k = (F · r̂_s) / (L_0 − |r_s|)`.
pub fn leg_stiffness(sample: &LegSample, rest_length: f64) -> Option<f64> {
    let rs = sample.com - sample.cop;
    let l = rs.norm();
    let dl = rest_length - l;
    if l == 0.0 || dl <= 1e-12 * rest_length {
        return None;
    }
    Some(sample.grf.dot(&(rs / l)) / dl)
}

/// Leg stiffness over a stance; `L_0` is the largest leg length observed (Sec. 7.5).
pub fn leg_stiffness_series(samples: &[LegSample]) -> Result<LegStiffness> {
    if samples.is_empty() {
        return Err(BalanceError::Empty { name: "leg samples".into() });
    }
    for (i, s) in samples.iter().enumerate() {
        super::check_vec(&format!("samples[{i}].com"), &s.com)?;
        super::check_vec(&format!("samples[{i}].cop"), &s.cop)?;
        super::check_vec(&format!("samples[{i}].grf"), &s.grf)?;
    }
    let l0 = samples.iter().map(|s| (s.com - s.cop).norm()).fold(0.0, f64::max);
    let k: Vec<Option<f64>> = samples.iter().map(|s| leg_stiffness(s, l0)).collect();
    let defined: Vec<f64> = k.iter().flatten().cloned().collect();
    if defined.is_empty() {
        return Err(BalanceError::Invalid("leg never compresses: stiffness undefined".into()));
    }
    let n = defined.len() as f64;
    let mean = defined.iter().sum::<f64>() / n;
    let var = defined.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    Ok(LegStiffness { rest_length: l0, stiffness: k, mean, std_dev: var.sqrt() })
}
