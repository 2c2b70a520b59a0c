//! Plausibility warnings after a vehicle or component file is loaded: printed on stderr as
//! `warning: FILE: PATH: why`, once per load, outside every hot loop. Warnings never stop a run.

use components::plausible::{self, Warning as Found};
use drivetrain::{Body, Powertrain, VehicleFile};
use std::fmt;

/// A plausible-but-odd value of a loaded file. Display is `FILE: PATH: why`, what the CLI
/// prints after `warning: ` (and the Python package warns with).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// The file as the user named it (`odd.json`, a preset's name).
    pub file: String,
    /// The JSON path of the value, e.g. `body.mass_kg`.
    pub path: String,
    /// The likely mistake, in words.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.path, self.message)
    }
}

/// `found` as warnings on `file`.
pub(crate) fn on(file: &str, found: Vec<Found>) -> Vec<Warning> {
    found
        .into_iter()
        .map(|w| Warning {
            file: file.to_owned(),
            path: w.path,
            message: w.message,
        })
        .collect()
}

/// Warnings on the body: the usual slips are a unit off by 1000 or a percentage.
fn body(b: &Body) -> Vec<Found> {
    let mut out = Vec::new();
    let mut warn = |path: &str, ok: bool, message: String| {
        if !ok {
            out.push(Found {
                path: format!("body.{path}"),
                message,
            });
        }
    };
    warn("mass_kg", (300.0..=40_000.0).contains(&b.mass_kg),
        format!("{} kg is outside what road vehicles weigh (300-40 000 kg): tonnes given where kg are expected?", b.mass_kg));
    warn(
        "drag_coefficient",
        b.drag_coefficient <= 1.5,
        format!(
            "{} is above any road vehicle's c_d (cars 0.25-0.40, trucks up to about 1)",
            b.drag_coefficient
        ),
    );
    warn(
        "frontal_area_m2",
        b.frontal_area_m2 <= 12.0,
        format!(
            "{} m² is above any road vehicle's frontal area (cars about 2 m²): cm² or dm²?",
            b.frontal_area_m2
        ),
    );
    // A motorcycle with its rider shows about 0.6 m², a small car 1.5 m²; 0 is a car
    // without air drag, which the road-load warning below covers.
    warn(
        "frontal_area_m2",
        b.frontal_area_m2 == 0.0 || b.frontal_area_m2 >= 0.5,
        format!(
            "{} m² is below any road vehicle's frontal area (cars about 2 m², a motorcycle \
             with rider 0.6 m²): a unit off, or the drag area c_d·A given?",
            b.frontal_area_m2
        ),
    );
    warn(
        "rolling_resistance",
        b.rolling_resistance > 0.0 || b.drag_coefficient * b.frontal_area_m2 > 0.0,
        "no rolling resistance and no air drag: the car meets no road load on level \
         ground, and coasts for ever"
            .to_string(),
    );
    warn("rolling_resistance", b.rolling_resistance <= 0.05,
        format!("{} is far above a tyre's c_r (0.007-0.015): per cent given where a fraction is expected?", b.rolling_resistance));
    warn("wheel_radius_m", (0.15..=1.5).contains(&b.wheel_radius_m),
        format!("{} m is outside what wheels measure (0.25-0.6 m for cars): mm or cm given where m is expected?", b.wheel_radius_m));
    warn(
        "aux_power_w",
        b.aux_power_w <= 20_000.0,
        format!(
            "{} W of auxiliaries is implausible (cars 200-2000 W)",
            b.aux_power_w
        ),
    );
    out
}

/// Every warning on an assembled car; `battery_capacity_ah` from the file when it has one.
pub(crate) fn car(
    car: &Powertrain,
    battery_capacity_ah: Option<f64>,
    rated_voltage_v: Option<f64>,
) -> Vec<Found> {
    let mut out = body(car.body());
    out.extend(
        plausible::engine(car.engine())
            .into_iter()
            .map(|w| w.within("engine")),
    );
    out.extend(
        car.transmission()
            .warnings()
            .into_iter()
            .map(|w| w.within("transmission")),
    );
    if let (Some(m), Some(v)) = (car.motor(), rated_voltage_v) {
        out.extend(
            plausible::motor(m, v)
                .into_iter()
                .map(|w| w.within("motor")),
        );
    }
    let layout = car.layout(&drivetrain::Toggles::default(), drivetrain::GearMode::Cycle);
    if car.motor().is_some() && !layout.machine_slots().contains(&"motor") {
        out.push(Found {
            path: "motor".into(),
            message:
                "no battery feeds it: the motor turns idle with the shaft (only its inertia counts)"
                    .into(),
        });
    }
    if let Some((motor_w, battery_w, soc)) = car.battery_limits_motor_w() {
        out.push(Found {
            path: "battery".into(),
            message: format!(
                "delivers at most {:.1} kW at SOC {} (its power limit or what its cells give), less than the motor's {:.1} kW: the motor is held to what the battery gives",
                battery_w / 1e3,
                soc,
                motor_w / 1e3
            ),
        });
    }
    if let Some(b) = car.battery() {
        out.extend(
            plausible::battery(b, battery_capacity_ah)
                .into_iter()
                .map(|w| w.within("battery")),
        );
    }
    out
}

/// What [`car`] needs from the file before assembly consumes it.
pub(crate) fn facts(v: &VehicleFile) -> (Option<f64>, Option<f64>) {
    let ah = v
        .battery
        .as_ref()
        .and_then(|b| serde_json::to_value(b).ok())
        .and_then(|j| j["capacity_ah"].as_f64());
    (ah, v.motor.as_ref().map(|m| m.rated_voltage_v()))
}

/// The scale factors of the vehicle's part references that are plausible but odd.
pub(crate) fn parts(v: &VehicleFile) -> Vec<Found> {
    v.parts
        .iter()
        .flat_map(|p| {
            p.warnings.iter().map(|w| Found {
                path: format!("{}.scale", p.slot),
                message: format!("part {}: {w}", p.part),
            })
        })
        .collect()
}

/// Warnings on a file `validate` accepted: a vehicle (assembled) or one engine, motor, battery
/// or transmission.
pub(crate) fn of_file(file: &str, text: &str, dir: &std::path::Path) -> Vec<Found> {
    let Ok(value) = serde_json::from_str::<serde_json::Value>(text) else {
        return Vec::new();
    };
    if value.get("body").is_some() {
        let Ok(v) = VehicleFile::from_json_in(file, text, Some(dir)) else {
            return Vec::new();
        };
        let (ah, volts) = facts(&v);
        let mut out = parts(&v);
        out.extend(Powertrain::assemble(v).map_or_else(|_| Vec::new(), |c| car(&c, ah, volts)));
        return out;
    }
    let tag = value
        .get("type")
        .and_then(|t| t.as_str())
        .unwrap_or_default();
    let role = components::kinds()
        .into_iter()
        .find(|k| k.tag == tag)
        .map(|k| k.role);
    let component = match role {
        Some("engine") => serde_json::from_value::<Box<dyn components::Engine>>(value.clone())
            .ok()
            .and_then(|e| e.map().ok())
            .map(|m| plausible::engine(&m)),
        Some("motor") => serde_json::from_value::<Box<dyn components::Motor>>(value.clone())
            .ok()
            .and_then(|m| Some(plausible::motor(&m.map().ok()?, m.rated_voltage_v()))),
        Some("battery") => serde_json::from_value::<Box<dyn components::Battery>>(value.clone())
            .ok()
            .and_then(|b| b.model().ok())
            .map(|b| plausible::battery(&b, value["capacity_ah"].as_f64())),
        Some("transmission") => {
            serde_json::from_value::<Box<dyn components::Transmission>>(value.clone())
                .ok()
                .map(|t| t.warnings())
        }
        _ => None,
    };
    component.unwrap_or_default()
}
