//! `willans_engine`: a physical (Willans-line) SI engine model that generates its own map.
//!
//! Fuel power follows the Willans form used by Guzzella & Sciarretta (*Vehicle Propulsion
//! Systems*, 3rd ed., §4.2): the fuel has to cover the brake torque plus friction and pumping,
//! at an indicated efficiency `e`:
//!
//! `m_dot · LHV = (T + T_fric(ω) + T_pump(ω, T)) · ω / e(ω, T)`
//!
//! * friction mean effective pressure (Chen–Flynn form) `fmep = c0 + c1·ω + c2·ω²`,
//!   `T_fric = fmep · V_d / (4π)` (four-stroke);
//! * pumping `T_pump = (p0 + p1·ω) · (1 − T/T_wot) · V_d / (4π)`: throttling losses fall as
//!   the throttle opens;
//! * `e = e0 · (1 − k_slow · exp(−ω/ω_slow)) · (1 − k_enr · r²)`, `r` the share of the load
//!   above `enrichment_start` of WOT: heat losses at low speed and enrichment near WOT;
//! * closed-throttle drag: `T_fric + pmep_closed · V_d/(4π)`; cylinder idling removes the
//!   share `cylinder_idling_pumping_reduction` of the pumping part.
//!
//! Torques scale with displacement at equal mean effective pressures, so a larger engine of
//! the same design is the same file with another `displacement_l` (`scale_wot_with_displacement`).

use super::tabulated::{
    check_fuel, check_speed_range, gasoline_density, gasoline_lhv, MAX_SPEED_RAD_S, MAX_TORQUE_NM,
};
use super::{Engine, EngineMap, FuelBasis};
use crate::error::{check, FieldError};
use crate::registry::Kind;
use crate::scale::{check_factor, Scale, Scaled};
use crate::table::{Curve, Map2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A Willans-line spark-ignition engine; see the module docs for the equations.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WillansEngine {
    /// Swept volume.
    pub displacement_l: f64,
    /// Displacement the WOT figures below were given for; torques scale by
    /// `displacement_l / reference_displacement_l`. Default: `displacement_l` (no scaling).
    #[serde(default)]
    pub reference_displacement_l: Option<f64>,
    /// Lowest running speed (map starts here).
    pub min_speed_rad_s: f64,
    /// Idle speed.
    pub idle_speed_rad_s: f64,
    /// Highest speed (map ends here).
    pub max_speed_rad_s: f64,
    /// Peak WOT torque (at the reference displacement).
    pub max_torque_nm: f64,
    /// Speed of peak torque.
    pub max_torque_speed_rad_s: f64,
    /// Rated power (at the reference displacement).
    pub max_power_w: f64,
    /// Speed of rated power.
    pub max_power_speed_rad_s: f64,
    /// WOT torque at `min_speed_rad_s` as a share of the peak, in (0, 1].
    pub min_speed_torque_fraction: f64,
    /// Peak indicated efficiency `e0`, in (0, 1].
    pub indicated_efficiency: f64,
    /// Low-speed heat-loss factor `k_slow`, in [0, 1).
    pub low_speed_loss: f64,
    /// Speed constant `ω_slow` of the heat-loss term.
    pub low_speed_rad_s: f64,
    /// Friction mean effective pressure coefficients `[c0 Pa, c1 Pa/(rad/s), c2 Pa/(rad/s)²]`.
    pub fmep_pa: [f64; 3],
    /// Pumping mean effective pressure at closed throttle, at zero speed.
    pub pumping_mep_closed_pa: f64,
    /// Growth of the closed-throttle pumping pressure with speed (throttling losses rise as
    /// the manifold empties faster).
    #[serde(default)]
    pub pumping_mep_pa_per_rad_s: f64,
    /// Load share (of WOT torque) where enrichment starts, in (0, 1].
    pub enrichment_start: f64,
    /// Relative efficiency loss at WOT from enrichment, in [0, 1).
    pub enrichment_loss: f64,
    /// Share of pumping drag removed by cylinder idling while decelerating, in [0, 1].
    #[serde(default)]
    pub cylinder_idling_pumping_reduction: f64,
    /// Crank and flywheel inertia.
    pub inertia_kg_m2: f64,
    /// Lower heating value.
    #[serde(default = "gasoline_lhv")]
    pub lhv_j_g: f64,
    /// Fuel density.
    #[serde(default = "gasoline_density")]
    pub fuel_density_kg_l: f64,
    /// Grid of the generated map: `[speed points, torque points]`.
    #[serde(default = "default_grid")]
    pub map_points: [usize; 2],
}

fn default_grid() -> [usize; 2] {
    [80, 80]
}

impl WillansEngine {
    fn torque_scale(&self) -> f64 {
        self.reference_displacement_l
            .map_or(1.0, |r| self.displacement_l / r)
    }

    fn mep_to_torque(&self) -> f64 {
        self.displacement_l * 1e-3 / (4.0 * PI)
    }

    /// WOT torque: two parabolas meeting at peak torque, through the min-speed point and the
    /// rated-power point.
    pub fn wot_torque_nm(&self, w: f64) -> f64 {
        let s = self.torque_scale();
        let tmax = self.max_torque_nm;
        let wt = self.max_torque_speed_rad_s;
        let t = if w < wt {
            let a =
                tmax * (1.0 - self.min_speed_torque_fraction) / (wt - self.min_speed_rad_s).powi(2);
            tmax - a * (w - wt).powi(2)
        } else {
            let tp = self.max_power_w / self.max_power_speed_rad_s;
            let b = (tmax - tp) / (self.max_power_speed_rad_s - wt).powi(2);
            tmax - b * (w - wt).powi(2)
        };
        (t * s).max(0.0)
    }

    fn pumping_closed_nm(&self, w: f64) -> f64 {
        (self.pumping_mep_closed_pa + self.pumping_mep_pa_per_rad_s * w) * self.mep_to_torque()
    }

    fn friction_nm(&self, w: f64) -> f64 {
        let [c0, c1, c2] = self.fmep_pa;
        (c0 + c1 * w + c2 * w * w) * self.mep_to_torque()
    }

    /// Fuel flow in g/s at brake torque `t` (>= 0) and speed `w`, by the Willans equation.
    pub fn fuel_g_s(&self, w: f64, t: f64) -> f64 {
        let wot = self.wot_torque_nm(w).max(1e-9);
        let load = (t / wot).clamp(0.0, 1.0);
        let pump = self.pumping_closed_nm(w) * (1.0 - load);
        let r = ((load - self.enrichment_start) / (1.0 - self.enrichment_start).max(1e-9))
            .clamp(0.0, 1.0);
        let e = self.indicated_efficiency
            * (1.0 - self.low_speed_loss * (-w / self.low_speed_rad_s).exp())
            * (1.0 - self.enrichment_loss * r * r);
        (t + self.friction_nm(w) + pump) * w / (e * self.lhv_j_g)
    }

    /// Plausible ranges of every parameter (after the sign and order checks).
    fn check_ranges(&self) -> Result<(), FieldError> {
        check::range("displacement_l", self.displacement_l, 0.01, 30.0, "l")?;
        if let Some(r) = self.reference_displacement_l {
            check::range("reference_displacement_l", r, 0.01, 30.0, "l")?;
        }
        check::positive_up_to("max_torque_nm", self.max_torque_nm, MAX_TORQUE_NM, "N·m")?;
        // Efficiencies of real engines: a tiny positive one divides fuel into infinity.
        check::range(
            "indicated_efficiency",
            self.indicated_efficiency,
            0.1,
            0.6,
            "",
        )?;
        check::range(
            "min_speed_torque_fraction",
            self.min_speed_torque_fraction,
            0.05,
            1.0,
            "",
        )?;
        check::positive_up_to("max_power_w", self.max_power_w, 5e6, "W")?;
        check::positive_up_to(
            "low_speed_rad_s",
            self.low_speed_rad_s,
            MAX_SPEED_RAD_S,
            "rad/s",
        )?;
        let [c0, c1, c2] = self.fmep_pa;
        check::range("fmep_pa[0]", c0, 0.0, 1e6, "Pa")?;
        check::range("fmep_pa[1]", c1, 0.0, 1e4, "Pa/(rad/s)")?;
        check::range("fmep_pa[2]", c2, 0.0, 100.0, "Pa/(rad/s)²")?;
        check::range(
            "pumping_mep_closed_pa",
            self.pumping_mep_closed_pa,
            0.0,
            1e6,
            "Pa",
        )?;
        check::range(
            "pumping_mep_pa_per_rad_s",
            self.pumping_mep_pa_per_rad_s,
            0.0,
            1e4,
            "Pa/(rad/s)",
        )?;
        check::positive_up_to("inertia_kg_m2", self.inertia_kg_m2, 100.0, "kg·m²")?;
        check_fuel(self.lhv_j_g, self.fuel_density_kg_l)
    }

    fn check(&self) -> Result<(), FieldError> {
        check::positive("displacement_l", self.displacement_l)?;
        if let Some(r) = self.reference_displacement_l {
            check::positive("reference_displacement_l", r)?;
        }
        // The floor this kind always had: below 10 rad/s (95 rpm) no SI engine runs.
        check_speed_range(
            self.min_speed_rad_s,
            self.idle_speed_rad_s,
            self.max_speed_rad_s,
            10.0,
        )?;
        check::within(
            "max_torque_speed_rad_s",
            self.max_torque_speed_rad_s,
            self.min_speed_rad_s * (1.0 + 1e-9),
            self.max_speed_rad_s,
        )?;
        check::within(
            "max_power_speed_rad_s",
            self.max_power_speed_rad_s,
            self.max_torque_speed_rad_s * (1.0 + 1e-9),
            self.max_speed_rad_s,
        )?;
        check::positive("max_torque_nm", self.max_torque_nm)?;
        check::positive("max_power_w", self.max_power_w)?;
        if self.max_power_w / self.max_power_speed_rad_s > self.max_torque_nm {
            return Err(FieldError::new(
                "max_power_w",
                format!(
                    "implies {:.1} N·m at rated speed, above max_torque_nm {}",
                    self.max_power_w / self.max_power_speed_rad_s,
                    self.max_torque_nm
                ),
                self.max_power_w,
            ));
        }
        check::efficiency("min_speed_torque_fraction", self.min_speed_torque_fraction)?;
        check::efficiency("indicated_efficiency", self.indicated_efficiency)?;
        check::within("low_speed_loss", self.low_speed_loss, 0.0, 0.99)?;
        check::positive("low_speed_rad_s", self.low_speed_rad_s)?;
        for (i, c) in self.fmep_pa.iter().enumerate() {
            check::non_negative(&format!("fmep_pa[{i}]"), *c)?;
        }
        check::non_negative("pumping_mep_closed_pa", self.pumping_mep_closed_pa)?;
        check::non_negative("pumping_mep_pa_per_rad_s", self.pumping_mep_pa_per_rad_s)?;
        check::efficiency("enrichment_start", self.enrichment_start)?;
        check::within("enrichment_loss", self.enrichment_loss, 0.0, 0.99)?;
        check::within(
            "cylinder_idling_pumping_reduction",
            self.cylinder_idling_pumping_reduction,
            0.0,
            1.0,
        )?;
        check::positive("inertia_kg_m2", self.inertia_kg_m2)?;
        check::positive("lhv_j_g", self.lhv_j_g)?;
        check::positive("fuel_density_kg_l", self.fuel_density_kg_l)?;
        self.check_ranges()?;
        for (i, n) in self.map_points.iter().enumerate() {
            if !(4..=1000).contains(n) {
                return Err(FieldError::new(
                    format!("map_points[{i}]"),
                    "must be in [4, 1000]",
                    n,
                ));
            }
        }
        Ok(())
    }
}

#[typetag::serde(name = "willans_engine")]
impl Engine for WillansEngine {
    fn validate(&self) -> Result<(), FieldError> {
        self.check()
    }

    /// Another displacement of the same design: the model's own scaling (torques at equal
    /// mean effective pressures, the WOT figures stay those of the reference displacement);
    /// inertia × s as for a tabulated engine.
    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Engine>>, FieldError> {
        match *scale {
            Scale::DisplacementL(d) => {
                let s = check_factor("displacement_l", d / self.displacement_l)?;
                let part = Self {
                    displacement_l: d,
                    reference_displacement_l: Some(
                        self.reference_displacement_l.unwrap_or(self.displacement_l),
                    ),
                    inertia_kg_m2: self.inertia_kg_m2 * s,
                    ..self.clone()
                };
                Ok(Scaled {
                    part: Box::new(part),
                    factor: s,
                    what: "displacement_l (the model scales its torques and fuel at equal mean effective pressures) and inertia x s",
                })
            }
            Scale::RatedPowerW(_) | Scale::Modules(_) => Err(scale.refused("willans_engine")),
        }
    }

    fn map(&self) -> Result<EngineMap, FieldError> {
        self.check()?;
        let [ns, nt] = self.map_points;
        let (lo, hi) = (self.min_speed_rad_s, self.max_speed_rad_s);
        let speeds: Vec<f64> = (0..ns)
            .map(|i| lo + (hi - lo) * i as f64 / (ns - 1) as f64)
            .collect();
        let t_top = speeds
            .iter()
            .map(|w| self.wot_torque_nm(*w))
            .fold(0.0, f64::max);
        let torques: Vec<f64> = (0..nt)
            .map(|j| t_top * j as f64 / (nt - 1) as f64)
            .collect();
        let fuel = Map2::from_fn(speeds.clone(), torques, |w, t| self.fuel_g_s(w, t));
        let wot = speeds.iter().map(|w| self.wot_torque_nm(*w)).collect();
        let drag = speeds
            .iter()
            .map(|w| self.friction_nm(*w) + self.pumping_closed_nm(*w))
            .collect();
        let drag_cis = speeds
            .iter()
            .map(|w| {
                self.friction_nm(*w)
                    + self.pumping_closed_nm(*w) * (1.0 - self.cylinder_idling_pumping_reduction)
            })
            .collect();
        Ok(EngineMap {
            fuel_g_s: fuel,
            wot_nm: Curve::new("wot", speeds.clone(), wot)?,
            drag_nm: Curve::new("drag", speeds.clone(), drag)?,
            drag_cis_nm: Curve::new("drag_cis", speeds, drag_cis)?,
            inertia_kg_m2: self.inertia_kg_m2 * self.torque_scale(),
            lhv_j_g: self.lhv_j_g,
            fuel_density_kg_l: self.fuel_density_kg_l,
            idle_speed_rad_s: self.idle_speed_rad_s,
            idle_fuel_g_s: self.fuel_g_s(self.idle_speed_rad_s, 0.0),
            fuel_basis: FuelBasis::SpeedTorque,
        })
    }
}

inventory::submit! {
    Kind { tag: "willans_engine", role: "engine", summary: "physical SI engine (Willans line: friction, pumping, enrichment) that generates its own fuel map" }
}
