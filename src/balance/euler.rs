//! The Euler pendulum (Sec. 7.1–7.3, App. C): a rigid body on a massless rigid leg ending in a
//! disc-shaped foot of radius `a`, COM at height `c` above the disc along the leg, inertia
//! `diag(J1, J2, J2)` symmetric about the leg axis `1̂`.
//!
//! Coordinates (Fig. 7.4): tilt `α` of the disc (0 = flat on the ground), heading `θ` of the
//! contact point about the vertical, spin `β` about `1̂`. The moving frame `1̂2̂3̂` turns at
//! `θ̇ ẑ + α̇ 2̂` (C.2); the contact point is at `c 1̂ + a 3̂` from the COM; `ẑ = −cα 1̂ − sα 3̂`
//! (C.3). All vectors inside this module are components in that frame.
//!
//! Rolling without slipping (7.1–7.3) is computed from its vector derivation rather than the
//! printed closed forms: body angular velocity C.9, angular acceleration C.11, COM
//! acceleration from the no-slip constraint C.12–C.13, Newton C.16 and Euler about the COM
//! C.17–C.18 with rolling resistance C.23 and spin friction C.26. Because both torques are
//! proportional to the normal force, the three accelerations still solve a 3×3 linear system.
//! (C.15 as printed is right only if `ω̇` there is the frame-relative derivative; here the
//! inertial `ω̇` of C.11 is used with `dH/dt = J ω̇ + (J1 − J2) β̇ (ω₁₂₃ × 1̂)`.)

use super::fpe3d::{BodyState, GroundPlane};
use super::{BalanceError, M3, Result, V3, check_finite, check_positive};
use crate::reduced::ode::{ErrorNorm, Work, next_h, try_step};

/// Model parameters (immutable).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerParams {
    /// Mass `m` \[kg\].
    pub mass: f64,
    /// Inertia about the leg axis `J1` \[kg m²\].
    pub j1: f64,
    /// Inertia about the two transverse axes `J2` \[kg m²\].
    pub j2: f64,
    /// COM height above the disc along the leg `c` \[m\].
    pub c: f64,
    /// Disc (contact ring) radius `a` \[m\].
    pub a: f64,
    /// Gravity `g` \[m/s²\].
    pub gravity: f64,
    /// Rolling-resistance coefficient `κ` of Eq. C.23.
    pub kappa: f64,
    /// Spin-friction coefficient `μ_S` of Eq. C.26.
    pub mu_s: f64,
    /// Regulariser `δ` of Eq. C.22 \[rad/s\].
    pub delta: f64,
}

impl EulerParams {
    /// Fig. 7.5: m = 75 kg, J1 = 12, J2 = 13 kg m², c = 1.0 m, a = 0.10 m, κ = 0.001,
    /// μ_S = 0.01 (g = 9.81, δ = 1e-6).
    pub fn fig_7_5() -> EulerParams {
        EulerParams { mass: 75.0, j1: 12.0, j2: 13.0, c: 1.0, a: 0.10, gravity: 9.81, kappa: 0.001, mu_s: 0.01, delta: 1e-6 }
    }

    /// The same body without rolling resistance or spin friction (conservative).
    pub fn frictionless(&self) -> EulerParams {
        EulerParams { kappa: 0.0, mu_s: 0.0, ..*self }
    }

    /// Checks every parameter; errors name the bad one.
    pub fn validate(&self) -> Result<()> {
        check_positive("mass", self.mass)?;
        check_positive("j1", self.j1)?;
        check_positive("j2", self.j2)?;
        check_positive("c", self.c)?;
        check_positive("a", self.a)?;
        check_positive("gravity", self.gravity)?;
        for (n, v) in [("kappa", self.kappa), ("mu_s", self.mu_s), ("delta", self.delta)] {
            check_finite(n, v)?;
            if v < 0.0 {
                return Err(BalanceError::Invalid(format!("{n} must be >= 0, got {v}")));
            }
        }
        Ok(())
    }

    /// Tilt at which the COM is above the contact point, `atan(a/c)` (Sec. 7.2.1).
    pub fn alpha_peak(&self) -> f64 {
        (self.a / self.c).atan()
    }

    /// Peak potential energy `m g √(a² + c²)`.
    pub fn peak_potential(&self) -> f64 {
        self.mass * self.gravity * (self.a * self.a + self.c * self.c).sqrt()
    }

    /// Inertia about the contact point for rotation about `2̂`: `J2 + m(a² + c²)`.
    pub fn pivot_inertia(&self) -> f64 {
        self.j2 + self.mass * (self.a * self.a + self.c * self.c)
    }
}

/// Generalised coordinates and speeds.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct EulerState {
    /// Spin `β` \[rad\].
    pub beta: f64,
    /// Tilt `α` \[rad\], `0 ≤ α`.
    pub alpha: f64,
    /// Heading `θ` \[rad\].
    pub theta: f64,
    /// `β̇` \[rad/s\].
    pub beta_dot: f64,
    /// `α̇` \[rad/s\].
    pub alpha_dot: f64,
    /// `θ̇` \[rad/s\].
    pub theta_dot: f64,
}

impl EulerState {
    fn to_array(self) -> [f64; 6] {
        [self.beta, self.alpha, self.theta, self.beta_dot, self.alpha_dot, self.theta_dot]
    }
    fn from_array(y: &[f64; 6]) -> EulerState {
        EulerState { beta: y[0], alpha: y[1], theta: y[2], beta_dot: y[3], alpha_dot: y[4], theta_dot: y[5] }
    }
    fn validate(&self) -> Result<()> {
        for (n, v) in [
            ("beta", self.beta),
            ("alpha", self.alpha),
            ("theta", self.theta),
            ("beta_dot", self.beta_dot),
            ("alpha_dot", self.alpha_dot),
            ("theta_dot", self.theta_dot),
        ] {
            check_finite(n, v)?;
        }
        if self.alpha < 0.0 {
            return Err(BalanceError::Invalid(format!("alpha must be >= 0, got {}", self.alpha)));
        }
        Ok(())
    }
}

/// Body angular velocity in the `1̂2̂3̂` frame, Eq. C.9: `β̇ 1̂ + α̇ 2̂ − θ̇ sα 3̂`.
pub fn angular_velocity(s: &EulerState) -> V3 {
    V3::new(s.beta_dot, s.alpha_dot, -s.theta_dot * s.alpha.sin())
}

/// Contact point relative to the COM, `c 1̂ + a 3̂`.
pub fn contact_offset(p: &EulerParams) -> V3 {
    V3::new(p.c, 0.0, p.a)
}

/// Upward vertical in the frame, Eq. C.3.
pub fn up(s: &EulerState) -> V3 {
    V3::new(-s.alpha.cos(), 0.0, -s.alpha.sin())
}

/// COM velocity from rolling without slipping, Eq. C.12: `v_q = −ω × (c 1̂ + a 3̂)`.
pub fn com_velocity(p: &EulerParams, s: &EulerState) -> V3 {
    -angular_velocity(s).cross(&contact_offset(p))
}

fn inertia(p: &EulerParams) -> M3 {
    M3::from_diagonal(&V3::new(p.j1, p.j2, p.j2))
}

/// System energy `U = T + V`, Eq. 7.15 (ground datum).
pub fn energy(p: &EulerParams, s: &EulerState) -> f64 {
    let w = angular_velocity(s);
    let v = com_velocity(p, s);
    0.5 * p.mass * v.norm_squared() + 0.5 * w.dot(&(inertia(p) * w)) + p.mass * p.gravity * (p.a * s.alpha.sin() + p.c * s.alpha.cos())
}

/// Accelerations and contact loads while rolling without slipping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerDynamics {
    /// `β̈` \[rad/s²\].
    pub beta_dd: f64,
    /// `α̈` \[rad/s²\].
    pub alpha_dd: f64,
    /// `θ̈` \[rad/s²\] (infinite at `α = 0`, the ring flattening; see Sec. 7.1.2).
    pub theta_dd: f64,
    /// Contact force `F = m a_q + m g ẑ` (C.16), frame components \[N\].
    pub contact_force: V3,
    /// `F · ẑ` (7.40–7.41) \[N\].
    pub normal_force: f64,
    /// Horizontal contact force magnitude \[N\] (numerator of 7.42).
    pub horizontal_force: f64,
    /// Rolling-resistance torque, C.23 \[N m\].
    pub rolling_torque: V3,
    /// Spin-friction torque, C.26 \[N m\].
    pub spin_torque: V3,
}

impl EulerDynamics {
    /// Friction needed to roll without slipping, `|F_h| / F_z` (Eq. 7.42).
    pub fn slip_ratio(&self) -> f64 {
        self.horizontal_force / self.normal_force
    }
}

/// Equations of motion for rolling without slipping (7.1–7.3 via C.1–C.26).
pub fn dynamics(p: &EulerParams, s: &EulerState) -> Result<EulerDynamics> {
    let (sa, ca) = s.alpha.sin_cos();
    let (bd, ad, td) = (s.beta_dot, s.alpha_dot, s.theta_dot);
    let m = p.mass;
    let rho = contact_offset(p);
    let z = V3::new(-ca, 0.0, -sa);
    let w123 = V3::new(-td * ca, ad, -td * sa);
    let w = V3::new(bd, ad, -td * sa);
    let j = inertia(p);
    // C.11: ω̇ = β̈ 1̂ + α̈ 2̂ − (sα θ̈) 3̂ + w0. The third unknown is y = sα θ̈ so the system
    // stays regular as α → 0.
    let w0 = V3::new(0.0, -bd * td * sa - td * td * sa * ca, -2.0 * ad * td * ca - bd * ad);
    let wcols = [V3::x(), V3::y(), -V3::z()];
    // C.13: a_q = −ω̇ × ρ − ω × (ω₁₂₃ × ρ) = Σ (ρ × W_i) q̈_i + a0.
    let acols = wcols.map(|c| rho.cross(&c));
    let a0 = -w0.cross(&rho) - w.cross(&w123.cross(&rho));
    // C.23 and C.26 written as τ = −F_z d.
    let wz = w.dot(&z);
    let wt = w - z * wz;
    let wtn = wt.norm();
    let dr = wt * (p.kappa * wtn * wtn / (wtn + p.delta));
    let ds = z * (p.mu_s * wz);
    let d = dr + ds;
    let g0 = w123.cross(&V3::x()) * ((p.j1 - p.j2) * bd);
    let mut mat = M3::zeros();
    for i in 0..3 {
        let col = j * wcols[i] - rho.cross(&acols[i]) * m + d * (m * z.dot(&acols[i]));
        mat.set_column(i, &col);
    }
    let rhs = -(j * w0) - g0 + rho.cross(&(a0 + z * p.gravity)) * m - d * (m * (a0.dot(&z) + p.gravity));
    let x = mat.lu().solve(&rhs).ok_or_else(|| BalanceError::Invalid(format!("Euler pendulum dynamics singular at {s:?}")))?;
    let acc = acols[0] * x[0] + acols[1] * x[1] + acols[2] * x[2] + a0;
    let f = acc * m + z * (m * p.gravity);
    let fz = f.dot(&z);
    Ok(EulerDynamics {
        beta_dd: x[0],
        alpha_dd: x[1],
        theta_dd: x[2] / sa,
        contact_force: f,
        normal_force: fz,
        horizontal_force: (f - z * fz).norm(),
        rolling_torque: -dr * fz,
        spin_torque: -ds * fz,
    })
}

/// Energy rate `U̇ = (τ_R + τ_F) · ω` (Eq. 7.17; the rolling contact force does no work).
pub fn energy_rate(p: &EulerParams, s: &EulerState) -> Result<f64> {
    let d = dynamics(p, s)?;
    Ok((d.rolling_torque + d.spin_torque).dot(&angular_velocity(s)))
}

/// Wight et al.'s planar model, Eq. 7.5: `θ̈_W = m g L sin(θ_W − β_W/2) / (I_com + m L²)` with
/// `L = √(a²+c²)`, `tan(β_W/2) = a/c`, `I_com = J2`, `θ_W = α`.
pub fn wight_alpha_dd(p: &EulerParams, alpha: f64) -> f64 {
    let l = (p.a * p.a + p.c * p.c).sqrt();
    let half_beta = (p.a / p.c).atan();
    p.mass * p.gravity * l * (alpha - half_beta).sin() / (p.j2 + p.mass * l * l)
}

/// Eq. 7.4: the planar projection (`θ = β = 0`, no rolling resistance) of Eq. 7.2.
pub fn planar_alpha_dd(p: &EulerParams, alpha: f64) -> f64 {
    let (sa, ca) = alpha.sin_cos();
    p.mass * p.gravity * (p.c * sa - p.a * ca) / p.pivot_inertia()
}

/// Eq. 7.41 (planar form): normal force `(a cα − c sα) m α̈ − (c cα + a sα) m α̇² + m g`.
pub fn planar_normal_force(p: &EulerParams, alpha: f64, alpha_dot: f64, alpha_dd: f64) -> f64 {
    let (sa, ca) = alpha.sin_cos();
    (p.a * ca - p.c * sa) * p.mass * alpha_dd - (p.c * ca + p.a * sa) * p.mass * alpha_dot * alpha_dot + p.mass * p.gravity
}

/// Ratio of post- to pre-impact `α̇` in the rocking impact, Eq. 7.13:
/// `(J2 + m(c² − a²)) / (J2 + m(a² + c²))`.
pub fn rocking_ratio(p: &EulerParams) -> f64 {
    (p.j2 + p.mass * (p.c * p.c - p.a * p.a)) / p.pivot_inertia()
}

/// Energy change of one rocking impact, Eq. 7.18: `−2 α̇² m a² (J2 + m c²)/(J2 + m(a²+c²))`.
pub fn rocking_energy_loss(p: &EulerParams, alpha_dot: f64) -> f64 {
    -2.0 * alpha_dot * alpha_dot * p.mass * p.a * p.a * (p.j2 + p.mass * p.c * p.c) / p.pivot_inertia()
}

/// Rocking impact (Sec. 7.1.2, Eqs. 7.6–7.13) at `α = 0`: plastic, momentum-conserving about
/// the new contact point `c 1̂ − a 3̂` opposite the old one. Solves
/// `[J + m(|r|² I − r rᵀ)] ω₂ = H_p1` (7.7, 7.11) in general and re-expresses the result in
/// the post-contact frame, rotated by π about `1̂` (7.8). The `3̂` component of `ω₂`, which
/// `α = 0` cannot represent (`θ̇ sin α = 0`), is discarded; it is zero in the planar case.
pub fn rocking_impact(p: &EulerParams, s: &EulerState) -> Result<EulerState> {
    p.validate()?;
    let w1 = V3::new(s.beta_dot, s.alpha_dot, 0.0);
    let rho = contact_offset(p);
    let v1 = -w1.cross(&rho);
    let r = V3::new(-p.c, 0.0, p.a); // COM relative to the new contact point
    let j = inertia(p);
    let h = j * w1 + r.cross(&(v1 * p.mass));
    let k = j + (M3::identity() * r.norm_squared() - r * r.transpose()) * p.mass;
    let w2 = k.lu().solve(&h).ok_or_else(|| BalanceError::Invalid("rocking impact: singular inertia".into()))?;
    Ok(EulerState { beta: s.beta, alpha: 0.0, theta: s.theta + std::f64::consts::PI, beta_dot: w2.x, alpha_dot: -w2.y, theta_dot: 0.0 })
}

/// Margin of stable region 1, Eq. 7.21 (left side minus right side); region 1 holds when it
/// is `≥ 0` and `α < atan(a/c)`.
pub fn region1_margin(p: &EulerParams, s: &EulerState) -> f64 {
    let (sa, ca) = s.alpha.sin_cos();
    let m = p.mass;
    let l = (p.a * p.a + p.c * p.c).sqrt();
    2.0 * m * p.gravity * (l - p.c * ca - p.a * sa)
        - (s.alpha_dot * s.alpha_dot * p.pivot_inertia()
            + (s.theta_dot * sa).powi(2) * (m * p.c * p.c + p.j2)
            + 2.0 * s.beta_dot * s.theta_dot * m * p.c * p.a * sa
            + s.beta_dot * s.beta_dot * (m * p.a * p.a + p.j1))
}

/// Upper bound on `α̇₀²` of stable region 2 (Eq. 7.27) and of region 3 (Eq. 7.33).
pub fn region2_alpha_dot_sq(p: &EulerParams, alpha: f64) -> f64 {
    let (sa, ca) = alpha.sin_cos();
    let m = p.mass;
    let ip = p.pivot_inertia();
    let n = p.j2 + m * (p.c * p.c - p.a * p.a);
    let l = (p.a * p.a + p.c * p.c).sqrt();
    2.0 * m * p.gravity * (l - p.c) * ip / (n * n) - 2.0 * m * p.gravity * (p.a * sa + p.c * (ca - 1.0)) / ip
}

/// Lower bound on `α̇₀²` of stable region 3, Eq. 7.32 (energy just enough to reach the top).
pub fn region3_lower_alpha_dot_sq(p: &EulerParams, alpha: f64) -> f64 {
    let (sa, ca) = alpha.sin_cos();
    let l = (p.a * p.a + p.c * p.c).sqrt();
    2.0 * p.mass * p.gravity * (l - p.c * ca - p.a * sa) / p.pivot_inertia()
}

/// The pendulum as a single body for the 3DFPE: world frame with `+Z` up, the contact point
/// at the origin, `X` along `r̂ = 2̂ × ẑ` (C.7) turned by the heading `θ` about `Z`.
/// Returns the body state, the ground plane `Z = 0` and the contact point.
pub fn to_body_state(p: &EulerParams, s: &EulerState) -> (BodyState, GroundPlane, V3) {
    let (sa, ca) = s.alpha.sin_cos();
    let rhat = V3::new(-sa, 0.0, ca);
    let z = V3::new(-ca, 0.0, -sa);
    let frame_to_level = M3::from_rows(&[rhat.transpose(), V3::y().transpose(), z.transpose()]);
    let heading = nalgebra::Rotation3::from_axis_angle(&V3::z_axis(), s.theta).into_inner();
    let r = heading * frame_to_level;
    let w = angular_velocity(s);
    let j = inertia(p);
    let state = BodyState {
        mass: p.mass,
        com: r * (-contact_offset(p)),
        com_velocity: r * com_velocity(p, s),
        inertia_about_com: r * j * r.transpose(),
        angular_momentum_about_com: r * (j * w),
    };
    (state, GroundPlane::z_up(), V3::zeros())
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimOptions {
    /// Give up after this simulated time \[s\].
    pub t_max: f64,
    /// Relative tolerance of the RK5(4) integrator.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The pendulum has fallen once `α` exceeds this \[rad\].
    pub alpha_fall: f64,
    /// Give up after this many integrator steps.
    pub max_steps: usize,
    /// Keep every accepted step in [`SimResult::samples`].
    pub record: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { t_max: 20.0, rtol: 1e-9, atol: 1e-11, alpha_fall: std::f64::consts::FRAC_PI_4, max_steps: 200_000, record: false }
    }
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// `U < m g √(a²+c²)` with `α < atan(a/c)`: since `U` never increases (7.17, 7.18) the
    /// pendulum can never pass the top again — it will come to rest on its foot.
    Stable,
    /// `α ≥ alpha_fall`, or `α > atan(a/c)` with `U` below the peak potential (it can never
    /// climb back).
    Fallen,
    /// The normal force dropped to zero (Eq. 7.41 violated): the model is invalid.
    LiftOff,
    /// Neither within `t_max` / `max_steps`.
    Undecided,
}

/// One simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Why it stopped.
    pub termination: Termination,
    /// Simulated time \[s\].
    pub time: f64,
    /// Final state.
    pub state: EulerState,
    /// Number of rocking impacts.
    pub impacts: usize,
    /// Smallest normal force seen \[N\].
    pub min_normal_force: f64,
    /// Largest `|F_h|/F_z` seen (friction needed, Eq. 7.42).
    pub max_slip_ratio: f64,
    /// `(t, state, U)` at every accepted step (only with `record`).
    pub samples: Vec<(f64, EulerState, f64)>,
}

fn rhs(p: &EulerParams, y: &[f64; 6]) -> Option<[f64; 6]> {
    let s = EulerState::from_array(y);
    if s.alpha <= 0.0 {
        // Below the flat disc the rolling equations do not apply; the event logic stops
        // before this is used, so extend smoothly with the α = 0⁺ limit of the planar terms.
        let d = dynamics(p, &EulerState { alpha: 1e-300_f64.max(s.alpha.abs()), ..s }).ok()?;
        return Some([s.beta_dot, s.alpha_dot, s.theta_dot, d.beta_dd, d.alpha_dd, 0.0]);
    }
    let d = dynamics(p, &s).ok()?;
    if !(d.beta_dd.is_finite() && d.alpha_dd.is_finite() && d.theta_dd.is_finite()) {
        return None;
    }
    Some([s.beta_dot, s.alpha_dot, s.theta_dot, d.beta_dd, d.alpha_dd, d.theta_dd])
}

/// Simulates from `s0` until it is provably stable, falls, lifts off or runs out of time,
/// handling the rocking impacts at `α = 0`.
pub fn simulate(p: &EulerParams, s0: &EulerState, opts: &SimOptions) -> Result<SimResult> {
    p.validate()?;
    s0.validate()?;
    check_positive("t_max", opts.t_max)?;
    check_positive("rtol", opts.rtol)?;
    check_positive("atol", opts.atol)?;
    let peak = p.peak_potential();
    let alpha_peak = p.alpha_peak();
    let mut y = s0.to_array();
    let mut t: f64 = 0.0;
    let mut h: f64 = 1e-3;
    let mut impacts = 0;
    let mut min_fz = f64::INFINITY;
    let mut max_slip: f64 = 0.0;
    let mut samples = Vec::new();
    let mut f = |y: &[f64; 6]| rhs(p, y);
    let mut steps = 0;
    let mut work = Work::new(6);
    let finish = |term, t, y: &[f64; 6], impacts, min_fz, max_slip, samples| SimResult {
        termination: term,
        time: t,
        state: EulerState::from_array(y),
        impacts,
        min_normal_force: min_fz,
        max_slip_ratio: max_slip,
        samples,
    };
    loop {
        let s = EulerState::from_array(&y);
        let u = energy(p, &s);
        if opts.record {
            samples.push((t, s, u));
        }
        if s.alpha >= opts.alpha_fall {
            return Ok(finish(Termination::Fallen, t, &y, impacts, min_fz, max_slip, samples));
        }
        if s.alpha > 0.0
            && let Ok(d) = dynamics(p, &s)
        {
            min_fz = min_fz.min(d.normal_force);
            max_slip = max_slip.max(d.slip_ratio());
            if d.normal_force <= 0.0 {
                return Ok(finish(Termination::LiftOff, t, &y, impacts, min_fz, max_slip, samples));
            }
        }
        if s.alpha < alpha_peak && u < peak * (1.0 - 1e-12) {
            return Ok(finish(Termination::Stable, t, &y, impacts, min_fz, max_slip, samples));
        }
        // Past the peak with less energy than it: it cannot come back (α ≥ α_fall returned above).
        if s.alpha > alpha_peak && u < peak * (1.0 - 1e-12) {
            return Ok(finish(Termination::Fallen, t, &y, impacts, min_fz, max_slip, samples));
        }
        if t >= opts.t_max || steps >= opts.max_steps {
            return Ok(finish(Termination::Undecided, t, &y, impacts, min_fz, max_slip, samples));
        }
        steps += 1;
        // Flat disc, moving down: rock onto the opposite edge.
        if y[1] <= 0.0 && y[4] <= 0.0 {
            y = rocking_impact(p, &EulerState::from_array(&y))?.to_array();
            impacts += 1;
            continue;
        }
        let k1 = match f(&y) {
            Some(k) => k,
            None => {
                return Ok(finish(Termination::Undecided, t, &y, impacts, min_fz, max_slip, samples));
            }
        };
        h = h.min(opts.t_max - t).max(1e-12);
        let (ynew, hacc) = loop {
            match rk_step(&mut f, &y, &k1, h, opts.rtol, opts.atol, &mut work) {
                Some((y5, err)) if err <= 1.0 => {
                    let hn = next_h(h, err);
                    let hacc = h;
                    h = hn;
                    break (y5, hacc);
                }
                Some((_, err)) => h = next_h(h, err).min(0.5 * h),
                None => h *= 0.25,
            }
            if h < 1e-14 {
                return Ok(finish(Termination::Undecided, t, &y, impacts, min_fz, max_slip, samples));
            }
        };
        if ynew[1] < 0.0 && y[1] > 0.0 {
            // Locate α = 0 by bisection on the step length (each trial is one RK step).
            let (mut lo, mut hi) = (0.0, hacc);
            let mut best = y;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                match rk_step(&mut f, &y, &k1, mid, opts.rtol, opts.atol, &mut work) {
                    Some((ym, _)) if ym[1] > 0.0 => {
                        lo = mid;
                        best = ym;
                    }
                    _ => hi = mid,
                }
                if hi - lo < 1e-13 {
                    break;
                }
            }
            t += lo;
            best[1] = 0.0;
            y = best;
            y[4] = y[4].min(0.0); // a grazing arrival counts as arriving flat
        } else {
            t += hacc;
            y = ynew;
        }
    }
}

/// One step of the crate's Dormand–Prince integrator on the autonomous pendulum state, its
/// error by the largest component: the new state and the error norm, `None` if `f` failed.
fn rk_step(
    f: &mut impl FnMut(&[f64; 6]) -> Option<[f64; 6]>,
    y: &[f64; 6],
    k1: &[f64; 6],
    h: f64,
    rtol: f64,
    atol: f64,
    work: &mut Work,
) -> Option<([f64; 6], f64)> {
    work.k[0].copy_from_slice(k1);
    let mut rhs = |_t: f64, y: &[f64], out: &mut [f64]| match f(y.try_into().expect("six states")) {
        Some(k) => {
            out.copy_from_slice(&k);
            true
        }
        None => false,
    };
    let err = try_step(&mut rhs, 0.0, y, h, work, rtol, atol, ErrorNorm::Max)?;
    Some((work.y1.as_slice().try_into().expect("six states"), err))
}
