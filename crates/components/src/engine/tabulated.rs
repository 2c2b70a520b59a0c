//! `tabulated_engine`: an engine given as measured tables (ADVISOR-style fuel map).

use super::{Engine, EngineMap, FuelBasis};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::scale::{check_factor, times, times2, Scale, Scaled};
use crate::table::{Curve, Map2};
use serde::{Deserialize, Serialize};

/// An engine from measured data: fuel rate on a speed × torque grid, WOT and drag curves.
///
/// Operating points outside the grid are infeasible; add a zero-torque column to the map if
/// the engine is to idle through it, or give `idle_fuel_g_s`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TabulatedEngine {
    /// Where the tables come from (free text, e.g. the ADVISOR file and its licence); not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Speed breakpoints, strictly increasing.
    pub speed_breakpoints_rad_s: Vec<f64>,
    /// Torque breakpoints, strictly increasing.
    pub torque_breakpoints_nm: Vec<f64>,
    /// `fuel_map_g_s[i][j]`: fuel flow at speed `i`, torque `j`; finite and >= 0.
    pub fuel_map_g_s: Vec<Vec<f64>>,
    /// Wide-open-throttle torque at each speed breakpoint.
    pub wot_torque_nm: Vec<f64>,
    /// Closed-throttle drag torque (positive) at each speed breakpoint.
    pub drag_torque_nm: Vec<f64>,
    /// Share of the drag left when cylinder idling is active, in (0, 1]; 1 without it.
    #[serde(default = "one")]
    pub cylinder_idling_drag_factor: f64,
    /// Crank and flywheel inertia.
    pub inertia_kg_m2: f64,
    /// Lower heating value of the fuel.
    #[serde(default = "gasoline_lhv")]
    pub lhv_j_g: f64,
    /// Fuel density.
    #[serde(default = "gasoline_density")]
    pub fuel_density_kg_l: f64,
    /// Idle speed (inside the speed range).
    pub idle_speed_rad_s: f64,
    /// Fuel flow when idling; default: the map at zero torque and idle speed.
    #[serde(default)]
    pub idle_fuel_g_s: Option<f64>,
    /// What the map's cells above the full-load curve mean: measured values, or
    /// placeholders (some ADVISOR maps repeat the full-load fuel rate there, so
    /// interpolating towards them understates the fuel near full load).
    #[serde(default, skip_serializing_if = "AboveWot::is_as_given")]
    pub fuel_above_wot: AboveWot,
    /// What the engine burns below the map's lowest torque column (at light load, where
    /// many maps stop above zero torque): nothing it can run (the map as given), or the
    /// fuel rate continued linearly in torque down to zero (the Willans line).
    #[serde(default, skip_serializing_if = "BelowMap::is_as_given")]
    pub fuel_below_map: BelowMap,
    /// Swept volume the tables were measured at; needed to scale the engine to another
    /// displacement. Not used in computing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displacement_l: Option<f64>,
}

/// How a fuel map's cells above the full-load torque are read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AboveWot {
    /// As the map gives them.
    #[default]
    AsGiven,
    /// Placeholders: replaced by the linear continuation, along torque, of the two
    /// highest cells of the row at or below full load.
    Extrapolated,
}

impl AboveWot {
    fn is_as_given(&self) -> bool {
        *self == AboveWot::AsGiven
    }
}

/// How a fuel map is read below its lowest torque breakpoint.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BelowMap {
    /// Outside the map: torques below the lowest breakpoint cannot be run.
    #[default]
    AsGiven,
    /// A zero-torque column is added, each row continued linearly (the Willans line through
    /// its two lowest cells, never below zero fuel), so light loads burn what the trend of
    /// the measured cells says.
    Extrapolated,
}

impl BelowMap {
    fn is_as_given(&self) -> bool {
        *self == BelowMap::AsGiven
    }
}

impl TabulatedEngine {
    /// The fuel map as the power flow reads it (see [`AboveWot`]); the file's own values
    /// where the shapes do not fit (the checks name those).
    fn fuel_rows(&self) -> std::borrow::Cow<'_, [Vec<f64>]> {
        let (ts, wot) = (&self.torque_breakpoints_nm, &self.wot_torque_nm);
        let fits = wot.len() == self.fuel_map_g_s.len()
            && self.fuel_map_g_s.iter().all(|r| r.len() == ts.len());
        match self.fuel_above_wot {
            AboveWot::Extrapolated if fits => {}
            AboveWot::Extrapolated | AboveWot::AsGiven => {
                return std::borrow::Cow::Borrowed(&self.fuel_map_g_s[..])
            }
        }
        let mut rows = self.fuel_map_g_s.clone();
        for (row, w) in rows.iter_mut().zip(wot) {
            let a = ts.partition_point(|t| t <= w);
            if a < 2 {
                continue;
            }
            let (t1, t0) = (ts[a - 1], ts[a - 2]);
            let slope = (row[a - 1] - row[a - 2]) / (t1 - t0);
            for j in a..ts.len() {
                row[j] = (row[a - 1] + slope * (ts[j] - t1)).max(0.0);
            }
        }
        std::borrow::Cow::Owned(rows)
    }
}

impl TabulatedEngine {
    /// The torque breakpoints and rows with the zero-torque column [`BelowMap::Extrapolated`]
    /// adds; the map as given where it already reaches zero or its shape does not fit.
    fn with_zero_torque(&self, mut rows: Vec<Vec<f64>>) -> (Vec<f64>, Vec<Vec<f64>>) {
        let ts = &self.torque_breakpoints_nm;
        let fits = ts.len() >= 2 && rows.iter().all(|r| r.len() == ts.len());
        if self.fuel_below_map == BelowMap::AsGiven || !fits || ts[0] <= 0.0 {
            return (ts.clone(), rows);
        }
        for row in &mut rows {
            let slope = (row[1] - row[0]) / (ts[1] - ts[0]);
            row.insert(0, (row[0] - slope * ts[0]).max(0.0));
        }
        let mut torques = vec![0.0];
        torques.extend_from_slice(ts);
        (torques, rows)
    }
}

/// Plausible limits shared by the engine kinds: beyond them a value is a typo or a unit
/// mix-up (a ship's engine aside), and the power flow would give inf or NaN, not an error.
pub(crate) const MAX_SPEED_RAD_S: f64 = 2000.0;
/// Largest torque (N·m).
pub(crate) const MAX_TORQUE_NM: f64 = 10_000.0;
/// Largest fuel flow (g/s): a 1 MW engine at 20 % efficiency burns about 110 g/s.
pub(crate) const MAX_FUEL_G_S: f64 = 1000.0;

/// Heating value and density of a real fuel (gasoline 44 000 J/g and 0.745 kg/l; hydrogen
/// 120 000 J/g).
pub(crate) fn check_fuel(lhv_j_g: f64, density_kg_l: f64) -> Result<(), FieldError> {
    check::range("lhv_j_g", lhv_j_g, 1000.0, 200_000.0, "J/g")?;
    check::range("fuel_density_kg_l", density_kg_l, 0.05, 2.0, "kg/l")
}

/// An engine's speed range: `min_speed_rad_s` from `lowest_rad_s` (where the kind's map may
/// start) to [`MAX_SPEED_RAD_S`], `max_speed_rad_s` above it and no higher, the idle speed
/// within. One check for the kinds given by a speed range instead of breakpoints.
pub(crate) fn check_speed_range(
    min_rad_s: f64,
    idle_rad_s: f64,
    max_rad_s: f64,
    lowest_rad_s: f64,
) -> Result<(), FieldError> {
    check::range(
        "min_speed_rad_s",
        min_rad_s,
        lowest_rad_s,
        MAX_SPEED_RAD_S,
        "rad/s",
    )?;
    check::range(
        "max_speed_rad_s",
        max_rad_s,
        lowest_rad_s,
        MAX_SPEED_RAD_S,
        "rad/s",
    )?;
    if max_rad_s <= min_rad_s {
        return Err(FieldError::new(
            "max_speed_rad_s",
            format!("must exceed min_speed_rad_s ({min_rad_s})"),
            max_rad_s,
        ));
    }
    check::within("idle_speed_rad_s", idle_rad_s, min_rad_s, max_rad_s)
}

fn one() -> f64 {
    1.0
}
pub(crate) fn gasoline_lhv() -> f64 {
    44_000.0
}
pub(crate) fn gasoline_density() -> f64 {
    0.745
}

/// What [`TabulatedEngine`]'s displacement scaling multiplies.
const SCALED: &str = "torque breakpoints, fuel map, WOT and drag torque, idle fuel and inertia x s (equal BMEP, equal speeds)";

impl TabulatedEngine {
    /// The engine at `displacement_l` at equal BMEP, as ADVISOR's `fc_trq_scale`: every
    /// torque and fuel flow × s = new / measured displacement, the speeds unchanged, so the
    /// efficiency map over (speed, BMEP) is the same. Inertia × s as well (ADVISOR's own
    /// convention where it scales one, `fc_inertia = 0.1·fc_pwr_scale`, e.g. `FC_CI37`).
    pub fn with_displacement(&self, displacement_l: f64) -> Result<Scaled<Self>, FieldError> {
        let base = self.displacement_l.ok_or_else(|| {
            FieldError::new(
                "displacement_l",
                "is needed to scale the engine by displacement (the part does not give it)",
                "none",
            )
        })?;
        check::positive("displacement_l", base)?;
        let s = check_factor("displacement_l", displacement_l / base)?;
        let part = Self {
            torque_breakpoints_nm: times(&self.torque_breakpoints_nm, s),
            fuel_map_g_s: times2(&self.fuel_map_g_s, s),
            wot_torque_nm: times(&self.wot_torque_nm, s),
            drag_torque_nm: times(&self.drag_torque_nm, s),
            inertia_kg_m2: self.inertia_kg_m2 * s,
            idle_fuel_g_s: self.idle_fuel_g_s.map(|f| f * s),
            displacement_l: Some(displacement_l),
            ..self.clone()
        };
        Ok(Scaled {
            part,
            factor: s,
            what: SCALED,
        })
    }
}

#[typetag::serde(name = "tabulated_engine")]
impl Engine for TabulatedEngine {
    fn validate(&self) -> Result<(), FieldError> {
        self.map().map(|_| ())
    }

    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Engine>>, FieldError> {
        match *scale {
            Scale::DisplacementL(d) => self.with_displacement(d).map(|s| Scaled {
                part: Box::new(s.part) as Box<dyn Engine>,
                factor: s.factor,
                what: s.what,
            }),
            Scale::RatedPowerW(_) | Scale::Modules(_) => Err(scale.refused("tabulated_engine")),
        }
    }

    fn map(&self) -> Result<EngineMap, FieldError> {
        let (torques, rows) = self.with_zero_torque(self.fuel_rows().into_owned());
        let fuel = Map2::new(
            "fuel_map_g_s",
            "speed_breakpoints_rad_s",
            self.speed_breakpoints_rad_s.clone(),
            "torque_breakpoints_nm",
            torques,
            &rows,
            |p, v| {
                if !(v.is_finite() && v >= 0.0) {
                    Err(FieldError::new(p, "fuel rate must be finite and >= 0", v))
                } else {
                    check::range(p, v, 0.0, MAX_FUEL_G_S, "g/s")
                }
            },
        )?;
        check::all_in(
            "speed_breakpoints_rad_s",
            &self.speed_breakpoints_rad_s,
            0.0,
            MAX_SPEED_RAD_S,
            "rad/s",
        )?;
        check::range(
            "speed_breakpoints_rad_s[0]",
            self.speed_breakpoints_rad_s[0],
            1.0,
            MAX_SPEED_RAD_S,
            "rad/s",
        )?;
        check::all_in(
            "torque_breakpoints_nm",
            &self.torque_breakpoints_nm,
            -MAX_TORQUE_NM,
            MAX_TORQUE_NM,
            "N·m",
        )?;
        check::positive(
            "speed_breakpoints_rad_s[0]",
            self.speed_breakpoints_rad_s[0],
        )?;
        let n = self.speed_breakpoints_rad_s.len();
        check::len(
            "wot_torque_nm",
            self.wot_torque_nm.len(),
            n,
            "speed breakpoint",
        )?;
        check::len(
            "drag_torque_nm",
            self.drag_torque_nm.len(),
            n,
            "speed breakpoint",
        )?;
        for (i, t) in self.wot_torque_nm.iter().enumerate() {
            check::positive(&format!("wot_torque_nm[{i}]"), *t)?;
        }
        for (i, t) in self.drag_torque_nm.iter().enumerate() {
            check::non_negative(&format!("drag_torque_nm[{i}]"), *t)?;
        }
        check::all_in(
            "wot_torque_nm",
            &self.wot_torque_nm,
            0.0,
            MAX_TORQUE_NM,
            "N·m",
        )?;
        check::all_in(
            "drag_torque_nm",
            &self.drag_torque_nm,
            0.0,
            MAX_TORQUE_NM,
            "N·m",
        )?;
        check::positive_up_to("inertia_kg_m2", self.inertia_kg_m2, 100.0, "kg·m²")?;
        check_fuel(self.lhv_j_g, self.fuel_density_kg_l)?;
        if let Some(d) = self.displacement_l {
            check::positive_up_to("displacement_l", d, 50.0, "l")?;
        }
        check::efficiency(
            "cylinder_idling_drag_factor",
            self.cylinder_idling_drag_factor,
        )?;
        check::positive("inertia_kg_m2", self.inertia_kg_m2)?;
        check::positive("lhv_j_g", self.lhv_j_g)?;
        check::positive("fuel_density_kg_l", self.fuel_density_kg_l)?;
        let (lo, hi) = (
            self.speed_breakpoints_rad_s[0],
            self.speed_breakpoints_rad_s[n - 1],
        );
        check::within("idle_speed_rad_s", self.idle_speed_rad_s, lo, hi)?;
        let xs = self.speed_breakpoints_rad_s.clone();
        let wot = Curve::new("wot_torque_nm", xs.clone(), self.wot_torque_nm.clone())?;
        let drag = Curve::new("drag_torque_nm", xs.clone(), self.drag_torque_nm.clone())?;
        let cis: Vec<f64> = self
            .drag_torque_nm
            .iter()
            .map(|t| t * self.cylinder_idling_drag_factor)
            .collect();
        let drag_cis = Curve::new("drag_torque_nm", xs, cis)?;
        let idle_fuel = match self.idle_fuel_g_s {
            Some(f) => {
                check::non_negative("idle_fuel_g_s", f)?;
                check::range("idle_fuel_g_s", f, 0.0, MAX_FUEL_G_S, "g/s")?;
                f
            }
            None => fuel.eval(self.idle_speed_rad_s, 0.0).ok_or_else(|| {
                FieldError::new(
                    "idle_fuel_g_s",
                    "is required when the fuel map has no zero-torque point at idle speed",
                    "none",
                )
            })?,
        };
        Ok(EngineMap {
            fuel_g_s: fuel,
            wot_nm: wot,
            drag_nm: drag,
            drag_cis_nm: drag_cis,
            inertia_kg_m2: self.inertia_kg_m2,
            lhv_j_g: self.lhv_j_g,
            fuel_density_kg_l: self.fuel_density_kg_l,
            idle_speed_rad_s: self.idle_speed_rad_s,
            idle_fuel_g_s: idle_fuel,
            fuel_basis: FuelBasis::SpeedTorque,
        })
    }
}

inventory::submit! {
    Kind { tag: "tabulated_engine", role: "engine", summary: "engine from measured tables: fuel map (g/s) over speed x torque, WOT and drag curves" }
}
