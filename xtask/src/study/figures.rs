//! SVG figures for the report (plotters' SVG backend: no system libraries, no fonts to load).

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// One named series of points.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Joined by lines (else markers).
    pub line: bool,
}

impl Series {
    /// Markers.
    pub fn dots(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            line: false,
        }
    }
    /// A line.
    pub fn line(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            line: true,
        }
    }
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws each series (a line or markers, colours from `first_colour` on) and the legend.
fn draw_series<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    series: &[Series],
    first_colour: usize,
    err: &dyn Fn(&dyn std::fmt::Display) -> String,
) -> Result<(), String> {
    for (i, s) in series.iter().enumerate() {
        let c = COLORS[(i + first_colour) % COLORS.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        if s.line {
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
        } else {
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 2, c.filled())))
                .map_err(|e| err(&e))?
                .label(s.name.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 3, c.filled()));
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 23, 23),
];

fn bounds(series: &[Series]) -> (f64, f64, f64, f64) {
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |a: f64, b: f64| if b > a { (b - a) * 0.05 } else { 1.0 };
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    (x0 - px, x1 + px, y0 - py, y1 + py)
}

/// Caption, axes with labels and mesh over the given ranges.
fn axes<'a, 'b: 'a>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    (x_label, y_label): (&str, &str),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    err: &dyn Fn(&dyn std::fmt::Display) -> String,
) -> Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| err(&e))?;
    Ok(chart)
}

/// A scatter/line chart of several series.
pub fn chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let root = SVGBackend::new(path, (800, 520)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (x0, x1, y0, y1) = bounds(series);
    let mut chart = axes(&root, title, (x_label, y_label), (x0, x1, y0, y1), &err)?;
    draw_series(&mut chart, series, 0, &err)?;
    root.present().map_err(|e| err(&e))
}

/// A colour map `z(x, y)` (e.g. BSFC or efficiency) with series drawn over it.
pub fn map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    grid: &MapGrid,
    over: &[Series],
) -> Result<(), String> {
    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (x0, x1) = (grid.xs[0], grid.xs[grid.xs.len() - 1]);
    let (y0, y1) = (grid.ys[0], grid.ys[grid.ys.len() - 1]);
    let mut chart = axes(&root, title, (x_label, y_label), (x0, x1, y0, y1), &err)?;
    let (zlo, zhi) = (grid.z_range.0, grid.z_range.1);
    let mut cells = Vec::new();
    for i in 0..grid.xs.len() - 1 {
        for j in 0..grid.ys.len() - 1 {
            let Some(z) = grid.z[i][j] else { continue };
            let f = ((z - zlo) / (zhi - zlo)).clamp(0.0, 1.0);
            // Light (good) to dark (poor), whichever way the caller oriented the range.
            let shade = (255.0 - 150.0 * f) as u8;
            let colour = RGBColor(shade, shade, 255);
            cells.push(Rectangle::new(
                [(grid.xs[i], grid.ys[j]), (grid.xs[i + 1], grid.ys[j + 1])],
                colour.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(|e| err(&e))?;
    draw_series(&mut chart, over, 1, &err)?;
    root.present().map_err(|e| err(&e))
}

/// A sampled map for [`map`]: `z[i][j]` at `(xs[i], ys[j])`, `None` outside the feasible region;
/// `z_range` maps light to dark.
pub struct MapGrid {
    /// Column edges.
    pub xs: Vec<f64>,
    /// Row edges.
    pub ys: Vec<f64>,
    /// Values.
    pub z: Vec<Vec<Option<f64>>>,
    /// Light..dark.
    pub z_range: (f64, f64),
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
        Self { xs, ys, z, z_range }
    }
}
