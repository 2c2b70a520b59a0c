//! One DP step, `J_{k+1}[y] = min_j (J_k[y − u_j] + c)` over a range of destination
//! states, for the matrix cost (the convex kernel where the row allows it, else the
//! vectorised reference) and the state-dependent cost (plain).
//!
//! Only minima are computed here, never argmins: the minimum of a set of floats is
//! exact and independent of evaluation order, so any split of the destination range
//! across threads yields bit-identical values, and the optimal controls are recovered
//! afterwards by exact equality (see `solver`). Tracking the argmin per element would
//! cost three more vector operations per add-and-compare with SSE2 and make the hot
//! loop about 2.5 times slower.

use rayon::prelude::*;

use crate::block::{chunk_min, Plan, BLOCK};
use crate::convex::{envelope_min, shape, Scratch, Shape};
use crate::cost::{CostMatrix, StateCost};
use crate::error::{invalid, DpError};
use crate::grid::Span;
use crate::layer::Layer;

const INF: f64 = f64::INFINITY;

thread_local! {
    /// The convex kernel's buffers, one set per thread, reused from step to step.
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
}

/// Which step kernel the matrix solvers run. Every kernel gives the same results, bit for
/// bit (the `convex` module notes say why).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// The exact convex min-plus convolution (linear in the states) on each convex run of at
    /// least `min_run` consecutive controls of a row, the other controls added directly; a
    /// row of more than a few such runs takes the reference. [`Kernel::default`] has the
    /// fastest `min_run` on the thesis's problem; small values exercise the convolution on
    /// small problems (tests).
    Convex {
        /// Shortest convex run convolved rather than added directly (at least 1).
        min_run: usize,
    },
    /// The vectorised add-and-min over every feasible control with exact pruning: the
    /// kernel before the convex one, kept as the reference and for benchmarks.
    Reference,
}

impl Default for Kernel {
    fn default() -> Self {
        Kernel::Convex {
            min_run: crate::convex::MIN_RUN,
        }
    }
}

/// The environment variable that sets the kernel of every solve that names none:
/// `reference` or `convex` (the default). The results are the same, bit for bit, on either;
/// it is there to measure what the convex kernel saves a whole study
/// (`HYBRID_EMS_DP_KERNEL=reference cargo xtask study`) and to test that it changes nothing.
pub const KERNEL_ENV: &str = "HYBRID_EMS_DP_KERNEL";

impl Kernel {
    /// The kernel [`KERNEL_ENV`] names (unset or empty: the default), or why its value is
    /// not one.
    pub fn from_env() -> Result<Kernel, String> {
        match std::env::var(KERNEL_ENV) {
            Err(std::env::VarError::NotPresent) => Ok(Kernel::default()),
            Ok(v) if v.trim().is_empty() || v.trim() == "convex" => Ok(Kernel::default()),
            Ok(v) if v.trim() == "reference" => Ok(Kernel::Reference),
            Ok(v) => Err(format!(
                "{KERNEL_ENV}={v}: must be `convex` (the default) or `reference`"
            )),
            Err(std::env::VarError::NotUnicode(_)) => Err(format!(
                "{KERNEL_ENV}: not valid UTF-8; must be `convex` or `reference`"
            )),
        }
    }

    /// The kernel of solves that name none: [`Kernel::from_env`], read once per process,
    /// the default where its value is not valid (a front end refuses that value first).
    pub fn configured() -> Kernel {
        static CONFIGURED: std::sync::OnceLock<Kernel> = std::sync::OnceLock::new();
        *CONFIGURED.get_or_init(|| Kernel::from_env().unwrap_or_default())
    }
}

/// How the forward pass of a solve stepped, counted per step and per convex piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct KernelStats {
    /// Forward steps.
    pub steps: u64,
    /// Forward steps that took the convex kernel.
    pub fast_steps: u64,
    /// Convex pieces (maximal convex runs of consecutive shifts) of the steps' cost rows.
    pub pieces: u64,
    /// Pieces convolved by the convex kernel; the others' controls were added directly.
    pub fast_pieces: u64,
}

impl KernelStats {
    pub(crate) fn add(&mut self, p: Path) {
        self.steps += 1;
        self.fast_steps += u64::from(p.fast);
        self.pieces += p.pieces as u64;
        self.fast_pieces += p.fast_pieces as u64;
    }
}

/// How one step was taken (see [`KernelStats`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Path {
    pub fast: bool,
    pub pieces: usize,
    pub fast_pieces: usize,
}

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
    ) -> Result<Path, DpError>;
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
    pub kernel: Kernel,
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
    ) -> Result<Path, DpError> {
        Ok(relax_row(
            self.u,
            self.cost.row(k),
            ctl,
            src,
            dst,
            out,
            self.kernel,
        ))
    }

    fn edge(&self, k: usize, _x: usize, j: usize) -> f64 {
        self.cost.get(k, j)
    }
}

/// The matrix step for one cost row: `J_{k+1}` on `dst` from `src` with the controls `ctl`
/// (non-empty, ascending, finite in `row`), under the conditions of [`Stepper::relax`], by
/// `kernel`.
pub(crate) fn relax_row(
    u: &[i64],
    row: &[f64],
    ctl: &[usize],
    src: &Layer,
    dst: Span,
    out: &mut Layer,
    kernel: Kernel,
) -> Path {
    if let Kernel::Convex { min_run } = kernel {
        if let Some(s) = shape(u, row, ctl, min_run) {
            relax_convex(u, row, &s, src, dst, out);
            return Path {
                fast: true,
                pieces: s.n_pieces,
                fast_pieces: s.runs.len(),
            };
        }
    }
    relax_reference(u, row, ctl, src, dst, out);
    Path {
        fast: false,
        pieces: crate::convex::count_pieces(u, row, ctl),
        fast_pieces: 0,
    }
}

/// Destination states per task of the convex kernel: a few per thread, each paying the
/// run's width in extra sources. Depends on the sizes only.
fn convex_chunk_len(n_pad: usize, width: usize) -> usize {
    let quarter = n_pad.div_ceil(4).div_ceil(BLOCK) * BLOCK;
    quarter.max((16 * width).div_ceil(BLOCK) * BLOCK).max(2048)
}

/// The convex kernel (`convex` module notes): the short runs' controls by the vectorised
/// add-and-min, then each long run's envelope, the minimum of all.
fn relax_convex(u: &[i64], row: &[f64], s: &Shape, src: &Layer, dst: Span, out: &mut Layer) {
    let n_out = dst.len();
    let n_pad = n_out.div_ceil(BLOCK) * BLOCK;
    let (buf, off) = src.raw();
    let direct = s.direct.last().map(|&last| {
        let dmax = u[last];
        let base = (off as i64 + dst.lo as i64 - src.lo as i64 - dmax) as usize;
        let plan = Plan::new(s.direct.iter().map(|&j| ((dmax - u[j]) as usize, row[j])));
        (base, plan)
    });
    let (jv, jlo) = (src.vals(), src.lo as i64);
    let width = s.runs.iter().map(|r| r.len).max().unwrap_or(0);
    let cl = convex_chunk_len(n_pad, width);
    let chunk = |i: usize, o: &mut [f64]| {
        o.fill(INF);
        let rows = o.len().min(n_out - i * cl);
        let y0 = (dst.lo + i * cl) as i64;
        SCRATCH.with_borrow_mut(|sc| {
            for r in &s.runs {
                let c = &row[r.j0..r.j0 + r.len];
                envelope_min(c, r.dlo, jv, jlo, y0, &mut o[..rows], sc);
            }
        });
        // The runs' minima bound the direct controls' candidates from the start.
        if let Some((base, plan)) = &direct {
            chunk_min(&buf[base + i * cl..], o, plan, true);
        }
    };
    let o = out.reset(dst, n_pad - n_out);
    if n_pad <= cl {
        chunk(0, o);
    } else {
        o.par_chunks_mut(cl)
            .enumerate()
            .for_each(|(i, o)| chunk(i, o));
    }
    out.clear_extra();
}

/// The reference matrix step: every control of `ctl`, vectorised and exactly pruned.
pub(crate) fn relax_reference(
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
        chunk_min(src, o, &plan, false);
    } else {
        o.par_chunks_mut(cl)
            .enumerate()
            .for_each(|(i, o)| chunk_min(&src[i * cl..], o, &plan, false));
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
    ) -> Result<Path, DpError> {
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
        Ok(Path::default())
    }

    fn edge(&self, k: usize, x: usize, j: usize) -> f64 {
        self.cost.cost(k, x, j)
    }
}
