//! The data half of a derivation: the DP's driving steps in a histogram on the rules' axis,
//! cut into mode regions by an exact segmentation, and least-squares laws inside them.

use crate::regions::{self, Region, RegionMode};
use drivetrain::Mode;
use serde::Serialize;
use std::collections::BTreeMap;

/// One histogram bin of the DP's driving steps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bin {
    /// Lower edge.
    pub from: f64,
    /// Upper edge.
    pub to: f64,
    /// Steps per DP mode (E, M, MA, CH).
    pub counts: BTreeMap<String, usize>,
}

pub(crate) fn region_mode(m: Mode) -> Option<RegionMode> {
    match m {
        Mode::E => Some(RegionMode::Engine),
        Mode::M => Some(RegionMode::MotorOnly),
        Mode::MA => Some(RegionMode::Assist),
        Mode::CH => Some(RegionMode::Charge),
        _ => None,
    }
}

/// The thesis's order of regions on both axes (§6.1, §6.2).
pub const THESIS_STRUCTURE: [RegionMode; 4] = [
    RegionMode::MotorOnly,
    RegionMode::Charge,
    RegionMode::Engine,
    RegionMode::Assist,
];

pub(crate) const MODES: [RegionMode; 4] = [
    RegionMode::MotorOnly,
    RegionMode::Charge,
    RegionMode::Engine,
    RegionMode::Assist,
];

/// A DP driving step: axis value, DP mode, motor law quantity (W or N·m at the prescribed
/// gear's speed).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    pub x: f64,
    pub mode: RegionMode,
    pub y: f64,
}

/// Bins from 0 to the largest axis value; counts per mode in the order of [`MODES`].
pub(crate) fn histogram(samples: &[Sample], width: f64) -> (Vec<Bin>, Vec<[usize; 4]>) {
    let x_max = samples.iter().map(|s| s.x).fold(0.0, f64::max);
    let n_bins = ((x_max / width).floor() as usize + 1).min(100_000);
    let mut counts = vec![[0usize; 4]; n_bins];
    for s in samples {
        let b = ((s.x.max(0.0) / width).floor() as usize).min(n_bins - 1);
        let m = MODES.iter().position(|m| *m == s.mode).unwrap_or(2);
        counts[b][m] += 1;
    }
    let bins = counts
        .iter()
        .enumerate()
        .map(|(i, c)| Bin {
            from: i as f64 * width,
            to: (i + 1) as f64 * width,
            counts: MODES
                .iter()
                .zip(c)
                .filter(|(_, n)| **n > 0)
                .map(|(m, n)| (m.name().to_string(), *n))
                .collect(),
        })
        .collect();
    (bins, counts)
}

/// Optimal segmentation of the bins into at most `k_max` runs, each with one mode:
/// maximise matching steps − `penalty` per run. Returns (first bin, end bin, mode) per run.
pub(crate) fn segment(
    counts: &[[usize; 4]],
    k_max: usize,
    penalty: f64,
) -> Vec<(usize, usize, RegionMode)> {
    let n = counts.len();
    // prefix[m][i]: steps of mode m in bins 0..i.
    let mut prefix = vec![vec![0usize; n + 1]; 4];
    for (i, c) in counts.iter().enumerate() {
        for m in 0..4 {
            prefix[m][i + 1] = prefix[m][i] + c[m];
        }
    }
    let gain = |a: usize, b: usize, m: usize| (prefix[m][b] - prefix[m][a]) as f64 - penalty;
    // best[k][i]: best score covering bins 0..i with k runs; back[k][i] = (start, mode).
    let neg = f64::NEG_INFINITY;
    let mut best = vec![vec![neg; n + 1]; k_max + 1];
    let mut back = vec![vec![(0usize, 0usize); n + 1]; k_max + 1];
    best[0][0] = 0.0;
    for k in 1..=k_max {
        for i in 1..=n {
            for a in 0..i {
                if best[k - 1][a] == neg {
                    continue;
                }
                for m in 0..4 {
                    let s = best[k - 1][a] + gain(a, i, m);
                    if s > best[k][i] {
                        best[k][i] = s;
                        back[k][i] = (a, m);
                    }
                }
            }
        }
    }
    let k_best = (1..=k_max)
        .max_by(|a, b| best[*a][n].total_cmp(&best[*b][n]).then(b.cmp(a)))
        .unwrap_or(1);
    let mut runs = Vec::new();
    let (mut k, mut i) = (k_best, n);
    while k > 0 && i > 0 {
        let (a, m) = back[k][i];
        runs.push((a, i, MODES[m]));
        i = a;
        k -= 1;
    }
    runs.reverse();
    // Neighbouring runs of one mode (possible only at zero penalty) merge.
    let mut merged: Vec<(usize, usize, RegionMode)> = Vec::new();
    for r in runs {
        match merged.last_mut() {
            Some(last) if last.2 == r.2 => last.1 = r.1,
            _ => merged.push(r),
        }
    }
    merged
}

/// Segmentation into the given sequence of modes, each region at least one bin wide where
/// there are bins enough (else the sequence is cut short), maximising matching steps.
pub(crate) fn segment_ordered(
    counts: &[[usize; 4]],
    order: &[RegionMode],
) -> Vec<(usize, usize, RegionMode)> {
    let n = counts.len();
    let order = &order[..order.len().min(n)];
    let s_n = order.len();
    let idx: Vec<usize> = order
        .iter()
        .map(|m| MODES.iter().position(|x| x == m).unwrap_or(2))
        .collect();
    let mut prefix = vec![vec![0usize; n + 1]; 4];
    for (i, c) in counts.iter().enumerate() {
        for m in 0..4 {
            prefix[m][i + 1] = prefix[m][i] + c[m];
        }
    }
    let neg = f64::NEG_INFINITY;
    // best[s][i]: bins 0..i covered by the first s regions; back[s][i]: start of region s.
    let mut best = vec![vec![neg; n + 1]; s_n + 1];
    let mut back = vec![vec![0usize; n + 1]; s_n + 1];
    best[0][0] = 0.0;
    for s in 1..=s_n {
        let m = idx[s - 1];
        for i in s..=n {
            for a in (s - 1)..i {
                if best[s - 1][a] == neg {
                    continue;
                }
                let v = best[s - 1][a] + (prefix[m][i] - prefix[m][a]) as f64;
                if v > best[s][i] {
                    best[s][i] = v;
                    back[s][i] = a;
                }
            }
        }
    }
    let mut runs = Vec::with_capacity(s_n);
    let mut i = n;
    for s in (1..=s_n).rev() {
        let a = back[s][i];
        runs.push((a, i, order[s - 1]));
        i = a;
    }
    runs.reverse();
    runs
}

/// Regions from the runs, with least-squares laws for charge and assist.
pub(crate) fn fit_laws(
    segs: &[(usize, usize, RegionMode)],
    width: f64,
    samples: &[Sample],
) -> Vec<Region> {
    let n = segs.len();
    segs.iter()
        .enumerate()
        .map(|(i, (a, b, mode))| {
            let lo = if i == 0 {
                f64::NEG_INFINITY
            } else {
                *a as f64 * width
            };
            let below = (i + 1 < n).then_some(*b as f64 * width);
            let hi = below.unwrap_or(f64::INFINITY);
            if !mode.has_law() {
                return Region::new(*mode, below);
            }
            let pts: Vec<(f64, f64)> = samples
                .iter()
                .filter(|s| s.mode == *mode && s.x >= lo && s.x < hi)
                .map(|s| (s.x, s.y))
                .collect();
            let (slope, intercept) = least_squares(&pts);
            Region::with_law(*mode, below, slope, intercept)
        })
        .collect()
}

/// y = slope·x + intercept by least squares; a constant when x does not vary.
fn least_squares(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    if pts.is_empty() {
        return (0.0, 0.0);
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if pts.len() < 3 || sxx <= 1e-12 * (1.0 + mx * mx) * n {
        return (0.0, my);
    }
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Share of DP driving steps whose region has the DP's mode.
pub(crate) fn region_agreement(regs: &[Region], samples: &[Sample]) -> f64 {
    let same = samples
        .iter()
        .filter(|s| regions::lookup(regs, s.x).is_some_and(|r| r.mode == s.mode))
        .count();
    same as f64 / samples.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segmentation_finds_majority_runs() {
        // bins: M M E E CH CH
        let c = vec![
            [5, 0, 1, 0],
            [4, 0, 0, 0],
            [0, 1, 6, 0],
            [1, 0, 5, 0],
            [0, 7, 1, 0],
            [0, 6, 0, 0],
        ];
        let s = segment(&c, 5, 1.0);
        let modes: Vec<_> = s.iter().map(|r| r.2).collect();
        assert_eq!(
            modes,
            vec![
                RegionMode::MotorOnly,
                RegionMode::Engine,
                RegionMode::Charge
            ]
        );
        assert_eq!((s[1].0, s[1].1), (2, 4));
    }

    #[test]
    fn least_squares_recovers_a_line() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 2.0 * i as f64 - 3.0)).collect();
        let (a, b) = least_squares(&pts);
        assert!((a - 2.0).abs() < 1e-12 && (b + 3.0).abs() < 1e-12);
    }
}
