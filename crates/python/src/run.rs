//! `optimize`, `simulate` and `derive`: the CLI's steps in the CLI's order (`xtask/src/cmd_*.rs`),
//! through the shared layer, on a worker thread with the GIL released ([`crate::interrupt`]).
//! Each returns the result's JSON (what `--json` prints, with `settings`), the per-step CSV
//! (what `--trajectory` writes) and the warnings the CLI prints on stderr.

use crate::cycle::Cycle;
use crate::interrupt::{self, Stop};
use crate::vehicle::Vehicle;
use api::optimize::{self as opt, Inputs, Method};
use api::{checks, settings, OptimizeOptions};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// A run's result JSON, per-step CSV and warnings (and the cost matrix when asked for).
struct Output {
    json: serde_json::Value,
    csv: Vec<u8>,
    warnings: Vec<String>,
    cost_matrix: Option<Vec<u8>>,
}

type Returned<'py> = (String, Bound<'py, PyBytes>, Vec<String>);
type Optimized<'py> = (
    String,
    Bound<'py, PyBytes>,
    Vec<String>,
    Option<Bound<'py, PyBytes>>,
);

impl Output {
    fn new(json: serde_json::Value, csv: Vec<u8>, warnings: Vec<String>) -> Self {
        Self {
            json,
            csv,
            warnings,
            cost_matrix: None,
        }
    }

    fn into_py(self, py: Python<'_>) -> PyResult<Returned<'_>> {
        Ok((
            crate::to_json(&self.json)?,
            PyBytes::new(py, &self.csv),
            self.warnings,
        ))
    }

    fn into_optimized(self, py: Python<'_>) -> PyResult<Optimized<'_>> {
        let cost = self.cost_matrix.as_deref().map(|b| PyBytes::new(py, b));
        let (json, csv, warnings) = self.into_py(py)?;
        Ok((json, csv, warnings, cost))
    }
}

fn inputs(v: &Vehicle, c: &Cycle) -> Inputs {
    Inputs {
        vehicle: v.settings(),
        cycle: c.settings(),
        program: crate::program(),
    }
}

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A note the CLI prints on stderr as `note: ...`, as one of a run's warnings.
fn note(n: Option<&str>) -> Option<String> {
    n.map(|n| format!("note: {n}"))
}

/// The DP optimum (or `method="pmp"`) of `vehicle` on `cycle`; options as `cargo xtask optimize`.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, model = "V".to_owned(), grid_j = opt::GRID_J, eta_s = None,
    gear = "cycle".to_owned(), engine_speed = "ool".to_owned(), engine_off = false, set = Vec::new(),
    best_effort = false, method = "dp".to_owned(), soc_tol = None, s_max_g_per_j = None,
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
    let o = OptimizeOptions {
        model,
        eta_s,
        grid_j,
        gear,
        engine_speed,
        engine_off,
        set,
        best_effort,
        modes: api::ModeOptions {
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
    };
    let (v, c) = (vehicle.get(), cycle.get());
    interrupt::run(py, |stop| match o.method()? {
        Method::Pmp => pmp(&o, v, c),
        Method::Dp if o.modes.active() => modes(&o, v, c, stop),
        Method::Dp => dp(&o, v, c, stop),
    })?
    .into_optimized(py)
}

fn dp(o: &OptimizeOptions, v: &Vehicle, c: &Cycle, stop: &Stop) -> Result<Output, String> {
    let spec = o.spec()?;
    let (car, mut warnings) = v.assemble()?;
    opt::check_freedoms(&car, &spec)?;
    let label = o.label(&spec);
    let size = opt::check_grid(&car, &c.cycle, &spec)?;
    warnings.extend(opt::grid_note(&size).map(|n| format!("grid: {n}")));
    let hook = |_: usize| stop.check();
    let run = problem::optimize_with_progress(&car, &c.cycle, &spec, &label, Some(&hook))
        .map_err(text)?;
    checks::finite_points("optimize", &run.points)?;
    let mut json = checks::finite("optimize", &run.result)?;
    warnings.extend(opt::soc_snap_note(&car, &run.result).map(|n| format!("note: {n}")));
    let csv = api::trajectory::trajectory_csv(&run.problem.cycle, &run.points, Some(&run.soc));
    warnings.extend(note(checks::undefined_per_distance(
        &mut json,
        run.result.distance_km,
    )));
    let s = o.dp_settings(&spec, &run.result.grid, &inputs(v, c));
    let mut out = Output::new(settings::wrap(&json, s)?, csv, warnings);
    if o.export_cost_matrix {
        out.cost_matrix = Some(opt::cost_matrix_json(&run.problem)?);
    }
    Ok(out)
}

fn modes(o: &OptimizeOptions, v: &Vehicle, c: &Cycle, stop: &Stop) -> Result<Output, String> {
    if o.export_cost_matrix {
        return Err(opt::EXPORT_WITH_MODES.into());
    }
    let mut spec = o.spec()?;
    if o.modes.gear_state {
        spec.gear = problem::GearMode::Optimal;
    }
    let (car, mut warnings) = v.assemble()?;
    let label = o.label(&spec);
    let mspec = o.modes.spec(&car);
    let size = opt::check_modes_grid(&car, &c.cycle, &spec, &mspec)?;
    warnings.extend(opt::grid_note(&size).map(|n| format!("grid: {n}")));
    let hook = |_: usize| stop.check();
    let r = problem::optimize_modes(&car, &c.cycle, &spec, &mspec, &label, Some(&hook))
        .map_err(text)?;
    checks::finite_points("optimize", &r.run.points)?;
    let mut json = checks::finite("optimize", &r.run.result)?;
    let modes_json = checks::finite("optimize", &r.modes)?;
    let csv = api::trajectory::mode_csv(&r);
    warnings.extend(note(checks::undefined_per_distance(
        &mut json,
        r.run.result.distance_km,
    )));
    if let serde_json::Value::Object(obj) = &mut json {
        obj.insert("modes".into(), modes_json);
    }
    let s = o.modes_settings(&spec, &mspec, &r.run.result.grid, &inputs(v, c));
    Ok(Output::new(settings::wrap(&json, s)?, csv, warnings))
}

fn pmp(o: &OptimizeOptions, v: &Vehicle, c: &Cycle) -> Result<Output, String> {
    let (soc_tol, s_max) = o.pmp_params()?;
    let spec = o.spec()?;
    let (car, mut warnings) = v.assemble()?;
    let size = api::simulate::check_pmp(&car, &c.cycle, &spec.toggles, true)?;
    warnings.extend(api::simulate::run_note(&size).map(|n| format!("pmp: {n}")));
    let layout = car.layout(&spec.toggles, drivetrain::GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort: o.best_effort,
        ..Default::default()
    };
    let prep = rules::Prepared::new(&car, layout.as_ref(), &c.cycle, &opts).map_err(text)?;
    let started = std::time::Instant::now();
    let found = rules::pmp(&prep, s_max, soc_tol).map_err(text)?;
    let seconds = started.elapsed().as_secs_f64();
    checks::finite_points("optimize --method pmp", &found.run.points)?;
    let converged = found.run.delta_soc.abs() <= soc_tol;
    if !converged {
        warnings.push(format!(
            "warning: {}",
            opt::pmp_unconverged(found.run.delta_soc, soc_tol, s_max)
        ));
    }
    let csv = rules::trajectory_csv(&found.run).into_bytes();
    let mut json = opt::pmp_json(&found, converged, seconds)?;
    warnings.extend(note(checks::undefined_per_distance(
        &mut json,
        found.run.distance_km,
    )));
    let s = o.pmp_settings(&spec.toggles, soc_tol, s_max, &inputs(v, c));
    Ok(Output::new(settings::wrap(&json, s)?, csv, warnings))
}

/// A forward run: a conventional car (or a hybrid with its battery idle) without a
/// controller, else under `controller` (a built-in name or a file) or `controller_json`.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, controller = None, controller_json = None, repeat = 1,
    model = "V".to_owned(), engine_off = false, best_effort = false))]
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
    best_effort: bool,
) -> PyResult<Returned<'py>> {
    let o = api::SimulateOptions {
        repeat,
        model,
        engine_off,
        best_effort,
    };
    let (v, c) = (vehicle.get(), cycle.get());
    let given = match (controller, controller_json) {
        (None, None) => None,
        (Some(name), None) => Some(Given::Name(name)),
        (None, Some(json)) => Some(Given::Json(json)),
        (Some(_), Some(_)) => {
            return Err(crate::err("give controller or controller_json, not both"))
        }
    };
    interrupt::run(py, |_| match &given {
        None => conventional(&o, v, c),
        Some(g) => with_controller(&o, v, c, g),
    })?
    .into_py(py)
}

/// A controller as Python gave it.
enum Given {
    /// A built-in name or a file path, as the CLI's `--controller`.
    Name(String),
    /// JSON text (a dict, or what `derive` returned).
    Json(String),
}

fn conventional(o: &api::SimulateOptions, v: &Vehicle, c: &Cycle) -> Result<Output, String> {
    o.check_without_controller()?;
    let (car, mut warnings) = v.assemble()?;
    let t = drivetrain::Toggles::CONVENTIONAL;
    let size = api::simulate::check_run(&car, &c.cycle, (&t, 1), true)?;
    warnings.extend(api::simulate::run_note(&size).map(|n| format!("simulate: {n}")));
    let (res, csv) = api::simulate::run_conventional(&car, &c.cycle, true)?;
    let csv = csv.unwrap_or_default();
    let mut json = checks::finite("simulate", &res)?;
    let how = if car.is_hybrid() {
        api::simulate::NO_CONTROLLER
    } else {
        api::simulate::CONVENTIONAL
    };
    warnings.extend(note(checks::undefined_per_distance(
        &mut json,
        res.distance_km,
    )));
    let s = api::simulate::conventional_settings(how, &inputs(v, c));
    Ok(Output::new(settings::wrap(&json, s)?, csv, warnings))
}

fn with_controller(
    o: &api::SimulateOptions,
    v: &Vehicle,
    c: &Cycle,
    given: &Given,
) -> Result<Output, String> {
    o.check_repeat()?;
    let (car, mut warnings) = v.assemble()?;
    let (t, opts) = o.with_controller()?;
    let (mut controller, source) = match given {
        Given::Name(name) => (
            rules::controller_by_name_or_path(name).map_err(text)?,
            api::simulate::controller_settings(name),
        ),
        Given::Json(json) => (
            rules::controller_from_json(json).map_err(text)?,
            serde_json::json!({"json": settings::sha256(json.as_bytes())}),
        ),
    };
    let size = api::simulate::check_run(&car, &c.cycle, (&t, opts.repeat), true)?;
    warnings.extend(api::simulate::run_note(&size).map(|n| format!("simulate: {n}")));
    let (run, csv) =
        api::simulate::run_controller(&car, &c.cycle, controller.as_mut(), (&t, &opts), true)?;
    let csv = csv.unwrap_or_default();
    let mut json = checks::finite("simulate", &run)?;
    warnings.extend(note(checks::undefined_per_distance(
        &mut json,
        run.distance_km,
    )));
    let s = o.settings(&t, source, &inputs(v, c));
    Ok(Output::new(settings::wrap(&json, s)?, csv, warnings))
}

/// A controller from the DP optimum of `cycle`, as `cargo xtask derive`: its JSON (what
/// `--out` writes), the report (what the CLI prints: the rules' table, or for ECMS the DP
/// against the controller on the training cycle), and the warnings.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, kind = "torque-split".to_owned(), model = "V".to_owned(),
    engine_off = false, grid_j = opt::GRID_J))]
pub fn derive<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    cycle: &Bound<'py, Cycle>,
    kind: String,
    model: String,
    engine_off: bool,
    grid_j: f64,
) -> PyResult<(String, String, Vec<String>)> {
    let o = api::DeriveOptions {
        kind,
        model,
        engine_off,
        grid_j,
    };
    let (v, c) = (vehicle.get(), cycle.get());
    interrupt::run(py, |stop| {
        let kind = o.kind()?;
        let (car, mut warnings) = v.assemble()?;
        let (t, spec) = o.spec()?;
        let size = opt::check_grid(&car, &c.cycle, &spec)?;
        warnings.extend(opt::grid_note(&size).map(|n| format!("grid: {n}")));
        let hook = |_: usize| stop.check();
        let dp = problem::optimize_with_progress(&car, &c.cycle, &spec, &o.model, Some(&hook))
            .map_err(text)?;
        let (json, report) = match kind {
            api::DeriveKind::Rules(k) => {
                let d =
                    rules::derive(&car, &c.cycle, &dp, k, &t, &Default::default()).map_err(text)?;
                checks::finite("derive", &d.controller)?;
                (serde_json::to_string_pretty(&d.controller), d.report)
            }
            api::DeriveKind::Ecms(adaptive) => {
                let (controller, report) = api::derive::ecms(&car, &t, &dp, adaptive)?;
                (serde_json::to_string_pretty(&controller), report)
            }
        };
        Ok((json.map_err(text)?, report, warnings))
    })
}
