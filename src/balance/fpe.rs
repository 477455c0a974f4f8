//! Planar foot placement estimator (Wight et al.; thesis Sec. 6.1, Eqs. 6.1–6.9) and its
//! sensitivities (Sec. 6.2.2, Eqs. 6.17–6.20).
//!
//! The simplified biped is a rigid body (mass `m`, inertia `J` about its COM) on a massless
//! rigid leg. The leg is placed at angle `φ` from the vertical, `X = h tan φ` ahead of the COM
//! (Eq. 6.9), leg length `L = h / cos φ` (6.4). Angular momentum about the foot is conserved
//! through the plastic impact (6.1–6.2); the FPE is the `φ` whose post-impact energy equals
//! the peak potential energy `m g L` (6.6–6.7), i.e. a root of Eq. 6.8.
//!
//! Solver: the residual is written as the signed square root
//! `S(φ) = ±H_o/√(2 I_o) − √W` (`H_o` angular momentum about the foot, `I_o = J + m L²`,
//! `W = m g (L − h)` the climb energy), whose roots are exactly the roots of 6.8 at which the
//! body rotates *toward* the foot (`H_o` has the sign of `φ`). A grid brackets the first sign
//! change on either side of `φ = 0`; a bisection-safeguarded Newton iteration refines it.

use super::{BalanceError, Result, check_finite, check_positive};

/// Planar state of the simplified biped in its vertical plane, at the instant before contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarState {
    /// Mass `m` \[kg\].
    pub mass: f64,
    /// Moment of inertia about the COM, `J_com` \[kg m²\].
    pub inertia: f64,
    /// COM height above the ground `h` \[m\].
    pub height: f64,
    /// Horizontal COM velocity along the step direction, `v_x` \[m/s\].
    pub vx: f64,
    /// Vertical COM velocity (up positive), `v_y` in Eq. 6.2 \[m/s\].
    pub vz: f64,
    /// Angular momentum about the COM in the plane, `J_com θ̇_1` (forward pitch positive)
    /// \[kg m²/s\].
    pub spin: f64,
    /// Gravitational acceleration `g` \[m/s²\].
    pub gravity: f64,
}

impl PlanarState {
    /// State from the angular speed `θ̇_1` (Eq. 6.3) instead of the spin momentum.
    pub fn from_angular_speed(mass: f64, inertia: f64, height: f64, vx: f64, vz: f64, theta_dot: f64, gravity: f64) -> PlanarState {
        PlanarState { mass, inertia, height, vx, vz, spin: inertia * theta_dot, gravity }
    }

    /// Checks every field; errors name the bad one.
    pub fn validate(&self) -> Result<()> {
        check_positive("mass", self.mass)?;
        check_positive("inertia", self.inertia)?;
        check_positive("height", self.height)?;
        check_finite("vx", self.vx)?;
        check_finite("vz", self.vz)?;
        check_finite("spin", self.spin)?;
        check_positive("gravity", self.gravity)?;
        Ok(())
    }

    /// Angular momentum about a foot placed at angle `phi` (Eq. 6.2 left side, with 6.4):
    /// `m L (v_x cφ + v_y sφ) + J θ̇ = m h (v_x + v_y tan φ) + J θ̇`.
    pub fn angular_momentum_about_foot(&self, phi: f64) -> f64 {
        self.mass * self.height * (self.vx + self.vz * phi.tan()) + self.spin
    }

    /// Leg length to a foot at angle `phi`, Eq. 6.4.
    pub fn leg_length(&self, phi: f64) -> f64 {
        self.height / phi.cos()
    }

    /// Pre-contact system energy `T + V` with the ground as datum.
    pub fn energy_before(&self) -> f64 {
        0.5 * self.mass * (self.vx * self.vx + self.vz * self.vz)
            + 0.5 * self.spin * self.spin / self.inertia
            + self.mass * self.gravity * self.height
    }
}

/// Eq. 6.8 exactly as printed (its right-hand side), for reference and tests.
pub fn eq_6_8(s: &PlanarState, phi: f64) -> f64 {
    let (sp, cp) = phi.sin_cos();
    let m = s.mass;
    let h = s.height;
    let num = m * h * (s.vx * cp + s.vz * sp) * cp + s.spin * cp * cp;
    num * num / (m * h * h + s.inertia * cp * cp) + 2.0 * m * s.gravity * h * cp * (cp - 1.0)
}

/// Additive violations of the FPE assumptions after contact (Sec. 6.2.2): angular momentum
/// gained `d_momentum`, inertia change `d_inertia`, leg length at the peak `d_leg_length`,
/// system energy change `d_energy`. All zero reproduces Eq. 6.8.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Perturbation {
    /// `ΔH_o` added to the conserved momentum \[kg m²/s\].
    pub d_momentum: f64,
    /// `ΔJ_com` added to the post-contact inertia \[kg m²\].
    pub d_inertia: f64,
    /// `ΔL` added to the leg length when the body reaches the top \[m\].
    pub d_leg_length: f64,
    /// `Δ(T+V)` gained by the system between contact and the top \[J\].
    pub d_energy: f64,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpeOptions {
    /// Largest leg angle searched \[rad\], on either side of vertical. Beyond it the step is
    /// reported as [`NoStepReason::NoRootWithinReach`]. Default 1.4 rad (`X ≈ 5.8 h`).
    pub phi_max: f64,
    /// Number of bracketing intervals on each side of `φ = 0`. Default 64.
    pub grid: usize,
    /// Absolute tolerance on `φ` \[rad\]. Default 1e-13.
    pub tolerance: f64,
    /// Treat a root at which the COM moves away from the foot (the sticking rigid leg would
    /// have to pull, [`PlanarFpe::impulse_along_leg`] < 0) as no step
    /// ([`NoStepReason::TensileContact`]). Default `false`: the thesis reports the FPE
    /// continuously, also while the COM rises.
    pub require_compressive_impact: bool,
    /// 3DFPE only: the spin the projected planar model starts with.
    pub plane_spin: PlaneSpin,
}

/// The spin of the 3DFPE's projected planar model (Sec. 7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlaneSpin {
    /// Eq. 7.48 as printed: the average angular velocity projected onto the plane normal,
    /// `ω⊥ = ω · ŵ`, spinning the plane's inertia `J = ŵᵀ J_C ŵ` (as Millard's own
    /// implementation, RBDL's balance addon, does).
    #[default]
    #[serde(rename = "eq-7-48")]
    Eq748,
    /// The COM angular momentum along the normal, `H_C · ŵ`, the quantity the impact
    /// conserves (7.37). Equal to Eq. 7.48 when `ŵ` is a principal axis of `J_C`.
    ComMomentum,
}

impl Default for FpeOptions {
    fn default() -> Self {
        FpeOptions { phi_max: 1.4, grid: 64, tolerance: 1e-13, require_compressive_impact: false, plane_spin: PlaneSpin::default() }
    }
}

/// The solved planar FPE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarFpe {
    /// Leg angle from vertical, positive ahead of the COM \[rad\].
    pub phi: f64,
    /// Foot location relative to the COM, `X = h tan φ`, Eq. 6.9 \[m\].
    pub x: f64,
    /// Leg length `L = h / cos φ`, Eq. 6.4 \[m\].
    pub leg_length: f64,
    /// Angular momentum about the foot, conserved through contact (6.1) \[kg m²/s\].
    pub momentum_about_foot: f64,
    /// Post-impact angular speed `θ̇_2`, Eq. 6.5 \[rad/s\].
    pub theta_dot_after: f64,
    /// Post-contact system energy `T_2 + V_2` (ground datum); equals `m g L` at the root \[J\].
    pub energy_after: f64,
    /// Contact impulse along the leg (positive = the ground pushes) \[N s\].
    pub impulse_along_leg: f64,
    /// Leg force right after impact divided by `m g` (`cos φ − L θ̇_2²/g`); the no-lift-off
    /// condition (planar Eq. 7.41) needs it positive.
    pub normal_force_ratio: f64,
}

/// Why no step stops the body.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum NoStepReason {
    /// Eq. 6.8 has no root (with the body turning toward the foot) for `|φ| ≤ phi_max`.
    NoRootWithinReach {
        /// The searched limit \[rad\].
        phi_max: f64,
    },
    /// Roots exist but at each the COM moves away from the foot, so a sticking rigid leg
    /// would have to pull (tensile impulse): e.g. the body is rising too fast. Only with
    /// [`FpeOptions::require_compressive_impact`].
    TensileContact {
        /// The smallest such root \[rad\].
        phi: f64,
    },
}

impl std::fmt::Display for NoStepReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoStepReason::NoRootWithinReach { phi_max } => {
                write!(f, "no step within |phi| <= {phi_max} rad stops the body")
            }
            NoStepReason::TensileContact { phi } => {
                write!(f, "the only stopping step (phi = {phi} rad) needs a pulling contact: the COM moves away from the foot")
            }
        }
    }
}

/// Result of an FPE solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FpeOutcome {
    /// Step here.
    Step(PlanarFpe),
    /// No single step stops the body.
    NoStep(NoStepReason),
}

impl FpeOutcome {
    /// The step, if any.
    pub fn step(&self) -> Option<&PlanarFpe> {
        match self {
            FpeOutcome::Step(s) => Some(s),
            FpeOutcome::NoStep(_) => None,
        }
    }
}

/// Sensitivities of the FPE location `X` (Eqs. 6.17–6.20), analytic by the implicit function
/// theorem on the residual of [`Perturbation`], at zero perturbation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sensitivities {
    /// `∂X/∂H_o` \[m per kg m²/s\], Eq. 6.17.
    pub angular_momentum: f64,
    /// `∂X/∂J_com` \[m per kg m²\], Eq. 6.18.
    pub inertia: f64,
    /// `∂X/∂L` \[m/m\], Eq. 6.19.
    pub leg_length: f64,
    /// `∂X/∂(T+V)` \[m/J\], Eq. 6.20.
    pub energy: f64,
}

impl Sensitivities {
    /// All four are finite numbers.
    pub fn is_finite(&self) -> bool {
        [self.angular_momentum, self.inertia, self.leg_length, self.energy].iter().all(|x| x.is_finite())
    }
}

struct Terms {
    h_post: f64,
    i_post: f64,
    w: f64,
    dh: f64,
    di: f64,
    dw: f64,
}

fn terms(s: &PlanarState, p: &Perturbation, phi: f64) -> Terms {
    let (sp, cp) = phi.sin_cos();
    let m = s.mass;
    let l = s.height / cp;
    let dl = s.height * sp / (cp * cp);
    Terms {
        h_post: s.angular_momentum_about_foot(phi) + p.d_momentum,
        i_post: s.inertia + p.d_inertia + m * l * l,
        w: m * s.gravity * (l + p.d_leg_length - s.height) - p.d_energy,
        dh: m * s.height * s.vz / (cp * cp),
        di: 2.0 * m * l * dl,
        dw: m * s.gravity * dl,
    }
}

/// Energy residual `R = ½ H²/I − W` (zero at the FPE; Eq. 6.7 rearranged).
fn residual(t: &Terms) -> f64 {
    0.5 * t.h_post * t.h_post / t.i_post - t.w
}

/// Signed-root residual on side `side` (+1 ahead, −1 behind) and its derivative.
fn signed(s: &PlanarState, p: &Perturbation, phi: f64, side: f64) -> (f64, f64) {
    let t = terms(s, p, phi);
    let root2i = (2.0 * t.i_post).sqrt();
    let a = side * t.h_post / root2i;
    let da = side * (t.dh / root2i - t.h_post * t.di / (2.0 * t.i_post).powf(1.5));
    let sw = t.w.abs().sqrt();
    let b = t.w.signum() * sw;
    let db = if sw > 0.0 { t.dw / (2.0 * sw) } else { f64::INFINITY };
    (a - b, da - db)
}

/// Safeguarded Newton on `f` in the bracket `[lo, hi]` with `f(lo)·f(hi) ≤ 0`.
fn refine(f: &dyn Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64, mut flo: f64, tol: f64) -> f64 {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == (flo > 0.0) {
            lo = x;
            flo = fx;
        } else {
            hi = x;
        }
        let newton = x - fx / dfx;
        let next = if newton.is_finite() && newton > lo.min(hi) && newton < lo.max(hi) { newton } else { 0.5 * (lo + hi) };
        if (next - x).abs() < tol || (hi - lo).abs() < tol {
            return next;
        }
        x = next;
    }
    x
}

/// Solves Eq. 6.8 for the FPE (see module doc).
pub fn solve_planar_fpe(s: &PlanarState, opts: &FpeOptions) -> Result<FpeOutcome> {
    solve_planar_fpe_perturbed(s, &Perturbation::default(), opts)
}

/// Solves the FPE with assumption violations `p` (used by the finite-difference
/// sensitivities of Eqs. 6.17–6.20).
pub fn solve_planar_fpe_perturbed(s: &PlanarState, p: &Perturbation, opts: &FpeOptions) -> Result<FpeOutcome> {
    s.validate()?;
    check_finite("perturbation.d_momentum", p.d_momentum)?;
    check_finite("perturbation.d_inertia", p.d_inertia)?;
    check_finite("perturbation.d_leg_length", p.d_leg_length)?;
    check_finite("perturbation.d_energy", p.d_energy)?;
    if !(opts.phi_max > 0.0 && opts.phi_max < std::f64::consts::FRAC_PI_2) {
        return Err(BalanceError::Invalid(format!("FpeOptions.phi_max must lie in (0, pi/2), got {}", opts.phi_max)));
    }
    if opts.grid == 0 || !(opts.tolerance > 0.0) {
        return Err(BalanceError::Invalid(format!(
            "FpeOptions.grid must be >= 1 and tolerance > 0, got {} and {}",
            opts.grid, opts.tolerance
        )));
    }
    // Already balanced: no momentum about the point under the COM and nothing to climb.
    let t0 = terms(s, p, 0.0);
    let scale = s.mass * s.height * (s.gravity * s.height).sqrt();
    let mut roots: Vec<f64> = Vec::new();
    if t0.h_post.abs() <= 1e-14 * scale && t0.w.abs() <= 1e-14 * s.mass * s.gravity * s.height {
        roots.push(0.0);
    } else {
        for side in [1.0_f64, -1.0] {
            let f = |phi: f64| signed(s, p, phi, side);
            let step = side * opts.phi_max / opts.grid as f64;
            let mut a = 0.0;
            let mut fa = f(a).0;
            for i in 1..=opts.grid {
                let b = step * i as f64;
                let fb = f(b).0;
                if fa == 0.0 && a != 0.0 {
                    roots.push(a);
                    break;
                }
                if (fa > 0.0 && fb <= 0.0) || (fa < 0.0 && fb >= 0.0) {
                    let (lo, hi) = if side > 0.0 { (a, b) } else { (b, a) };
                    let flo = if side > 0.0 { fa } else { fb };
                    roots.push(refine(&f, lo, hi, flo, opts.tolerance));
                    break;
                }
                a = b;
                fa = fb;
            }
        }
    }
    roots.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let mut tensile = None;
    for phi in roots {
        let sol = evaluate(s, p, phi);
        if !opts.require_compressive_impact || sol.impulse_along_leg >= -1e-12 * s.mass * (s.gravity * s.height).sqrt() {
            return Ok(FpeOutcome::Step(sol));
        }
        tensile.get_or_insert(phi);
    }
    Ok(FpeOutcome::NoStep(match tensile {
        Some(phi) => NoStepReason::TensileContact { phi },
        None => NoStepReason::NoRootWithinReach { phi_max: opts.phi_max },
    }))
}

fn evaluate(s: &PlanarState, p: &Perturbation, phi: f64) -> PlanarFpe {
    let t = terms(s, p, phi);
    let (sp, cp) = phi.sin_cos();
    let l = s.height / cp;
    let theta_dot_after = t.h_post / t.i_post;
    // Leg unit vector foot→COM is (−sφ, cφ); the impulse along it is −m v·e (Sec. 7.3,
    // Eq. 7.38 in the plane).
    let v_along = -s.vx * sp + s.vz * cp;
    PlanarFpe {
        phi,
        x: s.height * phi.tan(),
        leg_length: l,
        momentum_about_foot: t.h_post,
        theta_dot_after,
        energy_after: 0.5 * t.i_post * theta_dot_after * theta_dot_after + s.mass * s.gravity * s.height,
        impulse_along_leg: -s.mass * v_along,
        normal_force_ratio: cp - l * theta_dot_after * theta_dot_after / s.gravity,
    }
}

/// Analytic sensitivities of `X = h tan φ` at a solved FPE (Eqs. 6.17–6.20 computed
/// symbolically, as Sec. 6.2.2 suggests): `dX/dq = −h sec²φ (∂R/∂q)/(∂R/∂φ)` with
/// `R = ½ (H_o+ΔH)²/(J+ΔJ+mL²) − m g (L + ΔL − h) + Δ(T+V)`.
pub fn sensitivities(s: &PlanarState, sol: &PlanarFpe) -> Sensitivities {
    let t = terms(s, &Perturbation::default(), sol.phi);
    let r_phi = t.h_post * t.dh / t.i_post - 0.5 * t.h_post * t.h_post * t.di / (t.i_post * t.i_post) - t.dw;
    let c = sol.phi.cos();
    let dx_dphi = s.height / (c * c);
    let k = -dx_dphi / r_phi;
    Sensitivities {
        angular_momentum: k * (t.h_post / t.i_post),
        inertia: k * (-0.5 * t.h_post * t.h_post / (t.i_post * t.i_post)),
        leg_length: k * (-s.mass * s.gravity),
        energy: k * 1.0,
    }
}

/// Forward finite-difference sensitivities exactly as Eqs. 6.17–6.20: each assumed-constant
/// quantity `W ∈ {H_o, J_com, L, T+V}` is scaled by `(1 + δ)` after contact and the FPE
/// re-solved; `∂X/∂W ≈ (X(W(1+δ)) − X(W)) / (δ W)`.
pub fn finite_difference_sensitivities(s: &PlanarState, opts: &FpeOptions, delta: f64) -> Result<Sensitivities> {
    check_positive("delta", delta)?;
    let base = match solve_planar_fpe(s, opts)? {
        FpeOutcome::Step(b) => b,
        FpeOutcome::NoStep(r) => return Err(BalanceError::Invalid(format!("no FPE: {r}"))),
    };
    let quantities = [base.momentum_about_foot, s.inertia, base.leg_length, base.energy_after];
    let mut out = [0.0; 4];
    for (i, q) in quantities.iter().enumerate() {
        let dq = delta * q;
        if dq == 0.0 {
            return Err(BalanceError::ZeroDenominator { name: format!("quantity {i} of 6.17-6.20") });
        }
        let mut p = Perturbation::default();
        match i {
            0 => p.d_momentum = dq,
            1 => p.d_inertia = dq,
            2 => p.d_leg_length = dq,
            _ => p.d_energy = dq,
        }
        let x = match solve_planar_fpe_perturbed(s, &p, opts)? {
            FpeOutcome::Step(b) => b.x,
            FpeOutcome::NoStep(r) => {
                return Err(BalanceError::Invalid(format!("no perturbed FPE: {r}")));
            }
        };
        out[i] = (x - base.x) / dq;
    }
    Ok(Sensitivities { angular_momentum: out[0], inertia: out[1], leg_length: out[2], energy: out[3] })
}

/// Residual of Eq. 6.7 (energy form) with perturbation, exposed for tests of the solver.
pub fn energy_residual(s: &PlanarState, p: &Perturbation, phi: f64) -> f64 {
    residual(&terms(s, p, phi))
}
