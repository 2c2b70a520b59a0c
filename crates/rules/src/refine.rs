//! Derivative-free refinement of a region table: compass (coordinate pattern) search on the
//! bounds and laws, minimising SOC-corrected fuel on the training cycle.
//!
//! Fuel is piecewise constant in the bounds (a bound moves fuel only when it crosses a
//! step's axis value), so gradients are useless; compass search (Kolda, Lewis, Torczon,
//! *SIAM Review* 45 (2003) 385–482) polls ± one step along each parameter, takes the first
//! improvement, and halves the steps when none improves. It is deterministic.

use crate::error::RulesError;
use crate::regions::Region;

/// Search settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Compass {
    /// Objective evaluations allowed.
    pub max_evaluations: usize,
    /// Halvings of the initial steps before stopping.
    pub halvings: u32,
}

/// The parameter vector of a region table: the finite bounds, then (slope, intercept) of each
/// region with a law.
pub(crate) fn params(regions: &[Region]) -> Vec<f64> {
    let mut v: Vec<f64> = regions.iter().filter_map(|r| r.below).collect();
    for r in regions.iter().filter(|r| r.mode.has_law()) {
        v.push(r.slope);
        v.push(r.intercept);
    }
    v
}

/// The table `regions` with parameters `p` (as laid out by [`params`]); `None` when the
/// bounds are out of order or below zero.
pub(crate) fn with_params(regions: &[Region], p: &[f64]) -> Option<Vec<Region>> {
    let mut out = regions.to_vec();
    let mut i = 0;
    let mut last: Option<f64> = None;
    for r in out.iter_mut() {
        if r.below.is_some() {
            let b = *p.get(i)?;
            if !b.is_finite() || b < 0.0 || last.is_some_and(|l| b <= l) {
                return None;
            }
            last = Some(b);
            r.below = Some(b);
            i += 1;
        }
    }
    for r in out.iter_mut().filter(|r| r.mode.has_law()) {
        r.slope = *p.get(i)?;
        r.intercept = *p.get(i + 1)?;
        i += 2;
    }
    Some(out)
}

/// Initial poll steps: `bound_step` for bounds, 0.1 for slopes, `intercept_step` for
/// intercepts.
pub(crate) fn steps(regions: &[Region], bound_step: f64, intercept_step: f64) -> Vec<f64> {
    let n_b = regions.iter().filter(|r| r.below.is_some()).count();
    let n_l = regions.iter().filter(|r| r.mode.has_law()).count();
    let mut s = vec![bound_step; n_b];
    for _ in 0..n_l {
        s.push(0.1);
        s.push(intercept_step);
    }
    s
}

/// Minimises `f` from `x0`; returns the best point, its value and the evaluations used.
pub(crate) fn compass<F>(
    x0: Vec<f64>,
    steps0: &[f64],
    opts: Compass,
    mut f: F,
) -> Result<(Vec<f64>, f64, usize), RulesError>
where
    F: FnMut(&[f64]) -> Result<f64, RulesError>,
{
    let mut x = x0;
    let mut fx = f(&x)?;
    let mut evals = 1;
    let mut step = steps0.to_vec();
    let mut halvings = 0;
    'outer: while halvings <= opts.halvings {
        let mut improved = false;
        for i in 0..x.len() {
            for sign in [1.0, -1.0] {
                if evals >= opts.max_evaluations {
                    break 'outer;
                }
                let mut y = x.clone();
                y[i] += sign * step[i];
                let fy = f(&y)?;
                evals += 1;
                // A strict decrease beyond rounding, so the search cannot cycle.
                if fy < fx - 1e-9 {
                    x = y;
                    fx = fy;
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            step.iter_mut().for_each(|s| *s *= 0.5);
            halvings += 1;
        }
    }
    Ok((x, fx, evals))
}
