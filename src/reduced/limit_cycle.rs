//! Walking limit cycles of the bipedal SLIP as fixed points of the step return
//! map, and their Floquet multipliers.
//!
//! Poincaré section: single stance on leg 0 with the mass directly above the
//! contact (vertical leg, `x = c0`), section coordinates `z = (y, vx, vy)`.
//! The step map P takes `z` to the same section one step later on leg 1
//! (re-expressed for leg 0 by left/right symmetry); the stride map is P∘P.
//! A periodic gait at a target speed solves `P(z) = z` together with
//! `step length / step time = v` (or `E(z) = E*`); one of the four residuals is
//! redundant because P conserves energy, so the system is solved by
//! Levenberg–Marquardt least squares, started from a coarse grid and, if that
//! fails, from a Nelder–Mead minimum (like the thesis's `fminsearch`).

use super::ReducedError;
use super::slip::{self, SlipEvent, SlipParams, SlipState, SlipTrajectory, Stop};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3};
use serde::{Deserialize, Serialize};

/// What fixes the member of the one-parameter family of periodic gaits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum CycleTarget {
    /// Mean forward speed (m/s).
    Speed(f64),
    /// Total mechanical energy (J).
    Energy(f64),
}

/// Result of one application of the step map.
#[derive(Clone, Debug)]
pub struct StepResult {
    /// Section coordinates one step later (on the other leg).
    pub z_next: [f64; 3],
    /// Step duration (s).
    pub duration: f64,
    /// Forward travel of the mass over the step (m); equals the foot spacing
    /// for fixed contacts.
    pub length: f64,
    pub trajectory: SlipTrajectory,
}

/// Initial SLIP state on the section: single stance on leg 0 at x = 0.
pub fn section_state(z: [f64; 3]) -> SlipState {
    SlipState { t: 0.0, x: 0.0, y: z[0], vx: z[1], vy: z[2], feet: [Some(0.0), None], flight_ref_angle: 0.0 }
}

/// Energy of a section point (leg 0 vertical, length y).
pub fn section_energy(p: &SlipParams, z: [f64; 3]) -> f64 {
    0.5 * p.mass * (z[1] * z[1] + z[2] * z[2]) + p.mass * p.gravity * z[0] + 0.5 * p.stiffness * (z[0] - p.rest_length).powi(2)
}

/// The step return map. Fails unless the step is a walking step: touchdown of
/// leg 1, lift-off of leg 0, then mid-stance on leg 1.
pub fn step_map(p: &SlipParams, z: [f64; 3]) -> Result<StepResult, ReducedError> {
    if p.legs != 2 {
        return Err(ReducedError::BadParameter { name: "legs (walking needs 2)".into(), value: p.legs as f64 });
    }
    if !(z[0] > 0.0 && z[0] < p.rest_length) {
        return Err(ReducedError::BadParameter { name: "section height y (must be in (0, r0))".into(), value: z[0] });
    }
    let traj = slip::simulate(p, &section_state(z), Stop::MidStances(1))?;
    let seq: Vec<SlipEvent> = traj.events.iter().map(|(_, e)| *e).collect();
    if seq != [SlipEvent::Touchdown(1), SlipEvent::LiftOff(0), SlipEvent::MidStance(1)] {
        return Err(ReducedError::NotWalking { events: format!("{seq:?}") });
    }
    let s = traj.final_state();
    Ok(StepResult { z_next: [s.y, s.vx, s.vy], duration: s.t, length: s.x, trajectory: traj })
}

/// Two steps (left then right): the stride map.
pub fn stride_map(p: &SlipParams, z: [f64; 3]) -> Result<[f64; 3], ReducedError> {
    let a = step_map(p, z)?;
    Ok(step_map(p, a.z_next)?.z_next)
}

/// A periodic walking gait.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LimitCycle {
    pub params: SlipParams,
    /// Fixed point on the section `(y, vx, vy)`.
    pub z: [f64; 3],
    pub step_length: f64,
    pub step_period: f64,
    /// Stride period (two steps).
    pub stride_period: f64,
    pub speed: f64,
    pub energy: f64,
    /// Norm of `P∘P(z) - z`, the stride return-map residual.
    pub residual: f64,
    /// Floquet multipliers of the stride map restricted to the energy level
    /// (the energy direction carries an exact multiplier 1 and is left out),
    /// as `[re, im]`.
    pub floquet: Vec<[f64; 2]>,
    /// True when every multiplier above has modulus below 1.
    pub stable: bool,
}

impl LimitCycle {
    pub fn initial_state(&self) -> SlipState {
        section_state(self.z)
    }
}

fn residual(p: &SlipParams, target: CycleTarget, z: [f64; 3]) -> Result<[f64; 4], ReducedError> {
    let s = step_map(p, z)?;
    let last = match target {
        CycleTarget::Speed(v) => s.length / s.duration - v,
        // Scale energy to a velocity-like magnitude.
        CycleTarget::Energy(e) => (section_energy(p, z) - e) / (p.mass * p.gravity * p.rest_length),
    };
    Ok([s.z_next[0] - z[0], s.z_next[1] - z[1], s.z_next[2] - z[2], last])
}

fn norm4(r: &[f64; 4]) -> f64 {
    r.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Find the walking limit cycle of `p` with the given target.
pub fn find_limit_cycle(p: &SlipParams, target: CycleTarget) -> Result<LimitCycle, ReducedError> {
    p.validate()?;
    let v_guess = match target {
        CycleTarget::Speed(v) if v.is_finite() && v > 0.0 => v,
        CycleTarget::Speed(v) => return Err(ReducedError::BadParameter { name: "target speed".into(), value: v }),
        CycleTarget::Energy(e) if e.is_finite() => {
            // Speed at VLO with an uncompressed leg, as a first guess.
            let ke = e - p.mass * p.gravity * p.rest_length;
            if ke <= 0.0 {
                return Err(ReducedError::BadParameter { name: "target energy (below standing potential energy)".into(), value: e });
            }
            (2.0 * ke / p.mass).sqrt()
        }
        CycleTarget::Energy(e) => return Err(ReducedError::BadParameter { name: "target energy".into(), value: e }),
    };
    // Coarse grid over (y, vx) with vy = 0.
    let r0 = p.rest_length;
    let mut best: Option<([f64; 3], f64)> = None;
    for iy in 0..12 {
        let y = r0 * (0.90 + 0.0095 * iy as f64);
        for iv in 0..9 {
            let vx = v_guess * (0.6 + 0.1 * iv as f64);
            let z = [y, vx, 0.0];
            if let Ok(r) = residual(p, target, z) {
                let n = norm4(&r);
                if best.is_none_or(|(_, b)| n < b) {
                    best = Some((z, n));
                }
            }
        }
    }
    let (z0, _) = best.ok_or_else(|| ReducedError::NoLimitCycle { reason: "no walking step anywhere on the initial grid".into() })?;
    let z = match levenberg_marquardt(p, target, z0) {
        Ok(z) => z,
        Err(_) => {
            let zn = nelder_mead(p, target, z0)?;
            levenberg_marquardt(p, target, zn)?
        }
    };
    finish(p, z)
}

/// [`find_limit_cycle`] begun from a section point `guess` near the cycle (a neighbouring
/// cycle's, for a family of cycles followed by continuation); the grid search if the
/// descent from it fails.
pub fn find_limit_cycle_near(p: &SlipParams, target: CycleTarget, guess: [f64; 3]) -> Result<LimitCycle, ReducedError> {
    p.validate()?;
    let descend = || levenberg_marquardt(p, target, guess).or_else(|_| levenberg_marquardt(p, target, nelder_mead(p, target, guess)?));
    match descend() {
        Ok(z) => finish(p, z),
        Err(_) => find_limit_cycle(p, target),
    }
}

fn finish(p: &SlipParams, z: [f64; 3]) -> Result<LimitCycle, ReducedError> {
    let s1 = step_map(p, z)?;
    let s2 = step_map(p, s1.z_next)?;
    let res = (0..3).map(|i| (s2.z_next[i] - z[i]).powi(2)).sum::<f64>().sqrt();
    let floquet = energy_level_multipliers(p, z)?;
    let stable = floquet.iter().all(|m| m[0].hypot(m[1]) < 1.0);
    Ok(LimitCycle {
        params: *p,
        z,
        step_length: s1.length,
        step_period: s1.duration,
        stride_period: s1.duration + s2.duration,
        speed: (s1.length + s2.length) / (s1.duration + s2.duration),
        energy: section_energy(p, z),
        residual: res,
        floquet,
        stable,
    })
}

fn fd_jacobian(p: &SlipParams, target: CycleTarget, z: [f64; 3]) -> Result<DMatrix<f64>, ReducedError> {
    let mut j = DMatrix::zeros(4, 3);
    for k in 0..3 {
        let h = 1e-6 * z[k].abs().max(0.1);
        let (mut zp, mut zm) = (z, z);
        zp[k] += h;
        zm[k] -= h;
        let rp = residual(p, target, zp)?;
        let rm = residual(p, target, zm)?;
        for i in 0..4 {
            j[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    Ok(j)
}

fn levenberg_marquardt(p: &SlipParams, target: CycleTarget, z0: [f64; 3]) -> Result<[f64; 3], ReducedError> {
    let mut z = z0;
    let mut r = residual(p, target, z)?;
    let mut lambda = 1e-3;
    for _ in 0..60 {
        if norm4(&r) < 1e-11 {
            return Ok(z);
        }
        // A difference step that leaves walking (the mass falls, the step changes kind)
        // ends the descent here rather than the search.
        let Ok(j) = fd_jacobian(p, target, z) else { break };
        let rv = DVector::from_column_slice(&r);
        let jtj = j.transpose() * &j;
        let jtr = j.transpose() * rv;
        let mut improved = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for d in 0..3 {
                a[(d, d)] += lambda * jtj[(d, d)].max(1e-12);
            }
            let Some(dz) = a.lu().solve(&(-&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let zn = [z[0] + dz[0], z[1] + dz[1], z[2] + dz[2]];
            if let Ok(rn) = residual(p, target, zn)
                && norm4(&rn) < norm4(&r)
            {
                z = zn;
                r = rn;
                lambda = (lambda * 0.2).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    if norm4(&r) < 1e-9 {
        Ok(z)
    } else {
        Err(ReducedError::NoLimitCycle { reason: format!("Levenberg-Marquardt stalled at residual {:.3e}", norm4(&r)) })
    }
}

fn nelder_mead(p: &SlipParams, target: CycleTarget, z0: [f64; 3]) -> Result<[f64; 3], ReducedError> {
    let cost = |z: &[f64; 3]| residual(p, target, *z).map_or(1e6, |r| norm4(&r));
    let mut simplex: Vec<([f64; 3], f64)> = vec![(z0, cost(&z0))];
    let steps = [0.005 * p.rest_length, 0.05 * z0[1].abs().max(0.1), 0.02];
    for k in 0..3 {
        let mut z = z0;
        z[k] += steps[k];
        simplex.push((z, cost(&z)));
    }
    for _ in 0..600 {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[0].1 < 1e-8 || (simplex[3].1 - simplex[0].1).abs() < 1e-14 {
            break;
        }
        let mut c = [0.0; 3];
        for s in &simplex[..3] {
            for k in 0..3 {
                c[k] += s.0[k] / 3.0;
            }
        }
        let w = simplex[3];
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|k| c[k] + t * (w.0[k] - c[k])) };
        let zr = at(-1.0);
        let fr = cost(&zr);
        if fr < simplex[0].1 {
            let ze = at(-2.0);
            let fe = cost(&ze);
            simplex[3] = if fe < fr { (ze, fe) } else { (zr, fr) };
        } else if fr < simplex[2].1 {
            simplex[3] = (zr, fr);
        } else {
            let zc = at(0.5);
            let fc = cost(&zc);
            if fc < w.1 {
                simplex[3] = (zc, fc);
            } else {
                let b = simplex[0].0;
                for s in simplex.iter_mut().skip(1) {
                    s.0 = std::array::from_fn(|k| b[k] + 0.5 * (s.0[k] - b[k]));
                    s.1 = cost(&s.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    if simplex[0].1 >= 1e6 {
        return Err(ReducedError::NoLimitCycle { reason: "Nelder-Mead found no walking step".into() });
    }
    Ok(simplex[0].0)
}

/// Jacobian of the stride map in the full section coordinates (y, vx, vy),
/// by central differences. It has an eigenvalue 1 because P conserves energy.
pub fn stride_jacobian(p: &SlipParams, z: [f64; 3]) -> Result<Matrix3<f64>, ReducedError> {
    let mut j = Matrix3::zeros();
    for k in 0..3 {
        let h = 1e-6 * z[k].abs().max(0.1);
        let (mut zp, mut zm) = (z, z);
        zp[k] += h;
        zm[k] -= h;
        let a = stride_map(p, zp)?;
        let b = stride_map(p, zm)?;
        for i in 0..3 {
            j[(i, k)] = (a[i] - b[i]) / (2.0 * h);
        }
    }
    Ok(j)
}

/// Multipliers of the stride map restricted to the energy level of `z`, in
/// coordinates (y, vy) with vx > 0 recovered from the energy.
pub fn energy_level_multipliers(p: &SlipParams, z: [f64; 3]) -> Result<Vec<[f64; 2]>, ReducedError> {
    let e = section_energy(p, z);
    let lift = |y: f64, vy: f64| -> Result<[f64; 3], ReducedError> {
        let pe = p.mass * p.gravity * y + 0.5 * p.stiffness * (y - p.rest_length).powi(2);
        let v2 = 2.0 * (e - pe) / p.mass - vy * vy;
        if v2 <= 0.0 {
            return Err(ReducedError::NoLimitCycle { reason: "energy level too low for the perturbed section point".into() });
        }
        Ok([y, v2.sqrt(), vy])
    };
    let mut j = Matrix2::zeros();
    let base = [z[0], z[2]];
    for k in 0..2 {
        let h = 1e-6 * base[k].abs().max(0.1);
        let (mut bp, mut bm) = (base, base);
        bp[k] += h;
        bm[k] -= h;
        let a = stride_map(p, lift(bp[0], bp[1])?)?;
        let b = stride_map(p, lift(bm[0], bm[1])?)?;
        j[(0, k)] = (a[0] - b[0]) / (2.0 * h);
        j[(1, k)] = (a[2] - b[2]) / (2.0 * h);
    }
    Ok(eig2(&j))
}

/// Eigenvalues of a real 2×2 matrix as `[re, im]`.
pub fn eig2(j: &Matrix2<f64>) -> Vec<[f64; 2]> {
    let tr = j[(0, 0)] + j[(1, 1)];
    let det = j.determinant();
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        let s = disc.sqrt();
        vec![[tr / 2.0 + s, 0.0], [tr / 2.0 - s, 0.0]]
    } else {
        let s = (-disc).sqrt();
        vec![[tr / 2.0, s], [tr / 2.0, -s]]
    }
}
