//! Why a step or an operating point is infeasible, each naming the step and the limit.

use components::{BatteryLimit, EngineLimit, MotorLimit};

/// A step that no control can drive (the car cannot follow the trace).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The trace asks for traction with no gear engaged.
    #[error("t = {k} s: needs {:.1} kW at the wheels with no gear engaged", wheel_w / 1e3)]
    Neutral {
        /// Step.
        k: usize,
        /// Wheel power asked for.
        wheel_w: f64,
    },
    /// The gear would spin the engine past its maximum speed.
    #[error("t = {k} s: gear {gear} needs {:.0} rpm, above the engine's {:.0} rpm", speed_rad_s * 30.0 / std::f64::consts::PI, max_rad_s * 30.0 / std::f64::consts::PI)]
    Overspeed {
        /// Step.
        k: usize,
        /// Gear.
        gear: u8,
        /// Shaft speed needed.
        speed_rad_s: f64,
        /// Engine limit.
        max_rad_s: f64,
    },
    /// The cycle has no gear for a moving step and none could be scheduled.
    #[error("t = {k} s: no gear for a moving step (give the cycle a gear column or use a gear schedule)")]
    NoGear {
        /// Step.
        k: usize,
    },
    /// Every control breaks a limit; the reason given is the one at the least battery use.
    #[error("t = {k} s: needs {:.1} kW at {:.0} rpm: {reason}", demand_w / 1e3, speed_rad_s * 30.0 / std::f64::consts::PI)]
    NoFeasibleControl {
        /// Step.
        k: usize,
        /// Shaft demand.
        demand_w: f64,
        /// Shaft speed.
        speed_rad_s: f64,
        /// The limit.
        reason: Infeasible,
    },
}

/// Why one operating point (step, control) is infeasible.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Infeasible {
    /// Engine limit (speed range, WOT, map).
    #[error("{limit}")]
    Engine {
        /// Step.
        k: usize,
        /// Limit.
        limit: EngineLimit,
    },
    /// Motor limit.
    #[error("{limit}")]
    Motor {
        /// Step.
        k: usize,
        /// Limit.
        limit: MotorLimit,
    },
    /// Battery cell limit.
    #[error("{limit}")]
    Battery {
        /// Step.
        k: usize,
        /// Limit.
        limit: BatteryLimit,
    },
    /// Battery terminal power limit.
    #[error("battery terminal power {terminal_w:.0} W outside [-{max_discharge_w:.0}, {max_charge_w:.0}] W")]
    BatteryPower {
        /// Step.
        k: usize,
        /// Terminal power asked.
        terminal_w: f64,
        /// Discharge limit.
        max_discharge_w: f64,
        /// Charge limit.
        max_charge_w: f64,
    },
    /// The motor stands still and cannot take electrical power back.
    #[error("motor at standstill cannot return {:.0} W", -electrical_w)]
    MotorStopped {
        /// Step.
        k: usize,
        /// Electrical power asked.
        electrical_w: f64,
    },
    /// A conventional car asked to use a battery.
    #[error("no battery to take {internal_w:.0} W")]
    NoBattery {
        /// Step.
        k: usize,
        /// Internal power asked.
        internal_w: f64,
    },
    /// The engine would charge the battery with charging switched off.
    #[error("charging by the engine is switched off (battery would take {terminal_w:.0} W)")]
    ChargingDisabled {
        /// Step.
        k: usize,
        /// Terminal power.
        terminal_w: f64,
    },
    /// Engine off where the model does not allow it.
    #[error("the engine may not be switched off here")]
    EngineOffNotAllowed {
        /// Step.
        k: usize,
    },
    /// Engine off but the motor does not cover the demand.
    #[error("engine off but the motor falls {short_w:.0} W short")]
    EngineOffShort {
        /// Step.
        k: usize,
        /// Missing power.
        short_w: f64,
    },
}
