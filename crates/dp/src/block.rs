//! The vectorised inner loop of the matrix step, `out[i] = min_j src[i + off_j] + c_j`,
//! plain and with exact pruning.
//!
//! Pruning: a control can lower none of a block's 16 minima when a lower bound of its 16
//! candidates, `min(src[base + off .. base + off + 16]) + c`, is not below the largest of
//! the block's current minima. Float addition is monotone, so the bound is a true bound and
//! skipping is exact: the result is bit-identical to the plain loop. Controls are grouped
//! by offset into runs of 16 cells with a coarser bound per group, so that most controls
//! are dismissed a group at a time. On cost-to-come vectors that vary smoothly with the
//! state and costs that are convex-ish in the control (the hybrid-car case) few (block,
//! control) pairs survive: on the synthetic NEDC problem 10 % at the 100 J grid and under
//! 1 % at 10 J, for a speed-up of about 2 and 8 over the plain loop. Where pruning does not
//! pay (costs linear in the shift, all controls tying: `bench_support::synthetic_linear`)
//! the loop falls back to the plain form for a while and loses about 10 %.

use crate::layer::TAIL;

const INF: f64 = f64::INFINITY;

/// Destination states handled together in registers: 16 f64 are 8 SSE2 registers,
/// leaving room for the broadcast cost and temporaries.
pub(crate) const BLOCK: usize = 16;
const _: () = assert!(BLOCK <= TAIL);

/// Blocks between decisions to prune or not.
const STRETCH: usize = 8;
/// Updates between refreshes of the pruning threshold.
const REFRESH: usize = 4;
/// Stretches to run plain after a stretch where pruning kept more than half the work.
const BACKOFF: usize = 16;

/// The controls of one step as (source offset, cost), sorted by offset, and their
/// groups of offsets `16 q .. 16 q + 16`.
#[derive(Debug)]
pub(crate) struct Plan {
    offs: Vec<(usize, f64)>,
    groups: Vec<Group>,
}

#[derive(Debug)]
struct Group {
    q: usize,
    cmin: f64,
    start: usize,
    end: usize,
}

impl Plan {
    pub fn new(offs: impl Iterator<Item = (usize, f64)>) -> Plan {
        let mut offs: Vec<(usize, f64)> = offs.collect();
        offs.sort_by_key(|o| o.0);
        let mut groups: Vec<Group> = Vec::new();
        for (i, &(off, c)) in offs.iter().enumerate() {
            match groups.last_mut() {
                Some(g) if g.q == off / BLOCK => {
                    g.cmin = g.cmin.min(c);
                    g.end = i + 1;
                }
                _ => groups.push(Group {
                    q: off / BLOCK,
                    cmin: c,
                    start: i,
                    end: i + 1,
                }),
            }
        }
        Plan { offs, groups }
    }

    fn max_off(&self) -> usize {
        self.offs.last().map_or(0, |o| o.0)
    }
}

/// One chunk of the step: `out.len()` a multiple of [`BLOCK`], `src` starting at the
/// chunk's first source and long enough for the largest offset. With `onto`, the minima
/// start from `out`'s values (other controls' minima, which also sharpen the pruning)
/// instead of `+∞`.
pub(crate) fn chunk_min(src: &[f64], out: &mut [f64], plan: &Plan, onto: bool) {
    // Too few controls to be worth bounding (standstill steps).
    if plan.offs.len() < 2 * BLOCK {
        return block_min(src, out, &plan.offs, onto);
    }
    let n_blocks = out.len() / BLOCK;
    let bounds = Bounds::new(src, n_blocks, plan.max_off());
    let mut backoff = 0;
    for b0 in (0..n_blocks).step_by(STRETCH) {
        let b1 = (b0 + STRETCH).min(n_blocks);
        let o = &mut out[b0 * BLOCK..b1 * BLOCK];
        if backoff > 0 {
            backoff -= 1;
            block_min(&src[b0 * BLOCK..], o, &plan.offs, onto);
        } else {
            let updates = pruned(src, o, b0, plan, &bounds, onto);
            if 2 * updates > (b1 - b0) * plan.offs.len() {
                backoff = BACKOFF;
            }
        }
    }
}

/// `out[i] = min over (off, c) of src[i + off] + c` (and of `out[i]` itself with `onto`),
/// `out.len()` a multiple of [`BLOCK`] and `src` long enough for the largest offset.
///
/// Each block of outputs stays in registers while all controls stream past; the
/// compare-and-select compiles to `addpd` + `minpd` with plain SSE2.
pub(crate) fn block_min(src: &[f64], out: &mut [f64], offs: &[(usize, f64)], onto: bool) {
    for (b, ob) in out.chunks_exact_mut(BLOCK).enumerate() {
        let base = b * BLOCK;
        let mut acc = start(ob, onto);
        for &(off, c) in offs {
            update(&mut acc, &src[base + off..], c);
        }
        ob.copy_from_slice(&acc);
    }
}

/// `acc[t] = min(acc[t], s[t] + c)`. The operand order matters: `minpd` returns its
/// second operand unless the first is smaller, so selecting `acc` when `acc < v` lets
/// LLVM update the accumulator in place, whereas `v < acc` costs a register copy per
/// vector and a spill (about 30 % slower).
#[inline(always)]
fn update(acc: &mut [f64; BLOCK], s: &[f64], c: f64) {
    let s: &[f64; BLOCK] = s[..BLOCK].try_into().expect("BLOCK elements");
    for t in 0..BLOCK {
        let v = s[t] + c;
        acc[t] = if acc[t] < v { acc[t] } else { v };
    }
}

/// A block's minima before any control: `+∞`, or `out`'s values with `onto`.
#[inline(always)]
fn start(ob: &[f64], onto: bool) -> [f64; BLOCK] {
    if onto {
        ob.try_into().expect("BLOCK elements")
    } else {
        [INF; BLOCK]
    }
}

#[inline(always)]
fn hmax(acc: &[f64; BLOCK]) -> f64 {
    let max = |a: f64, b: f64| if a > b { a } else { b };
    let mut m = [0.0; 4];
    for t in 0..4 {
        m[t] = max(max(acc[t], acc[t + 4]), max(acc[t + 8], acc[t + 12]));
    }
    max(max(m[0], m[1]), max(m[2], m[3]))
}

/// Window minima of the chunk's sources.
struct Bounds {
    /// `m16[p] = min(src[p .. p + 16])`: one control's 16 candidates at block offset p.
    m16: Vec<f64>,
    /// `m32[q] = min(src[16 q .. 16 q + 32])`: a group's candidates, at whole blocks.
    m32: Vec<f64>,
}

impl Bounds {
    fn new(src: &[f64], n_blocks: usize, max_off: usize) -> Bounds {
        let min = |a: f64, b: f64| if a < b { a } else { b };
        let n16 = (n_blocks - 1) * BLOCK + max_off + 1;
        let mut m16 = src[..n16 + BLOCK - 1].to_vec();
        for w in [1, 2, 4, 8] {
            for p in 0..m16.len() - w {
                m16[p] = min(m16[p], m16[p + w]);
            }
            m16.truncate(m16.len() - w);
        }
        // Cells past the end of `src` belong to no layer: +inf.
        let n_q = n_blocks + max_off / BLOCK + 1;
        let mut bm = vec![INF; n_q + 1];
        for (q, m) in bm.iter_mut().enumerate() {
            if let Some(s) = src.get(q * BLOCK..) {
                *m = s.iter().take(BLOCK).fold(INF, |a, &b| min(a, b));
            }
        }
        let m32 = bm.windows(2).map(|w| min(w[0], w[1])).collect();
        Bounds { m16, m32 }
    }
}

/// Pruned form of [`block_min`] for the blocks from `b0` on that make up `out`;
/// returns the number of control updates done.
fn pruned(
    src: &[f64],
    out: &mut [f64],
    b0: usize,
    plan: &Plan,
    bounds: &Bounds,
    onto: bool,
) -> usize {
    let (offs, groups) = (&plan.offs, &plan.groups);
    let mut updates = 0;
    for (b, ob) in (b0..).zip(out.chunks_exact_mut(BLOCK)) {
        let base = b * BLOCK;
        let group_bound = |g: &Group| bounds.m32[b + g.q] + g.cmin;
        let bound = |i: usize| bounds.m16[base + offs[i].0] + offs[i].1;
        let mut acc = start(ob, onto);
        // Seed with the most promising control so that the bound bites at once (unless
        // the block starts from other minima). The threshold stays +inf while any lane is
        // +inf: then every control is tried.
        let mut seed = usize::MAX;
        let mut amax = hmax(&acc);
        if let (false, Some(g)) = (
            onto,
            groups
                .iter()
                .min_by(|a, b| group_bound(a).total_cmp(&group_bound(b))),
        ) {
            let i = (g.start..g.end)
                .min_by(|&i, &j| bound(i).total_cmp(&bound(j)))
                .expect("groups are not empty");
            if bound(i) < INF {
                update(&mut acc, &src[base + offs[i].0..], offs[i].1);
                updates += 1;
                (seed, amax) = (i, hmax(&acc));
            }
        }
        // A stale (larger) threshold still prunes exactly, only less: refresh it
        // after a few updates rather than after each.
        let mut stale = 0;
        for g in groups {
            if group_bound(g) >= amax {
                continue;
            }
            for i in g.start..g.end {
                if i != seed && bound(i) < amax {
                    update(&mut acc, &src[base + offs[i].0..], offs[i].1);
                    updates += 1;
                    stale += 1;
                    if stale == REFRESH {
                        amax = hmax(&acc);
                        stale = 0;
                    }
                }
            }
            if stale > 0 {
                amax = hmax(&acc);
                stale = 0;
            }
        }
        ob.copy_from_slice(&acc);
    }
    updates
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_support::SplitMix64;
    use proptest::prelude::*;

    /// Sources shaped like cost-to-come vectors (a trend plus noise, `+∞` runs at the
    /// ends and inside), and costs random, equal (ties everywhere) or linear in the
    /// offset (every control equally good on a linear trend: pruning fails).
    fn case(seed: u64) -> (Vec<f64>, Vec<(usize, f64)>, usize) {
        let mut r = SplitMix64::new(seed);
        let n_out = BLOCK * r.range(1, 40);
        let width = r.range(0, 300);
        let slope = [0.0, 0.01, 1.0][r.range(0, 2)];
        let noise = [0.0, 0.001, 1.0][r.range(0, 2)];
        let mut src: Vec<f64> = (0..n_out + width + TAIL)
            .map(|p| 5.0 + slope * p as f64 + noise * r.next_f64())
            .collect();
        for _ in 0..r.range(0, 3) {
            let a = r.range(0, src.len() - 1);
            let b = r.range(a, (a + 200).min(src.len() - 1));
            src[a..=b].fill(INF);
        }
        let kind = r.range(0, 2);
        let mut offs = Vec::new();
        for off in 0..=width {
            if r.next_f64() < 0.3 {
                continue;
            }
            let c = match kind {
                0 => 2.0 * r.next_f64(),
                1 => 0.5,
                _ => 1.0 + slope * (width - off) as f64,
            };
            offs.push((off, if r.next_f64() < 0.05 { 0.0 } else { c }));
        }
        if offs.is_empty() {
            offs.push((0, 1.0));
        }
        (src, offs, n_out)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]

        #[test]
        fn pruned_is_bit_identical_to_plain_and_to_the_definition(seed in any::<u64>()) {
            let (src, offs, n_out) = case(seed);
            let plan = Plan::new(offs.iter().copied());
            let mut plain = vec![0.0; n_out];
            block_min(&src, &mut plain, &plan.offs, false);
            let mut fast = vec![0.0; n_out];
            chunk_min(&src, &mut fast, &plan, false);
            // Onto other minima: half the controls first, then the rest onto them.
            let half = Plan::new(offs.iter().copied().step_by(2));
            let rest = Plan::new(offs.iter().copied().skip(1).step_by(2));
            let mut onto = vec![0.0; n_out];
            chunk_min(&src, &mut onto, &half, false);
            chunk_min(&src, &mut onto, &rest, true);
            for i in 0..n_out {
                let def = offs.iter().map(|&(o, c)| src[i + o] + c).fold(INF, f64::min);
                prop_assert_eq!(plain[i].to_bits(), def.to_bits(), "plain at {}", i);
                prop_assert_eq!(fast[i].to_bits(), def.to_bits(), "pruned at {}", i);
                prop_assert_eq!(onto[i].to_bits(), def.to_bits(), "onto at {}", i);
            }
        }
    }
}
