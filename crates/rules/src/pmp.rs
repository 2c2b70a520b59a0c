//! Pontryagin's minimum principle, offline: the constant costate (equivalence factor) found
//! by shooting so that the forward run ends at its starting SOC, and the run at that factor.

use crate::ecms::Ecms;
use crate::error::RulesError;
use crate::simulate::{Prepared, RuleRun};

/// The PMP result: the costate found and the run at it.
#[derive(Debug, Clone)]
pub struct PmpRun {
    /// The equivalence factor (costate) found, g/J.
    pub equivalence_g_per_j: f64,
    /// Shooting iterations run.
    pub iterations: usize,
    /// The forward run at that factor.
    pub run: RuleRun,
}

/// Shoots on the equivalence factor over `[0, s_max]` (g/J) until the run ends within
/// `soc_tolerance` of its starting SOC: a larger factor charges more, so the final SOC rises
/// with it, and bisection brackets the root. Where no factor in the bracket meets the
/// tolerance (the final SOC jumps across it on the discrete candidates), the run nearest to
/// the starting SOC is returned.
pub fn pmp(
    prep: &Prepared<'_>,
    s_max_g_per_j: f64,
    soc_tolerance: f64,
) -> Result<PmpRun, RulesError> {
    let run_at = |s: f64| {
        prep.run(&mut Ecms {
            equivalence_g_per_j: s,
        })
    };
    let (mut lo, mut hi) = (0.0, s_max_g_per_j);
    let mut best: Option<(f64, RuleRun)> = None;
    let mut iterations = 0;
    for _ in 0..40 {
        let s = 0.5 * (lo + hi);
        let run = run_at(s)?;
        iterations += 1;
        let miss = run.delta_soc;
        let better = best
            .as_ref()
            .is_none_or(|(_, b)| miss.abs() < b.delta_soc.abs());
        if miss > 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        if better {
            best = Some((s, run));
        }
        if miss.abs() <= soc_tolerance || hi - lo < 1e-9 * s_max_g_per_j {
            break;
        }
    }
    let (equivalence_g_per_j, run) =
        best.ok_or_else(|| RulesError::Derive("PMP: no run".to_string()))?;
    Ok(PmpRun {
        equivalence_g_per_j,
        iterations,
        run,
    })
}
