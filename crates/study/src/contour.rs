//! Iso-lines of a sampled map (marching squares), for the labelled contours of the BSFC and
//! motor-efficiency figures.

/// A straight piece of an iso-line, from one cell edge to another.
pub type Segment = ((f64, f64), (f64, f64));

/// The pieces of the iso-line `z = level` through values `z[i][j]` at `(xs[i], ys[j])`; a
/// square with a missing corner (infeasible) draws nothing.
pub fn segments(xs: &[f64], ys: &[f64], z: &[Vec<Option<f64>>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for i in 0..xs.len().saturating_sub(1) {
        for j in 0..ys.len().saturating_sub(1) {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Option<Vec<f64>> = corners.iter().map(|&(a, b)| z[a][b]).collect();
            let Some(v) = v else { continue };
            // Where the level crosses each edge (corner k to k+1), if it does.
            let cross = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (k, (k + 1) % 4);
                if (v[a] < level) == (v[b] < level) {
                    return None;
                }
                let f = (level - v[a]) / (v[b] - v[a]);
                let (pa, pb) = (corners[a], corners[b]);
                let x = xs[pa.0] + f * (xs[pb.0] - xs[pa.0]);
                let y = ys[pa.1] + f * (ys[pb.1] - ys[pa.1]);
                Some((x, y))
            };
            let pts: Vec<(f64, f64)> = (0..4).filter_map(cross).collect();
            match pts.len() {
                2 => out.push((pts[0], pts[1])),
                // A saddle: pair the crossings by the centre's side, so lines do not cross.
                4 => {
                    let centre = v.iter().sum::<f64>() / 4.0;
                    if (centre < level) == (v[0] < level) {
                        out.push((pts[0], pts[3]));
                        out.push((pts[1], pts[2]));
                    } else {
                        out.push((pts[0], pts[1]));
                        out.push((pts[2], pts[3]));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the plane z = x + y every piece of the level-1 line satisfies x + y = 1.
    #[test]
    fn a_plane_gives_its_straight_iso_line() {
        let xs: Vec<f64> = (0..=10).map(|i| f64::from(i) / 10.0).collect();
        let z: Vec<Vec<Option<f64>>> = xs
            .iter()
            .map(|x| xs.iter().map(|y| Some(x + y)).collect())
            .collect();
        let segs = segments(&xs, &xs, &z, 1.0);
        assert!(segs.len() >= 10, "{}", segs.len());
        for ((x0, y0), (x1, y1)) in segs {
            approx::assert_relative_eq!(x0 + y0, 1.0, epsilon = 1e-12);
            approx::assert_relative_eq!(x1 + y1, 1.0, epsilon = 1e-12);
        }
        // A missing corner removes the pieces of its squares only.
        let mut holed = z.clone();
        holed[5][5] = None;
        assert!(segments(&xs, &xs, &holed, 1.0).len() < segments(&xs, &xs, &z, 1.0).len());
        assert!(segments(&xs, &xs, &z, 5.0).is_empty());
    }
}
