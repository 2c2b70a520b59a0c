//! Model toggles as data: which losses and modes the power flow includes (thesis models I–XI).

use serde::{Deserialize, Serialize};

/// What an unloaded, running engine burns (motor-only and braking modes with the engine on).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnloadedEngine {
    /// The idle fuel rate, as the thesis assumes (§5.1, §6.3: 0.076 g/s).
    IdleRate,
    /// The map's fuel at zero brake torque at the shaft speed.
    MapAtZeroTorque,
}

/// How the gear is chosen at each step (stepped gearboxes; gearless layouts ignore it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GearMode {
    /// The cycle's prescribed gear (or the default schedule), one lower where the engine
    /// cannot deliver in it (the thesis's setting).
    Cycle,
    /// For each step and control, the lowest-fuel feasible gear (no shift cost).
    Optimal,
}

/// How a layout that decouples engine speed from road speed (a power split) picks it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EngineSpeed {
    /// On Ω, a smooth monotone fit of the engine's optimal operating line (the paper's
    /// control).
    #[default]
    Ool,
    /// For each step and control, the cheapest feasible speed for the engine power it needs.
    Optimal,
}

/// The switches of one model. Every thesis model I–XI is one value of this struct.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Toggles {
    /// Battery losses (η_batt(P)); off: internal = terminal power.
    pub battery_efficiency: bool,
    /// Motor losses (η_em(T, ω)); off: electrical = mechanical power.
    pub motor_efficiency: bool,
    /// Model VI: a constant efficiency of battery and motor together, in [0, 1]; replaces both.
    pub constant_eta_s: Option<f64>,
    /// Engine drag torque absorbs braking power before the motor does.
    pub engine_drag: bool,
    /// Auxiliary load on.
    pub auxiliaries: bool,
    /// Engine off at standstill (IS).
    pub idle_stop: bool,
    /// Brake energy recovery (BER) through the motor.
    pub ber: bool,
    /// The engine may charge the battery through the motor (CH).
    pub charging: bool,
    /// Engine switched off, not idling, in motor-only and braking modes (thesis §6.3).
    pub engine_off_unloaded: bool,
    /// What an unloaded running engine burns.
    pub unloaded_engine: UnloadedEngine,
    /// Gearbox / CVT / final-drive losses.
    pub transmission_losses: bool,
    /// Clutch slip losses at launch.
    pub clutch_slip: bool,
    /// A car without a battery brakes through its closed clutch first: the wheels drive the
    /// crank's auxiliaries and the engine's drag, the friction brakes take the rest (a power
    /// split's EM2 feeds the bus's auxiliaries from the braking power while its engine is
    /// unloaded). Off: the
    /// friction brakes take every braking joule and the engine keeps fuelling its auxiliaries,
    /// as FASTSim 3.1 drives a conventional car. Hybrids recover by `ber` instead.
    #[serde(default = "on")]
    pub braking_drives_auxiliaries: bool,
    /// Engine speed choice where the layout leaves it free (ignored by the others).
    #[serde(default)]
    pub engine_speed: EngineSpeed,
}

fn on() -> bool {
    true
}

impl Default for Toggles {
    /// Model V, the full IMA.
    fn default() -> Self {
        Self::FULL
    }
}

impl Toggles {
    /// Model VII: the hybrid's losses with idle stop, BER and charging off — how a
    /// conventional car is driven (the conventional benchmark of tables 3.1, 3.2, G.1).
    pub const CONVENTIONAL: Toggles = Toggles {
        idle_stop: false,
        ber: false,
        charging: false,
        ..Self::FULL
    };

    const FULL: Toggles = Toggles {
        battery_efficiency: true,
        motor_efficiency: true,
        constant_eta_s: None,
        engine_drag: true,
        auxiliaries: true,
        idle_stop: true,
        ber: true,
        charging: true,
        engine_off_unloaded: false,
        unloaded_engine: UnloadedEngine::IdleRate,
        transmission_losses: true,
        clutch_slip: true,
        braking_drives_auxiliaries: true,
        engine_speed: EngineSpeed::Ool,
    };

    /// Names accepted by [`Toggles::model`].
    pub const MODELS: [&'static str; 13] = [
        "I",
        "II",
        "III",
        "IV",
        "IV+drag",
        "IV+drag+aux",
        "V",
        "VI",
        "VII",
        "VIII",
        "IX",
        "X",
        "XI",
    ];

    /// The thesis's models (tables 5.1–5.3). `VI` is model IV's setting with a constant
    /// η_s (set `constant_eta_s` after); `XI` equals `V`.
    pub fn model(name: &str) -> Option<Self> {
        let f = Self::FULL;
        // The thesis lists "IV + drag + auxiliaries" (4.45) apart from V (4.57) without saying
        // what separates them; we read the gap as the clutch's launch losses, so models I to
        // IV+drag+aux leave clutch slip out and V puts it in.
        let basic = Toggles {
            battery_efficiency: false,
            motor_efficiency: false,
            engine_drag: false,
            auxiliaries: false,
            clutch_slip: false,
            ..f
        };
        Some(match name.trim().to_ascii_uppercase().as_str() {
            "I" => basic,
            "II" => Toggles {
                battery_efficiency: true,
                ..basic
            },
            "III" => Toggles {
                motor_efficiency: true,
                ..basic
            },
            "IV" => Toggles {
                battery_efficiency: true,
                motor_efficiency: true,
                ..basic
            },
            "IV+DRAG" => Toggles {
                battery_efficiency: true,
                motor_efficiency: true,
                engine_drag: true,
                ..basic
            },
            "IV+DRAG+AUX" => Toggles {
                clutch_slip: false,
                ..f
            },
            "V" | "XI" => f,
            "VI" => Toggles {
                constant_eta_s: Some(1.0),
                ..basic
            },
            "VII" => Self::CONVENTIONAL,
            "VIII" => Toggles {
                ber: false,
                charging: false,
                ..f
            },
            "IX" => Toggles {
                charging: false,
                ..f
            },
            "X" => Toggles { ber: false, ..f },
            _ => return None,
        })
    }
}
