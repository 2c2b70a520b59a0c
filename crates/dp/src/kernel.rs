//! One DP step, `J_{k+1}[y] = min_j (J_k[y − u_j] + c)` over a range of destination
//! states, for the matrix cost (vectorised) and the state-dependent cost (plain).
//!
//! Only minima are computed here, never argmins: the minimum of a set of floats is
//! exact and independent of evaluation order, so any split of the destination range
//! across threads yields bit-identical values, and the optimal controls are recovered
//! afterwards by exact equality (see `solver`). Tracking the argmin per element would
//! cost three more vector operations per add-and-compare with SSE2 and make the hot
//! loop about 2.5 times slower.

use rayon::prelude::*;

use crate::block::{chunk_min, Plan, BLOCK};
use crate::cost::{CostMatrix, StateCost};
use crate::error::{invalid, DpError};
use crate::grid::Span;
use crate::layer::Layer;

const INF: f64 = f64::INFINITY;

/// One step of either cost form, as the solver driver sees it.
pub(crate) trait Stepper: Sync {
    fn u_steps(&self) -> &[i64];
    /// The controls that may have finite cost at step `k`, ascending.
    fn controls(&self, k: usize, out: &mut Vec<usize>);
    /// `J_{k+1}` on `dst` into `out` from `J_k` = `src`, using the controls `ctl`
    /// (non-empty, ascending, from `controls`). `src` must hold every finite source of
    /// `dst`, and its margins must reach every source cell of `dst`: true in the forward
    /// pass (`dst` within `src`'s span widened by the shifts) and for the backtracking
    /// cones (whose clipped ends lie within the forward window's).
    fn relax(
        &self,
        k: usize,
        ctl: &[usize],
        src: &Layer,
        dst: Span,
        out: &mut Layer,
    ) -> Result<(), DpError>;
    /// Cost of one move, computed exactly as inside `relax`.
    fn edge(&self, k: usize, x: usize, j: usize) -> f64;
}

/// Chunk length for splitting `n` destination states across threads. It depends on
/// the size only, never on the thread count, so that even the choice among several
/// invalid costs to report is the same on any pool.
pub(crate) fn chunk_len(n: usize) -> usize {
    (n.div_ceil(16)).div_ceil(BLOCK).max(1024 / BLOCK) * BLOCK
}

#[derive(Debug)]
pub(crate) struct MatrixStepper<'a> {
    pub u: &'a [i64],
    pub cost: &'a CostMatrix,
}

impl Stepper for MatrixStepper<'_> {
    fn u_steps(&self) -> &[i64] {
        self.u
    }

    fn controls(&self, k: usize, out: &mut Vec<usize>) {
        out.clear();
        out.extend((0..self.u.len()).filter(|&j| self.cost.get(k, j) < INF));
    }

    fn relax(
        &self,
        k: usize,
        ctl: &[usize],
        src: &Layer,
        dst: Span,
        out: &mut Layer,
    ) -> Result<(), DpError> {
        relax_row(self.u, self.cost.row(k), ctl, src, dst, out);
        Ok(())
    }

    fn edge(&self, k: usize, _x: usize, j: usize) -> f64 {
        self.cost.get(k, j)
    }
}

/// The matrix step for one cost row: `J_{k+1}` on `dst` from `src` with the controls `ctl`
/// (non-empty, ascending, finite in `row`), under the conditions of [`Stepper::relax`].
pub(crate) fn relax_row(
    u: &[i64],
    row: &[f64],
    ctl: &[usize],
    src: &Layer,
    dst: Span,
    out: &mut Layer,
) {
    let dmax = u[ctl[ctl.len() - 1]];
    let n_out = dst.len();
    let n_pad = n_out.div_ceil(BLOCK) * BLOCK;
    // Destination i's source under control j is buf[base + i + (dmax − u_j)]; the
    // margins keep all of them in bounds.
    let (buf, off) = src.raw();
    let base = (off as i64 + dst.lo as i64 - src.lo as i64 - dmax) as usize;
    let src = &buf[base..];
    let plan = Plan::new(ctl.iter().map(|&j| ((dmax - u[j]) as usize, row[j])));
    let o = out.reset(dst, n_pad - n_out);
    let cl = chunk_len(n_pad);
    if n_pad <= cl {
        chunk_min(src, o, &plan);
    } else {
        o.par_chunks_mut(cl)
            .enumerate()
            .for_each(|(i, o)| chunk_min(&src[i * cl..], o, &plan));
    }
    out.clear_extra();
}

#[derive(Debug)]
pub(crate) struct StateStepper<'a, C> {
    pub u: &'a [i64],
    pub cost: &'a C,
}

impl<C: StateCost> Stepper for StateStepper<'_, C> {
    fn u_steps(&self) -> &[i64] {
        self.u
    }

    fn controls(&self, _k: usize, out: &mut Vec<usize>) {
        out.clear();
        out.extend(0..self.u.len());
    }

    fn relax(
        &self,
        k: usize,
        ctl: &[usize],
        src: &Layer,
        dst: Span,
        out: &mut Layer,
    ) -> Result<(), DpError> {
        let n_out = dst.len();
        let cl = chunk_len(n_out);
        let (s, vals) = (src.span(), src.vals());
        let run = |ci: usize, o: &mut [f64]| -> Result<(), DpError> {
            o.fill(INF);
            let y0 = (dst.lo + ci * cl) as i64;
            let y1 = y0 + o.len() as i64 - 1;
            for &j in ctl {
                let d = self.u[j];
                let xlo = (s.lo as i64).max(y0 - d);
                let xhi = (s.hi as i64).min(y1 - d);
                for x in xlo..=xhi {
                    let jx = vals[(x - s.lo as i64) as usize];
                    if jx == INF {
                        continue;
                    }
                    let c = self.cost.cost(k, x as usize, j);
                    if c.is_nan() || c < 0.0 {
                        return Err(invalid(format!(
                            "state cost({k}, {x}, {j}) = {c} is NaN or negative"
                        )));
                    }
                    let v = jx + c;
                    let t = &mut o[(x + d - y0) as usize];
                    if v < *t {
                        *t = v;
                    }
                }
            }
            Ok(())
        };
        let o = out.reset(dst, 0);
        if n_out <= cl {
            run(0, o)?;
        } else {
            let results: Vec<Result<(), DpError>> = o
                .par_chunks_mut(cl)
                .enumerate()
                .map(|(i, o)| run(i, o))
                .collect();
            results.into_iter().collect::<Result<(), DpError>>()?;
        }
        Ok(())
    }

    fn edge(&self, k: usize, x: usize, j: usize) -> f64 {
        self.cost.cost(k, x, j)
    }
}
