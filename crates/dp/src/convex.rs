//! The exact fast step for cost rows that are convex in the shift: a min-plus convolution
//! `J'[y] = min_d J[y − d] + c(d)` in time linear in the states, whatever `J` looks like.
//!
//! **Why it is exact.** Rounding to nearest is monotone, so the smallest of the rounded
//! candidates `fl(J[x] + c(d))` is the rounding of the smallest *exact* candidate
//! `J[x] + c(d)` (the stored doubles read as exact reals). It is enough to find, for each
//! destination, one source whose exact candidate is smallest, and to add that pair in floats:
//! the value is the same sum of the same two doubles as in the reference kernel, so the
//! minimum is bit-identical. Every decision below is taken in exact arithmetic: differences of
//! doubles are carried as unevaluated sums (Knuth's TwoSum, [`Diff`]), compared exactly.
//!
//! **Why it is linear.** Where `c` is convex on a run of consecutive shifts (second
//! differences `≥ 0`, checked exactly on the stored values), the matrix
//! `M[y][x] = J[x] + c(y − x)` is Monge, `+∞` outside the band of the run's shifts and in the
//! columns where `J` is `+∞` included. Then each pair of sources `a < b` has one crossing
//! row: `b` beats `a` strictly from some row on and never before. The lower envelope of the
//! sources is built left to right on a stack of `(source, first row won)`, popping a source
//! when the new one beats it from the row it starts winning at (Galil and Park, 1990; the
//! `O(n)` relative of SMAWK for this shape). For adjacent sources the crossing is where
//! `c(d + 1) − c(d)` first exceeds `J[b] − J[a]` in the sorted differences of the run, found
//! by a pointer that moves little from one source to the next; otherwise by galloping. The
//! envelope gives each row its leftmost exact argmin.
//!
//! **Rows that are not convex** are split into maximal convex runs of consecutive shifts (a
//! run's end is the next one's start, so a run is never shorter than it need be). Runs of at
//! least `min_run` controls ([`MIN_RUN`] by default) are convolved this way, the others'
//! controls are added onto the runs' minima by the vectorised add-and-min of the reference
//! kernel: minima of exact values, so again bit-identical. Of more than [`MAX_RUNS`] long
//! runs the longest are convolved; a row with no long run, or whose costs are too large for
//! exact differences, takes the reference kernel.

const INF: f64 = f64::INFINITY;

/// Shortest convex run convolved by the envelope by default; shorter runs' controls are added
/// directly. On the Civic IMA's NEDC problem at 100 J, 6 to 8 take the fewest instructions
/// (3, 4, 6, 8, 12 and 16 tried: within 5 % of each other) and time the same within noise.
pub(crate) const MIN_RUN: usize = 8;
/// Most runs of a row convolved by the envelope (the longest); the others' controls are
/// added directly.
pub(crate) const MAX_RUNS: usize = 16;
/// Largest finite cost the fast path accepts: differences and sums of such values (and of
/// cost-to-come built from them over any plausible number of steps) stay far from overflow.
const MAX_COST: f64 = 1e250;

/// The exact difference `a − b` of two doubles as `hi + lo`, `hi = fl(a − b)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Diff {
    hi: f64,
    lo: f64,
}

/// `a − b` exactly (TwoSum on `a` and `−b`; exact for finite operands whose difference does
/// not overflow).
#[inline(always)]
pub(crate) fn diff(a: f64, b: f64) -> Diff {
    let hi = a - b;
    let bv = hi - a;
    let lo = (a - (hi - bv)) - (b + bv);
    Diff { hi, lo }
}

/// `p < q` exactly. `hi` is the rounding of the exact value, and rounding is monotone, so a
/// smaller `hi` means a smaller value; equal `hi`s leave the exact remainders to decide.
#[inline(always)]
pub(crate) fn less(p: Diff, q: Diff) -> bool {
    p.hi < q.hi || (p.hi == q.hi && p.lo < q.lo)
}

/// A maximal convex run of a row: controls `j0..j0 + costs.len()`, shifts `dlo..`.
#[derive(Debug, Clone)]
pub(crate) struct Run {
    pub j0: usize,
    pub dlo: i64,
    pub len: usize,
}

/// How one cost row is stepped on the fast path.
#[derive(Debug, Clone, Default)]
pub(crate) struct Shape {
    /// Long convex runs, convolved by the envelope.
    pub runs: Vec<Run>,
    /// Controls added directly (those of short runs not in a long run), ascending.
    pub direct: Vec<usize>,
    /// Number of convex runs of the row, long and short.
    pub n_pieces: usize,
}

/// The maximal convex runs of a row's finite controls `ctl` (ascending) as (first, last)
/// positions in `ctl`: consecutive indices with consecutive shifts and second differences
/// `≥ 0`, exactly. Where convexity breaks at a control, one run ends and the next starts there.
fn pieces(u: &[i64], row: &[f64], ctl: &[usize]) -> Vec<(usize, usize)> {
    let mut pieces = Vec::new();
    let mut start = 0;
    for i in 1..ctl.len() {
        let (a, b) = (ctl[i - 1], ctl[i]);
        if !(b == a + 1 && u[b] == u[a] + 1) {
            pieces.push((start, i - 1));
            start = i;
        } else if i - start >= 2 {
            let (p, q, r) = (row[ctl[i - 2]], row[a], row[b]);
            if less(diff(r, q), diff(q, p)) {
                pieces.push((start, i - 1));
                start = i - 1;
            }
        }
    }
    if !ctl.is_empty() {
        pieces.push((start, ctl.len() - 1));
    }
    pieces
}

/// Number of convex runs of a row (for [`KernelStats`](crate::KernelStats)).
pub(crate) fn count_pieces(u: &[i64], row: &[f64], ctl: &[usize]) -> usize {
    pieces(u, row, ctl).len()
}

/// How the fast path steps a row: its longest convex runs of at least `min_run` controls
/// (at most [`MAX_RUNS`]) by the envelope, every other control directly; `None` where no run
/// is that long or the costs are too large (module notes).
pub(crate) fn shape(u: &[i64], row: &[f64], ctl: &[usize], min_run: usize) -> Option<Shape> {
    if ctl.iter().any(|&j| row[j] > MAX_COST) {
        return None;
    }
    let pieces = pieces(u, row, ctl);
    let mut long: Vec<(usize, usize)> = pieces
        .iter()
        .copied()
        .filter(|&(a, b)| b + 1 - a >= min_run.max(1))
        .collect();
    if long.is_empty() {
        return None;
    }
    // The longest first (the earlier of equals), then back in the row's order.
    long.sort_by_key(|&(a, b)| (std::cmp::Reverse(b - a), a));
    long.truncate(MAX_RUNS);
    long.sort_unstable();
    let mut covered = vec![false; ctl.len()];
    for &(a, b) in &long {
        covered[a..=b].fill(true);
    }
    Some(Shape {
        runs: long
            .iter()
            .map(|&(a, b)| Run {
                j0: ctl[a],
                dlo: u[ctl[a]],
                len: b + 1 - a,
            })
            .collect(),
        direct: (0..ctl.len())
            .filter(|&i| !covered[i])
            .map(|i| ctl[i])
            .collect(),
        n_pieces: pieces.len(),
    })
}

/// A stretch of the envelope: sources `i0..i0 + len` winning one row each from row `r0` on
/// (so at one shift index), the last one perhaps more rows, up to the next stretch's first.
#[derive(Debug, Clone, Copy)]
struct Stretch {
    i0: u32,
    len: u32,
    r0: i64,
}

/// Reusable buffers of [`envelope_min`].
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// The envelope (a stack of sources and the first row each wins) by stretches.
    st: Vec<Stretch>,
    /// The exact differences `c[q] − c[q − 1]` of the run's costs as `(hi, lo)`, between a
    /// `−∞` and a `+∞` sentinel.
    dch: Vec<f64>,
    dcl: Vec<f64>,
}

impl Scratch {
    /// The top of the stack: its source and the first row it wins.
    fn top(&self) -> Option<(i64, i64)> {
        self.st.last().map(|s| {
            let k = i64::from(s.len) - 1;
            (i64::from(s.i0) + k, s.r0 + k)
        })
    }

    fn pop(&mut self) {
        if let Some(s) = self.st.last_mut() {
            s.len -= 1;
            if s.len == 0 {
                self.st.pop();
            }
        }
    }

    /// Pushes source `i` winning from row `r`, extending the top stretch where it continues it.
    fn push(&mut self, i: usize, r: i64) {
        if let Some(s) = self.st.last_mut() {
            if s.i0 as usize + s.len as usize == i && s.r0 + i64::from(s.len) == r {
                s.len += 1;
                return;
            }
        }
        self.st.push(Stretch {
            i0: i as u32,
            len: 1,
            r0: r,
        });
    }
}

/// `out[y − y0] = min(out[y − y0], min_d fl(J[y − d] + c[d − dlo]))` for the convex run of
/// costs `c` (shifts `dlo..dlo + c.len()`), `J[x] = jv[x − jlo]` (`+∞` outside `jv`), on
/// the rows `y0..y0 + out.len()`.
pub(crate) fn envelope_min(
    c: &[f64],
    dlo: i64,
    jv: &[f64],
    jlo: i64,
    y0: i64,
    out: &mut [f64],
    sc: &mut Scratch,
) {
    let w = c.len() as i64;
    let y1 = y0 + out.len() as i64 - 1;
    let xa = (y0 - (dlo + w - 1)).max(jlo);
    let xb = (y1 - dlo).min(jlo + jv.len() as i64 - 1);
    if xa > xb {
        return;
    }
    // Sources `xa + i` for `i` in `0..js.len()`; source `i` at shift index `q` is row
    // `base + i + q`.
    let js = &jv[(xa - jlo) as usize..=(xb - jlo) as usize];
    let base = xa + dlo;
    sc.dch.clear();
    sc.dcl.clear();
    sc.dch.push(-INF);
    sc.dcl.push(0.0);
    for p in c.windows(2) {
        let d = diff(p[1], p[0]);
        sc.dch.push(d.hi);
        sc.dcl.push(d.lo);
    }
    sc.dch.push(INF);
    sc.dcl.push(0.0);
    sc.st.clear();
    build(c, js, base, sc);
    emit(c, js, base, y0, out, &sc.st);
}

/// The envelope of the sources `js` (module notes) into `sc.st`.
fn build(c: &[f64], js: &[f64], base: i64, sc: &mut Scratch) {
    let w = c.len() as i64;
    // Source `x` beats source `b < x` at row `y` (in both bands), `dj = J[x] − J[b]`, exactly.
    let beats = |b: i64, x: i64, dj: Diff, y: i64| {
        less(
            dj,
            diff(c[(y - base - b) as usize], c[(y - base - x) as usize]),
        )
    };
    // First row `y ≥ from` (`from ≥ base + x`) where `x` beats `b`; `b` is `+∞` past its band.
    let cross = |b: i64, x: i64, dj: Diff, from: i64| -> i64 {
        let hi = base + b + w - 1;
        if from > hi || beats(b, x, dj, from) {
            return from;
        }
        // Gallop, then bisect: `lo` is known to lose, `top` to win.
        let (mut lo, mut step) = (from, 1);
        let mut top = loop {
            let y = lo + step;
            if y > hi {
                break hi + 1;
            }
            if beats(b, x, dj, y) {
                break y;
            }
            lo = y;
            step *= 2;
        };
        while top - lo > 1 {
            let mid = lo + (top - lo) / 2;
            if beats(b, x, dj, mid) {
                top = mid;
            } else {
                lo = mid;
            }
        }
        top
    };
    let n = js.len();
    let (mut i, mut p) = (0usize, 0usize);
    let mut jprev = INF;
    // `tight`: the top is source `i − 1`, pushed by the adjacent rule at pointer `p`, so a
    // source whose difference keeps the pointer starts winning one row later.
    let mut tight = false;
    while i < n {
        if tight {
            let (lo_b, hi_b) = (sc.dch[p], sc.dch[p + 1]);
            let at = i;
            // The common case, one compare pair per source: `J[i] − J[i − 1]` strictly between
            // the differences around the pointer (rounding is monotone, so this is exact; a
            // `+∞` on either side fails it).
            let inside = |h: f64| (lo_b < h) & (h < hi_b);
            // Eight at a time while all pass (one branch for eight), then one at a time.
            while let Some(s) = js.get(i..i + 8) {
                let ok = inside(s[0] - jprev)
                    & inside(s[1] - s[0])
                    & inside(s[2] - s[1])
                    & inside(s[3] - s[2])
                    & inside(s[4] - s[3])
                    & inside(s[5] - s[4])
                    & inside(s[6] - s[5])
                    & inside(s[7] - s[6]);
                if !ok {
                    break;
                }
                jprev = s[7];
                i += 8;
            }
            while i < n {
                let h = js[i] - jprev;
                if !(lo_b < h && h < hi_b) {
                    break;
                }
                jprev = js[i];
                i += 1;
            }
            sc.st.last_mut().expect("a stretch is open").len += (i - at) as u32;
            if i == n {
                break;
            }
        }
        let jx = js[i];
        tight = false;
        if jx == INF {
            jprev = INF;
            i += 1;
            continue;
        }
        let x = i as i64;
        if let (true, Some((_, sb))) = (jprev < INF, sc.top()) {
            // Adjacent: `x` beats `x − 1` from the row where the sorted cost differences
            // first exceed `J[x] − J[x − 1]`; the pointer moves little from source to source.
            let jb = jprev;
            let h = jx - jb;
            let (dch, dcl) = (&sc.dch, &sc.dcl);
            while !(h < dch[p + 1] || (h == dch[p + 1] && diff(jx, jb).lo < dcl[p + 1])) {
                p += 1;
            }
            while h < dch[p] || (h == dch[p] && diff(jx, jb).lo < dcl[p]) {
                p -= 1;
            }
            let r = base + x + p as i64;
            if r > sb {
                sc.push(i, r);
                tight = true;
                jprev = jx;
                i += 1;
                continue;
            }
            // `x` beats `x − 1` from the row it starts winning at: `x − 1` never wins.
            sc.pop();
        }
        let mut r = base + x;
        while let Some((b, sb)) = sc.top() {
            let dj = diff(jx, js[b as usize]);
            if !(sb >= base + x && beats(b, x, dj, sb)) {
                r = cross(b, x, dj, (sb + 1).max(base + x));
                break;
            }
            sc.pop();
        }
        sc.push(i, r);
        jprev = jx;
        i += 1;
    }
}

/// Each row takes the candidate of the source that wins it, the same sum the reference
/// kernel forms: a stretch's rows at one shift index (vectorised), then the further rows
/// its last source wins at rising shift indices.
fn emit(c: &[f64], js: &[f64], base: i64, y0: i64, out: &mut [f64], st: &[Stretch]) {
    let w = c.len() as i64;
    let y1 = y0 + out.len() as i64 - 1;
    for (n, s) in st.iter().enumerate() {
        let (i0, len) = (i64::from(s.i0), i64::from(s.len));
        let q = s.r0 - base - i0;
        let (a, b) = (s.r0.max(y0), (s.r0 + len - 1).min(y1));
        if a <= b {
            let cq = c[q as usize];
            let len = (b - a + 1) as usize;
            let o = &mut out[(a - y0) as usize..][..len];
            let j = &js[(a - base - q) as usize..][..len];
            for (o, &j) in o.iter_mut().zip(j) {
                let v = j + cq;
                *o = if *o < v { *o } else { v };
            }
        }
        let x = i0 + len - 1;
        let end = st.get(n + 1).map_or(y1, |s| s.r0 - 1);
        let end = end.min(y1).min(base + x + w - 1);
        for y in (s.r0 + len).max(y0)..=end {
            let v = js[x as usize] + c[(y - base - x) as usize];
            let o = &mut out[(y - y0) as usize];
            *o = if *o < v { *o } else { v };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_support::SplitMix64;
    use proptest::prelude::*;

    #[test]
    fn diff_is_exact_and_less_orders_exactly() {
        let e = |k: i32| (2f64).powi(k);
        // 1 − 2^-60 rounds to 1: the remainder keeps it.
        let (p, q) = (diff(1.0, e(-60)), diff(1.0, e(-61)));
        assert_eq!((p.hi, p.lo), (1.0, -e(-60)));
        assert!(less(p, q) && !less(q, p) && !less(p, p));
        let d = diff(1.0, 1.0 - e(-53));
        assert_eq!((d.hi, d.lo), (e(-53), 0.0));
    }

    /// Sources with `+∞` holes and ends, trends and noise at the scale of rounding; costs
    /// convex by construction (sums of rising slopes, with ties and flat parts).
    fn case(seed: u64) -> (Vec<f64>, Vec<f64>, i64, i64, usize) {
        let mut r = SplitMix64::new(seed);
        let n = r.range(1, 300);
        let scale = [1.0, 1e-3, 300.0][r.range(0, 2)];
        let curv = [0.0, 1e-6, 1e-2][r.range(0, 2)];
        let mut jv: Vec<f64> = (0..n)
            .map(|i| {
                let z = i as f64 - n as f64 / 2.0;
                scale + curv * z * z + [0.0, 1e-15, 1e-3][r.range(0, 2)] * r.next_f64()
            })
            .collect();
        for _ in 0..r.range(0, 3) {
            let a = r.range(0, n - 1);
            let b = r.range(a, (a + 20).min(n - 1));
            jv[a..=b].fill(INF);
        }
        // Slopes in multiples of 2^-30, so the sums are exact and the row exactly convex.
        let w = r.range(1, 60);
        let q = (2f64).powi(-30);
        let mut slope = -(r.range(0, 4) as f64) * 0.125;
        let mut c = vec![r.range(0, 8) as f64 * 0.25 + 32.0];
        for _ in 1..w {
            if r.next_f64() < 0.5 {
                slope += [0.0, 0.125, q, r.range(0, 1 << 20) as f64 * q][r.range(0, 3)];
            }
            c.push(c[c.len() - 1] + slope);
        }
        let dlo = r.range(0, 40) as i64 - 20;
        let jlo = r.range(0, 40) as i64;
        let n_out = r.range(1, 400);
        (jv, c, dlo, jlo, n_out)
    }

    /// Costs and cost-to-come half an ulp apart (0.5 + 2^-53 against 2^-54, ...): rounded
    /// differences tie and only the exact remainders decide, and the decision shows in the
    /// rounded sums. Every value is a multiple of 2^-54 below 4, so convexity is checked in
    /// integers, independently of [`less`].
    fn ulp_case(seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut r = SplitMix64::new(seed);
        let e = |k: i32| (2f64).powi(k);
        let set = [
            0.0,
            e(-54),
            e(-53),
            3.0 * e(-54),
            0.5,
            0.5 + e(-53),
            0.5 + e(-52),
            1.0,
            1.5,
        ];
        let pick = |r: &mut SplitMix64| set[r.range(0, set.len() - 1)];
        let whole = |v: f64| (v * e(54)) as i128;
        let c = loop {
            let c: Vec<f64> = (0..r.range(1, 4)).map(|_| pick(&mut r)).collect();
            let convex = c
                .windows(3)
                .all(|p| whole(p[2]) - whole(p[1]) >= whole(p[1]) - whole(p[0]));
            if convex {
                break c;
            }
        };
        let jv = (0..r.range(1, 6))
            .map(|_| {
                if r.next_f64() < 0.15 {
                    INF
                } else {
                    pick(&mut r)
                }
            })
            .collect();
        (jv, c)
    }

    fn definition(c: &[f64], dlo: i64, jv: &[f64], y: i64) -> f64 {
        let mut want = INF;
        for (k, &cv) in c.iter().enumerate() {
            let x = y - dlo - k as i64;
            if x >= 0 && x < jv.len() as i64 {
                want = want.min(jv[x as usize] + cv);
            }
        }
        want
    }

    #[test]
    fn envelope_decides_half_ulp_ties_exactly() {
        let mut tied = 0;
        for seed in 0..40_000 {
            let (jv, c) = ulp_case(seed);
            let mut out = vec![INF; jv.len() + c.len()];
            envelope_min(&c, 0, &jv, 0, 0, &mut out, &mut Scratch::default());
            for (y, &o) in out.iter().enumerate() {
                let want = definition(&c, 0, &jv, y as i64);
                assert_eq!(o.to_bits(), want.to_bits(), "seed {seed}, row {y}");
            }
            // Cases where a rounded comparison of adjacent differences ties and is wrong.
            tied += usize::from(jv.windows(2).any(|p| {
                c.windows(2).any(|q| {
                    let (dj, dc) = (diff(p[1], p[0]), diff(q[1], q[0]));
                    dj.hi == dc.hi && dj.lo != dc.lo
                })
            }));
        }
        assert!(
            tied > 400,
            "only {tied} cases with tied rounded differences"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        #[test]
        fn envelope_is_bit_identical_to_the_definition(seed in any::<u64>(), y0 in -60i64..60) {
            let (jv, c, dlo, jlo, n_out) = case(seed);
            let convex = c.windows(3).all(|p| !less(diff(p[2], p[1]), diff(p[1], p[0])));
            prop_assert!(convex && c.iter().all(|&v| v >= 0.0));
            let mut out = vec![INF; n_out];
            envelope_min(&c, dlo, &jv, jlo, y0, &mut out, &mut Scratch::default());
            for (i, &o) in out.iter().enumerate() {
                let want = definition(&c, dlo + jlo, &jv, y0 + i as i64);
                prop_assert_eq!(o.to_bits(), want.to_bits(), "row {}", y0 + i as i64);
            }
        }
    }
}
