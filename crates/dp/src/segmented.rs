//! A state-dependent cost that is affine in a weight of the state within segments of
//! states, `c(k, x, j) = a(k, s, j) + w(x) · b(k, s, j)` for `x` in segment `s` (costs
//! interpolated linearly between tables at a few state nodes), and its vectorised step.
//!
//! The step runs segment by segment on the sources: the cost-to-come outside the segment
//! is masked to `+∞` and the weights beyond its ends clamped, then each block of 16
//! destinations takes `min_j J[x] + (a_j + w[x] · b_j)` in registers like the matrix
//! kernel, skipping (block, control) pairs whose lower bound `min J + (a + w_end · b)`
//! (the weight at the end that minimises, as `w` rises with the state) cannot improve
//! the block: float operations are monotone, so the bound is a true one and the skip
//! exact. The result is bit-identical to evaluating [`StateCost::cost`] per pair.

use rayon::prelude::*;

use crate::cost::StateCost;
use crate::error::{invalid, DpError};
use crate::grid::Span;
use crate::kernel::{chunk_len, Path, Stepper};
use crate::layer::Layer;

const INF: f64 = f64::INFINITY;
const BLOCK: usize = 16;

/// `c(k, x, j) = a + w(x) · b` per segment of states (module notes); `+∞` where `a` is.
#[derive(Debug, Clone)]
pub struct SegmentedCost {
    n_steps: usize,
    n_controls: usize,
    /// First state of each segment, then the number of states.
    starts: Vec<usize>,
    seg: Vec<u32>,
    weight: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl SegmentedCost {
    /// `starts`: first state of each segment (ascending from 0) and the number of states
    /// last; `weight[x]` finite and non-decreasing within each segment; `a`, `b` laid out
    /// as `[(k · n_segments + s) · n_controls + j]`, `a ≥ 0` or `+∞`, `b` finite, and
    /// `a + w · b ≥ 0` at both ends of each segment (so everywhere between).
    pub fn new(
        n_steps: usize,
        n_controls: usize,
        starts: Vec<usize>,
        weight: Vec<f64>,
        a: Vec<f64>,
        b: Vec<f64>,
    ) -> Result<Self, DpError> {
        let n_seg = starts.len().saturating_sub(1);
        let n_x = *starts.last().unwrap_or(&0);
        if n_seg == 0 || starts[0] != 0 || starts.windows(2).any(|w| w[0] >= w[1]) {
            return Err(invalid("segment starts must ascend strictly from 0"));
        }
        if weight.len() != n_x {
            return Err(invalid("one weight per state"));
        }
        let want = n_steps * n_seg * n_controls;
        if a.len() != want || b.len() != want {
            return Err(invalid(format!("a and b need {want} entries each")));
        }
        let mut seg = vec![0u32; n_x];
        for s in 0..n_seg {
            let w = &weight[starts[s]..starts[s + 1]];
            if w.iter().any(|v| !v.is_finite()) || w.windows(2).any(|p| p[0] > p[1]) {
                return Err(invalid(format!(
                    "weights of segment {s} not finite and rising"
                )));
            }
            seg[starts[s]..starts[s + 1]].fill(s as u32);
            let (w0, w1) = (w[0], w[w.len() - 1]);
            for k in 0..n_steps {
                for j in 0..n_controls {
                    let i = (k * n_seg + s) * n_controls + j;
                    let ok = a[i] == INF && b[i] == 0.0
                        || a[i] >= 0.0
                            && b[i].is_finite()
                            && a[i] + w0 * b[i] >= 0.0
                            && a[i] + w1 * b[i] >= 0.0;
                    if !ok {
                        return Err(invalid(format!(
                            "segmented cost (step {k}, segment {s}, control {j}) is NaN or negative"
                        )));
                    }
                }
            }
        }
        Ok(SegmentedCost {
            n_steps,
            n_controls,
            starts,
            seg,
            weight,
            a,
            b,
        })
    }

    /// Number of states the segments cover.
    pub fn n_states(&self) -> usize {
        self.weight.len()
    }

    /// Number of controls.
    pub fn n_controls(&self) -> usize {
        self.n_controls
    }

    fn n_seg(&self) -> usize {
        self.starts.len() - 1
    }

    fn at(&self, k: usize, s: usize) -> usize {
        (k * self.n_seg() + s) * self.n_controls
    }
}

impl StateCost for SegmentedCost {
    fn n_steps(&self) -> usize {
        self.n_steps
    }

    #[inline]
    fn cost(&self, k: usize, x: usize, j: usize) -> f64 {
        let i = self.at(k, self.seg[x] as usize) + j;
        self.a[i] + self.weight[x] * self.b[i]
    }
}

pub(crate) struct SegmentStepper<'a> {
    pub u: &'a [i64],
    pub cost: &'a SegmentedCost,
}

impl Stepper for SegmentStepper<'_> {
    fn u_steps(&self) -> &[i64] {
        self.u
    }

    fn controls(&self, k: usize, out: &mut Vec<usize>) {
        out.clear();
        let c = self.cost;
        out.extend(
            (0..self.u.len()).filter(|&j| (0..c.n_seg()).any(|s| c.a[c.at(k, s) + j] < INF)),
        );
    }

    fn relax(
        &self,
        k: usize,
        ctl: &[usize],
        src: &Layer,
        dst: Span,
        out: &mut Layer,
    ) -> Result<Path, DpError> {
        let o = out.reset(dst, 0);
        o.fill(INF);
        let c = self.cost;
        let span = src.span();
        for s in 0..c.n_seg() {
            let seg = Span::new(c.starts[s], c.starts[s + 1] - 1);
            let Some(from) = seg.intersect(span) else {
                continue;
            };
            let at = c.at(k, s);
            let mut offs: Vec<(i64, f64, f64)> = ctl
                .iter()
                .filter(|&&j| c.a[at + j] < INF)
                .map(|&j| (self.u[j], c.a[at + j], c.b[at + j]))
                .collect();
            if offs.is_empty() {
                continue;
            }
            let (umin, umax) = (offs[0].0, offs[offs.len() - 1].0);
            let Some(to) = from
                .widen(umin, umax, usize::MAX >> 2)
                .and_then(|t| t.intersect(dst))
            else {
                continue;
            };
            // Sources of `to`: states to.lo − umax ..= to.hi − umin (+ a block's tail).
            let n_out = to.len().div_ceil(BLOCK) * BLOCK;
            let x0 = to.lo as i64 - umax;
            let len = n_out + (umax - umin) as usize + BLOCK;
            let mut jv = vec![INF; len];
            let mut wv = vec![0.0; len];
            let (w_lo, w_hi) = (c.weight[seg.lo], c.weight[seg.hi]);
            for (i, (jx, wx)) in jv.iter_mut().zip(wv.iter_mut()).enumerate() {
                let x = x0 + i as i64;
                *wx = if x < seg.lo as i64 {
                    w_lo
                } else if x > seg.hi as i64 {
                    w_hi
                } else {
                    c.weight[x as usize]
                };
                if from.lo as i64 <= x && x <= from.hi as i64 {
                    *jx = src.get(x as usize);
                }
            }
            let m16 = min16(&jv);
            for o in &mut offs {
                o.0 = umax - o.0;
            }
            let mut res = vec![INF; n_out];
            let cl = chunk_len(n_out);
            res.par_chunks_mut(cl).enumerate().for_each(|(i, r)| {
                let b0 = i * cl;
                affine_min(&jv[b0..], &wv[b0..], &m16[b0..], r, &offs);
            });
            let lo = to.lo - dst.lo;
            for (t, v) in o[lo..lo + to.len()].iter_mut().zip(&res) {
                *t = if *t < *v { *t } else { *v };
            }
        }
        out.clear_extra();
        Ok(Path::default())
    }

    fn edge(&self, k: usize, x: usize, j: usize) -> f64 {
        self.cost.cost(k, x, j)
    }
}

/// `m[p] = min(v[p .. p + 16])` (shorter windows at the end).
fn min16(v: &[f64]) -> Vec<f64> {
    let mut m = v.to_vec();
    for w in [1, 2, 4, 8] {
        for p in 0..m.len() {
            let q = m.get(p + w).copied().unwrap_or(INF);
            m[p] = if m[p] < q { m[p] } else { q };
        }
    }
    m
}

#[inline(always)]
fn update(acc: &mut [f64; BLOCK], j: &[f64], w: &[f64], a: f64, b: f64) {
    let j: &[f64; BLOCK] = j[..BLOCK].try_into().expect("BLOCK elements");
    let w: &[f64; BLOCK] = w[..BLOCK].try_into().expect("BLOCK elements");
    for t in 0..BLOCK {
        let v = j[t] + (a + w[t] * b);
        acc[t] = if acc[t] < v { acc[t] } else { v };
    }
}

fn hmax(acc: &[f64; BLOCK]) -> f64 {
    acc.iter()
        .fold(f64::NEG_INFINITY, |m, &v| if v > m { v } else { m })
}

/// `out[i] = min over (off, a, b) of j[i + off] + (a + w[i + off] · b)`, pruned exactly.
fn affine_min(j: &[f64], w: &[f64], m16: &[f64], out: &mut [f64], offs: &[(i64, f64, f64)]) {
    let mut bounds = vec![0.0; offs.len()];
    for (bi, ob) in out.chunks_exact_mut(BLOCK).enumerate() {
        let base = bi * BLOCK;
        let mut seed = 0;
        for (i, &(off, a, b)) in offs.iter().enumerate() {
            let p = base + off as usize;
            let we = if b >= 0.0 { w[p] } else { w[p + BLOCK - 1] };
            bounds[i] = m16[p] + (a + we * b);
            if bounds[i] < bounds[seed] {
                seed = i;
            }
        }
        let mut acc = [INF; BLOCK];
        if bounds[seed] < INF {
            let (off, a, b) = offs[seed];
            let p = base + off as usize;
            update(&mut acc, &j[p..], &w[p..], a, b);
        }
        let mut amax = hmax(&acc);
        let mut stale = 0;
        for (i, &(off, a, b)) in offs.iter().enumerate() {
            if i != seed && bounds[i] < amax {
                let p = base + off as usize;
                update(&mut acc, &j[p..], &w[p..], a, b);
                stale += 1;
                if stale == 4 {
                    amax = hmax(&acc);
                    stale = 0;
                }
            }
        }
        ob.copy_from_slice(&acc);
    }
}
