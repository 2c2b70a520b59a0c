//! An efficiency curve over the fraction of a component's peak power (FASTSim 3.1's
//! `eff_interp_from_pwr_out` and `eff_interp_achieved`), and the geometric grids the
//! power-efficiency kinds tabulate it on.
//!
//! A curve over power alone has no speed, but the power flow reads maps over speed × torque.
//! On geometric speed and torque grids with the same step `s`, every node's power is
//! `ω_0·T_0·(1+s)^(i+j)`, so every cell spans the same relative power range wherever it is:
//! the bilinear map reproduces the curve to the same relative accuracy at 700 W and at 100 kW
//! (a uniform torque grid would be coarse at high speed and light load).

use crate::error::{check, FieldError};
use crate::table::Map2;

/// Efficiency η over the fraction of peak power `x = |P| / P_max`, linear between nodes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PowerCurve {
    fractions: Vec<f64>,
    efficiencies: Vec<f64>,
}

impl PowerCurve {
    /// Checks the nodes: `fractions` strictly increasing from 0 to 1 (FASTSim's grids span the
    /// whole power range and FASTSim refuses to extrapolate), each efficiency in (0, `max_eff`].
    pub(crate) fn new(
        fractions: &[f64],
        efficiencies: &[f64],
        max_eff: f64,
    ) -> Result<Self, FieldError> {
        check::breakpoints("power_fractions", fractions)?;
        check::len(
            "efficiencies",
            efficiencies.len(),
            fractions.len(),
            "power fraction",
        )?;
        if fractions[0] != 0.0 {
            return Err(FieldError::new(
                "power_fractions[0]",
                "must be 0 (the curve has to cover light load)",
                fractions[0],
            ));
        }
        let last = fractions.len() - 1;
        if (fractions[last] - 1.0).abs() > 1e-9 {
            return Err(FieldError::new(
                format!("power_fractions[{last}]"),
                "must be 1 (the curve has to reach peak power)",
                fractions[last],
            ));
        }
        for (i, e) in efficiencies.iter().enumerate() {
            let path = format!("efficiencies[{i}]");
            check::efficiency(&path, *e)?;
            check::range(&path, *e, 0.0, max_eff, "")?;
        }
        Ok(Self {
            fractions: fractions.to_vec(),
            efficiencies: efficiencies.to_vec(),
        })
    }

    /// η at a fraction of peak power, held at the end values outside [0, 1].
    pub(crate) fn efficiency(&self, fraction: f64) -> f64 {
        let xs = &self.fractions;
        let x = fraction.clamp(0.0, 1.0);
        let (i, f) = interp::segment(xs, x);
        interp::lerp(self.efficiencies[i], self.efficiencies[i + 1], f)
    }

    /// Checks that input power `P/η(P)` rises with output power `P` on every segment: on a
    /// segment η = a + b·P, and `P/(a + b·P)` rises exactly where its intercept `a` > 0.
    /// Where it does not, more output would cost less input, which no real component does.
    pub(crate) fn check_input_rises(&self) -> Result<(), FieldError> {
        let (xs, es) = (&self.fractions, &self.efficiencies);
        for k in 0..xs.len() - 1 {
            let slope = (es[k + 1] - es[k]) / (xs[k + 1] - xs[k]);
            let intercept = es[k] - slope * xs[k];
            if intercept <= 0.0 {
                return Err(FieldError::new(
                    format!("efficiencies[{}]", k + 1),
                    format!(
                        "rises faster than power from fraction {} to {}: input power P/η would fall as P rises",
                        xs[k],
                        xs[k + 1]
                    ),
                    es[k + 1],
                ));
            }
        }
        Ok(())
    }
}

/// `lo, lo·q, lo·q², …, hi` with `q <= 1 + step` (`n` equal ratios, the last node exactly `hi`).
pub(crate) fn geometric(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi / lo).ln() / (1.0 + step).ln()).ceil().max(1.0) as usize;
    let mut xs: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / n as f64))
        .collect();
    xs.push(hi);
    xs
}

/// Which side of zero torque a tabulated curve covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Torques {
    /// Zero and driving torques only (an engine).
    Driving,
    /// Braking and driving torques, mirrored about zero (a machine).
    BothWays,
}

/// Tabulates a function of power on `speeds` × a geometric torque grid of relative `step`
/// from the torque of [`LOWEST_POWER_SHARE`] of `max_power_w` at the top speed up to
/// `max_torque_nm` (mirrored below zero for [`Torques::BothWays`]), with zero torque as a node
/// whose value is `at_zero_torque` (an engine's idle fuel is not its curve's value at zero
/// power). Every other node is `at_power(ω·T)`.
pub(crate) fn tabulate(
    speeds: Vec<f64>,
    max_power_w: f64,
    max_torque_nm: f64,
    step: f64,
    sides: Torques,
    at_zero_torque: f64,
    at_power: impl Fn(f64) -> f64,
) -> Map2 {
    let top_speed = speeds.last().copied().unwrap_or(1.0);
    let t_lo = (LOWEST_POWER_SHARE * max_power_w / top_speed).min(0.5 * max_torque_nm);
    let up = geometric(t_lo, max_torque_nm, step);
    let mut torques: Vec<f64> = match sides {
        Torques::Driving => Vec::new(),
        Torques::BothWays => up.iter().rev().map(|t| -t).collect(),
    };
    torques.push(0.0);
    torques.extend(up);
    Map2::from_fn(speeds, torques, |w, t| {
        if t == 0.0 {
            at_zero_torque
        } else {
            at_power(w * t)
        }
    })
}

/// Range of the grid step (relative): below, maps of millions of nodes; above, cells so coarse
/// that the curve's shape is lost.
pub(crate) fn check_step(step: f64) -> Result<(), FieldError> {
    check::range("map_step", step, 0.002, 0.2, "")
}

/// Power of the lowest non-zero torque node at the highest speed, as a share of peak power:
/// below it a map is linear from zero torque, which misses how η changes over that range
/// (13 W of a 130 kW engine: FASTSim's first node above zero is at 0.5 %).
const LOWEST_POWER_SHARE: f64 = 1e-4;

/// A node's power is clamped here (a multiple of peak power): any cell with a node beyond it
/// lies wholly above full load for a step up to 0.2 (its lowest corner is above
/// `2 / 1.2² · P_max`), so the clamp changes no feasible point and keeps the map's values
/// within the plausible fuel and loss ranges.
pub(crate) const CLAMP_POWER_SHARE: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_grid_has_equal_ratios_and_exact_ends() {
        let xs = geometric(10.0, 1000.0, 0.02);
        assert_eq!(xs[0], 10.0);
        assert_eq!(*xs.last().unwrap(), 1000.0);
        for w in xs.windows(2) {
            assert!(w[1] / w[0] <= 1.02 + 1e-12 && w[1] > w[0], "{w:?}");
        }
    }

    #[test]
    fn falling_input_power_is_refused() {
        // From 10 % to 20 % of peak power η goes 0.1 -> 0.35: input 1.0 -> 0.57 (× P_max).
        let c = PowerCurve::new(&[0.0, 0.1, 0.2, 1.0], &[0.1, 0.1, 0.35, 0.3], 1.0).unwrap();
        let e = c.check_input_rises().unwrap_err().to_string();
        assert!(e.contains("efficiencies[2]") && e.contains("fall"), "{e}");
        let ok = PowerCurve::new(&[0.0, 0.1, 0.2, 1.0], &[0.1, 0.2, 0.35, 0.3], 1.0).unwrap();
        assert!(ok.check_input_rises().is_ok());
    }
}
