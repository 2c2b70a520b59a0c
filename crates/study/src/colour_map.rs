//! Colour maps for the report (BSFC, motor efficiency): shaded cells, labelled iso-lines, a
//! colour bar, and series drawn over them.

use super::figures::{axes, draw_series, Chart, Series};
use plotters::prelude::*;
use std::path::Path;

/// The shade of `z` on the grid's scale: light (good) to dark (poor).
fn shade(grid: &MapGrid, z: f64) -> RGBColor {
    let (zlo, zhi) = grid.z_range;
    let f = ((z - zlo) / (zhi - zlo)).clamp(0.0, 1.0);
    let v = (255.0 - 150.0 * f) as u8;
    RGBColor(v, v, 255)
}

/// A colour map `z(x, y)` (e.g. BSFC or efficiency) with labelled iso-lines, a colour bar,
/// and series drawn over it.
pub fn map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    grid: &MapGrid,
    over: &[Series],
) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (left, bar) = root.split_horizontally(790);
    let (x0, x1) = (grid.xs[0], grid.xs[grid.xs.len() - 1]);
    let (y0, y1) = (grid.ys[0], grid.ys[grid.ys.len() - 1]);
    let mut chart = axes(&left, title, (x_label, y_label), (x0, x1, y0, y1), &err)?;
    let mut cells = Vec::new();
    for i in 0..grid.xs.len() - 1 {
        for j in 0..grid.ys.len() - 1 {
            let Some(z) = grid.z[i][j] else { continue };
            cells.push(Rectangle::new(
                [(grid.xs[i], grid.ys[j]), (grid.xs[i + 1], grid.ys[j + 1])],
                shade(grid, z).filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(|e| err(&e))?;
    iso_lines(&mut chart, grid, &err)?;
    draw_series(&mut chart, over, 1, (x0, x1, y0, y1), &err)?;
    colour_bar(&bar, grid, &err)?;
    root.present().map_err(|e| err(&e))
}

/// The grid's iso-lines, each labelled once with its value.
fn iso_lines<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    grid: &MapGrid,
    err: &dyn Fn(&dyn std::fmt::Display) -> String,
) -> Result<(), String> {
    // Values sit at cell centres.
    let mid = |e: &[f64]| -> Vec<f64> { e.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect() };
    let (cx, cy) = (mid(&grid.xs), mid(&grid.ys));
    let (x0, x1) = (cx[0], cx[cx.len() - 1]);
    let ink = RGBColor(40, 40, 70);
    let font = ("sans-serif", 13).into_font().color(&ink);
    for (k, level) in grid.levels.iter().enumerate() {
        let segs = super::contour::segments(&cx, &cy, &grid.z, *level);
        chart
            .draw_series(
                segs.iter()
                    .map(|(a, b)| PathElement::new(vec![*a, *b], ink.mix(0.7).stroke_width(1))),
            )
            .map_err(|e| err(&e))?;
        // A label on each branch that crosses a vertical line, staggered across the width
        // from level to level so neighbours do not overlap.
        let target = x0 + (x1 - x0) * (0.3 + 0.15 * (k % 4) as f64);
        let (dx, dy) = ((x1 - x0) * 0.03, (cy[cy.len() - 1] - cy[0]) * 0.1);
        let mut near: Vec<(f64, f64)> = segs
            .iter()
            .map(|(a, b)| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1)))
            .filter(|p| (p.0 - target).abs() <= dx)
            .collect();
        near.sort_by(|p, q| p.1.total_cmp(&q.1));
        let mut at: Vec<(f64, f64)> = Vec::new();
        for p in near {
            if at.last().is_none_or(|q| p.1 - q.1 > dy) {
                at.push(p);
            }
        }
        let text = (grid.format)(*level);
        let w = 7 * text.len() as i32 + 4;
        chart
            .draw_series(at.into_iter().map(|p| {
                EmptyElement::at(p)
                    + Rectangle::new([(-2, -8), (w - 2, 8)], WHITE.mix(0.8).filled())
                    + Text::new(text.clone(), (0, -7), font.clone())
            }))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// The colour scale beside the map, labelled at the iso-line values.
fn colour_bar(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    grid: &MapGrid,
    err: &dyn Fn(&dyn std::fmt::Display) -> String,
) -> Result<(), String> {
    let (lo, hi) = (
        grid.z_range.0.min(grid.z_range.1),
        grid.z_range.0.max(grid.z_range.1),
    );
    let mut bar = ChartBuilder::on(area)
        .margin_top(44)
        .margin_bottom(52)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(44)
        .caption(&grid.z_label, ("sans-serif", 13))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?
        .set_secondary_coord(0.0..1.0, lo..hi);
    let n = 60;
    bar.draw_series((0..n).map(|k| {
        let (a, b) = (
            lo + (hi - lo) * f64::from(k) / f64::from(n),
            lo + (hi - lo) * f64::from(k + 1) / f64::from(n),
        );
        Rectangle::new([(0.0, a), (1.0, b)], shade(grid, 0.5 * (a + b)).filled())
    }))
    .map_err(|e| err(&e))?;
    let levels = grid.levels.clone();
    let format = grid.format;
    bar.configure_secondary_axes()
        .y_labels(12)
        .label_style(("sans-serif", 12))
        .y_label_formatter(&|v| format(*v))
        .draw()
        .map_err(|e| err(&e))?;
    bar.draw_series(
        levels
            .iter()
            .map(|l| PathElement::new(vec![(0.0, *l), (1.0, *l)], BLACK.stroke_width(1))),
    )
    .map_err(|e| err(&e))?;
    Ok(())
}

/// A sampled map for [`map`]: `z[i][j]` at the centre of cell `(i, j)`, `None` outside the
/// feasible region; `z_range` maps light to dark; iso-lines at `levels`.
pub struct MapGrid {
    /// Column edges.
    pub xs: Vec<f64>,
    /// Row edges.
    pub ys: Vec<f64>,
    /// Values.
    pub z: Vec<Vec<Option<f64>>>,
    /// Light..dark.
    pub z_range: (f64, f64),
    /// Iso-line values.
    pub levels: Vec<f64>,
    /// What `z` is, with its unit (the colour bar's caption).
    pub z_label: String,
    /// How a value is written on the iso-lines and the bar.
    pub format: fn(f64) -> String,
}

impl MapGrid {
    /// `n × n` cells over the ranges, each valued at its centre by `f` (`None`: infeasible).
    pub fn sample(
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
        n: u32,
        z_range: (f64, f64),
        f: impl Fn(f64, f64) -> Option<f64>,
    ) -> Self {
        let edges = |a: f64, b: f64| -> Vec<f64> {
            (0..=n)
                .map(|i| a + (b - a) * f64::from(i) / f64::from(n))
                .collect()
        };
        let (xs, ys) = (edges(x0, x1), edges(y0, y1));
        let z = (0..xs.len() - 1)
            .map(|i| {
                (0..ys.len() - 1)
                    .map(|j| f((xs[i] + xs[i + 1]) / 2.0, (ys[j] + ys[j + 1]) / 2.0))
                    .collect()
            })
            .collect();
        Self {
            xs,
            ys,
            z,
            z_range,
            levels: Vec::new(),
            z_label: String::new(),
            format: |v| format!("{v}"),
        }
    }

    /// The same grid with iso-lines at `levels`, a caption for the colour bar, and a format.
    #[must_use]
    pub fn with_levels(mut self, levels: &[f64], z_label: &str, format: fn(f64) -> String) -> Self {
        self.levels = levels.to_vec();
        self.z_label = z_label.to_owned();
        self.format = format;
        self
    }
}
