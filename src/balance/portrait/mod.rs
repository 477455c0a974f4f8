//! Phase portraits of the Euler pendulum over `(α, α̇)` (Fig. 7.5).
//!
//! Each cell centre is simulated with [`super::euler::simulate`] and classified; the analytic
//! region boundaries (Eqs. 7.21, 7.27/7.33, 7.32) and the 3DFPE line (states whose 3DFPE lies
//! exactly on the current contact point) are computed as curves. [`draw_png`] writes them with
//! `plotters`: a title, a panel per `θ̇` with its axes, ticks and labels, and a legend, in a
//! stroke font of our own (`font`), so no font file is needed. The **colours**:
//!
//! * cells: white = [`CellClass::Stable`] (proved by energy), light grey (200) =
//!   [`CellClass::NotFallen`] (still upright at `t_max`), dark grey (90) =
//!   [`CellClass::Fallen`], red = [`CellClass::LiftOff`] (model invalid, 7.41), yellow =
//!   [`CellClass::Undecided`] (integrator gave up or ended beyond the top);
//! * blue = region 1 boundary (7.21, both signs of `α̇`); green = region 2 / region 3 upper
//!   bound (7.27 = 7.33); magenta = region 3 lower bound (7.32); orange vertical =
//!   `α = atan(a/c)`; black dots = 3DFPE line; thin light-blue lines = grid at the ticks,
//!   with the `α̇ = 0` line drawn darker;
//! * panels left to right in the order of the grids given (for [`euler_portrait`]: the
//!   `theta_dots` in order, Fig. 7.5 uses `θ̇ = 0` then `θ̇ = 5`). `α` runs left to right,
//!   `α̇` bottom to top.

mod font;
mod png;

pub use png::draw_png;

use std::path::Path;

use super::euler::{
    EulerParams, EulerState, SimOptions, Termination, region1_margin, region2_alpha_dot_sq, region3_lower_alpha_dot_sq, simulate,
    to_body_state,
};
use super::fpe::FpeOptions;
use super::fpe3d::fpe_3d;
use super::{BalanceError, Result, check_finite};

/// Class of one phase-portrait cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CellClass {
    /// Will come to rest on its foot (energy below the peak inside the foot).
    Stable,
    /// Not fallen and inside the foot when `t_max` ran out.
    NotFallen,
    /// Fell.
    Fallen,
    /// The normal force vanished: the rolling model is invalid there.
    LiftOff,
    /// Undecided (integrator limit, or beyond the top at `t_max`).
    Undecided,
}

/// One simulated cell.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cell {
    /// Initial `α` \[rad\].
    pub alpha: f64,
    /// Initial `α̇` \[rad/s\].
    pub alpha_dot: f64,
    /// Classification.
    pub class: CellClass,
    /// Rocking impacts before the end.
    pub impacts: usize,
    /// Simulated time \[s\].
    pub time: f64,
    /// Largest friction ratio needed (7.42).
    pub max_slip_ratio: f64,
}

/// A named polyline in `(α, α̇)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    /// Short name.
    pub name: String,
    /// Thesis equation.
    pub equation: String,
    /// Points `[α, α̇]`.
    pub points: Vec<[f64; 2]>,
}

/// What to compute for one portrait.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PortraitSpec {
    /// Pendulum.
    pub params: EulerParams,
    /// Initial `θ̇` of every cell \[rad/s\].
    pub theta_dot: f64,
    /// Initial `β̇` of every cell \[rad/s\].
    pub beta_dot: f64,
    /// `α` range \[rad\].
    pub alpha_range: (f64, f64),
    /// `α̇` range \[rad/s\].
    pub alpha_dot_range: (f64, f64),
    /// Cells along `α`.
    pub n_alpha: usize,
    /// Cells along `α̇`.
    pub n_alpha_dot: usize,
    /// Simulation settings per cell.
    pub sim: SimOptions,
    /// Worker threads (1 = the calling thread only).
    pub threads: usize,
}

impl PortraitSpec {
    /// Fig. 7.5 parameters at the given `θ̇`, `β̇ = 0`, `α ∈ [0, 0.5]`, `α̇ ∈ [−1.5, 0.5]`,
    /// 100 × 100 cells, `t_max` = 10 s, tolerances 1e-8.
    pub fn fig_7_5(theta_dot: f64) -> PortraitSpec {
        PortraitSpec {
            params: EulerParams::fig_7_5(),
            theta_dot,
            beta_dot: 0.0,
            alpha_range: (0.0, 0.5),
            alpha_dot_range: (-1.5, 0.5),
            n_alpha: 100,
            n_alpha_dot: 100,
            sim: SimOptions { t_max: 10.0, rtol: 1e-8, atol: 1e-10, ..SimOptions::default() },
            threads: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        }
    }

    fn validate(&self) -> Result<()> {
        self.params.validate()?;
        check_finite("theta_dot", self.theta_dot)?;
        check_finite("beta_dot", self.beta_dot)?;
        let (a0, a1) = self.alpha_range;
        let (d0, d1) = self.alpha_dot_range;
        if !(a0.is_finite() && a1.is_finite() && a0 >= 0.0 && a1 > a0) {
            return Err(BalanceError::Invalid(format!("alpha_range must satisfy 0 <= lo < hi, got ({a0}, {a1})")));
        }
        if !(d0.is_finite() && d1.is_finite() && d1 > d0) {
            return Err(BalanceError::Invalid(format!("alpha_dot_range must satisfy lo < hi, got ({d0}, {d1})")));
        }
        if self.n_alpha == 0 || self.n_alpha_dot == 0 {
            return Err(BalanceError::Invalid(format!("grid must be at least 1x1, got {}x{}", self.n_alpha, self.n_alpha_dot)));
        }
        Ok(())
    }
}

/// The classified grid plus curves, as plain data (for PNG and Rerun).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PhaseGrid {
    /// The spec it was computed from.
    pub spec: PortraitSpec,
    /// Cell-centre `α` values (length `n_alpha`).
    pub alpha: Vec<f64>,
    /// Cell-centre `α̇` values (length `n_alpha_dot`).
    pub alpha_dot: Vec<f64>,
    /// Cells, row-major: index `j * n_alpha + i` for `alpha_dot[j]`, `alpha[i]`.
    pub cells: Vec<Cell>,
    /// Analytic region boundaries.
    pub curves: Vec<Curve>,
    /// 3DFPE line: states whose 3DFPE is the current contact point.
    pub fpe_line: Vec<[f64; 2]>,
}

impl PhaseGrid {
    /// Number of cells of class `c`.
    pub fn count(&self, c: CellClass) -> usize {
        self.cells.iter().filter(|x| x.class == c).count()
    }
}

/// Simulates and classifies one initial condition `(α, α̇)` at `θ̇`, `β̇`.
pub fn classify_cell(params: &EulerParams, alpha: f64, alpha_dot: f64, theta_dot: f64, beta_dot: f64, sim: &SimOptions) -> Result<Cell> {
    let s0 = EulerState { alpha, alpha_dot, theta_dot, beta_dot, ..EulerState::default() };
    let r = simulate(params, &s0, &SimOptions { record: false, ..*sim })?;
    let class = match r.termination {
        Termination::Stable => CellClass::Stable,
        Termination::Fallen => CellClass::Fallen,
        Termination::LiftOff => CellClass::LiftOff,
        Termination::Undecided if r.time >= sim.t_max && r.state.alpha < params.alpha_peak() => CellClass::NotFallen,
        Termination::Undecided => CellClass::Undecided,
    };
    Ok(Cell { alpha, alpha_dot, class, impacts: r.impacts, time: r.time, max_slip_ratio: r.max_slip_ratio })
}

/// Analytic boundaries of stable regions 1–3 over `alphas` (Eqs. 7.21, 7.27/7.33, 7.32).
pub fn region_curves(p: &EulerParams, theta_dot: f64, beta_dot: f64, alphas: &[f64]) -> Vec<Curve> {
    let ap = p.alpha_peak();
    let mut r1_up = Vec::new();
    let mut r1_dn = Vec::new();
    let mut r2 = Vec::new();
    let mut r3 = Vec::new();
    for &a in alphas {
        if a < ap {
            let s = EulerState { alpha: a, theta_dot, beta_dot, ..EulerState::default() };
            let m0 = region1_margin(p, &s);
            if m0 >= 0.0 {
                let ad = (m0 / p.pivot_inertia()).sqrt();
                r1_up.push([a, ad]);
                r1_dn.push([a, -ad]);
            }
        }
        let u2 = region2_alpha_dot_sq(p, a);
        if u2 >= 0.0 {
            r2.push([a, -u2.sqrt()]);
        }
        if a >= ap {
            r3.push([a, -region3_lower_alpha_dot_sq(p, a).max(0.0).sqrt()]);
        }
    }
    r1_dn.reverse();
    r1_up.extend(r1_dn);
    vec![
        Curve { name: "region 1".into(), equation: "7.21".into(), points: r1_up },
        Curve { name: "region 2 / region 3 upper".into(), equation: "7.27, 7.33".into(), points: r2 },
        Curve { name: "region 3 lower".into(), equation: "7.32".into(), points: r3 },
        Curve { name: "alpha = atan(a/c)".into(), equation: "7.19".into(), points: vec![[ap, -1e3], [ap, 1e3]] },
    ]
}

/// Signed distance along world `X` from the contact point to the 3DFPE, `None` if no step.
fn fpe_offset(p: &EulerParams, s: &EulerState) -> Option<f64> {
    let (body, ground, contact) = to_body_state(p, s);
    let r = fpe_3d(&body, &ground, p.gravity, &FpeOptions::default()).ok()?;
    r.fpe.map(|f| (f - contact).x)
}

/// 3DFPE line: for each `α`, the `α̇` in `range` at which the 3DFPE of the pendulum's state
/// lies on its current contact point (found by scanning `samples` values and bisection).
pub fn fpe_line(p: &EulerParams, theta_dot: f64, beta_dot: f64, alphas: &[f64], range: (f64, f64), samples: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let n = samples.max(2);
    for &a in alphas {
        let st = |ad: f64| EulerState { alpha: a, alpha_dot: ad, theta_dot, beta_dot, ..EulerState::default() };
        let g = |ad: f64| fpe_offset(p, &st(ad));
        let mut prev: Option<(f64, f64)> = None;
        for k in 0..=n {
            let ad = range.0 + (range.1 - range.0) * k as f64 / n as f64;
            let cur = g(ad).map(|v| (ad, v));
            if let (Some((x0, g0)), Some((x1, g1))) = (prev, cur)
                && (g0 == 0.0 || (g0 < 0.0) != (g1 < 0.0))
            {
                let (mut lo, mut hi, mut glo) = (x0, x1, g0);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    match g(mid) {
                        Some(gm) if (gm < 0.0) == (glo < 0.0) => {
                            lo = mid;
                            glo = gm;
                        }
                        Some(_) => hi = mid,
                        None => break,
                    }
                }
                out.push([a, 0.5 * (lo + hi)]);
            }
            prev = cur;
        }
    }
    out
}

/// Classifies every cell of `spec` and computes the curves.
pub fn phase_portrait(spec: &PortraitSpec) -> Result<PhaseGrid> {
    spec.validate()?;
    let (a0, a1) = spec.alpha_range;
    let (d0, d1) = spec.alpha_dot_range;
    let na = spec.n_alpha;
    let nd = spec.n_alpha_dot;
    let alpha: Vec<f64> = (0..na).map(|i| a0 + (a1 - a0) * (i as f64 + 0.5) / na as f64).collect();
    let alpha_dot: Vec<f64> = (0..nd).map(|j| d0 + (d1 - d0) * (j as f64 + 0.5) / nd as f64).collect();
    let total = na * nd;
    let threads = spec.threads.clamp(1, total.max(1));
    let chunk = total.div_ceil(threads);
    let run = |range: std::ops::Range<usize>| -> Result<Vec<Cell>> {
        range
            .map(|idx| {
                let (i, j) = (idx % na, idx / na);
                classify_cell(&spec.params, alpha[i], alpha_dot[j], spec.theta_dot, spec.beta_dot, &spec.sim)
            })
            .collect()
    };
    let cells: Vec<Cell> = if threads == 1 {
        run(0..total)?
    } else {
        let parts: Vec<Result<Vec<Cell>>> = std::thread::scope(|sc| {
            let handles: Vec<_> = (0..threads)
                .map(|t| {
                    let r = (t * chunk).min(total)..((t + 1) * chunk).min(total);
                    let run = &run;
                    sc.spawn(move || run(r))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|_| Err(BalanceError::Invalid("portrait worker panicked".into()))))
                .collect()
        });
        let mut v = Vec::with_capacity(total);
        for p in parts {
            v.extend(p?);
        }
        v
    };
    let fine: Vec<f64> = (0..=400).map(|k| a0 + (a1 - a0) * k as f64 / 400.0).collect();
    let curves = region_curves(&spec.params, spec.theta_dot, spec.beta_dot, &fine);
    let line_alphas: Vec<f64> = (0..=120).map(|k| a0 + (a1 - a0) * k as f64 / 120.0).collect();
    let fpe_line = fpe_line(&spec.params, spec.theta_dot, spec.beta_dot, &line_alphas, (d0, d1), 200);
    Ok(PhaseGrid { spec: *spec, alpha, alpha_dot, cells, curves, fpe_line })
}

/// Colour of a cell class, the one legend of the PNG and the Rerun points.
pub fn class_rgb(c: CellClass) -> [u8; 3] {
    match c {
        CellClass::Stable => [255, 255, 255],
        CellClass::NotFallen => [200, 200, 200],
        CellClass::Fallen => [90, 90, 90],
        CellClass::LiftOff => [220, 30, 30],
        CellClass::Undecided => [240, 220, 40],
    }
}

/// Options of `gaitlab euler-pendulum --portrait`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerPortraitOptions {
    /// Base spec; `theta_dot` is overridden per panel.
    pub spec: PortraitSpec,
    /// One panel per value (Fig. 7.5: `[0.0, 5.0]`).
    pub theta_dots: Vec<f64>,
    /// Pixel size of each panel.
    pub panel_px: (u32, u32),
}

impl Default for EulerPortraitOptions {
    fn default() -> Self {
        EulerPortraitOptions { spec: PortraitSpec::fig_7_5(0.0), theta_dots: vec![0.0, 5.0], panel_px: (500, 500) }
    }
}

/// Per-panel summary.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PanelSummary {
    /// `θ̇` of the panel.
    pub theta_dot: f64,
    /// Cells per class.
    pub stable: usize,
    /// Cells per class.
    pub not_fallen: usize,
    /// Cells per class.
    pub fallen: usize,
    /// Cells per class.
    pub lift_off: usize,
    /// Cells per class.
    pub undecided: usize,
    /// Points on the 3DFPE line.
    pub fpe_line_points: usize,
}

/// Result of [`euler_portrait`]: a serialisable summary; the grids themselves (for a Rerun
/// logger) are in `grids`, skipped by serde.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EulerPortrait {
    /// The PNG written.
    pub png: String,
    /// Pendulum parameters.
    pub params: EulerParams,
    /// Grid size `[n_alpha, n_alpha_dot]`.
    pub grid: [usize; 2],
    /// `α` range \[rad\].
    pub alpha_range: (f64, f64),
    /// `α̇` range \[rad/s\].
    pub alpha_dot_range: (f64, f64),
    /// `atan(a/c)` \[rad\].
    pub alpha_peak: f64,
    /// One entry per panel.
    pub panels: Vec<PanelSummary>,
    /// Colour legend of the PNG.
    pub legend: Vec<(String, String)>,
    /// The classified grids.
    #[serde(skip)]
    pub grids: Vec<PhaseGrid>,
}

/// Fig. 7.5: classify a portrait per `θ̇`, draw them into `png`, return the summary + grids.
pub fn euler_portrait(png: &Path, opts: &EulerPortraitOptions) -> Result<EulerPortrait> {
    let mut portrait = classify_portraits(opts)?;
    draw_png(&portrait.grids, png, opts.panel_px)?;
    portrait.png = png.display().to_string();
    Ok(portrait)
}

/// [`euler_portrait`] without the picture (`png` left empty).
pub fn classify_portraits(opts: &EulerPortraitOptions) -> Result<EulerPortrait> {
    if opts.theta_dots.is_empty() {
        return Err(BalanceError::Empty { name: "theta_dots".into() });
    }
    let mut grids = Vec::new();
    for &td in &opts.theta_dots {
        grids.push(phase_portrait(&PortraitSpec { theta_dot: td, ..opts.spec })?);
    }
    let panels = grids
        .iter()
        .map(|g| PanelSummary {
            theta_dot: g.spec.theta_dot,
            stable: g.count(CellClass::Stable),
            not_fallen: g.count(CellClass::NotFallen),
            fallen: g.count(CellClass::Fallen),
            lift_off: g.count(CellClass::LiftOff),
            undecided: g.count(CellClass::Undecided),
            fpe_line_points: g.fpe_line.len(),
        })
        .collect();
    let legend = [
        ("white", "stable (energy below the peak inside the foot)"),
        ("light grey", "not fallen at t_max"),
        ("dark grey", "fallen"),
        ("red", "lift-off (7.41 violated)"),
        ("yellow", "undecided"),
        ("blue", "region 1 boundary (7.21)"),
        ("green", "region 2 / region 3 upper bound (7.27, 7.33)"),
        ("magenta", "region 3 lower bound (7.32)"),
        ("orange", "alpha = atan(a/c)"),
        ("black dots", "3DFPE line"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    Ok(EulerPortrait {
        png: String::new(),
        params: opts.spec.params,
        grid: [opts.spec.n_alpha, opts.spec.n_alpha_dot],
        alpha_range: opts.spec.alpha_range,
        alpha_dot_range: opts.spec.alpha_dot_range,
        alpha_peak: opts.spec.params.alpha_peak(),
        panels,
        legend,
        grids,
    })
}
