//! Why a step or an operating point is infeasible, each naming the step and the limit.

use components::{BatteryLimit, EngineLimit, MotorLimit};

/// A step that no control can drive (the car cannot follow the trace).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The step itself cannot be driven, whatever the control (no gear, overspeed, traction
    /// in neutral).
    #[error("t = {k} s: {reason}", k = .0.k(), reason = .0)]
    Cannot(Infeasible),
    /// Every control breaks a limit; the reason given is the one at the least battery use.
    #[error("t = {k} s: needs {:.1} kW at {:.0} rpm: {reason}", demand_w / 1e3, speed_rad_s * 30.0 / std::f64::consts::PI)]
    NoFeasibleControl {
        /// Step.
        k: usize,
        /// Power asked of the power sources.
        demand_w: f64,
        /// Speed of the engine-side shaft.
        speed_rad_s: f64,
        /// The limit.
        reason: Infeasible,
    },
}

impl StepError {
    /// The step.
    pub fn k(&self) -> usize {
        match self {
            StepError::Cannot(r) => r.k(),
            StepError::NoFeasibleControl { k, .. } => *k,
        }
    }

    /// The limit behind the error.
    pub fn reason(&self) -> Infeasible {
        match self {
            StepError::Cannot(r) | StepError::NoFeasibleControl { reason: r, .. } => *r,
        }
    }
}

/// Why one operating point (step, control) is infeasible. The first three concern the step
/// whatever the control; the rest one control.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Infeasible {
    /// The trace asks for traction with no gear engaged.
    #[error("needs {:.1} kW at the wheels with no gear engaged", wheel_w / 1e3)]
    Neutral {
        /// Step.
        k: usize,
        /// Wheel power asked for.
        wheel_w: f64,
    },
    /// The gear would spin the engine past its maximum speed.
    #[error("gear {gear} needs {:.0} rpm, above the engine's {:.0} rpm", speed_rad_s * 30.0 / std::f64::consts::PI, max_rad_s * 30.0 / std::f64::consts::PI)]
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
    #[error("no gear for a moving step (give the cycle a gear column or use a gear schedule)")]
    NoGear {
        /// Step.
        k: usize,
    },
    /// Engine limit (speed range, WOT, map).
    #[error("{limit}")]
    Engine {
        /// Step.
        k: usize,
        /// Limit.
        limit: EngineLimit,
    },
    /// Electric machine limit (the message names the machine by its limit's own words; the
    /// slot tells which machine when a layout has several).
    #[error("{limit}")]
    Motor {
        /// Step.
        k: usize,
        /// The machine's slot in the vehicle file (`motor`, `generator`).
        slot: &'static str,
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
    /// The machine stands still and cannot take electrical power back.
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
    /// A power split's engine at the most its line allows here, with the battery power
    /// given, still leaves the machines short of electrical power.
    #[error("the engine at {engine_max_w:.0} W on its line and the battery leave the machines {short_w:.0} W short")]
    SplitShort {
        /// Step.
        k: usize,
        /// The most engine power the line allows at this step.
        engine_max_w: f64,
        /// Electrical power missing at that engine power.
        short_w: f64,
    },
}

impl Infeasible {
    /// The step.
    pub fn k(&self) -> usize {
        match self {
            Infeasible::Neutral { k, .. }
            | Infeasible::Overspeed { k, .. }
            | Infeasible::NoGear { k }
            | Infeasible::Engine { k, .. }
            | Infeasible::Motor { k, .. }
            | Infeasible::Battery { k, .. }
            | Infeasible::BatteryPower { k, .. }
            | Infeasible::MotorStopped { k, .. }
            | Infeasible::NoBattery { k, .. }
            | Infeasible::ChargingDisabled { k, .. }
            | Infeasible::EngineOffNotAllowed { k }
            | Infeasible::EngineOffShort { k, .. }
            | Infeasible::SplitShort { k, .. } => *k,
        }
    }

    /// Whether the reason concerns the step whatever the control.
    pub fn is_step_level(&self) -> bool {
        match self {
            Infeasible::Neutral { .. }
            | Infeasible::Overspeed { .. }
            | Infeasible::NoGear { .. } => true,
            Infeasible::Engine { .. }
            | Infeasible::Motor { .. }
            | Infeasible::Battery { .. }
            | Infeasible::BatteryPower { .. }
            | Infeasible::MotorStopped { .. }
            | Infeasible::NoBattery { .. }
            | Infeasible::ChargingDisabled { .. }
            | Infeasible::EngineOffNotAllowed { .. }
            | Infeasible::EngineOffShort { .. }
            | Infeasible::SplitShort { .. } => false,
        }
    }

    /// Whether the engine is asked for more than its full-load torque.
    pub fn is_above_wot(&self) -> bool {
        matches!(
            self,
            Infeasible::Engine {
                limit: EngineLimit::AboveWot { .. },
                ..
            }
        )
    }
}
