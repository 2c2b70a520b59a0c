//! The central query: a step's demand and a battery power in, the whole operating point out.

use crate::demand::{ClutchState, Demand};
use crate::model::{Toggles, UnloadedEngine};
use crate::powertrain::Powertrain;
use crate::Infeasible;
use serde::Serialize;

/// Below this mechanical power (W) the motor counts as idle when modes are named.
pub const MODE_ZERO_W: f64 = 50.0;

/// The operating modes of the thesis (§1.2) plus the two a conventional car also has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[non_exhaustive]
pub enum Mode {
    /// Engine only.
    E,
    /// Motor only.
    M,
    /// Motor assist: engine and motor drive.
    MA,
    /// Charging: the engine drives the motor as a generator.
    CH,
    /// Brake energy recovery.
    BER,
    /// Idle stop: engine off at standstill.
    IS,
    /// Engine idling at standstill, motor idle.
    Idle,
    /// Braking on the friction brakes (and drag) only.
    Brake,
}

impl Mode {
    /// All modes, in the order reports list them.
    pub const ALL: [Mode; 8] = [
        Mode::E,
        Mode::M,
        Mode::MA,
        Mode::CH,
        Mode::BER,
        Mode::IS,
        Mode::Idle,
        Mode::Brake,
    ];

    /// Short name as in the thesis.
    pub fn name(self) -> &'static str {
        match self {
            Mode::E => "E",
            Mode::M => "M",
            Mode::MA => "MA",
            Mode::CH => "CH",
            Mode::BER => "BER",
            Mode::IS => "IS",
            Mode::Idle => "idle",
            Mode::Brake => "brake",
        }
    }
}

/// Everything about one step at one control. Powers in W; battery powers positive charging,
/// motor and engine powers positive driving the shaft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OperatingPoint {
    /// Step index.
    pub k: usize,
    /// Mode.
    pub mode: Mode,
    /// Gear (0: none / CVT).
    pub gear: u8,
    /// Gearbox ratio in use.
    pub ratio: f64,
    /// Clutch state.
    pub clutch: ClutchState,
    /// Whether the engine runs.
    pub engine_on: bool,
    /// Engine speed (0 when off).
    pub engine_speed_rad_s: f64,
    /// Engine brake torque.
    pub engine_torque_nm: f64,
    /// Engine brake power.
    pub engine_w: f64,
    /// Fuel flow.
    pub fuel_g_s: f64,
    /// Motor speed.
    pub motor_speed_rad_s: f64,
    /// Motor torque (> 0 motoring).
    pub motor_torque_nm: f64,
    /// Motor mechanical power.
    pub motor_w: f64,
    /// Motor electrical power (> 0 drawn).
    pub motor_electrical_w: f64,
    /// Motor efficiency (mech/el motoring, el/mech generating; 1 when idle).
    pub motor_efficiency: f64,
    /// Battery power at the terminals (> 0 charging).
    pub battery_terminal_w: f64,
    /// Battery internal power P_s (> 0 charging): what changes the stored energy.
    pub battery_internal_w: f64,
    /// Auxiliary load.
    pub aux_w: f64,
    /// Wheel power incl. inertia.
    pub wheel_w: f64,
    /// Shaft demand.
    pub shaft_demand_w: f64,
    /// Friction braking (wheels and surplus at the shaft).
    pub friction_brake_w: f64,
    /// Transmission loss.
    pub transmission_loss_w: f64,
    /// Clutch slip loss.
    pub clutch_loss_w: f64,
    /// Braking power taken by engine drag.
    pub drag_w: f64,
    /// Electrical power the grid rounding left unused with the engine off (< one grid step).
    pub unused_electrical_w: f64,
}

impl OperatingPoint {
    /// Motor losses incl. electronics.
    pub fn motor_loss_w(&self) -> f64 {
        self.motor_electrical_w - self.motor_w - self.unused_electrical_w
    }
    /// Battery losses.
    pub fn battery_loss_w(&self) -> f64 {
        self.battery_terminal_w - self.battery_internal_w
    }
}

impl Powertrain {
    /// The operating point for a battery internal power `internal_w` (positive charging) with
    /// the engine running or off. A conventional car takes `internal_w = 0`. Infeasible
    /// points say which limit they break.
    pub fn evaluate(
        &self,
        d: &Demand,
        internal_w: f64,
        engine_on: bool,
        t: &Toggles,
    ) -> Result<OperatingPoint, Infeasible> {
        let soc = self.battery.as_ref().map_or(0.5, |b| b.soc_initial);
        self.evaluate_at_soc(d, internal_w, engine_on, t, soc)
    }

    /// As [`Powertrain::evaluate`], with the battery at `soc` (the DP assumes the battery at its
    /// initial SOC, thesis §2.4.3; forward simulations follow the real SOC).
    pub fn evaluate_at_soc(
        &self,
        d: &Demand,
        internal_w: f64,
        engine_on: bool,
        t: &Toggles,
        soc: f64,
    ) -> Result<OperatingPoint, Infeasible> {
        let k = d.k;
        if !engine_on {
            let allowed = if d.standstill {
                t.idle_stop
            } else {
                t.engine_off_unloaded
            };
            if !allowed {
                return Err(Infeasible::EngineOffNotAllowed { k });
            }
        }
        let w = if engine_on || d.clutch != ClutchState::Open {
            d.shaft_speed_rad_s
        } else {
            0.0
        };
        let (terminal, el, mech, torque, eta_m, unused) = match (&self.motor, &self.battery) {
            (Some(motor), Some(batt)) => {
                let terminal = if t.battery_efficiency && t.constant_eta_s.is_none() {
                    batt.terminal_from_internal(internal_w, soc)
                        .map_err(|e| Infeasible::Battery { k, limit: e })?
                } else {
                    internal_w
                };
                let tol = 1e-6;
                if terminal < -batt.max_discharge_power_w - tol
                    || terminal > batt.max_charge_power_w + tol
                {
                    return Err(Infeasible::BatteryPower {
                        k,
                        terminal_w: terminal,
                        max_discharge_w: batt.max_discharge_power_w,
                        max_charge_w: batt.max_charge_power_w,
                    });
                }
                let el = -terminal - d.aux_electric_w;
                if w <= 0.0 {
                    if el < -1e-9 {
                        return Err(Infeasible::MotorStopped {
                            k,
                            electrical_w: el,
                        });
                    }
                    (terminal, el, 0.0, 0.0, 1.0, el.max(0.0))
                } else {
                    let torque = if let Some(eta) = t.constant_eta_s {
                        let mech = if el >= 0.0 {
                            el * eta
                        } else if eta > 0.0 {
                            el / eta
                        } else {
                            f64::NEG_INFINITY
                        };
                        if !mech.is_finite() {
                            return Err(Infeasible::MotorStopped {
                                k,
                                electrical_w: el,
                            });
                        }
                        within_limits(motor, w, mech / w, k)?
                    } else if let Some(at) = &d.motor_at {
                        // The table's nodes span exactly the torque limits at this speed, so an
                        // inverted torque is inside them: no second check on the hot path.
                        at.torque_for_electrical(el)
                            .map_err(|e| Infeasible::Motor { k, limit: e })?
                    } else {
                        within_limits(motor, w, el / w, k)?
                    };
                    let mech = torque * w;
                    let eta = if mech > 0.0 {
                        mech / el
                    } else if mech < 0.0 {
                        el / mech
                    } else {
                        1.0
                    };
                    (terminal, el, mech, torque, eta, 0.0)
                }
            }
            _ => {
                if internal_w != 0.0 {
                    return Err(Infeasible::NoBattery { k, internal_w });
                }
                (0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
            }
        };
        let raw = d.shaft_demand_w - mech;
        if !t.charging && engine_on && raw > 1e-9 && terminal > 1e-6 {
            return Err(Infeasible::ChargingDisabled {
                k,
                terminal_w: terminal,
            });
        }
        let mut point = OperatingPoint {
            k,
            mode: Mode::E,
            gear: d.gear,
            ratio: d.ratio,
            clutch: d.clutch,
            engine_on,
            engine_speed_rad_s: 0.0,
            engine_torque_nm: 0.0,
            engine_w: 0.0,
            fuel_g_s: 0.0,
            motor_speed_rad_s: w,
            motor_torque_nm: torque,
            motor_w: mech,
            motor_electrical_w: el,
            motor_efficiency: eta_m,
            battery_terminal_w: terminal,
            battery_internal_w: internal_w,
            aux_w: d.aux_electric_w + d.aux_shaft_w,
            wheel_w: d.wheel_w,
            shaft_demand_w: d.shaft_demand_w,
            friction_brake_w: d.wheel_brake_w + (-raw).max(0.0),
            transmission_loss_w: d.transmission_loss_w,
            clutch_loss_w: d.clutch_loss_w,
            drag_w: d.drag_w,
            unused_electrical_w: unused,
        };
        if engine_on {
            let we = d.shaft_speed_rad_s;
            point.engine_speed_rad_s = we;
            if raw > 0.0 {
                let te = raw / we;
                point.fuel_g_s = self
                    .engine
                    .fuel_rate_g_s(we, te)
                    .map_err(|e| Infeasible::Engine { k, limit: e })?;
                point.engine_torque_nm = te;
                point.engine_w = raw;
            } else {
                point.fuel_g_s = match t.unloaded_engine {
                    UnloadedEngine::MapAtZeroTorque => self
                        .engine
                        .fuel_rate_g_s(we, 0.0)
                        .unwrap_or(self.engine.idle_fuel_g_s),
                    _ => self.engine.idle_fuel_g_s,
                };
            }
        } else if raw > 1e-9 {
            return Err(Infeasible::EngineOffShort { k, short_w: raw });
        }
        point.mode = classify(&point, d);
        Ok(point)
    }
}

/// `torque` if the motor's torque and power limits at `w` allow it.
fn within_limits(
    motor: &components::MotorMap,
    w: f64,
    torque: f64,
    k: usize,
) -> Result<f64, Infeasible> {
    motor
        .electrical_power_w(w, torque, false)
        .map(|_| torque)
        .map_err(|e| Infeasible::Motor { k, limit: e })
}

impl Powertrain {
    /// The battery internal power that makes the motor put `motor_w` on the shaft at this
    /// step (negative: generate), with the battery at `soc`: how a controller that decides
    /// a motor power reaches [`Powertrain::evaluate_at_soc`].
    pub fn internal_for_motor_power(
        &self,
        d: &Demand,
        motor_w: f64,
        engine_on: bool,
        t: &Toggles,
        soc: f64,
    ) -> Result<f64, Infeasible> {
        let k = d.k;
        let (Some(motor), Some(batt)) = (&self.motor, &self.battery) else {
            return if motor_w == 0.0 {
                Ok(0.0)
            } else {
                Err(Infeasible::NoBattery {
                    k,
                    internal_w: motor_w,
                })
            };
        };
        let w = if engine_on || d.clutch != ClutchState::Open {
            d.shaft_speed_rad_s
        } else {
            0.0
        };
        let el = if motor_w == 0.0 {
            0.0
        } else if w <= 0.0 {
            return Err(Infeasible::MotorStopped {
                k,
                electrical_w: motor_w,
            });
        } else {
            let torque = motor_w / w;
            if let Some(eta) = t.constant_eta_s {
                if motor_w >= 0.0 {
                    if eta > 0.0 {
                        motor_w / eta
                    } else {
                        f64::INFINITY
                    }
                } else {
                    motor_w * eta
                }
            } else {
                motor
                    .electrical_power_w(w, torque, t.motor_efficiency)
                    .map_err(|e| Infeasible::Motor { k, limit: e })?
            }
        };
        let terminal = -el - d.aux_electric_w;
        if t.battery_efficiency && t.constant_eta_s.is_none() {
            batt.internal_from_terminal(terminal, soc)
                .map_err(|e| Infeasible::Battery { k, limit: e })
        } else {
            Ok(terminal)
        }
    }
}

fn classify(p: &OperatingPoint, d: &Demand) -> Mode {
    // Motoring is read off the motor, charging off the battery: a motor that only feeds the
    // auxiliaries from the engine is an alternator, and that is engine-only driving.
    let motoring = p.motor_w > MODE_ZERO_W;
    let charging = p.battery_internal_w > MODE_ZERO_W || (p.battery_terminal_w > MODE_ZERO_W);
    let engine = p.engine_w > 0.0;
    if d.standstill {
        return if !p.engine_on {
            Mode::IS
        } else if charging {
            Mode::CH
        } else {
            Mode::Idle
        };
    }
    match (engine, motoring, charging) {
        (true, true, _) => Mode::MA,
        (true, false, true) => Mode::CH,
        (true, false, false) => Mode::E,
        (false, true, _) => Mode::M,
        (false, false, true) if d.braking => Mode::BER,
        (false, false, _) if d.braking => Mode::Brake,
        (false, false, _) => {
            if p.engine_on {
                Mode::Idle
            } else {
                Mode::M
            }
        }
    }
}
