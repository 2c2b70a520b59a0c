//! The loaders under fuzz, each with its valid seed files and what it must do with a mutant:
//! refuse it with a message, or accept it and then give only finite results.

use drivetrain::{Powertrain, Toggles, VehicleFile};
use std::sync::OnceLock;

/// A loader: its name, valid files to mutate, and the check of one mutant (`Ok(true)`:
/// accepted and used, `Ok(false)`: refused with a message, `Err`: a broken promise).
pub struct Target {
    /// `vehicle`, `component`, `cycle-csv`, `cycle-json` or `controller`.
    pub name: &'static str,
    /// (label, text) of each valid file.
    pub seeds: Vec<(String, String)>,
    /// The check.
    pub check: fn(&[u8]) -> Result<bool, String>,
}

impl std::fmt::Debug for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Target").field("name", &self.name).finish()
    }
}

/// A refusal must say something readable; a panic, an empty message or a number echoed in
/// more digits than a person reads (`1e300` as 301 digits) is a failure.
fn refused(msg: String) -> Result<bool, String> {
    if msg.trim().is_empty() {
        return Err("refused with an empty message".into());
    }
    let longest = msg
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    if longest > LONGEST_DIGITS {
        return Err(format!(
            "refused with a number of {longest} digits in its message: {msg}"
        ));
    }
    Ok(false)
}

/// The most digits a message may show in a row: a 20-digit integer a user wrote
/// (`18446744073709551616`) is echoed as written, a double never takes more than 17.
const LONGEST_DIGITS: usize = 20;

fn text(bytes: &[u8]) -> Option<&str> {
    std::str::from_utf8(bytes).ok()
}

/// The ECE part of the NEDC: short, with gears, for driving what a loader accepted.
fn ece() -> &'static cycles::Cycle {
    static ECE: OnceLock<cycles::Cycle> = OnceLock::new();
    ECE.get_or_init(|| cycles::by_name("ece").unwrap_or_else(|_| cycles::nedc()))
}

fn civic() -> &'static Powertrain {
    static CAR: OnceLock<Powertrain> = OnceLock::new();
    CAR.get_or_init(|| {
        VehicleFile::resolve("civic_ima_mt")
            .ok()
            .and_then(|v| Powertrain::assemble(v).ok())
            .expect("the civic_ima_mt preset assembles")
    })
}

fn jazz() -> &'static Powertrain {
    static CAR: OnceLock<Powertrain> = OnceLock::new();
    CAR.get_or_init(|| {
        VehicleFile::resolve("jazz_1.4_mt")
            .ok()
            .and_then(|v| Powertrain::assemble(v).ok())
            .expect("the jazz_1.4_mt preset assembles")
    })
}

/// Drives `car` over `cycle` as `simulate` would; a refusal is fine, a non-finite result not.
fn drive(car: &Powertrain, cycle: &cycles::Cycle) -> Result<(), String> {
    if car.is_hybrid() {
        let mut c = rules::controller_by_name_or_path("power-split").map_err(|e| e.to_string())?;
        let t = Toggles::model("V").ok_or("model V")?;
        if let Ok(run) = rules::simulate(car, cycle, c.as_mut(), &t, &rules::SimOptions::default())
        {
            crate::checks::finite_points("simulate", &run.points)?;
            crate::checks::finite("simulate", &run)?;
        }
    } else if let Ok((res, points)) =
        drivetrain::simulate_conventional(car, cycle, &Toggles::CONVENTIONAL)
    {
        crate::checks::finite_points("simulate", &points)?;
        crate::checks::finite("simulate", &res)?;
    }
    Ok(())
}

fn check_vehicle(bytes: &[u8]) -> Result<bool, String> {
    let Some(t) = text(bytes) else {
        return Ok(false);
    };
    let car = match VehicleFile::from_json("fuzz.json", t).map_err(|e| e.to_string()) {
        Ok(v) => Powertrain::assemble(v).map_err(|e| e.to_string()),
        Err(e) => Err(e),
    };
    match car {
        Err(e) => refused(e),
        Ok(car) => drive(&car, ece()).map(|()| true),
    }
}

fn check_component(bytes: &[u8]) -> Result<bool, String> {
    let Some(t) = text(bytes) else {
        return Ok(false);
    };
    if let Err(e) = drivetrain::validate_json("fuzz.json", t) {
        return refused(e.to_string());
    }
    // Accepted components must give finite tables.
    fn finite(xs: impl IntoIterator<Item = f64>, what: &str) -> Result<(), String> {
        match xs.into_iter().find(|x| !x.is_finite()) {
            Some(x) => Err(format!("{what} holds {x}")),
            None => Ok(()),
        }
    }
    if let Ok(e) = serde_json::from_str::<Box<dyn components::Engine>>(t) {
        let m = e.map().map_err(|e| format!("validated but no map: {e}"))?;
        finite(m.fuel_g_s.values().iter().copied(), "fuel map")?;
        finite(m.wot_nm.ys().iter().copied(), "WOT curve")?;
        let ool = m.ool(40, 30);
        finite(
            (0..=10).map(|i| ool.speed_for_power(f64::from(i) * 5e3)),
            "OOL",
        )?;
    }
    if let Ok(mo) = serde_json::from_str::<Box<dyn components::Motor>>(t) {
        let m = mo.map().map_err(|e| format!("validated but no map: {e}"))?;
        finite(m.loss_w.values().iter().copied(), "motor loss map")?;
    }
    Ok(true)
}

fn check_cycle(bytes: &[u8], ext: &str) -> Result<bool, String> {
    // Through a file, as users give traces: the extension picks the format.
    let path = std::env::temp_dir().join(format!(
        "hybrid-ems-fuzz-{}-{:?}.{ext}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::write(&path, bytes).map_err(|e| e.to_string())?;
    let loaded = cycles::load(&path, &cycles::LoadOptions::default());
    let _ = std::fs::remove_file(&path);
    match loaded {
        Err(e) => refused(e.to_string()),
        Ok(c) => {
            if let Some(s) = c
                .steps()
                .find(|s| !(s.speed_m_s.is_finite() && s.grade.is_finite()))
            {
                return Err(format!("accepted a non-finite step {s:?}"));
            }
            if c.n_steps() <= 5000 {
                drive(jazz(), &c)?;
            }
            Ok(true)
        }
    }
}

fn check_csv(bytes: &[u8]) -> Result<bool, String> {
    check_cycle(bytes, "csv")
}

fn check_json(bytes: &[u8]) -> Result<bool, String> {
    check_cycle(bytes, "json")
}

fn check_controller(bytes: &[u8]) -> Result<bool, String> {
    let Some(t) = text(bytes) else {
        return Ok(false);
    };
    match rules::controller_from_json(t) {
        Err(e) => refused(e.to_string()),
        Ok(mut c) => {
            let t = Toggles::model("V").ok_or("model V")?;
            let opts = rules::SimOptions::default();
            if let Ok(run) = rules::simulate(civic(), ece(), c.as_mut(), &t, &opts) {
                crate::checks::finite("simulate", &run)?;
            }
            Ok(true)
        }
    }
}

/// Every target with its seeds.
pub fn all() -> Result<Vec<Target>, String> {
    let vehicles: Vec<(String, String)> = drivetrain::PRESETS
        .iter()
        .map(|(n, t)| ((*n).to_string(), (*t).to_string()))
        .collect();
    let mut components = Vec::new();
    for (name, text) in &vehicles[..2] {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
        for role in ["engine", "motor", "battery", "transmission", "clutch"] {
            if let Some(c) = v.get(role) {
                let pretty = serde_json::to_string_pretty(c).map_err(|e| e.to_string())?;
                components.push((format!("{name}.{role}"), pretty));
            }
        }
    }
    components.push(("tabulated_engine".into(), TABULATED_ENGINE.into()));
    components.push(("tabulated_motor".into(), TABULATED_MOTOR.into()));
    let ece = ece();
    let short = ece.slice(&cycles::Phase::new("short", 0, 120));
    let csv_seeds = vec![
        ("ece.csv".into(), csv_of(&short)),
        ("semicolons.csv".into(), SEMICOLON_CSV.into()),
    ];
    let rows: Vec<serde_json::Value> = (0..=short.n_steps())
        .map(|k| serde_json::json!({"t": k, "speed_kmh": short.speed_m_s[k] * 3.6}))
        .collect();
    let json_seeds = vec![
        (
            "cycle.json".into(),
            serde_json::to_string(&short).map_err(|e| e.to_string())?,
        ),
        (
            "rows.json".into(),
            serde_json::to_string(&rows).map_err(|e| e.to_string())?,
        ),
        ("columns.json".into(), COLUMNS_JSON.into()),
    ];
    let mut controllers = Vec::new();
    for name in rules::CONTROLLER_NAMES {
        let c = rules::controller_by_name_or_path(name).map_err(|e| e.to_string())?;
        let text = serde_json::to_string_pretty(&c).map_err(|e| e.to_string())?;
        controllers.push((name.to_string(), text));
    }
    Ok(vec![
        Target {
            name: "vehicle",
            seeds: vehicles,
            check: check_vehicle,
        },
        Target {
            name: "component",
            seeds: components,
            check: check_component,
        },
        Target {
            name: "cycle-csv",
            seeds: csv_seeds,
            check: check_csv,
        },
        Target {
            name: "cycle-json",
            seeds: json_seeds,
            check: check_json,
        },
        Target {
            name: "controller",
            seeds: controllers,
            check: check_controller,
        },
    ])
}

fn csv_of(c: &cycles::Cycle) -> String {
    let mut s = String::from("time,speed_kmh,gear,grade\n");
    for k in 0..c.n_steps() {
        let gear = c.gear.as_ref().and_then(|g| g.get(k)).copied().unwrap_or(0);
        s.push_str(&format!("{k},{:.2},{gear},0.01\n", c.speed_m_s[k] * 3.6));
    }
    s
}

const SEMICOLON_CSV: &str = "# a comment\ncycSecs;cycMps;grade_percent\n0;0;0\n0.5;0.3;1\n1;1;2\n2;2.5;2\n3;3;0\n4;3;-1\n5;2;0\n6;0;0\n";

const COLUMNS_JSON: &str = r#"{"name": "cols", "time": [0, 1, 2, 3, 4, 5, 6], "speed_mph": [0, 2, 4, 6, 6, 3, 0], "grade": [0, 0, 0.02, 0.02, 0, 0, 0]}"#;

const TABULATED_ENGINE: &str = r#"{"type": "tabulated_engine",
  "speed_breakpoints_rad_s": [80, 200, 400, 600], "torque_breakpoints_nm": [0, 40, 80, 120],
  "fuel_map_g_s": [[0.1, 0.5, 0.9, 1.3], [0.2, 1.0, 1.8, 2.6], [0.4, 2.0, 3.6, 5.2], [0.6, 3.0, 5.4, 7.8]],
  "wot_torque_nm": [100, 120, 120, 100], "drag_torque_nm": [8, 10, 14, 20],
  "inertia_kg_m2": 0.12, "idle_speed_rad_s": 84}"#;

const TABULATED_MOTOR: &str = r#"{"type": "tabulated_motor",
  "speed_breakpoints_rad_s": [0, 100, 300, 600], "torque_breakpoints_nm": [0, 20, 40, 60],
  "efficiency_map": [[0.7, 0.7, 0.7, 0.7], [0.8, 0.88, 0.86, 0.84], [0.85, 0.9, 0.89, 0.87], [0.84, 0.89, 0.88, 0.86]],
  "max_torque_nm": [60, 60, 33, 16], "max_power_w": 10000, "inertia_kg_m2": 0.01, "rated_voltage_v": 144}"#;
