//! What a controller sees at a step ([`Context`]) and what it answers ([`Decision`]).

use drivetrain::{ClutchState, Mode, StepView};
use serde::Serialize;

/// One step as a controller sees it: the demand of the prescribed gear, the battery's state
/// and what the motor can do at this speed.
///
/// `drive_w` is the thesis's drive power P_v: what engine and motor together must put on the
/// shaft (gearbox input), negative when braking power is available to the motor, already net
/// of engine drag and of the share the friction brakes keep (thesis §6.1: `P_em = P_v −
/// P_drag` in BER). `torque_nm` is the torque at the gearbox input, T_mt = P_v / ω (§6.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Context {
    /// Step index.
    pub k: usize,
    /// Drive power at the gearbox input P_v (W).
    pub drive_w: f64,
    /// Power at the wheels incl. rotating inertia (W).
    pub wheel_w: f64,
    /// Torque at the gearbox input T_mt = P_v / ω (N·m); 0 with the clutch open.
    pub torque_nm: f64,
    /// Vehicle speed (m/s).
    pub speed_m_s: f64,
    /// Engine and motor speed (rad/s), idle speed when the clutch is open.
    pub shaft_speed_rad_s: f64,
    /// Gear (0: none).
    pub gear: u8,
    /// Clutch state.
    pub clutch: ClutchState,
    /// The car stands still.
    pub standstill: bool,
    /// The wheels brake.
    pub braking: bool,
    /// Battery state of charge (energy based, as the DP).
    pub soc: f64,
    /// Lower end of the SOC window.
    pub soc_min: f64,
    /// Upper end of the SOC window.
    pub soc_max: f64,
    /// Most generating mechanical motor power at this speed (W, ≤ 0), within the motor's
    /// torque and power limits and the battery's charge limit.
    pub motor_min_w: f64,
    /// Most motoring mechanical power at this speed (W, ≥ 0), within the motor's limits and
    /// the battery's discharge limit (auxiliaries included).
    pub motor_max_w: f64,
    /// Braking power engine drag takes before the motor (W).
    pub drag_w: f64,
    /// Whether the engine may be off here (idle stop at standstill; the engine-off variant
    /// of thesis §6.3 while moving).
    pub engine_off_allowed: bool,
}

/// A controller's answer: the motor's mechanical power on the shaft and whether the engine
/// runs; the engine covers the rest of the drive power.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Decision {
    /// The mode the rule meant (the simulated point may differ after a fallback).
    pub mode: Mode,
    /// Motor mechanical power (W, > 0 driving, < 0 generating).
    pub motor_w: f64,
    /// Whether the engine runs (idling or loaded).
    pub engine_on: bool,
}

impl Decision {
    /// Standstill: engine off where allowed (IS), else idling; motor idle.
    pub fn idle_stop(ctx: &Context) -> Self {
        let off = ctx.engine_off_allowed;
        Self {
            mode: if off { Mode::IS } else { Mode::Idle },
            motor_w: 0.0,
            engine_on: !off,
        }
    }

    /// Brake energy recovery: the motor takes all the braking power offered at the shaft,
    /// up to its generating limit; the engine idles or, where allowed, is off.
    pub fn ber(ctx: &Context) -> Self {
        Self {
            mode: Mode::BER,
            motor_w: ctx.drive_w.min(0.0).max(ctx.motor_min_w),
            engine_on: !ctx.engine_off_allowed,
        }
    }

    /// Motor only: the motor covers the whole drive power; the engine idles or is off.
    ///
    /// The motor is asked for a hair more (10⁻⁶ relative + 1 mW) so that rounding in the
    /// motor map's inversion never leaves the engine a few nanowatts to deliver, which would
    /// make the step motor assist.
    pub fn motor_only(ctx: &Context) -> Self {
        let p = ctx.drive_w.max(0.0);
        Self {
            mode: Mode::M,
            motor_w: p + 1e-6 * p + 1e-3,
            engine_on: !ctx.engine_off_allowed,
        }
    }

    /// Engine only.
    pub fn engine(_ctx: &Context) -> Self {
        Self {
            mode: Mode::E,
            motor_w: 0.0,
            engine_on: true,
        }
    }

    /// Charging: the motor generates `-motor_w` (clamped to `[motor_min_w, 0]`).
    pub fn charge(ctx: &Context, motor_w: f64) -> Self {
        Self {
            mode: Mode::CH,
            motor_w: motor_w.min(0.0).max(ctx.motor_min_w),
            engine_on: true,
        }
    }

    /// Motor assist with `motor_w` (clamped to `[0, motor_max_w]` and to the drive power).
    pub fn assist(ctx: &Context, motor_w: f64) -> Self {
        Self {
            mode: Mode::MA,
            motor_w: motor_w.min(ctx.motor_max_w).min(ctx.drive_w).max(0.0),
            engine_on: true,
        }
    }
}

impl Context {
    /// The context of a step from what its layout shows a controller, the battery at `soc`
    /// in its window `(soc_min, soc_max)`.
    pub fn new(view: &StepView, soc: f64, (soc_min, soc_max): (f64, f64)) -> Self {
        let w = view.shaft_speed_rad_s;
        let torque_nm = if view.clutch != ClutchState::Open && w > 0.0 {
            view.drive_w / w
        } else {
            0.0
        };
        Self {
            k: view.k,
            drive_w: view.drive_w,
            wheel_w: view.wheel_w,
            torque_nm,
            speed_m_s: view.speed_m_s,
            shaft_speed_rad_s: w,
            gear: view.gear,
            clutch: view.clutch,
            standstill: view.standstill,
            braking: view.braking,
            soc,
            soc_min,
            soc_max,
            motor_min_w: view.machine_min_w,
            motor_max_w: view.machine_max_w,
            drag_w: view.drag_w,
            engine_off_allowed: view.engine_off_allowed,
        }
    }
}
