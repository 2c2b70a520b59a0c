//! The sweep file as written in JSON: base vehicle, axes, designs, cycles, methods.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A design sweep (see the crate docs for an example).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name of the study (letters, digits, `_`, `-`, `.`).
    pub name: String,
    /// Sources and assumptions, for the reader.
    #[serde(default)]
    pub notes: Vec<String>,
    /// The base vehicle: a preset name or a vehicle JSON file (relative to the sweep file).
    pub vehicle: String,
    /// What varies, each axis one value of the vehicle's JSON.
    pub axes: Vec<Axis>,
    /// An explicit list of designs (axis name → value); absent: the full grid of the axes'
    /// values, the first axis varying slowest.
    #[serde(default)]
    pub designs: Option<Vec<BTreeMap<String, f64>>>,
    /// Cycles: built-in names or trace files (relative to the sweep file).
    pub cycles: Vec<String>,
    /// How each design is driven over each cycle.
    pub methods: Vec<Method>,
}

/// One dimension of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Column name in the results (letters, digits, `_`; unique).
    pub name: String,
    /// JSON Pointer into the vehicle file (`/transmission/final_drive_ratio`, `/motor`).
    pub path: String,
    /// What a value does there.
    pub op: Op,
    /// The values (full grid only).
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// Evenly spaced values (full grid only), instead of `values`.
    #[serde(default)]
    pub range: Option<Range>,
    /// `battery_modules`: how many modules the base vehicle's battery has.
    #[serde(default)]
    pub base_modules: Option<u32>,
    /// Body mass added per unit of the value above the base's (kg per unit; the base is the
    /// vehicle's value for `set`, 1 for `scale`, the rated power in W for `motor_power`,
    /// `base_modules` for `battery_modules`); negative below the base.
    #[serde(default)]
    pub added_mass_kg_per_unit: Option<f64>,
    /// Other numbers (JSON Pointers) multiplied by the same factor as the axis's target:
    /// `x / base` for `set`, `x` for `scale`, the power or module ratio for `motor_power`
    /// and `battery_modules` (a motor's `rated_voltage_v` that follows the pack's voltage).
    #[serde(default)]
    pub scale_also: Vec<String>,
}

/// What an axis value does at its path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Op {
    /// Replace the number at the path.
    Set,
    /// Multiply the number, or every number of the array, at the path.
    Scale,
    /// The motor object at the path re-rated to this mechanical power (W): torque scaled at
    /// equal speed range, losses and inertia with it (see [`crate::scale::motor`]).
    MotorPower,
    /// The battery object at the path built of this many modules in series: voltage,
    /// energy, resistance and power limits scale with the count (see [`crate::scale::battery`]).
    BatteryModules,
}

/// `from` to `to` inclusive, by `step` or in `count` values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub from: f64,
    /// Last value (included).
    pub to: f64,
    /// Spacing; `(to − from) / step` must be a whole number.
    #[serde(default)]
    pub step: Option<f64>,
    /// Number of values, instead of `step`.
    #[serde(default)]
    pub count: Option<usize>,
}

/// How a design is driven over a cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Method {
    /// The DP optimum.
    Dp(DpMethod),
    /// A rule-based controller driven forward.
    Controller(ControllerMethod),
}

/// The DP optimum under a model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DpMethod {
    /// Label in the results; default `dp_MODEL_GRIDJ`.
    #[serde(default)]
    pub label: Option<String>,
    /// Thesis model (I … XI).
    #[serde(default = "default_model")]
    pub model: String,
    /// Model VI's constant battery + motor efficiency.
    #[serde(default)]
    pub eta_s: Option<f64>,
    /// Energy grid step (J).
    #[serde(default = "default_grid_j")]
    pub grid_j: f64,
    /// `cycle` (prescribed gears) or `optimal`.
    #[serde(default = "default_gear")]
    pub gear: String,
    /// Toggles set over the model's (`{"engine_off_unloaded": true}`).
    #[serde(default)]
    pub set: BTreeMap<String, bool>,
    /// Drive steps beyond the car at its most instead of calling the design infeasible.
    #[serde(default)]
    pub best_effort: bool,
}

/// A controller: a built-in name or a controller JSON file (relative to the sweep file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerMethod {
    /// Label in the results; default the controller's name.
    #[serde(default)]
    pub label: Option<String>,
    /// `power-split`, `torque-split`, `power-split-cs`, `torque-split-cs` or a file.
    pub controller: String,
    /// Thesis model whose losses the simulation includes.
    #[serde(default = "default_model")]
    pub model: String,
    /// Copies of the cycle driven back to back.
    #[serde(default = "default_repeat")]
    pub repeat: usize,
    /// Drive steps beyond the car at its most instead of calling the design infeasible.
    #[serde(default)]
    pub best_effort: bool,
}

fn default_model() -> String {
    "V".into()
}
fn default_grid_j() -> f64 {
    100.0
}
fn default_gear() -> String {
    "cycle".into()
}
fn default_repeat() -> usize {
    1
}

impl Method {
    /// The label of its result rows.
    pub fn label(&self) -> String {
        match self {
            Method::Dp(m) => m
                .label
                .clone()
                .unwrap_or_else(|| format!("dp_{}_{}J", m.model.trim(), m.grid_j)),
            Method::Controller(c) => c.label.clone().unwrap_or_else(|| c.controller.clone()),
        }
    }
}
