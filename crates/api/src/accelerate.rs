//! `accelerate`: a full-throttle run from standstill (crates/performance) with the CLI's
//! defaults, its last checks and the `settings` of its JSON result.

use drivetrain::Powertrain;
use performance::{AccelRun, AccelSettings};
use serde_json::{Map, Value};

/// The run's settings from the two options the CLI has (`--dt-s`, `--top-speed-m-s`).
pub fn options(dt_s: f64, top_speed_m_s: f64) -> AccelSettings {
    AccelSettings {
        dt_s,
        top_speed_m_s,
        ..AccelSettings::default()
    }
}

/// The run of `car` (named `given` in errors, as the user gave it), every number checked.
pub fn run(car: &Powertrain, given: &str, s: &AccelSettings) -> Result<AccelRun, String> {
    let run = performance::accelerate(car, s).map_err(|e| format!("{given}: {e}"))?;
    // The numbers (the settings hold nulls of their own: toggles not set).
    let numbers = (
        &run.steps,
        &run.engine_load,
        run.top_speed_m_s,
        run.time_0_100_s.unwrap_or(0.0),
        run.distance_0_100_m.unwrap_or(0.0),
    );
    crate::checks::finite("accelerate", &numbers)?;
    Ok(run)
}

/// The settings object of a run's JSON result (`vehicle` as [`crate::settings::vehicle`]).
pub fn settings(s: &AccelSettings, vehicle: Value, program: Value) -> Map<String, Value> {
    let mut m = crate::settings::model("V", &s.toggles, true);
    m.insert("command".into(), "accelerate".into());
    m.insert("vehicle".into(), vehicle);
    m.insert("run".into(), serde_json::to_value(s).unwrap_or_default());
    m.insert("program".into(), program);
    m
}

/// The JSON result (what `--json` prints and `--out` writes): the run with its settings.
pub fn json(
    run: &AccelRun,
    s: &AccelSettings,
    vehicle: Value,
    program: Value,
) -> Result<Value, String> {
    crate::settings::wrap(run, settings(s, vehicle, program))
}
