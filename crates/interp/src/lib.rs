//! Breakpoint search and linear interpolation: the one implementation that every table of
//! the workspace uses (component curves and maps, the OOL, a machine at one speed, costs
//! between SOC nodes, resampled drive-cycle traces).
//!
//! Breakpoints are sorted ascending; a cell `i` spans `[xs[i], xs[i+1]]`.
//!
//! Also [`Shown`], how every crate echoes a number in a message (the one formatting rule
//! that the crates below `api` share, which is why it sits at the bottom with this).
//!
//! ```
//! let xs = [0.0, 1.0, 3.0];
//! let ys = [10.0, 20.0, 0.0];
//! assert_eq!(interp::cell(&xs, 2.0), Some(1));
//! let (i, f) = interp::cell_clamped(&xs, 2.0);
//! assert_eq!(interp::lerp(ys[i], ys[i + 1], f), 10.0);
//! assert_eq!(interp::cell_clamped(&xs, -1.0), (0, 0.0));
//! ```

mod shown;

pub use shown::Shown;

/// Index `i` of the cell `[xs[i], xs[i+1]]` holding `x`, or `None` outside `[xs[0], xs[n-1]]`
/// (and for NaN).
#[inline]
pub fn cell(xs: &[f64], x: f64) -> Option<usize> {
    let n = xs.len();
    if n < 2 || !(x >= xs[0] && x <= xs[n - 1]) {
        return None;
    }
    // The cell is the last breakpoint at or below x (the last cell for x at the top). Most
    // tables are evenly spaced: guess from the spacing and check the guess, which is the
    // answer exactly when it holds; else search.
    let guess = ((x - xs[0]) / (xs[n - 1] - xs[0]) * (n - 1) as f64) as usize;
    let g = guess.min(n - 2);
    if xs[g] <= x && (g == n - 2 || x < xs[g + 1]) {
        return Some(g);
    }
    // partition_point gives the first breakpoint above x; the cell starts one before it.
    let i = xs.partition_point(|b| *b <= x);
    Some(i.saturating_sub(1).min(n - 2))
}

/// The cell and the position in it, clamped into the table (`f` in `[0, 1]`): a curve that
/// extends flat beyond its ends. Needs two breakpoints or more.
#[inline]
pub fn cell_clamped(xs: &[f64], x: f64) -> (usize, f64) {
    let n = xs.len();
    if x <= xs[0] {
        return (0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 2, 1.0);
    }
    let i = xs.partition_point(|b| *b <= x).saturating_sub(1).min(n - 2);
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

/// The cell nearest `x` and the position in it, not clamped (beyond the ends the first or
/// last cell extends linearly; a zero-width cell gives 0). Needs two breakpoints or more.
#[inline]
pub fn segment(xs: &[f64], x: f64) -> (usize, f64) {
    let i = xs.partition_point(|t| *t <= x).clamp(1, xs.len() - 1) - 1;
    let (x0, x1) = (xs[i], xs[i + 1]);
    (i, if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 })
}

/// `a` and `b` blended at `f` (0: `a`, 1: `b`).
#[inline]
pub fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search `cell` replaced: the last breakpoint at or below `x`, capped at the last
    /// cell.
    fn cell_by_search(xs: &[f64], x: f64) -> Option<usize> {
        let n = xs.len();
        if n < 2 || !(x >= xs[0] && x <= xs[n - 1]) {
            return None;
        }
        Some(xs.partition_point(|b| *b <= x).saturating_sub(1).min(n - 2))
    }

    /// The next double above (`dir` 1) or below (-1) a finite `x`.
    fn ulp_step(x: f64, dir: f64) -> f64 {
        if x == 0.0 {
            return dir * f64::from_bits(1);
        }
        let away = (x > 0.0) == (dir > 0.0);
        let bits = x.to_bits();
        f64::from_bits(if away { bits + 1 } else { bits - 1 })
    }

    #[test]
    fn the_guessed_cell_is_the_searched_one() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 2..40 {
            // Evenly spaced as the generated maps are (with the rounding of `lo + step * i`),
            // and uneven.
            let even: Vec<f64> = (0..n)
                .map(|i| -3.7 + 91.3 * i as f64 / (n - 1) as f64)
                .collect();
            let mut uneven = vec![next() * 10.0 - 5.0];
            for _ in 1..n {
                let last = uneven[uneven.len() - 1];
                uneven.push(last + next().powi(3) * 20.0 + 1e-9);
            }
            for xs in [even, uneven] {
                let (lo, hi) = (xs[0], xs[n - 1]);
                let mut probes: Vec<f64> = xs.clone();
                probes.extend(xs.iter().map(|x| ulp_step(*x, 1.0)));
                probes.extend(xs.iter().map(|x| ulp_step(*x, -1.0)));
                probes.extend((0..200).map(|_| lo - 1.0 + (hi - lo + 2.0) * next()));
                probes.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
                for x in probes {
                    assert_eq!(cell(&xs, x), cell_by_search(&xs, x), "n {n}, x {x}");
                }
            }
        }
    }

    #[test]
    fn cells_cover_the_table_and_nothing_outside() {
        let xs = [0.0, 1.0, 2.0, 4.0];
        assert_eq!(cell(&xs, 0.0), Some(0));
        assert_eq!(cell(&xs, 1.0), Some(1));
        assert_eq!(cell(&xs, 4.0), Some(2));
        assert_eq!(cell(&xs, 4.000001), None);
        assert_eq!(cell(&xs, f64::NAN), None);
        assert_eq!(cell(&[1.0], 1.0), None);
        assert_eq!(cell_clamped(&xs, 3.0), (2, 0.5));
        assert_eq!(cell_clamped(&xs, 9.0), (2, 1.0));
        assert_eq!(segment(&xs, 5.0), (2, 1.5));
        assert_eq!(segment(&xs, -1.0), (0, -1.0));
        assert_eq!(segment(&[1.0, 1.0], 3.0), (0, 0.0));
        approx::assert_relative_eq!(lerp(2.0, 4.0, 0.25), 2.5);
    }
}
