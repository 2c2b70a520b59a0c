//! `optimize`, `simulate` and `derive`: the options as keywords, handed to `hybrid_ems` flat
//! (its `*Flags`, the CLI's too, so the checks and their order are the CLI's), on a worker
//! thread with the GIL released ([`crate::interrupt`]). Each returns the result's JSON (what
//! `--json` prints, with `settings`), the per-step CSV (what `--trajectory` writes) and the
//! warnings the CLI prints on stderr.

use crate::cycle::Cycle;
use crate::interrupt;
use crate::vehicle::Vehicle;
use hybrid_ems::{
    defaults, ControllerChoice, DeriveFlags, ModeFlags, OptimizeFlags, SimulateFlags,
};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

type Returned<'py> = (String, Bound<'py, PyBytes>, Vec<String>);
type Optimized<'py> = (
    String,
    Bound<'py, PyBytes>,
    Vec<String>,
    Option<Bound<'py, PyBytes>>,
);

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The vehicle's warnings, then the job's notes: what the CLI prints on stderr, in its order.
fn warnings(v: &Vehicle, notes: &[hybrid_ems::Note]) -> Vec<String> {
    let mut out = v.warning_lines();
    out.extend(notes.iter().map(ToString::to_string));
    out
}

/// The DP optimum (or `method="pmp"`) of `vehicle` on `cycle`; options as `cargo xtask optimize`.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, model = defaults::MODEL.to_owned(), grid_j = defaults::GRID_J,
    eta_s = None, gear = defaults::GEAR.to_owned(), engine_speed = defaults::ENGINE_SPEED.to_owned(),
    engine_off = false, set = Vec::new(), best_effort = false, method = defaults::METHOD.to_owned(),
    soc_tol = None, s_max_g_per_j = None,
    engine_state = false, start_cost_g = None, min_on_s = None, min_off_s = None,
    gear_state = false, shift_cost_g = None, adjacent_shifts = false, export_cost_matrix = false))]
#[allow(clippy::too_many_arguments)]
pub fn optimize<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    cycle: &Bound<'py, Cycle>,
    model: String,
    grid_j: f64,
    eta_s: Option<f64>,
    gear: String,
    engine_speed: String,
    engine_off: bool,
    set: Vec<String>,
    best_effort: bool,
    method: String,
    soc_tol: Option<f64>,
    s_max_g_per_j: Option<f64>,
    engine_state: bool,
    start_cost_g: Option<f64>,
    min_on_s: Option<usize>,
    min_off_s: Option<usize>,
    gear_state: bool,
    shift_cost_g: Option<f64>,
    adjacent_shifts: bool,
    export_cost_matrix: bool,
) -> PyResult<Optimized<'py>> {
    let flags = OptimizeFlags {
        model,
        eta_s,
        grid_j,
        gear,
        engine_speed,
        engine_off,
        set,
        best_effort,
        modes: ModeFlags {
            engine_state,
            start_cost_g,
            min_on_s,
            min_off_s,
            gear_state,
            shift_cost_g,
            adjacent_shifts,
        },
        method,
        soc_tol,
        s_max_g_per_j,
        export_cost_matrix,
        // The package always returns the per-step columns.
        trajectory: true,
    };
    let (v, c) = (vehicle.get(), cycle.get());
    let out = interrupt::run(py, |stop| {
        let request = flags.request().map_err(text)?;
        hybrid_ems::optimize(v.get(), c.get(), &request, &stop.context()).map_err(text)
    })?;
    let cost = out.cost_matrix_json.as_deref().map(|b| PyBytes::new(py, b));
    Ok((
        crate::to_json(&out.result)?,
        PyBytes::new(py, &out.trajectory_csv),
        warnings(v, &out.notes),
        cost,
    ))
}

/// A forward run: a conventional car (or a hybrid with its battery idle) without a
/// controller, else under `controller` (a built-in name or a file) or `controller_json`;
/// `horizon_s` a `horizon_dp` controller's preview in place of its own.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, controller = None, controller_json = None,
    repeat = defaults::REPEAT, model = defaults::MODEL.to_owned(), engine_off = false,
    set = Vec::new(), best_effort = false, horizon_s = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    cycle: &Bound<'py, Cycle>,
    controller: Option<String>,
    controller_json: Option<String>,
    repeat: usize,
    model: String,
    engine_off: bool,
    set: Vec<String>,
    best_effort: bool,
    horizon_s: Option<f64>,
) -> PyResult<Returned<'py>> {
    let (v, c) = (vehicle.get(), cycle.get());
    let controller = match (controller, controller_json) {
        (None, None) => None,
        (Some(name), None) => Some(ControllerChoice::Named(name)),
        (None, Some(json)) => Some(ControllerChoice::Json(json)),
        (Some(_), Some(_)) => {
            return Err(crate::err("give controller or controller_json, not both"))
        }
    };
    let flags = SimulateFlags {
        controller,
        repeat,
        model,
        engine_off,
        set,
        best_effort,
        horizon_s,
        // The package always returns the per-step columns.
        trajectory: true,
    };
    let out = interrupt::run(py, |stop| {
        let request = flags.request().map_err(text)?;
        hybrid_ems::simulate(v.get(), c.get(), &request, &stop.context()).map_err(text)
    })?;
    Ok((
        crate::to_json(&out.result)?,
        PyBytes::new(py, out.trajectory_csv.as_deref().unwrap_or_default()),
        warnings(v, &out.notes),
    ))
}

/// A controller from the DP optimum of `cycle`, as `cargo xtask derive`: its JSON (what
/// `--out` writes), the report (what the CLI prints: the rules' table, or for ECMS the DP
/// against the controller on the training cycle), and the warnings.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, kind = defaults::DERIVE_KIND.to_owned(),
    model = defaults::MODEL.to_owned(), engine_off = false, grid_j = defaults::GRID_J))]
pub fn derive<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    cycle: &Bound<'py, Cycle>,
    kind: String,
    model: String,
    engine_off: bool,
    grid_j: f64,
) -> PyResult<(String, String, Vec<String>)> {
    let flags = DeriveFlags {
        kind,
        model,
        engine_off,
        grid_j,
    };
    let (v, c) = (vehicle.get(), cycle.get());
    let out = interrupt::run(py, |stop| {
        let request = flags.request().map_err(text)?;
        hybrid_ems::derive(v.get(), c.get(), &request, &stop.context()).map_err(text)
    })?;
    Ok((out.controller_json, out.report, warnings(v, &out.notes)))
}
