//! 3D foot placement estimator (Sec. 7.4, Eqs. 7.43–7.49) and capture point (7.50–7.51).
//!
//! The whole-body state is projected onto the vertical plane through the COM whose normal is
//! the horizontal part of the angular momentum about the COM ground projection, `H_GP`
//! (7.43). The planar FPE of [`super::fpe`] is solved in that plane and the step is taken
//! along the line where the plane meets the ground.
//!
//! Conventions (see the module doc of [`super`]): up `k` = ground normal, gravity `−g k`,
//! step direction `u = normalize(H_GP,h × k)` (the horizontal direction the body is falling
//! toward; Eq. 7.43 with the handedness fixed so that `u` points forward), plane normal
//! `w = k × u`, along which `H_GP` points.

use super::fpe::{FpeOptions, FpeOutcome, PlanarFpe, PlanarState, PlaneSpin, Sensitivities, sensitivities, solve_planar_fpe};
use super::{BalanceError, M3, Result, V3, check_inertia, check_positive, check_vec, unit};

/// A ground plane through `point` with upward unit `normal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundPlane {
    /// Any point of the plane.
    pub point: V3,
    /// Upward unit normal (gravity acts along `-normal`).
    pub normal: V3,
}

impl GroundPlane {
    /// Plane through `point` with normal along `normal` (normalised; errors if zero).
    pub fn new(point: V3, normal: V3) -> Result<GroundPlane> {
        check_vec("ground_point", &point)?;
        let normal = unit("ground_normal", &normal)?;
        Ok(GroundPlane { point, normal })
    }

    /// The level plane `z = 0` with `+z` up.
    pub fn z_up() -> GroundPlane {
        GroundPlane { point: V3::zeros(), normal: V3::z() }
    }

    /// Height of `p` above the plane.
    pub fn height(&self, p: &V3) -> f64 {
        (p - self.point).dot(&self.normal)
    }

    /// Orthogonal projection of `p` onto the plane.
    pub fn project(&self, p: &V3) -> V3 {
        p - self.normal * self.height(p)
    }
}

/// Single-body state the 3DFPE works on (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Mass \[kg\].
    pub mass: f64,
    /// COM position \[m\].
    pub com: V3,
    /// COM velocity \[m/s\].
    pub com_velocity: V3,
    /// Inertia about the COM \[kg m²\].
    pub inertia_about_com: M3,
    /// Angular momentum about the COM \[kg m²/s\].
    pub angular_momentum_about_com: V3,
}

impl BodyState {
    /// State from an angular velocity instead of the angular momentum (`H = J ω`).
    pub fn from_angular_velocity(mass: f64, com: V3, com_velocity: V3, inertia_about_com: M3, angular_velocity: V3) -> BodyState {
        BodyState { mass, com, com_velocity, inertia_about_com, angular_momentum_about_com: inertia_about_com * angular_velocity }
    }

    /// Checks every field; errors name the bad one.
    pub fn validate(&self) -> Result<()> {
        check_positive("mass", self.mass)?;
        check_vec("com", &self.com)?;
        check_vec("com_velocity", &self.com_velocity)?;
        check_vec("angular_momentum_about_com", &self.angular_momentum_about_com)?;
        check_inertia("inertia_about_com", &self.inertia_about_com)
    }

    /// Average angular velocity `ω = J⁻¹ H` (Eq. C.36).
    pub fn angular_velocity(&self) -> V3 {
        self.inertia_about_com.cholesky().map(|c| c.solve(&self.angular_momentum_about_com)).unwrap_or_else(V3::zeros)
    }

    /// Angular momentum about a fixed point: `H_com + (r_com − p) × m v`.
    pub fn angular_momentum_about(&self, p: &V3) -> V3 {
        self.angular_momentum_about_com + (self.com - p).cross(&(self.com_velocity * self.mass))
    }

    /// System energy `T + V` measured from `ground` (Eq. 6.15 for one body).
    pub fn energy(&self, ground: &GroundPlane, gravity: f64) -> f64 {
        0.5 * self.mass * self.com_velocity.norm_squared()
            + 0.5 * self.angular_momentum_about_com.dot(&self.angular_velocity())
            + self.mass * gravity * ground.height(&self.com)
    }
}

/// Result of the 3DFPE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fpe3d {
    /// COM height above the ground `h` \[m\].
    pub height: f64,
    /// COM ground projection \[m\].
    pub ground_projection: V3,
    /// Angular momentum about the COM ground projection, `H_GP` \[kg m²/s\].
    pub momentum_about_projection: V3,
    /// Horizontal step direction `û` (Eq. 7.43). When `H_GP` has no horizontal part the
    /// horizontal COM velocity direction is used, else the plane's first tangent.
    pub u: V3,
    /// Projection-plane normal `w = k × u`.
    pub w: V3,
    /// Projection error `ε = 1 − Ĥ_GP · ŵ` (Eq. 7.44, the fraction of `H_GP` that the
    /// vertical-plane projection discards; 0 when `H_GP = 0`).
    pub projection_error: f64,
    /// The fraction of `H_GP` out of the plane, `|H_GP × ŵ| / |H_GP|`: the sine of the angle
    /// whose `1 − cos` is `projection_error`.
    pub projection_error_sin: f64,
    /// `ε` of Eq. 7.44 evaluated with the momentum about the FPE point itself (`H_p1`).
    pub projection_error_at_contact: Option<f64>,
    /// Projected planar state (7.45–7.48).
    pub planar: PlanarState,
    /// `ω⊥ = ω · w`, the projected average angular velocity (7.48) \[rad/s\].
    pub omega_perp: f64,
    /// The planar FPE solve in the plane.
    pub outcome: FpeOutcome,
    /// FPE point on the ground, `GP + h tan φ û` (7.49).
    pub fpe: Option<V3>,
    /// Capture point on the ground, `GP + v∥ √(h/g) û` (7.50).
    pub capture_point: V3,
    /// Pre-contact system energy `T_1 + V_1` (ground datum) \[J\].
    pub energy_before: f64,
    /// Post-contact system energy `T_2 + V_2` at the FPE (= `m g L`) \[J\].
    pub energy_after: Option<f64>,
    /// Sensitivities of the step distance along `û` (Eqs. 6.17–6.20 in the plane).
    pub sensitivities: Option<Sensitivities>,
}

impl Fpe3d {
    /// The planar solution, if a step exists.
    pub fn step(&self) -> Option<&PlanarFpe> {
        self.outcome.step()
    }
}

fn tangent(k: &V3) -> V3 {
    let a = if k.x.abs() < 0.9 { V3::x() } else { V3::y() };
    (a - k * a.dot(k)).normalize()
}

/// Projection plane of Eq. 7.43 and the projected quantities 7.45–7.48.
struct Projection {
    h: f64,
    gp: V3,
    hgp: V3,
    u: V3,
    w: V3,
    eps: f64,
    sin: f64,
    planar: PlanarState,
    omega_perp: f64,
}

fn project(s: &BodyState, ground: &GroundPlane, gravity: f64, spin: PlaneSpin) -> Result<Projection> {
    s.validate()?;
    check_positive("gravity", gravity)?;
    check_vec("ground_point", &ground.point)?;
    let k = unit("ground_normal", &ground.normal)?;
    let ground = GroundPlane { point: ground.point, normal: k };
    let h = ground.height(&s.com);
    if !(h > 0.0) {
        return Err(BalanceError::ComNotAboveGround { height: h });
    }
    let gp = ground.project(&s.com);
    let m = s.mass;
    let v = s.com_velocity;
    let hgp = s.angular_momentum_about(&gp);
    let hh = hgp - k * hgp.dot(&k);
    let scale = m * h * (gravity * h).sqrt();
    let u = if hh.norm() > 1e-14 * scale {
        hh.cross(&k).normalize()
    } else {
        let vh = v - k * v.dot(&k);
        if vh.norm() > 1e-14 * (gravity * h).sqrt() { vh.normalize() } else { tangent(&k) }
    };
    let w = k.cross(&u);
    let (eps, sin) = if hgp.norm() > 0.0 { (1.0 - hgp.dot(&w) / hgp.norm(), hgp.cross(&w).norm() / hgp.norm()) } else { (0.0, 0.0) };
    let j_perp = w.dot(&(s.inertia_about_com * w));
    let omega_perp = s.angular_velocity().dot(&w);
    let spin = match spin {
        PlaneSpin::Eq748 => j_perp * omega_perp,
        PlaneSpin::ComMomentum => s.angular_momentum_about_com.dot(&w),
    };
    let planar = PlanarState { mass: m, inertia: j_perp, height: h, vx: v.dot(&u), vz: v.dot(&k), spin, gravity };
    Ok(Projection { h, gp, hgp, u, w, eps, sin, planar, omega_perp })
}

/// 3DFPE and capture point of `state` over `ground` (Sec. 7.4).
pub fn fpe_3d(state: &BodyState, ground: &GroundPlane, gravity: f64, opts: &FpeOptions) -> Result<Fpe3d> {
    let p = project(state, ground, gravity, opts.plane_spin)?;
    let outcome = solve_planar_fpe(&p.planar, opts)?;
    let k = p.u.cross(&p.w);
    let fpe = outcome.step().map(|st| p.gp + p.u * st.x);
    let projection_error_at_contact = fpe.map(|f| {
        let hp = state.angular_momentum_about(&f);
        if hp.norm() > 0.0 { 1.0 - hp.dot(&p.w) / hp.norm() } else { 0.0 }
    });
    let ground_n = GroundPlane { point: ground.point, normal: k };
    Ok(Fpe3d {
        height: p.h,
        ground_projection: p.gp,
        momentum_about_projection: p.hgp,
        u: p.u,
        w: p.w,
        projection_error: p.eps,
        projection_error_sin: p.sin,
        projection_error_at_contact,
        planar: p.planar,
        omega_perp: p.omega_perp,
        outcome,
        fpe,
        capture_point: p.gp + p.u * (p.planar.vx * (p.h / gravity).sqrt()),
        energy_before: state.energy(&ground_n, gravity),
        energy_after: outcome.step().map(|s| s.energy_after),
        // At rest the root is double and the derivatives are unbounded: no numbers then.
        sensitivities: outcome.step().map(|s| sensitivities(&p.planar, s)).filter(Sensitivities::is_finite),
    })
}

/// Capture point alone (Eq. 7.50): `GP + (v · û) √(h/g) û`, with `û` from Eq. 7.43.
pub fn capture_point(state: &BodyState, ground: &GroundPlane, gravity: f64) -> Result<V3> {
    let p = project(state, ground, gravity, PlaneSpin::default())?;
    Ok(p.gp + p.u * (p.planar.vx * (p.h / gravity).sqrt()))
}

/// Stiffness of the capture-point leg spring, Eq. 7.51: `k_CAP = −m g / h`.
pub fn capture_leg_stiffness(mass: f64, gravity: f64, height: f64) -> Result<f64> {
    check_positive("mass", mass)?;
    check_positive("gravity", gravity)?;
    check_positive("height", height)?;
    Ok(-mass * gravity / height)
}

/// Preload of the capture-point leg spring, `f_0 = (m g / h) √(L_CAP² + h²)` (Sec. 7.4).
pub fn capture_leg_preload(mass: f64, gravity: f64, height: f64, l_cap: f64) -> Result<f64> {
    let k = capture_leg_stiffness(mass, gravity, height)?;
    Ok(-k * (l_cap * l_cap + height * height).sqrt())
}
