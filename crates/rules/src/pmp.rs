//! Pontryagin's minimum principle, offline: the constant costate (equivalence factor) found
//! by shooting so that the forward run ends at its starting SOC, and the run at that factor.
//!
//! The final SOC rises with the factor, but not always smoothly. At the costate many steps
//! of a cycle can tie between two choices (the Prius on NEDC: a 70 km/h cruise driven
//! electrically or charging), and with the stored power priced at the actual SOC, as ECMS
//! prices it, a tie feeds on itself: a lower SOC makes discharging look cheaper still, so
//! the one step where the tie first breaks decides the run, and the final SOC jumps across
//! the start between two adjacent floats (−0.024 to +0.148). Where the bisection meets such
//! a jump the shooting prices the stored power at the start SOC instead, as a constant
//! costate assumes (battery losses that do not depend on the SOC; the DP evaluates the
//! battery there too): alike steps then flip together at one factor, and the shooting
//! selects the upper choice up to a switch step and the lower after it, the switch step
//! bisected so the run ends at its start. That is the discrete counterpart of a singular
//! arc, where the Hamiltonian leaves the control open and the boundary condition decides it
//! (A. E. Bryson, Y.-C. Ho, *Applied Optimal Control*, 1975, ch. 8): both choices minimise
//! the Hamiltonian at the costate to within the bracket's width (10⁻⁹ of `s_max`), so the
//! mixture is as optimal as either. The fuel is always the step's own at the actual SOC.
//!
//! A probe that drains the battery to the window's lower end and then meets a step the car
//! cannot drive without it says its factor is too low (and one that fills the battery and
//! cannot brake, too high), so the bisection goes on where a probe fails that way.

use crate::context::{Context, Decision};
use crate::ecms::minimise_priced;
use crate::error::RulesError;
use crate::simulate::{Prepared, RuleRun};
use drivetrain::StepModel;

/// The PMP result: the costate found and the run at it.
#[derive(Debug, Clone)]
pub struct PmpRun {
    /// The equivalence factor (costate) found, g/J (with a switch: the factor before it).
    pub equivalence_g_per_j: f64,
    /// Shooting runs made (bisection on the factor, then on the switch step).
    pub iterations: usize,
    /// The forward run at that factor.
    pub run: RuleRun,
    /// Where the final SOC jumps across the start at the costate: the switch that closes
    /// the gap; `None` when one factor alone ends within the tolerance (or nothing does).
    pub switch: Option<PmpSwitch>,
    /// Whether the run ends within the tolerance of its starting SOC.
    pub converged: bool,
    /// Why not, when it does not: the bracket and the nearest run.
    pub unconverged_reason: Option<String>,
}

impl PmpRun {
    /// The run if it ends within the tolerance, else the error that says why not.
    pub fn into_converged(self) -> Result<PmpRun, RulesError> {
        match self.unconverged_reason {
            None => Ok(self),
            Some(why) => Err(RulesError::Pmp(why)),
        }
    }
}

/// A switch between the two sides of the costate's jump.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PmpSwitch {
    /// First step that takes the lower factor's minimiser.
    pub step: usize,
    /// The factor before the switch (the bracket's upper end: charges more), g/J.
    pub before_g_per_j: f64,
    /// The factor from the switch on (the bracket's lower end), g/J.
    pub after_g_per_j: f64,
}

/// Bisection steps on the factor.
const FACTOR_STEPS: usize = 40;
/// A probe that fails this near an end of the SOC window failed for want of charge (or of
/// room for it): the battery had too little left to help with the step.
const WINDOW_END_SOC: f64 = 0.005;

/// One shooting run: how far from the start SOC it ended (±∞ for a probe that emptied or
/// filled the battery and then met a step it could not drive).
struct Shooting<'p, 'a> {
    prep: &'p Prepared<'a>,
    /// The SOC the stored power is priced at (`None`: the actual SOC, as ECMS prices it).
    price_soc: Option<f64>,
    runs: usize,
    /// The run nearest to the start SOC so far, with its factor and switch.
    best: Option<(f64, Option<PmpSwitch>, RuleRun)>,
}

impl Shooting<'_, '_> {
    /// Runs the minimiser at `factor(k)` and returns the miss.
    fn shoot(
        &mut self,
        s: f64,
        switch: Option<PmpSwitch>,
        factor: &dyn Fn(usize) -> f64,
    ) -> Result<f64, RulesError> {
        self.runs += 1;
        let price_soc = self.price_soc;
        let mut decide = |ctx: &Context, step: &dyn StepModel| -> Decision {
            minimise_priced(ctx, step, factor(ctx.k), price_soc)
        };
        let run = match self.prep.run_with("pmp", &mut decide) {
            Ok(run) => run,
            Err(e) => {
                let end = match &e {
                    RulesError::NoFeasiblePoint { soc, .. } => self.at_window_end(*soc),
                    _ => None,
                };
                return end.ok_or(e);
            }
        };
        let miss = run.delta_soc;
        let nearer = self
            .best
            .as_ref()
            .is_none_or(|(_, _, b)| miss.abs() < b.delta_soc.abs());
        if nearer {
            self.best = Some((s, switch, run));
        }
        Ok(miss)
    }

    /// −∞ near the window's lower end, +∞ near its upper end, else `None`.
    fn at_window_end(&self, soc: f64) -> Option<f64> {
        let b = self.prep.car().battery()?;
        let margin = WINDOW_END_SOC;
        if soc <= b.soc_min + margin {
            Some(f64::NEG_INFINITY)
        } else if soc >= b.soc_max - margin {
            Some(f64::INFINITY)
        } else {
            None
        }
    }
}

/// Shoots on the equivalence factor over `[0, s_max]` (g/J) until the run ends within
/// `soc_tolerance` of its starting SOC: a larger factor charges more, so the final SOC rises
/// with it, and bisection brackets the root. First with the stored power priced at the
/// actual SOC, as ECMS prices it; where the final SOC jumps across the start at the
/// bracket's factor, again with it priced at the start SOC, and the switch step between the
/// jump's two sides bisected too (module notes). Where nothing ends within the tolerance,
/// the run nearest to the starting SOC is returned with `converged: false` and the reason
/// ([`PmpRun::into_converged`] makes that an error); an error where no run ends at all.
pub fn pmp(
    prep: &Prepared<'_>,
    s_max_g_per_j: f64,
    soc_tolerance: f64,
) -> Result<PmpRun, RulesError> {
    let mut shot = Shooting {
        prep,
        price_soc: None,
        runs: 0,
        best: None,
    };
    let near = |shot: &Shooting<'_, '_>| {
        shot.best
            .as_ref()
            .is_some_and(|(_, _, r)| r.delta_soc.abs() <= soc_tolerance)
    };
    let mut bracket = bisect(&mut shot, s_max_g_per_j, soc_tolerance)?;
    if !near(&shot) && bracket.jumps() {
        // The stored power priced at the actual SOC, a tie feeds on itself (a lower SOC
        // makes discharging look cheaper still) and one step's choice decides the whole
        // run; priced at the start SOC, as a constant costate assumes (losses that do not
        // depend on the SOC), alike steps flip together and a switch can split them.
        shot.price_soc = Some(prep.soc_start());
        bracket = bisect(&mut shot, s_max_g_per_j, soc_tolerance)?;
        if !near(&shot) && bracket.jumps() {
            switch_between(&mut shot, (bracket.lo, bracket.hi), soc_tolerance)?;
        }
    }
    let Bracket {
        hi, below, above, ..
    } = bracket;
    let converged = near(&shot);
    let runs = shot.runs;
    let Some((s, switch, run)) = shot.best else {
        return Err(RulesError::Pmp(format!(
            "no factor in [0, {s_max_g_per_j:e}] g/J drives the cycle: every run empties or fills the battery and then meets a step the car cannot drive"
        )));
    };
    let unconverged_reason = (!converged).then(|| {
        let gap = if below.is_nan() || above.is_nan() {
            format!("the bracket [0, {s_max_g_per_j:e}] g/J does not hold the costate (every run ends on one side)")
        } else {
            format!(
                "the final SOC jumps from {below:+.4} to {above:+.4} at s = {hi:.6e} g/J{}",
                switch.map_or(String::new(), |w| format!(
                    ", and the best switch between the two sides (step {}) still leaves one step's battery energy",
                    w.step
                ))
            )
        };
        format!(
            "no run ends within {soc_tolerance} of the start SOC: {gap}; the nearest ends {:+.4} off",
            run.delta_soc
        )
    });
    Ok(PmpRun {
        equivalence_g_per_j: s,
        iterations: runs,
        run,
        switch,
        converged,
        unconverged_reason,
    })
}

/// Where the bisection on the factor ended: the bracket and the misses at its ends (NaN
/// where that end was never run, ±∞ where its run stopped at an end of the SOC window).
#[derive(Debug, Clone, Copy)]
struct Bracket {
    lo: f64,
    hi: f64,
    below: f64,
    above: f64,
}

impl Bracket {
    /// Whether both ends ran to the end of the cycle, on both sides of the start SOC.
    fn jumps(&self) -> bool {
        self.below.is_finite() && self.above.is_finite()
    }
}

/// Bisection on the factor over `[0, s_max]` until a run ends within the tolerance or the
/// bracket is 10⁻⁹ of `s_max` wide.
fn bisect(
    shot: &mut Shooting<'_, '_>,
    s_max: f64,
    soc_tolerance: f64,
) -> Result<Bracket, RulesError> {
    let mut b = Bracket {
        lo: 0.0,
        hi: s_max,
        below: f64::NAN,
        above: f64::NAN,
    };
    for _ in 0..FACTOR_STEPS {
        let s = 0.5 * (b.lo + b.hi);
        let miss = shot.shoot(s, None, &|_| s)?;
        if miss > 0.0 {
            (b.hi, b.above) = (s, miss);
        } else {
            (b.lo, b.below) = (s, miss);
        }
        if miss.abs() <= soc_tolerance || b.hi - b.lo < 1e-9 * s_max {
            break;
        }
    }
    Ok(b)
}

/// Bisects the switch step between the bracket's upper factor (before it) and lower factor
/// (from it on): switching at step 0 is the lower factor's run (ending below the start
/// SOC), at the last step the upper's (above).
fn switch_between(
    shot: &mut Shooting<'_, '_>,
    (lo, hi): (f64, f64),
    soc_tolerance: f64,
) -> Result<(), RulesError> {
    let (mut k_lo, mut k_hi) = (0, shot.prep.cycle().n_steps());
    while k_hi - k_lo > 1 {
        let step = k_lo + (k_hi - k_lo) / 2;
        let switch = PmpSwitch {
            step,
            before_g_per_j: hi,
            after_g_per_j: lo,
        };
        let miss = shot.shoot(hi, Some(switch), &|k| if k < step { hi } else { lo })?;
        if miss > 0.0 {
            k_hi = step;
        } else {
            k_lo = step;
        }
        if miss.abs() <= soc_tolerance {
            break;
        }
    }
    Ok(())
}
