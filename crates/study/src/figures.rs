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
    /// Joined by lines.
    pub line: bool,
    /// A marker at each point (where the points are samples).
    pub markers: bool,
    /// Text beside each point (empty: none).
    pub labels: Vec<String>,
}

impl Series {
    /// Markers.
    pub fn dots(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            line: false,
            markers: true,
            labels: Vec::new(),
        }
    }
    /// A line.
    pub fn line(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            line: true,
            markers: false,
            labels: Vec::new(),
        }
    }
    /// Samples joined by a line: markers where the data are, the line between.
    pub fn samples(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            markers: true,
            ..Self::line(name, points)
        }
    }
    /// The same series with a text beside each point.
    #[must_use]
    pub fn labelled(mut self, labels: Vec<String>) -> Self {
        self.labels = labels;
        self
    }
}

pub(super) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws each series (a line, markers, labels; colours from `first_colour` on) and the
/// legend, in the corner of `view` with the fewest points.
pub(super) fn draw_series<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    series: &[Series],
    first_colour: usize,
    view: (f64, f64, f64, f64),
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
        let (line, markers) = (s.line, s.markers);
        let anno = if line {
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(|e| err(&e))?
        } else {
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(|e| err(&e))?
        };
        // Line and marker both in every entry; the one a series lacks is drawn invisible.
        let line_style = if line {
            c.stroke_width(2)
        } else {
            c.mix(0.0).stroke_width(0)
        };
        let dot_style = if markers {
            c.filled()
        } else {
            c.mix(0.0).filled()
        };
        anno.label(s.name.clone()).legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (16, 0)], line_style)
                + Circle::new((8, 0), 3, dot_style)
        });
        if markers {
            let r = if line { 3 } else { 2 };
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, r, c.filled())))
                .map_err(|e| err(&e))?;
        }
        let font = ("sans-serif", 14).into_font().color(&c);
        chart
            .draw_series(
                pts.iter().zip(&s.labels).map(|(p, l)| {
                    EmptyElement::at(*p) + Text::new(l.clone(), (6, -16), font.clone())
                }),
            )
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .position(emptiest_corner(series, view))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

/// The legend's corner: the one whose quarter-width, third-height box holds fewest points.
fn emptiest_corner(
    series: &[Series],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> SeriesLabelPosition {
    let (wx, wy) = ((x1 - x0) * 0.35, (y1 - y0) * 0.3);
    let corners = [
        (SeriesLabelPosition::UpperRight, x1 - wx, x1, y1 - wy, y1),
        (SeriesLabelPosition::UpperLeft, x0, x0 + wx, y1 - wy, y1),
        (SeriesLabelPosition::LowerRight, x1 - wx, x1, y0, y0 + wy),
        (SeriesLabelPosition::LowerLeft, x0, x0 + wx, y0, y0 + wy),
    ];
    let count = |(a, b, c, d): (f64, f64, f64, f64)| {
        series
            .iter()
            .flat_map(|s| {
                // A line covers the space between its points too: sample along it.
                let dense: Vec<(f64, f64)> = if s.line {
                    s.points
                        .windows(2)
                        .flat_map(|w| {
                            (0..8).map(move |k| {
                                let f = f64::from(k) / 8.0;
                                (
                                    w[0].0 + f * (w[1].0 - w[0].0),
                                    w[0].1 + f * (w[1].1 - w[0].1),
                                )
                            })
                        })
                        .collect()
                } else {
                    s.points.clone()
                };
                dense.into_iter()
            })
            .filter(|(x, y)| *x >= a && *x <= b && *y >= c && *y <= d)
            .count()
    };
    corners
        .iter()
        .min_by_key(|(_, a, b, c, d)| count((*a, *b, *c, *d)))
        .map_or(SeriesLabelPosition::UpperRight, |c| c.0.clone())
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
pub(super) fn axes<'a, 'b: 'a>(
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
    let svg = chart_svg(title, x_label, y_label, series)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(path, svg).map_err(|e| format!("{}: {e}", path.display()))
}

/// The SVG text of [`chart`], for a caller that writes it where it wants.
pub fn chart_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 520)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let (x0, x1, y0, y1) = bounds(series);
        let mut chart = axes(&root, title, (x_label, y_label), (x0, x1, y0, y1), &err)?;
        draw_series(&mut chart, series, 0, (x0, x1, y0, y1), &err)?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}
