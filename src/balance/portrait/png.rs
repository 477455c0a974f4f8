//! The portrait as a PNG: a title, one panel per grid with ticks, tick labels and axis
//! labels, and a legend under the panels; text in the stroke font of [`super::font`].

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::font;
use super::{CellClass, PhaseGrid, class_rgb};
use crate::balance::{BalanceError, Result};

const TITLE_PX: u32 = 34;
const PANEL_TOP_PX: u32 = 26;
const LEFT_PX: u32 = 70;
const RIGHT_PX: u32 = 16;
const BOTTOM_PX: u32 = 52;
const LEGEND_ROW_PX: u32 = 20;
const TEXT_PX: f64 = 13.0;

/// Colours of the curves, in the order of [`super::region_curves`].
const CURVE_COLOURS: [RGBColor; 4] = [RGBColor(20, 60, 230), RGBColor(20, 160, 40), RGBColor(200, 0, 200), RGBColor(255, 140, 0)];
const GRID: RGBColor = RGBColor(170, 200, 235);
const ZERO_LINE: RGBColor = RGBColor(60, 90, 160);

fn class_colour(c: CellClass) -> RGBColor {
    let [r, g, b] = class_rgb(c);
    RGBColor(r, g, b)
}

/// Where text sits relative to its anchor.
#[derive(Clone, Copy)]
enum Align {
    Left,
    Centre,
    Right,
}

/// Draws `text` with its vertical middle at `y` (or, `upright`, turned a quarter to read
/// upwards with its middle at `x`).
fn text(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    s: &str,
    (x, y): (i32, i32),
    size: f64,
    align: Align,
    upright: bool,
) -> std::result::Result<(), String> {
    let u = size / font::HEIGHT;
    let w = font::width(s) * u;
    let start = match align {
        Align::Left => 0.0,
        Align::Centre => -w / 2.0,
        Align::Right => -w,
    };
    for stroke in font::layout(s) {
        let points: Vec<(i32, i32)> = stroke
            .iter()
            .map(|&(gx, gy)| {
                let along = start + gx * u;
                let up = (gy - font::HEIGHT / 2.0) * u;
                if upright {
                    ((x as f64 - up).round() as i32, (y as f64 - along).round() as i32)
                } else {
                    ((x as f64 + along).round() as i32, (y as f64 - up).round() as i32)
                }
            })
            .collect();
        area.draw(&PathElement::new(points, BLACK.stroke_width(1))).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// A tick step giving at most `max` intervals over `span`.
fn tick_step(span: f64, max: f64) -> f64 {
    let raw = span / max;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag)
}

/// The multiples of `step` within `[lo, hi]`.
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// `v` with as many decimals as `step` needs.
fn label(v: f64, step: f64) -> String {
    let decimals = (0..=4).find(|d| ((step * 10f64.powi(*d)) - (step * 10f64.powi(*d)).round()).abs() < 1e-9).unwrap_or(4) as usize;
    let s = format!("{v:.decimals$}");
    // No "-0.0".
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') { s[1..].to_string() } else { s }
}

/// The legend's entries: a swatch (filled for cells, a line for curves, a dot for the FPE).
enum Swatch {
    Fill(RGBColor),
    Line(RGBColor),
    Dot,
}

fn legend(grids: &[PhaseGrid]) -> Vec<(Swatch, String)> {
    let mut out: Vec<(Swatch, String)> = [
        (CellClass::Stable, "stable (energy)"),
        (CellClass::NotFallen, "not fallen at t max"),
        (CellClass::Fallen, "fallen"),
        (CellClass::LiftOff, "lift-off (7.41)"),
        (CellClass::Undecided, "undecided"),
    ]
    .into_iter()
    .map(|(c, name)| (Swatch::Fill(class_colour(c)), name.to_string()))
    .collect();
    if let Some(g) = grids.first() {
        for (curve, colour) in g.curves.iter().zip(CURVE_COLOURS) {
            let name = curve.name.replace("alpha", "α");
            out.push((Swatch::Line(colour), format!("{name} ({})", curve.equation)));
        }
    }
    out.push((Swatch::Dot, "3DFPE on the contact".into()));
    out
}

/// Writes the grids side by side as a PNG: `panel_px` is each panel's plotting area.
pub fn draw_png(grids: &[PhaseGrid], path: &Path, panel_px: (u32, u32)) -> Result<()> {
    let pstr = path.display().to_string();
    let err = |e: &dyn std::fmt::Display| BalanceError::Plot { path: pstr.clone(), message: e.to_string() };
    if grids.is_empty() {
        return Err(BalanceError::Empty { name: "phase grids".into() });
    }
    if panel_px.0 < 50 || panel_px.1 < 50 {
        return Err(BalanceError::Invalid(format!("panel size must be >= 50x50 px, got {panel_px:?}")));
    }
    let entries = legend(grids);
    let panel_w = LEFT_PX + panel_px.0 + RIGHT_PX;
    let width = panel_w * grids.len() as u32;
    // Legend entries in columns as wide as the longest entry.
    let widest = entries.iter().map(|(_, name)| font::width(name) * (TEXT_PX - 1.0) / font::HEIGHT).fold(0.0, f64::max);
    let columns = ((width as f64 - 12.0) / (widest + 44.0)).floor().max(1.0) as usize;
    let rows = entries.len().div_ceil(columns) as u32;
    let height = TITLE_PX + PANEL_TOP_PX + panel_px.1 + BOTTOM_PX + rows * LEGEND_ROW_PX + 8;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    text(&root, "Euler pendulum phase portraits (Fig. 7.5)", ((width / 2) as i32, (TITLE_PX / 2) as i32), 17.0, Align::Centre, false)
        .map_err(|e| err(&e))?;

    for (k, g) in grids.iter().enumerate() {
        let x0 = k as u32 * panel_w + LEFT_PX;
        let y0 = TITLE_PX + PANEL_TOP_PX;
        let area = root.clone().shrink((x0, y0), panel_px);
        let (a0, a1) = g.spec.alpha_range;
        let (d0, d1) = g.spec.alpha_dot_range;
        let mut chart = ChartBuilder::on(&area).build_cartesian_2d(a0..a1, d0..d1).map_err(|e| err(&e))?;
        let da = (a1 - a0) / g.spec.n_alpha as f64;
        let dd = (d1 - d0) / g.spec.n_alpha_dot as f64;
        chart
            .draw_series(g.cells.iter().map(|c| {
                Rectangle::new(
                    [(c.alpha - 0.5 * da, c.alpha_dot - 0.5 * dd), (c.alpha + 0.5 * da, c.alpha_dot + 0.5 * dd)],
                    class_colour(c.class).filled(),
                )
            }))
            .map_err(|e| err(&e))?;
        let (xs, ys) = (tick_step(a1 - a0, 6.0), tick_step(d1 - d0, 8.0));
        for x in ticks(a0, a1, xs) {
            chart.draw_series(LineSeries::new(vec![(x, d0), (x, d1)], &GRID)).map_err(|e| err(&e))?;
        }
        for y in ticks(d0, d1, ys) {
            let colour = if y.abs() < 1e-12 { ZERO_LINE } else { GRID };
            chart.draw_series(LineSeries::new(vec![(a0, y), (a1, y)], &colour)).map_err(|e| err(&e))?;
        }
        for (curve, colour) in g.curves.iter().zip(CURVE_COLOURS) {
            let pts: Vec<(f64, f64)> = curve.points.iter().map(|p| (p[0], p[1].clamp(d0, d1))).filter(|p| p.0 >= a0 && p.0 <= a1).collect();
            chart.draw_series(LineSeries::new(pts, ShapeStyle::from(&colour).stroke_width(2))).map_err(|e| err(&e))?;
        }
        chart
            .draw_series(g.fpe_line.iter().filter(|p| p[1] >= d0 && p[1] <= d1).map(|p| Circle::new((p[0], p[1]), 2, BLACK.filled())))
            .map_err(|e| err(&e))?;
        chart.draw_series(std::iter::once(Rectangle::new([(a0, d0), (a1, d1)], BLACK.stroke_width(1)))).map_err(|e| err(&e))?;

        // Ticks and their labels, in root pixels.
        let (px, py) = (x0 as i32, y0 as i32);
        let (pw, ph) = (panel_px.0 as i32, panel_px.1 as i32);
        let to_x = |a: f64| px + ((a - a0) / (a1 - a0) * pw as f64).round() as i32;
        let to_y = |d: f64| py + ph - ((d - d0) / (d1 - d0) * ph as f64).round() as i32;
        for x in ticks(a0, a1, xs) {
            let sx = to_x(x);
            root.draw(&PathElement::new(vec![(sx, py + ph), (sx, py + ph + 5)], BLACK)).map_err(|e| err(&e))?;
            text(&root, &label(x, xs), (sx, py + ph + 14), TEXT_PX, Align::Centre, false).map_err(|e| err(&e))?;
        }
        for y in ticks(d0, d1, ys) {
            let sy = to_y(y);
            root.draw(&PathElement::new(vec![(px - 5, sy), (px, sy)], BLACK)).map_err(|e| err(&e))?;
            text(&root, &label(y, ys), (px - 8, sy), TEXT_PX, Align::Right, false).map_err(|e| err(&e))?;
        }
        text(&root, "α (rad)", (px + pw / 2, py + ph + 36), TEXT_PX + 1.0, Align::Centre, false).map_err(|e| err(&e))?;
        text(&root, "dα/dt (rad/s)", (px - 54, py + ph / 2), TEXT_PX + 1.0, Align::Centre, true).map_err(|e| err(&e))?;
        let heading = format!("θ' = {} rad/s, β' = {} rad/s", label(g.spec.theta_dot, 0.1), label(g.spec.beta_dot, 0.1));
        text(&root, &heading, (px + pw / 2, py - PANEL_TOP_PX as i32 / 2), TEXT_PX + 1.0, Align::Centre, false).map_err(|e| err(&e))?;
    }

    // The legend, in rows under the panels.
    let top = (TITLE_PX + PANEL_TOP_PX + panel_px.1 + BOTTOM_PX) as i32;
    let column_w = (width as usize / columns) as i32;
    for (i, (swatch, name)) in entries.iter().enumerate() {
        let x = 12 + (i % columns) as i32 * column_w;
        let y = top + (i / columns) as i32 * LEGEND_ROW_PX as i32 + LEGEND_ROW_PX as i32 / 2;
        match swatch {
            Swatch::Fill(c) => {
                root.draw(&Rectangle::new([(x, y - 6), (x + 18, y + 6)], c.filled())).map_err(|e| err(&e))?;
                root.draw(&Rectangle::new([(x, y - 6), (x + 18, y + 6)], BLACK.stroke_width(1))).map_err(|e| err(&e))?;
            }
            Swatch::Line(c) => root.draw(&PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))).map_err(|e| err(&e))?,
            Swatch::Dot => root.draw(&Circle::new((x + 9, y), 3, BLACK.filled())).map_err(|e| err(&e))?,
        }
        text(&root, name, (x + 26, y), TEXT_PX - 1.0, Align::Left, false).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_few() {
        assert_eq!(tick_step(0.5, 6.0), 0.1);
        assert_eq!(tick_step(2.0, 8.0), 0.25);
        assert_eq!(tick_step(20.0, 8.0), 2.5);
        let t = ticks(-1.5, 0.5, 0.25);
        assert_eq!(t.len(), 9);
        assert!((t[0] + 1.5).abs() < 1e-12 && (t[8] - 0.5).abs() < 1e-12);
        assert_eq!(label(0.1, 0.1), "0.1");
        assert_eq!(label(-1.25, 0.25), "-1.25");
        assert_eq!(label(-0.0, 0.5), "0.0");
        assert_eq!(label(5.0, 1.0), "5");
    }
}
