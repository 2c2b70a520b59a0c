//! The tabulated engine: fuel map, wide-open-throttle and drag curves, BSFC and the OOL.

use crate::table::{Curve, Map2, Map2Row};

/// Why an engine operating point cannot be run.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EngineLimit {
    /// Shaft speed below the map.
    #[error("engine speed {speed_rad_s:.1} rad/s is below the map's {min_rad_s:.1} rad/s")]
    SpeedBelow { speed_rad_s: f64, min_rad_s: f64 },
    /// Shaft speed above the map.
    #[error("engine speed {speed_rad_s:.1} rad/s is above the map's {max_rad_s:.1} rad/s")]
    SpeedAbove { speed_rad_s: f64, max_rad_s: f64 },
    /// Torque above the wide-open-throttle curve.
    #[error(
        "engine torque {torque_nm:.1} N·m at {speed_rad_s:.1} rad/s exceeds WOT {wot_nm:.1} N·m"
    )]
    AboveWot {
        torque_nm: f64,
        wot_nm: f64,
        speed_rad_s: f64,
    },
    /// Torque outside the fuel map's torque range.
    #[error(
        "engine torque {torque_nm:.1} N·m is outside the fuel map's [{min_nm:.1}, {max_nm:.1}] N·m"
    )]
    OutsideMap {
        torque_nm: f64,
        min_nm: f64,
        max_nm: f64,
    },
}

/// An engine as tables: fuel rate over speed × torque, WOT and drag curves over speed.
///
/// Points outside the map or above WOT are infeasible ([`EngineLimit`]), never clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineMap {
    /// Fuel mass flow in g/s over (speed rad/s, torque N·m).
    pub fuel_g_s: Map2,
    /// Wide-open-throttle torque over speed.
    pub wot_nm: Curve,
    /// Closed-throttle drag torque over speed (a positive number resists rotation).
    pub drag_nm: Curve,
    /// Drag torque with cylinder idling active (equal to `drag_nm` when there is none).
    pub drag_cis_nm: Curve,
    /// Rotating inertia of crank and flywheel.
    pub inertia_kg_m2: f64,
    /// Lower heating value of the fuel.
    pub lhv_j_g: f64,
    /// Fuel density, for litres.
    pub fuel_density_kg_l: f64,
    /// Speed at which the engine idles.
    pub idle_speed_rad_s: f64,
    /// Fuel flow while idling unloaded.
    pub idle_fuel_g_s: f64,
    /// What the fuel map states; checks that read the map (plausibility) need it.
    pub fuel_basis: FuelBasis,
}

/// What an engine's fuel map is a function of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FuelBasis {
    /// Fuel over speed and torque, measured or modelled point by point.
    SpeedTorque,
    /// Fuel a function of brake power only (FASTSim's engines), tabulated over speed ×
    /// torque; its zero-torque column is a separate statement, the no-load fuel
    /// (`idle_fuel_g_s`), which may exceed the curve's fuel at the lowest loads.
    PowerOnly,
}

/// Tolerance on WOT so a point computed exactly on the curve stays feasible.
const WOT_TOL_NM: f64 = 1e-9;

impl EngineMap {
    /// Lowest speed in the map.
    pub fn min_speed_rad_s(&self) -> f64 {
        self.fuel_g_s.xs()[0]
    }

    /// Highest speed in the map.
    pub fn max_speed_rad_s(&self) -> f64 {
        *self.fuel_g_s.xs().last().unwrap_or(&0.0)
    }

    fn speed_ok(&self, speed_rad_s: f64) -> Result<(), EngineLimit> {
        let (lo, hi) = (self.min_speed_rad_s(), self.max_speed_rad_s());
        let tol = 1e-9 * hi;
        if speed_rad_s < lo - tol || speed_rad_s.is_nan() {
            Err(EngineLimit::SpeedBelow {
                speed_rad_s,
                min_rad_s: lo,
            })
        } else if speed_rad_s > hi + tol {
            Err(EngineLimit::SpeedAbove {
                speed_rad_s,
                max_rad_s: hi,
            })
        } else {
            Ok(())
        }
    }

    /// WOT torque at a speed inside the map.
    pub fn max_torque_nm(&self, speed_rad_s: f64) -> Result<f64, EngineLimit> {
        self.speed_ok(speed_rad_s)?;
        Ok(self.wot_nm.eval(speed_rad_s))
    }

    /// Maximum power over the map's speed range (on the WOT breakpoints and between).
    pub fn max_power_w(&self) -> f64 {
        let (lo, hi) = (self.min_speed_rad_s(), self.max_speed_rad_s());
        (0..=400)
            .map(|i| {
                let w = lo + (hi - lo) * f64::from(i) / 400.0;
                w * self.wot_nm.eval(w)
            })
            .fold(0.0, f64::max)
    }

    /// The same engine without drag torque (a model that leaves engine drag out, built once
    /// when the drivetrain is assembled).
    pub fn without_drag(&self) -> Self {
        let zero = |c: &Curve| {
            Curve::new("drag", c.xs().to_vec(), vec![0.0; c.xs().len()])
                .expect("the breakpoints of a validated curve stay valid")
        };
        Self {
            drag_nm: zero(&self.drag_nm),
            drag_cis_nm: zero(&self.drag_cis_nm),
            ..self.clone()
        }
    }

    /// Closed-throttle drag torque (positive), with or without cylinder idling.
    pub fn drag_torque_nm(&self, speed_rad_s: f64, cylinder_idling: bool) -> f64 {
        if cylinder_idling {
            self.drag_cis_nm.eval(speed_rad_s)
        } else {
            self.drag_nm.eval(speed_rad_s)
        }
    }

    /// Fuel flow in g/s at a brake torque and speed; infeasible points say which limit.
    #[inline]
    pub fn fuel_rate_g_s(&self, speed_rad_s: f64, torque_nm: f64) -> Result<f64, EngineLimit> {
        self.at_speed(speed_rad_s)?.fuel_rate_g_s(self, torque_nm)
    }

    /// The engine at one speed, its WOT torque and fuel-map row looked up once for many
    /// torques ([`EngineAtSpeed::fuel_rate_g_s`] gives what [`EngineMap::fuel_rate_g_s`]
    /// gives, bit for bit); the error where the speed is off the map.
    #[inline]
    pub fn at_speed(&self, speed_rad_s: f64) -> Result<EngineAtSpeed, EngineLimit> {
        self.speed_ok(speed_rad_s)?;
        let speed_rad_s = speed_rad_s.clamp(self.min_speed_rad_s(), self.max_speed_rad_s());
        Ok(EngineAtSpeed {
            speed_rad_s,
            wot_nm: self.wot_nm.eval(speed_rad_s),
            row: self.fuel_g_s.row(speed_rad_s),
        })
    }

    /// Brake-specific fuel consumption in g/kWh (infinite at zero torque).
    pub fn bsfc_g_kwh(&self, speed_rad_s: f64, torque_nm: f64) -> Result<f64, EngineLimit> {
        let f = self.fuel_rate_g_s(speed_rad_s, torque_nm)?;
        Ok(f * 3.6e6 / (speed_rad_s * torque_nm))
    }

    /// Brake efficiency P / (m_dot · LHV) (thesis eq. 2.4).
    pub fn efficiency(&self, speed_rad_s: f64, torque_nm: f64) -> Result<f64, EngineLimit> {
        let f = self.fuel_rate_g_s(speed_rad_s, torque_nm)?;
        Ok(if f > 0.0 {
            speed_rad_s * torque_nm / (f * self.lhv_j_g)
        } else {
            0.0
        })
    }

    /// The optimal operating line: for each power on a grid of `n_power` points from 0 to
    /// the maximum, the speed (searched on `n_speed` points) that burns the least fuel.
    pub fn ool(&self, n_power: usize, n_speed: usize) -> Ool {
        let n_power = n_power.max(2);
        let n_speed = n_speed.max(2);
        let (lo, hi) = (self.min_speed_rad_s(), self.max_speed_rad_s());
        let p_max = self.max_power_w();
        let mut points = Vec::with_capacity(n_power);
        for ip in 0..n_power {
            let p = p_max * ip as f64 / (n_power - 1) as f64;
            let mut best: Option<OolPoint> = None;
            for is in 0..n_speed {
                let w = lo + (hi - lo) * is as f64 / (n_speed - 1) as f64;
                let t = p / w;
                if let Ok(f) = self.fuel_rate_g_s(w, t) {
                    if best.is_none_or(|b| f < b.fuel_g_s) {
                        best = Some(OolPoint {
                            power_w: p,
                            speed_rad_s: w,
                            torque_nm: t,
                            fuel_g_s: f,
                        });
                    }
                }
            }
            if let Some(b) = best {
                points.push(b);
            }
        }
        Ool {
            powers_w: points.iter().map(|p| p.power_w).collect(),
            points,
        }
    }
}

/// One point of the optimal operating line.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OolPoint {
    /// Brake power.
    pub power_w: f64,
    /// The fuel-optimal speed for that power.
    pub speed_rad_s: f64,
    /// Torque at that speed.
    pub torque_nm: f64,
    /// Fuel flow there.
    pub fuel_g_s: f64,
}

/// The optimal operating line (minimum fuel for each output power), increasing in power.
#[derive(Debug, Clone, PartialEq)]
pub struct Ool {
    /// Points in increasing power.
    points: Vec<OolPoint>,
    /// The points' powers, for the search.
    powers_w: Vec<f64>,
}

impl Ool {
    /// The points, in increasing power.
    pub fn points(&self) -> &[OolPoint] {
        &self.points
    }

    /// The OOL speed for a power, linear between points, end values outside.
    pub fn speed_for_power(&self, power_w: f64) -> f64 {
        let pts = &self.points;
        if pts.is_empty() {
            return 0.0;
        }
        if power_w <= pts[0].power_w {
            return pts[0].speed_rad_s;
        }
        let last = pts[pts.len() - 1];
        if power_w >= last.power_w {
            return last.speed_rad_s;
        }
        let (i, f) = interp::segment(&self.powers_w, power_w);
        interp::lerp(pts[i].speed_rad_s, pts[i + 1].speed_rad_s, f)
    }
}

/// An engine at one speed inside its map ([`EngineMap::at_speed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineAtSpeed {
    /// The speed, held inside the map's range.
    speed_rad_s: f64,
    wot_nm: f64,
    row: Option<Map2Row>,
}

impl EngineAtSpeed {
    /// Fuel flow in g/s at a brake torque, as [`EngineMap::fuel_rate_g_s`] at this speed
    /// (`map` must be the engine this was made from).
    #[inline]
    pub fn fuel_rate_g_s(&self, map: &EngineMap, torque_nm: f64) -> Result<f64, EngineLimit> {
        if torque_nm > self.wot_nm + WOT_TOL_NM {
            return Err(EngineLimit::AboveWot {
                torque_nm,
                wot_nm: self.wot_nm,
                speed_rad_s: self.speed_rad_s,
            });
        }
        let ts = map.fuel_g_s.ys();
        let (lo, hi) = (ts[0], ts[ts.len() - 1]);
        let t = if torque_nm > hi && torque_nm <= hi + WOT_TOL_NM {
            hi
        } else {
            torque_nm
        };
        self.row
            .and_then(|r| r.eval(&map.fuel_g_s, t))
            .ok_or(EngineLimit::OutsideMap {
                torque_nm,
                min_nm: lo,
                max_nm: hi,
            })
    }
}
