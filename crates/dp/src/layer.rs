//! A cost-to-come vector over a span of states, stored between `+∞` margins.
//!
//! The margins let the vectorised step read every source of every destination straight
//! from the buffer, with no bounds test and no copy into a padded scratch buffer: the
//! values of the states just outside the span are really stored there, as `+∞`.

use crate::grid::Span;

const INF: f64 = f64::INFINITY;

/// Cells written beyond a span's end by whole [`BLOCK`](crate::kernel::BLOCK)s.
pub(crate) const TAIL: usize = 16;

/// `J_k` on the states `lo..lo + len`, held at `buf[off..off + len]`; `+∞` elsewhere,
/// and at least `margin` cells of `+∞` on the left and `margin + TAIL` on the right.
#[derive(Debug, Clone)]
pub(crate) struct Layer {
    pub lo: usize,
    len: usize,
    off: usize,
    margin: usize,
    buf: Vec<f64>,
}

impl Layer {
    /// A layer for moves of at most `margin` cells between the smallest and largest shift.
    pub fn new(margin: usize) -> Layer {
        Layer {
            lo: 0,
            len: 0,
            off: margin,
            margin,
            buf: Vec::new(),
        }
    }

    pub fn span(&self) -> Span {
        Span::new(self.lo, self.lo + self.len - 1)
    }

    pub fn vals(&self) -> &[f64] {
        &self.buf[self.off..self.off + self.len]
    }

    /// The buffer and the index in it of state `lo`.
    pub fn raw(&self) -> (&[f64], usize) {
        (&self.buf, self.off)
    }

    pub fn get(&self, x: usize) -> f64 {
        match x.checked_sub(self.lo) {
            Some(i) if i < self.len => self.buf[self.off + i],
            _ => INF,
        }
    }

    /// Makes this layer cover `dst` and returns its cells from `dst.lo` on, `extra` more
    /// than `dst.len()` of them; their contents are left to the caller, the margins are `+∞`.
    pub fn reset(&mut self, dst: Span, extra: usize) -> &mut [f64] {
        let (m, len) = (self.margin, dst.len());
        self.buf.resize(m + len + extra + m + TAIL, INF);
        self.buf[..m].fill(INF);
        self.buf[m + len..].fill(INF);
        self.lo = dst.lo;
        self.len = len;
        self.off = m;
        &mut self.buf[m..m + len + extra]
    }

    /// Clears the cells past the span written by [`reset`](Self::reset)'s `extra`.
    pub fn clear_extra(&mut self) {
        let end = self.off + self.len;
        self.buf[end..].fill(INF);
    }

    /// Shrinks the span to the smallest one holding all finite values; `false` if none.
    pub fn trim(&mut self) -> bool {
        let v = self.vals();
        let Some(first) = v.iter().position(|v| *v < INF) else {
            return false;
        };
        let last = v.iter().rposition(|v| *v < INF).unwrap_or(first);
        self.lo += first;
        self.off += first;
        self.len = last - first + 1;
        true
    }

    /// A layer holding `vals` on the span `s`.
    pub fn from_slice(s: Span, vals: &[f64], margin: usize) -> Layer {
        let mut out = Layer::new(margin);
        out.reset(s, 0).copy_from_slice(vals);
        out
    }
}
