//! `simulate`: a cycle driven forward, by a conventional car (or a hybrid with its battery
//! idle, which says so) or by a hybrid under an online controller.

use crate::checks::{
    best_effort_line, duration, finite, finite_point, per_100km, undefined_per_distance,
};
use crate::settings::{effective_model, model, wrap};
use crate::{
    defaults, Context, Controller, ControllerChoice, Cycle, Error, Model, Note, Override,
    Powertrain, Result, RuleRun, RunSize, SimResult, Toggles, Trace, Vehicle,
};
use serde_json::{Map, Value};

/// What a hybrid without a controller does, in the result's settings and the text output.
pub const NO_CONTROLLER: &str =
    "no controller, so battery idle: motor unused, no idle stop, no braking recovery";
/// The same for a car without battery.
pub const CONVENTIONAL: &str = "conventional car";

/// What `simulate` runs besides the vehicle and the cycle; `Default` is the CLI's (no
/// controller: the car as a conventional one).
#[derive(Debug, Clone)]
pub struct SimulateRequest {
    /// The controller of a hybrid; `None`: the car driven as a conventional one (model VII).
    pub controller: Option<ControllerChoice>,
    /// Under a controller: the cycle this many times back to back, the SOC carried over.
    pub repeat: usize,
    /// Under a controller: the thesis model of the hybrid's losses and modes (not VI).
    pub model: Model,
    /// How the settings name the model; `None`: its name.
    pub label: Option<String>,
    /// Under a controller: the engine off in motor-only and braking modes.
    pub engine_off: bool,
    /// Toggles set on or off over the model's (`--set NAME=on|off`), with or without a
    /// controller: without one over model VII, the conventional car's (e.g.
    /// `clutch_slip=off` for a launch without clutch losses and `braking_drives_auxiliaries=off`
    /// for an engine that fuels its auxiliaries while braking, as FASTSim drives).
    pub set: Vec<Override>,
    /// Under a controller: deliver what the car can where it cannot follow the trace.
    pub best_effort: bool,
    /// Under a `horizon_dp` controller: its preview (s) in place of its own `horizon_s`;
    /// `None`: the controller's. Any other controller refuses one.
    pub horizon_s: Option<f64>,
    /// Make the per-step CSV ([`SimulateOutcome::trajectory_csv`]; the CLI's
    /// `--trajectory`): it is the one part of the outcome whose memory grows with the run.
    pub trajectory: bool,
}

impl Default for SimulateRequest {
    fn default() -> Self {
        Self {
            controller: None,
            repeat: defaults::REPEAT,
            model: Model::V,
            label: None,
            engine_off: false,
            set: Vec::new(),
            best_effort: false,
            horizon_s: None,
            trajectory: false,
        }
    }
}

impl SimulateRequest {
    /// A run under `controller`, once, model V.
    pub fn with(controller: ControllerChoice) -> Self {
        Self {
            controller: Some(controller),
            ..Self::default()
        }
    }

    /// Refuses options that need a controller without one, a repeat count out of range, and
    /// model VI.
    pub fn check(&self) -> Result<()> {
        crate::options::check_overrides(&self.set, self.engine_off)?;
        if self.controller.is_none() {
            return check_without_controller(
                self.repeat,
                self.engine_off,
                self.best_effort,
                self.horizon_s,
            );
        }
        check_repeat(self.repeat)?;
        if matches!(self.model, Model::VI { .. }) {
            return Err(Error::Option(
                "--model VI is for the optimiser (`optimize --model VI --eta-s X`)".into(),
            ));
        }
        Ok(())
    }

    /// The toggles of a run under a controller.
    pub fn toggles(&self) -> Toggles {
        crate::options::apply(self.model.toggles(), self.engine_off, &self.set)
    }

    /// The toggles of a run without controller: model VII's with the overrides.
    pub fn conventional_toggles(&self) -> Toggles {
        crate::options::apply(Toggles::CONVENTIONAL, false, &self.set)
    }

    fn model_label(&self) -> String {
        self.label
            .clone()
            .unwrap_or_else(|| self.model.name().to_owned())
    }
}

fn check_without_controller(
    repeat: usize,
    engine_off: bool,
    best_effort: bool,
    horizon_s: Option<f64>,
) -> Result<()> {
    if horizon_s.is_some() {
        return Err(Error::Option(
            "--horizon-s sets a horizon_dp controller's preview: give the controller with \
             --controller FILE.json"
                .into(),
        ));
    }
    if repeat != 1 || engine_off || best_effort {
        return Err(Error::Option(
            "--repeat, --engine-off and --best-effort need --controller (a hybrid under rules)"
                .into(),
        ));
    }
    Ok(())
}

fn check_repeat(repeat: usize) -> Result<()> {
    if repeat == 0 || repeat > 1000 {
        return Err(Error::Option(format!(
            "--repeat: must be in 1..=1000, got {repeat}"
        )));
    }
    Ok(())
}

/// `simulate`'s options as a command line or a keyword call gives them; `Default` is the
/// CLI's.
#[derive(Debug, Clone)]
pub struct SimulateFlags {
    /// `--controller`.
    pub controller: Option<ControllerChoice>,
    /// `--repeat`.
    pub repeat: usize,
    /// `--model`.
    pub model: String,
    /// `--engine-off`.
    pub engine_off: bool,
    /// `--set NAME=on|off`, in order.
    pub set: Vec<String>,
    /// `--best-effort`.
    pub best_effort: bool,
    /// `--horizon-s`: a `horizon_dp` controller's preview (s); `None`: its file's.
    pub horizon_s: Option<f64>,
    /// `--trajectory` given: the per-step CSV is made.
    pub trajectory: bool,
}

impl Default for SimulateFlags {
    fn default() -> Self {
        Self {
            controller: None,
            repeat: defaults::REPEAT,
            model: defaults::MODEL.into(),
            engine_off: false,
            set: Vec::new(),
            best_effort: false,
            horizon_s: None,
            trajectory: false,
        }
    }
}

impl SimulateFlags {
    /// What the CLI checks before it reads the vehicle: without a controller, that none of
    /// its options is given; with one, the repeat count.
    pub fn check_early(&self) -> Result<()> {
        match self.controller {
            None => check_without_controller(
                self.repeat,
                self.engine_off,
                self.best_effort,
                self.horizon_s,
            ),
            Some(_) => check_repeat(self.repeat),
        }
    }

    /// The typed request: the model is read (and VI refused) only under a controller, as
    /// the CLI does after reading the vehicle and the cycle.
    pub fn request(&self) -> Result<SimulateRequest> {
        self.check_early()?;
        let set = crate::options::parse_overrides(&self.set, self.engine_off)?;
        let model = match self.controller {
            None => Model::default(),
            Some(_) => Model::parse_for_rules(&self.model)?,
        };
        Ok(SimulateRequest {
            controller: self.controller.clone(),
            repeat: self.repeat,
            model,
            label: self.controller.as_ref().map(|_| self.model.clone()),
            engine_off: self.engine_off,
            set,
            best_effort: self.best_effort,
            horizon_s: self.horizon_s,
            trajectory: self.trajectory,
        })
    }
}

/// What a forward run gave. The run is streamed: its steps are not kept (the per-step CSV
/// holds them when asked for), so a long trace or many repeats take no memory per step
/// beyond the SOC series.
#[derive(Debug, Clone)]
pub enum Simulated {
    /// The car as a conventional one (a hybrid with its battery idle): totals, per phase,
    /// traction energy, modes.
    Conventional(SimResult),
    /// A hybrid under a controller (boxed: it is the larger by far); its per-step fields
    /// (`points`, `notes`, `speed_m_s`) are empty.
    Rules(Box<RuleRun>),
}

/// Everything `simulate` gives: the run, what the CLI prints and what it writes.
#[derive(Debug, Clone)]
pub struct SimulateOutcome {
    /// The run.
    pub run: Simulated,
    /// The result JSON with its `settings` (what `--json` prints).
    pub result: Value,
    /// The per-step CSV (what `--trajectory` writes), when
    /// [`SimulateRequest::trajectory`] asked for it.
    pub trajectory_csv: Option<Vec<u8>>,
    /// The text result.
    pub report: String,
    /// What is said besides: the plan's run note, then the run's.
    pub notes: Vec<Note>,
}

/// A `simulate` run ready to go: checked, its controller loaded, its size known (one past
/// the memory limit, or longer than a trace may be, refused here, before it starts).
#[derive(Debug)]
pub struct SimulatePlan<'a> {
    vehicle: &'a Vehicle,
    cycle: &'a Cycle,
    request: &'a SimulateRequest,
    controller: Option<(Controller, Value)>,
    size: RunSize,
    notes: Vec<Note>,
}

/// Checks `request` on `vehicle` and `cycle`, loads its controller and sizes the run.
pub fn simulate_plan<'a>(
    vehicle: &'a Vehicle,
    cycle: &'a Cycle,
    request: &'a SimulateRequest,
) -> Result<SimulatePlan<'a>> {
    request.check()?;
    let controller = request
        .controller
        .as_ref()
        .map(|c| with_horizon(c.resolve()?, request.horizon_s))
        .transpose()?;
    let (t, repeat) = match controller {
        None => (request.conventional_toggles(), 1),
        Some(_) => (request.toggles(), request.repeat),
    };
    let size = check_run(vehicle, cycle, (&t, repeat), request.trajectory)?;
    let notes = run_note("simulate", &size).into_iter().collect();
    Ok(SimulatePlan {
        vehicle,
        cycle,
        request,
        controller,
        size,
        notes,
    })
}

/// The controller with its preview set to `horizon_s` where one is given (a `horizon_dp`;
/// the others refuse it), the settings recording it.
fn with_horizon(
    (mut controller, mut source): (Controller, Value),
    horizon_s: Option<f64>,
) -> Result<(Controller, Value)> {
    if let Some(h) = horizon_s {
        controller.0.set_horizon_s(h)?;
        if let Some(obj) = source.as_object_mut() {
            obj.insert("horizon_s".into(), h.into());
        }
    }
    Ok((controller, source))
}

/// Drives `cycle` with `vehicle` as `request` says: [`simulate_plan`], then
/// [`SimulatePlan::run`].
pub fn simulate(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    ctx: &Context<'_>,
) -> Result<SimulateOutcome> {
    simulate_plan(vehicle, cycle, request)?.run(ctx)
}

impl SimulatePlan<'_> {
    /// The run's size: steps, estimated peak memory and time.
    pub fn size(&self) -> &RunSize {
        &self.size
    }

    /// What is said before the run: what a long one will need.
    pub fn notes(&self) -> &[Note] {
        &self.notes
    }

    /// Runs it; the outcome's notes start with the plan's.
    pub fn run(self, ctx: &Context<'_>) -> Result<SimulateOutcome> {
        let (vehicle, cycle, request) = (self.vehicle, self.cycle, self.request);
        let mut out = match self.controller {
            None => conventional(vehicle, cycle, request, ctx)?,
            Some((mut c, source)) => {
                with_controller(vehicle, cycle, request, (&mut c, source), ctx)?
            }
        };
        let mut notes = self.notes;
        notes.append(&mut out.notes);
        out.notes = notes;
        Ok(out)
    }
}

fn conventional(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    ctx: &Context<'_>,
) -> Result<SimulateOutcome> {
    let car = vehicle.powertrain();
    let t = request.conventional_toggles();
    let (res, csv) = run_conventional(car, cycle.trace(), &t, request.trajectory)?;
    let mut json = finite("simulate", &res)?;
    let mut how = if car.is_hybrid() {
        NO_CONTROLLER
    } else {
        CONVENTIONAL
    }
    .to_string();
    if !request.set.is_empty() {
        how = format!("{how}; {}", effective_model("VII", &t, false));
    }
    let notes = undefined_per_distance(&mut json, res.distance_km)
        .into_iter()
        .collect();
    let mut s = model("VII", &t, false);
    s.insert("command".into(), "simulate".into());
    s.insert("vehicle".into(), vehicle.source().clone());
    s.insert("cycle".into(), cycle.source().clone());
    s.insert("controller".into(), Value::Null);
    s.insert("mode".into(), how.clone().into());
    s.insert("program".into(), ctx.program().record());
    let mut lines = vec![format!(
        "{} on {} ({how}): {:.1} g, {} over {:.3} km",
        res.vehicle,
        res.cycle,
        res.fuel_g,
        per_100km(res.fuel_l_per_100km, res.distance_km, 2),
        res.distance_km
    )];
    for (name, p) in &res.phases {
        lines.push(format!(
            "  {name:<22} {:8.1} g {:>14} {:7.3} km",
            p.fuel_g,
            per_100km(p.fuel_l_per_100km, p.distance_km, 2),
            p.distance_km
        ));
    }
    lines.push(format!(
        "  traction energy +{:.0} / {:.0} kJ",
        res.traction_energy_kj.positive, res.traction_energy_kj.negative
    ));
    Ok(SimulateOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: csv,
        report: lines.join("\n"),
        notes,
        run: Simulated::Conventional(res),
    })
}

fn with_controller(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    (controller, source): (&mut Controller, Value),
    ctx: &Context<'_>,
) -> Result<SimulateOutcome> {
    let t = request.toggles();
    let opts = rules::SimOptions {
        repeat: request.repeat,
        soc0: None,
        best_effort: request.best_effort,
    };
    let (run, csv) = run_controller(
        vehicle.powertrain(),
        cycle.trace(),
        controller.0.as_mut(),
        (&t, &opts),
        request.trajectory,
    )?;
    let mut json = finite("simulate", &run)?;
    let notes = undefined_per_distance(&mut json, run.distance_km)
        .into_iter()
        .collect();
    let s = rule_settings(vehicle, cycle, request, &t, source, ctx);
    let per = |x| per_100km(x, run.distance_km, 3);
    let modes: Vec<String> = run
        .mode_seconds
        .iter()
        .map(|(m, s)| format!("{m} {s} s"))
        .collect();
    let mut report = vec![
        format!(
            "{} on {} with {}, {}: {:.1} g, {} raw; SOC {:.3} -> {:.3} (min {:.3}, max {:.3}); SOC-corrected {:.1} g, {}",
            run.vehicle, run.cycle, run.controller, effective_model(&request.model_label(), &t, false), run.fuel_g, per(run.fuel_l_per_100km), run.soc_start, run.soc_end, run.soc_min_reached, run.soc_max_reached, run.fuel_corrected_g, per(run.fuel_corrected_l_per_100km)
        ),
        format!("  modes: {}", modes.join(", ")),
        format!(
            "  fallbacks: {} steps {:?}; correction priced at {:.3e} g/J",
            run.fallback_steps, run.fallbacks, run.charge_point.fuel_g_per_j
        ),
    ];
    if request.best_effort {
        report.push(best_effort_line(&run.unmet_steps, run.unmet_energy_j));
    }
    Ok(SimulateOutcome {
        result: wrap(&json, s)?,
        trajectory_csv: csv,
        report: report.join("\n"),
        notes,
        run: Simulated::Rules(Box::new(run)),
    })
}

/// A hybrid under `controller`, streamed ([`rules::simulate_streamed`]): no memory per
/// step beyond the SOC series and, when `csv` is asked for, the per-step CSV itself. Every
/// point is checked finite.
fn run_controller(
    car: &Powertrain,
    cycle: &Trace,
    controller: &mut dyn rules::Controller,
    (t, opts): (&Toggles, &rules::SimOptions),
    csv: bool,
) -> Result<(RuleRun, Option<Vec<u8>>)> {
    let slots = car.layout(t, drivetrain::GearMode::Cycle).machine_slots();
    let mut rows = csv.then(|| rules::TrajectoryCsv::new(slots));
    let mut bad = None;
    let run = rules::simulate_streamed(car, cycle, controller, t, opts, &mut |r| {
        if bad.is_none() {
            bad = finite_point("simulate", r.k, r.point).err();
        }
        if let Some(w) = rows.as_mut() {
            w.push(&r);
        }
    })?;
    match bad {
        Some(e) => Err(e),
        None => Ok((run, rows.map(|w| w.finish().into_bytes()))),
    }
}

/// A car driven with its battery idle (a conventional car, or a hybrid without
/// controller), streamed, every point checked finite, the per-step CSV (its `soc` cells
/// empty) when `csv` is asked for.
pub(crate) fn run_conventional(
    car: &Powertrain,
    cycle: &Trace,
    t: &Toggles,
    csv: bool,
) -> Result<(SimResult, Option<Vec<u8>>)> {
    let slots = car.layout(t, drivetrain::GearMode::Cycle).machine_slots();
    let mut rows = csv.then(|| format!("{}\n", drivetrain::trajectory_header(slots)));
    let mut bad = None;
    let res = drivetrain::simulate_conventional_with(car, cycle, t, &mut |k, p| {
        if bad.is_none() {
            bad = finite_point("simulate", k, p).err();
        }
        if let Some(out) = rows.as_mut() {
            let v = cycle.step(k).speed_m_s;
            out.push_str(&drivetrain::trajectory_row(
                k,
                v,
                p,
                p.mode.name(),
                None,
                slots,
            ));
            out.push('\n');
        }
    })?;
    match bad {
        Some(e) => Err(e),
        None => Ok((res, rows.map(String::into_bytes))),
    }
}

/// The columns of the per-step CSV of a run of `car` (a controller's run has two more).
fn csv_columns(car: &Powertrain, t: &Toggles) -> usize {
    let slots = car.layout(t, drivetrain::GearMode::Cycle).machine_slots();
    drivetrain::trajectory_header(slots).split(',').count() + 2
}

/// The size of a `simulate` run of `vehicle` on `cycle` repeated `repeat` times (with the
/// per-step CSV when `csv`); a run longer than a trace may be, or past the memory limit, is
/// refused.
fn check_run(
    vehicle: &Vehicle,
    cycle: &Cycle,
    (t, repeat): (&Toggles, usize),
    csv: bool,
) -> Result<RunSize> {
    let car = vehicle.powertrain();
    let steps = rules::steps_driven(cycle.trace(), repeat)?;
    refuse_past_limit(rules::streamed_size(
        steps,
        csv.then(|| csv_columns(car, t)),
    ))
}

/// The size of a PMP run (`optimize --method pmp`) of `car` on `cycle`, refused past the
/// memory limit.
pub(crate) fn check_pmp(
    car: &Powertrain,
    cycle: &Trace,
    t: &Toggles,
    csv: bool,
) -> Result<RunSize> {
    let steps = rules::steps_driven(cycle, 1)?;
    refuse_past_limit(rules::pmp_size(steps, csv.then(|| csv_columns(car, t))))
}

fn refuse_past_limit(size: RunSize) -> Result<RunSize> {
    if size.bytes > problem::MAX_GRID_BYTES {
        return Err(Error::RunTooBig {
            size,
            message: format!(
                "this run needs {:.1} GB ({} steps; at most {:.0} GB is allowed): a shorter \
                 trace or fewer repeats",
                size.bytes / 1e9,
                size.steps,
                problem::MAX_GRID_BYTES / 1e9
            ),
        });
    }
    Ok(size)
}

/// What a run that takes long or much memory will need, said up front (as for a DP grid);
/// `job` is the note's prefix.
pub(crate) fn run_note(job: &'static str, size: &RunSize) -> Option<Note> {
    (size.bytes > 500e6 || size.seconds > 10.0).then(|| {
        Note::Run(
            job,
            format!(
                "{} steps: needs up to {:.2} GB and roughly {}",
                size.steps,
                size.bytes / 1e9,
                duration(size.seconds)
            ),
        )
    })
}

/// The settings of a run under a controller.
fn rule_settings(
    vehicle: &Vehicle,
    cycle: &Cycle,
    request: &SimulateRequest,
    t: &Toggles,
    controller: Value,
    ctx: &Context<'_>,
) -> Map<String, Value> {
    let mut s = model(&request.model_label(), t, false);
    s.insert("command".into(), "simulate".into());
    s.insert("vehicle".into(), vehicle.source().clone());
    s.insert("cycle".into(), cycle.source().clone());
    s.insert("controller".into(), controller);
    s.insert("repeat".into(), request.repeat.into());
    s.insert("engine_off".into(), request.engine_off.into());
    s.insert("best_effort".into(), request.best_effort.into());
    s.insert("program".into(), ctx.program().record());
    s
}
