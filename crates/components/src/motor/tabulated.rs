//! `tabulated_motor`: a machine given as a measured efficiency map (ADVISOR-style).

use super::limits::{check_inertia_voltage, check_ranges, MAX_POWER_W, MAX_TORQUE_NM};
use super::{Motor, MotorMap};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::scale::{check_factor, times, Scale, Scaled};
use crate::table::{Curve, Map2};
use serde::{Deserialize, Serialize};

/// A motor from an efficiency map over speed × torque (incl. power electronics).
///
/// Torque breakpoints may cover both signs; if they are all >= 0 the map is mirrored for
/// generating. Efficiency converts to loss power: `T·ω·(1/η − 1)` motoring,
/// `|T·ω|·(1 − η)` generating, and the loss map is interpolated bilinearly.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TabulatedMotor {
    /// Where the tables come from (free text, e.g. the ADVISOR file and its licence); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Speed breakpoints, from 0, strictly increasing.
    pub speed_breakpoints_rad_s: Vec<f64>,
    /// Torque breakpoints, strictly increasing.
    pub torque_breakpoints_nm: Vec<f64>,
    /// `efficiency_map[i][j]` at speed `i`, torque `j`, each in (0, 1].
    pub efficiency_map: Vec<Vec<f64>>,
    /// Motoring torque limit at each speed breakpoint.
    pub max_torque_nm: Vec<f64>,
    /// Generating torque limit (positive) at each speed breakpoint; default: the motoring one.
    #[serde(default)]
    pub max_generating_torque_nm: Option<Vec<f64>>,
    /// Mechanical power limit; default: none beyond the torque curve.
    #[serde(default)]
    pub max_power_w: Option<f64>,
    /// Rotor inertia.
    pub inertia_kg_m2: f64,
    /// Rated DC voltage.
    pub rated_voltage_v: f64,
}

impl TabulatedMotor {
    /// Peak mechanical power of the map: the most of `max_torque_nm · ω` over the speed
    /// breakpoints, capped by `max_power_w`.
    pub fn peak_power_w(&self) -> f64 {
        let p = self
            .speed_breakpoints_rad_s
            .iter()
            .zip(&self.max_torque_nm)
            .map(|(w, t)| w * t)
            .fold(0.0, f64::max);
        self.max_power_w.map_or(p, |m| p.min(m))
    }

    /// The machine torque-scaled to a peak mechanical power, as ADVISOR's `mc_trq_scale`:
    /// torque breakpoints, torque limits and the power limit × s = `rated_power_w` / the
    /// map's peak power, speeds and the efficiency map unchanged (so the efficiency at
    /// s·T equals the measured one at T). Inertia × s too: a longer rotor of the same
    /// section, whose torque and inertia both grow with its length.
    pub fn with_rated_power(&self, rated_power_w: f64) -> Result<Scaled<Self>, FieldError> {
        let base = self.peak_power_w();
        check::positive("max_torque_nm (peak power of the map)", base)?;
        let s = check_factor("rated_power_w", rated_power_w / base)?;
        let part = Self {
            torque_breakpoints_nm: times(&self.torque_breakpoints_nm, s),
            max_torque_nm: times(&self.max_torque_nm, s),
            max_generating_torque_nm: self.max_generating_torque_nm.as_ref().map(|g| times(g, s)),
            max_power_w: self.max_power_w.map(|p| p * s),
            inertia_kg_m2: self.inertia_kg_m2 * s,
            ..self.clone()
        };
        Ok(Scaled {
            part,
            factor: s,
            what: "torque breakpoints, torque limits, power limit and inertia x s (efficiency map and speeds unchanged)",
        })
    }
}

#[typetag::serde(name = "tabulated_motor")]
impl Motor for TabulatedMotor {
    fn validate(&self) -> Result<(), FieldError> {
        self.map().map(|_| ())
    }

    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Motor>>, FieldError> {
        match *scale {
            Scale::RatedPowerW(p) => self.with_rated_power(p).map(|s| Scaled {
                part: Box::new(s.part) as Box<dyn Motor>,
                factor: s.factor,
                what: s.what,
            }),
            Scale::DisplacementL(_) | Scale::Modules(_) => Err(scale.refused("tabulated_motor")),
        }
    }

    fn rated_voltage_v(&self) -> f64 {
        self.rated_voltage_v
    }

    fn map(&self) -> Result<MotorMap, FieldError> {
        let eff = Map2::new(
            "efficiency_map",
            "speed_breakpoints_rad_s",
            self.speed_breakpoints_rad_s.clone(),
            "torque_breakpoints_nm",
            self.torque_breakpoints_nm.clone(),
            &self.efficiency_map,
            check::efficiency,
        )?;
        if self.speed_breakpoints_rad_s[0] != 0.0 {
            return Err(FieldError::new(
                "speed_breakpoints_rad_s[0]",
                "must be 0 (the map has to cover standstill)",
                self.speed_breakpoints_rad_s[0],
            ));
        }
        let t_last = self.torque_breakpoints_nm[self.torque_breakpoints_nm.len() - 1];
        if t_last < 0.0 {
            // All-generating maps leave zero torque outside the limits: the motor could never idle.
            return Err(FieldError::new(
                "torque_breakpoints_nm",
                "must reach torque >= 0 (the map has to cover zero torque)",
                format!("last breakpoint {t_last}"),
            ));
        }
        let n = self.speed_breakpoints_rad_s.len();
        check::len(
            "max_torque_nm",
            self.max_torque_nm.len(),
            n,
            "speed breakpoint",
        )?;
        for (i, t) in self.max_torque_nm.iter().enumerate() {
            check::non_negative(&format!("max_torque_nm[{i}]"), *t)?;
        }
        let gen = self
            .max_generating_torque_nm
            .clone()
            .unwrap_or_else(|| self.max_torque_nm.clone());
        check::len("max_generating_torque_nm", gen.len(), n, "speed breakpoint")?;
        for (i, t) in gen.iter().enumerate() {
            check::non_negative(&format!("max_generating_torque_nm[{i}]"), *t)?;
        }
        if let Some(p) = self.max_power_w {
            check::positive("max_power_w", p)?;
        }
        check::positive("inertia_kg_m2", self.inertia_kg_m2)?;
        check::positive("rated_voltage_v", self.rated_voltage_v)?;
        check_ranges(
            &self.speed_breakpoints_rad_s,
            &self.max_torque_nm,
            "max_torque_nm",
        )?;
        check::all_in("max_generating_torque_nm", &gen, 0.0, MAX_TORQUE_NM, "N·m")?;
        for (i, row) in self.efficiency_map.iter().enumerate() {
            // A tiny efficiency makes the loss T·ω·(1/η − 1) infinite.
            check::all_in(&format!("efficiency_map[{i}]"), row, 0.01, 1.0, "")?;
        }
        check::all_in(
            "torque_breakpoints_nm",
            &self.torque_breakpoints_nm,
            -MAX_TORQUE_NM,
            MAX_TORQUE_NM,
            "N·m",
        )?;
        if let Some(p) = self.max_power_w {
            check::positive_up_to("max_power_w", p, MAX_POWER_W, "W")?;
        }
        check_inertia_voltage(self.inertia_kg_m2, self.rated_voltage_v)?;

        let ws = self.speed_breakpoints_rad_s.clone();
        let mut ts = self.torque_breakpoints_nm.clone();
        let mirrored = ts[0] >= 0.0;
        if mirrored {
            let neg: Vec<f64> = ts.iter().rev().filter(|t| **t > 0.0).map(|t| -t).collect();
            ts = neg.into_iter().chain(ts).collect();
        }
        let loss = Map2::from_fn(ws.clone(), ts, |w, t| {
            let e = eff
                .eval(w, if mirrored { t.abs() } else { t })
                .unwrap_or(1.0);
            let pm = (t * w).abs();
            if t > 0.0 {
                pm * (1.0 / e - 1.0)
            } else {
                pm * (1.0 - e)
            }
        });
        Ok(MotorMap {
            loss_w: loss,
            max_torque_nm: Curve::new("max_torque_nm", ws.clone(), self.max_torque_nm.clone())?,
            max_generating_torque_nm: Curve::new("max_generating_torque_nm", ws, gen)?,
            max_power_w: self.max_power_w.unwrap_or(f64::INFINITY),
            inertia_kg_m2: self.inertia_kg_m2,
        })
    }
}

inventory::submit! {
    Kind { tag: "tabulated_motor", role: "motor", summary: "motor from a measured efficiency map over speed x torque, with torque limits" }
}
