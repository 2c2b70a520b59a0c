//! The drive cycle: a speed trace on a 1 s time base, with grade, gears and named phases.

use serde::{Deserialize, Serialize};

use crate::error::{CycleError, Location, Place};
use crate::schedule::GearSchedule;

/// Below this speed a car counts as standing still (m/s). EPA traces step in 0.1 mph
/// (0.045 m/s), so the smallest speed they write still counts as moving.
pub const STANDSTILL_M_S: f64 = 0.01;

/// A named span of steps of a cycle, e.g. `ece` in the NEDC.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// The phase's name.
    pub name: String,
    /// First step of the phase.
    pub start_step: usize,
    /// One past the last step of the phase.
    pub end_step: usize,
}

impl Phase {
    /// A phase spanning steps `start_step..end_step`.
    pub fn new(name: &str, start_step: usize, end_step: usize) -> Self {
        Self {
            name: name.to_owned(),
            start_step,
            end_step,
        }
    }

    /// Number of steps in the phase.
    pub fn n_steps(&self) -> usize {
        self.end_step.saturating_sub(self.start_step)
    }
}

/// One 1 s step of a cycle, from sample `k` to sample `k + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Step {
    /// Index of the step.
    pub k: usize,
    /// Mean speed over the step (m/s).
    pub speed_m_s: f64,
    /// Acceleration over the step (m/s²).
    pub accel_m_s2: f64,
    /// Speed at the start of the step (m/s).
    pub v_start_m_s: f64,
    /// Speed at the end of the step (m/s).
    pub v_end_m_s: f64,
    /// Road grade (rise over run).
    pub grade: f64,
    /// Prescribed gear, 0 for neutral or clutch disengaged; `None` if the cycle prescribes none.
    pub gear: Option<u8>,
    /// Distance covered (m).
    pub distance_m: f64,
}

impl Step {
    /// Whether the car stands still for the whole step.
    pub fn is_standstill(&self) -> bool {
        self.v_start_m_s < STANDSTILL_M_S && self.v_end_m_s < STANDSTILL_M_S
    }
}

/// The figures `cargo xtask cycles` lists for a cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSummary {
    /// The cycle's name.
    pub name: String,
    /// Driven duration (s).
    pub duration_s: f64,
    /// Distance (km).
    pub distance_km: f64,
    /// Highest speed (km/h).
    pub max_speed_kmh: f64,
    /// Share of the steps spent standing still, 0 to 1.
    pub idle_share: f64,
}

/// A drive cycle sampled every second.
///
/// `speed_m_s` holds the samples at t = 0, 1, 2, … s; the `n_steps()` intervals between them
/// are the steps, and `grade` and `gear` hold one value per step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cycle {
    /// The cycle's name.
    pub name: String,
    /// Speed samples at t = 0, 1, 2, … s (m/s); one more than there are steps.
    pub speed_m_s: Vec<f64>,
    /// Road grade per step (rise over run); zeros where the trace gives none.
    #[serde(default)]
    pub grade: Vec<f64>,
    /// Prescribed gear per step, 0 = neutral or clutch disengaged (idle, "K", gear change).
    #[serde(default)]
    pub gear: Option<Vec<u8>>,
    /// Named spans of steps.
    #[serde(default)]
    pub phases: Vec<Phase>,
    /// An engine-off soak the procedure prescribes but the trace does not drive (s); FTP-75
    /// reports its 600 s here.
    #[serde(default)]
    pub soak_s: f64,
}

impl Cycle {
    /// Number of 1 s steps (one less than the number of speed samples).
    pub fn n_steps(&self) -> usize {
        self.speed_m_s.len().saturating_sub(1)
    }

    /// Step `k`.
    ///
    /// # Panics
    /// If `k >= self.n_steps()`.
    pub fn step(&self, k: usize) -> Step {
        let v_start_m_s = self.speed_m_s[k];
        let v_end_m_s = self.speed_m_s[k + 1];
        let speed_m_s = 0.5 * (v_start_m_s + v_end_m_s);
        Step {
            k,
            speed_m_s,
            accel_m_s2: v_end_m_s - v_start_m_s,
            v_start_m_s,
            v_end_m_s,
            grade: self.grade.get(k).copied().unwrap_or(0.0),
            gear: self.gear.as_ref().and_then(|g| g.get(k).copied()),
            distance_m: speed_m_s,
        }
    }

    /// All steps in order.
    pub fn steps(&self) -> impl Iterator<Item = Step> + '_ {
        (0..self.n_steps()).map(|k| self.step(k))
    }

    /// Distance driven (m), by the trapezoid rule over the samples.
    pub fn distance_m(&self) -> f64 {
        self.steps().map(|s| s.distance_m).sum()
    }

    /// Driven duration (s), without any soak.
    pub fn duration_s(&self) -> f64 {
        self.n_steps() as f64
    }

    /// Name, duration, distance, top speed and idle share.
    pub fn summary(&self) -> CycleSummary {
        let n = self.n_steps();
        let idle = self.steps().filter(Step::is_standstill).count();
        CycleSummary {
            name: self.name.clone(),
            duration_s: self.duration_s(),
            distance_km: self.distance_m() / 1000.0,
            max_speed_kmh: self.speed_m_s.iter().copied().fold(0.0, f64::max) * 3.6,
            idle_share: if n == 0 { 0.0 } else { idle as f64 / n as f64 },
        }
    }

    /// The phase called `name`.
    pub fn phase(&self, name: &str) -> Option<&Phase> {
        self.phases.iter().find(|p| p.name == name)
    }

    /// The part of the cycle inside `phase` (clipped to the cycle), named after the phase;
    /// phases overlapping it are kept, clipped and renumbered.
    pub fn slice(&self, phase: &Phase) -> Cycle {
        let end = phase.end_step.min(self.n_steps());
        let start = phase.start_step.min(end);
        let phases = self
            .phases
            .iter()
            .filter(|p| p.start_step < end && p.end_step > start)
            .map(|p| {
                Phase::new(
                    &p.name,
                    p.start_step.max(start) - start,
                    p.end_step.min(end) - start,
                )
            })
            .collect();
        Cycle {
            name: phase.name.clone(),
            speed_m_s: self.speed_m_s.get(start..=end).unwrap_or_default().to_vec(),
            grade: (start..end)
                .map(|k| self.grade.get(k).copied().unwrap_or(0.0))
                .collect(),
            gear: self
                .gear
                .as_ref()
                .map(|g| g.get(start..end).unwrap_or_default().to_vec()),
            phases,
            soak_s: 0.0,
        }
    }

    /// `n` copies back to back (`n = 0` counts as 1), for repeat-cycle runs. The first copy
    /// keeps its phase names, copy `i` gets `name#i`. Copies join at their first sample, so
    /// a cycle that does not end at its starting speed jumps there within the joining step.
    pub fn repeat(&self, n: usize) -> Cycle {
        let n = n.max(1);
        let steps = self.n_steps();
        let mut out = self.clone();
        for i in 2..=n {
            out.speed_m_s
                .extend_from_slice(self.speed_m_s.get(1..).unwrap_or_default());
            out.grade
                .extend((0..steps).map(|k| self.grade.get(k).copied().unwrap_or(0.0)));
            if let (Some(all), Some(one)) = (out.gear.as_mut(), self.gear.as_ref()) {
                all.extend_from_slice(one);
            }
            let offset = (i - 1) * steps;
            out.phases.extend(self.phases.iter().map(|p| {
                Phase::new(
                    &format!("{}#{i}", p.name),
                    p.start_step + offset,
                    p.end_step + offset,
                )
            }));
        }
        if n > 1 {
            out.name = format!("{}_x{n}", self.name);
        }
        out.soak_s = self.soak_s * n as f64;
        out
    }

    /// This cycle with `gear` filled from `schedule` if it prescribes none; a cycle with
    /// prescribed gears comes back unchanged.
    pub fn with_gears(&self, schedule: &GearSchedule) -> Cycle {
        let mut out = self.clone();
        if out.gear.is_none() {
            out.gear = Some(schedule.gears(self));
        }
        out
    }

    /// Checks that every prescribed gear exists in an `n_gears`-speed gearbox.
    pub fn validate_gears(&self, n_gears: u8) -> Result<(), CycleError> {
        let Some(gears) = &self.gear else {
            return Ok(());
        };
        match gears.iter().position(|&g| g > n_gears) {
            Some(k) => Err(CycleError::GearOutOfRange {
                place: Place::new(&format!("cycle '{}'", self.name), Location::Step(k)),
                gear: gears[k],
                n_gears,
            }),
            None => Ok(()),
        }
    }

    /// The gear to drive with at step `k`: the prescribed gear if one is engaged; for a
    /// gear-0 step where the car moves (gear change or clutch disengaged at speed), the next
    /// gear engaged before the car stops, else the last one engaged since it started. `None`
    /// at standstill, when nothing is engaged in the whole moving stretch, when the cycle
    /// prescribes no gears (see [`Cycle::with_gears`]) or past the end.
    pub fn traction_gear(&self, k: usize) -> Option<u8> {
        let gears = self.gear.as_ref()?;
        if k >= self.n_steps() {
            return None;
        }
        let engaged = |j: usize| gears.get(j).copied().filter(|&g| g > 0);
        if let Some(g) = engaged(k) {
            return Some(g);
        }
        if self.step(k).is_standstill() {
            return None;
        }
        let moving = |j: &usize| !self.step(*j).is_standstill();
        let ahead = (k + 1..self.n_steps()).take_while(moving).find_map(engaged);
        ahead.or_else(|| (0..k).rev().take_while(moving).find_map(engaged))
    }

    /// Checks the shape rules a cycle read whole must meet: at least 2 steps, per-step
    /// vectors of the right length (an empty grade means level road), finite non-negative
    /// speeds, finite grades, phases inside the cycle and a finite non-negative soak.
    pub(crate) fn check_shape(&mut self, origin: &str) -> Result<(), CycleError> {
        let n = self.n_steps();
        let invalid = |at, rule: String| CycleError::InvalidCycle {
            place: Place::new(origin, at),
            rule,
        };
        if n < 2 {
            return Err(CycleError::TooShort {
                place: Place::new(origin, Location::Whole),
                duration_s: n as f64,
            });
        }
        if n as f64 > crate::load::MAX_DURATION_S {
            return Err(CycleError::TooLong {
                place: Place::new(origin, Location::Whole),
                duration_s: n as f64,
                max_s: crate::load::MAX_DURATION_S,
            });
        }
        if let Some(k) = self
            .speed_m_s
            .iter()
            .position(|v| !v.is_finite() || *v < 0.0)
        {
            let v = interp::Shown(self.speed_m_s[k]);
            return Err(invalid(
                Location::Element(k),
                format!("speed_m_s is {v} (speeds must be finite and at least 0)"),
            ));
        }
        if self.grade.is_empty() {
            self.grade = vec![0.0; n];
        }
        if self.grade.len() != n {
            let rule = format!(
                "grade has {} values for {n} steps (one per step)",
                self.grade.len()
            );
            return Err(invalid(Location::Whole, rule));
        }
        if let Some(k) = self.grade.iter().position(|g| !g.is_finite()) {
            return Err(invalid(Location::Step(k), "grade is not finite".into()));
        }
        for (k, g) in self.grade.iter().enumerate() {
            crate::load::check_plausible(|| Place::new(origin, Location::Step(k)), *g, 0.0)?;
        }
        for (k, v) in self.speed_m_s.iter().enumerate() {
            crate::load::check_plausible(|| Place::new(origin, Location::Element(k)), 0.0, *v)?;
        }
        if let Some(g) = &self.gear {
            if g.len() != n {
                let rule = format!("gear has {} values for {n} steps (one per step)", g.len());
                return Err(invalid(Location::Whole, rule));
            }
        }
        if let Some(p) = self
            .phases
            .iter()
            .find(|p| p.start_step > p.end_step || p.end_step > n)
        {
            let rule = format!(
                "phase '{}' spans steps {}..{}, outside the cycle's 0..{n}",
                p.name, p.start_step, p.end_step
            );
            return Err(invalid(Location::Whole, rule));
        }
        if !self.soak_s.is_finite() || self.soak_s < 0.0 {
            let rule = format!(
                "soak_s is {} (must be finite and at least 0)",
                interp::Shown(self.soak_s)
            );
            return Err(invalid(Location::Whole, rule));
        }
        Ok(())
    }
}
