//! How each thesis number of the study is made, as a job that can run on an altered vehicle:
//! the same car, cycle, model and quantity as its experiment, read from the same files of
//! `studies/thesis/` (a run whose grid equals the experiment's must give the summary's value;
//! `mod.rs` checks that). Runs of the same car, model, cycle and grid are one job.

use super::super::engine_off_6_3::Variant;
use super::super::eta_s_5_7::EtaS;
use super::super::grid_5_4::Grids;
use super::super::power_split_6_1::PowerSplit;
use super::super::shared::{Cars, Cvt, Models};
use super::super::torque_split_6_2::{derive, TorqueSplit};
use super::super::traction::Traction;
use super::super::{
    backward, cycle, dp, named, phase_fuel, plan, rule_run, toggles, toggles_set,
};
use super::factors::Setup;
use crate::thesis::Data;
use hybrid_ems::{Powertrain, Toggles};

/// What a job runs.
#[derive(Debug, Clone)]
pub enum Kind {
    /// Backward simulation of a cycle: `<prefix>/city`, `/highway`, `/combined`.
    Conventional {
        /// The cycle.
        cycle: String,
        /// The prefix of its ids.
        prefix: String,
        /// The phases of the city and highway figures.
        phases: [String; 2],
    },
    /// Drive energy of the cycle: `traction/<cycle>/positive`, `/negative`.
    Traction(String),
    /// A DP run on the cycle at a grid (`None`: the study's); its ids are `outputs`.
    Dp {
        /// The cycle.
        cycle: String,
        /// The experiment's own grid, if it has one.
        grid_j: Option<f64>,
        /// The ids it gives and what each is.
        outputs: Vec<(String, Out)>,
    },
    /// The power-split rules of §6.1.
    PowerSplit(PowerSplit),
    /// The torque split derived from DP, §6.2.
    TorqueSplit(TorqueSplit),
}

/// A quantity of a DP run.
#[derive(Debug, Clone, Copy)]
pub enum Out {
    FuelL,
    FuelG,
    Battery,
    Motor,
    EtaS,
}

/// One job: a preset, a model and what it yields.
#[derive(Debug, Clone)]
pub struct Job {
    pub vehicle: String,
    pub toggles: Toggles,
    pub kind: Kind,
    /// Runs only in the full study (FTP-75 rows).
    pub full_only: bool,
}

impl Job {
    /// Whether its value depends on the DP grid.
    pub fn grid(&self, study_grid_j: f64) -> Option<f64> {
        match self.kind {
            Kind::Dp { grid_j, .. } => Some(grid_j.unwrap_or(study_grid_j)),
            Kind::TorqueSplit(_) => Some(study_grid_j),
            Kind::Conventional { .. } | Kind::Traction(_) | Kind::PowerSplit(_) => None,
        }
    }
}

const L: Out = Out::FuelL;

/// The DP jobs being collected: a run joins the job of the same car, model, cycle and grid.
#[derive(Default)]
struct DpJobs(Vec<Job>);

impl DpJobs {
    /// The jobs with only the ids some file compares (a run's other rows are not thesis
    /// numbers); a job left without one is dropped.
    fn compared(mut self, data: &[Data]) -> Vec<Job> {
        let compared = |id: &str| data.iter().any(|f| f.compares(id));
        for j in &mut self.0 {
            if let Kind::Dp { outputs, .. } = &mut j.kind {
                outputs.retain(|(id, _)| compared(id));
            }
        }
        self.0
            .retain(|j| !matches!(&j.kind, Kind::Dp { outputs, .. } if outputs.is_empty()));
        self.0
    }

    /// A run of `vehicle` under `toggles` on `cycle` at `grid_j` giving `id`: joins the job
    /// of the same run, or starts one.
    fn add(
        &mut self,
        vehicle: &str,
        toggles: Toggles,
        (cycle, grid_j): (&str, Option<f64>),
        id: String,
        out: Out,
        full_only: bool,
    ) {
        let same = |j: &&mut Job| {
            j.vehicle == vehicle
                && j.toggles == toggles
                && j.full_only == full_only
                && matches!(&j.kind, Kind::Dp { cycle: c, grid_j: g, .. } if c == cycle && *g == grid_j)
        };
        if let Some(j) = self.0.iter_mut().find(same) {
            if let Kind::Dp { outputs, .. } = &mut j.kind {
                outputs.push((id, out));
            }
            return;
        }
        self.0.push(Job {
            vehicle: vehicle.to_string(),
            toggles,
            kind: Kind::Dp {
                cycle: cycle.to_string(),
                grid_j,
                outputs: vec![(id, out)],
            },
            full_only,
        });
    }
}

/// Every job of the thesis numbers: the runs of the experiments whose rows have one, as
/// their files say (the measured-CVT twins and Appendix F are left out: see `exempt`).
pub fn all() -> Result<Vec<Job>, String> {
    let mut jobs = Vec::new();
    for id in ["3.1", "3.2", "G.1"] {
        let p: Cars = plan(id)?;
        let t = toggles(&p.model)?;
        for c in &p.cars {
            let (cycle, prefix) = (p.cycle.clone(), c.id.clone());
            let phases = [p.city_phase.clone(), p.highway_phase.clone()];
            jobs.push(Job {
                vehicle: c.vehicle.clone(),
                toggles: t,
                kind: Kind::Conventional {
                    cycle,
                    prefix,
                    phases,
                },
                full_only: false,
            });
        }
    }
    let tr: Traction = plan("traction")?;
    for c in &tr.cycles {
        jobs.push(Job {
            vehicle: tr.vehicle.clone(),
            toggles: toggles(&tr.model)?,
            kind: Kind::Traction(c.clone()),
            full_only: !tr.quick_cycles.contains(c),
        });
    }
    let data = super::super::data()?;
    jobs.extend(manual_dp()?.compared(&data));
    let ps: PowerSplit = plan("6.1")?;
    let ts: TorqueSplit = plan("6.2")?;
    for (vehicle, model, kind) in [
        (ps.vehicle.clone(), ps.model.clone(), Kind::PowerSplit(ps)),
        (ts.vehicle.clone(), ts.model.clone(), Kind::TorqueSplit(ts)),
    ] {
        jobs.push(Job {
            vehicle,
            toggles: toggles(&model)?,
            kind,
            full_only: false,
        });
    }
    jobs.extend(cvt_dp()?.compared(&data));
    Ok(jobs)
}

/// The DP runs of the manual car: 5.4, 5.5, 5.7, 5.6 and 6.3, joined where they are the
/// same run.
fn manual_dp() -> Result<DpJobs, String> {
    let mut d = DpJobs::default();
    let g: Grids = plan("5.4")?;
    for &grid in &g.grids_j {
        let id = format!("5.4/{}/{grid:.0}J", g.model);
        d.add(
            &g.vehicle,
            toggles(&g.model)?,
            (&g.cycle, Some(grid)),
            id,
            L,
            false,
        );
    }
    let m55: Models = plan("5.5")?;
    for run in &m55.models {
        let (m, at) = (run.model.as_str(), (m55.cycle.as_str(), None));
        let t = toggles(m)?;
        d.add(&m55.vehicle, t, at, format!("5.5/{m}"), L, false);
        if run.efficiencies {
            let id = |what: &str| format!("5.5/{m}/mean_{what}_efficiency");
            d.add(&m55.vehicle, t, at, id("battery"), Out::Battery, false);
            d.add(&m55.vehicle, t, at, id("motor"), Out::Motor, false);
        }
    }
    let e: EtaS = plan("5.7")?;
    for m in &e.means {
        let id = format!("5.7/{m}/mean_eta_s");
        d.add(
            &e.vehicle,
            toggles(m)?,
            (&e.cycle, None),
            id,
            Out::EtaS,
            false,
        );
    }
    let m56: Models = plan("5.6")?;
    for run in &m56.models {
        let (m, at) = (run.model.as_str(), (m56.cycle.as_str(), None));
        let t = toggles(m)?;
        d.add(&m56.vehicle, t, at, format!("5.6/{m}"), L, false);
        for id in &run.also {
            d.add(&m56.vehicle, t, at, id.clone(), L, false);
        }
    }
    if let Some(o) = &m56.other_cycle {
        let at = (o.cycle.as_str(), None);
        d.add(&m56.vehicle, toggles(&o.model)?, at, o.id.clone(), L, true);
    }
    let v: Variant = plan("6.3")?;
    let id = format!("6.3/engine_off/{}", v.cycle);
    let t = toggles_set(&v.model, &v.set)?;
    d.add(&v.vehicle, t, (&v.cycle, None), id, L, false);
    Ok(d)
}

/// The DP runs of the CVT hybrid as the thesis ran it: G.2 and G.3.
fn cvt_dp() -> Result<DpJobs, String> {
    let mut d = DpJobs::default();
    let g2: Cvt = plan("G.2")?;
    for c in &g2.cases {
        let t = toggles_set(&c.model, &g2.set)?;
        let id = format!("G.2/{}", c.id);
        d.add(&g2.vehicle, t, (&g2.cycle, None), id, Out::FuelG, false);
    }
    let g3: Cvt = plan("G.3")?;
    for c in &g3.cases {
        let with = toggles_set(&c.model, &g3.set)?;
        let at = (g3.cycle.as_str(), None);
        let without = Toggles { ber: false, ..with };
        let id = |tag: &str| format!("G.3/{}/{tag}", c.id);
        d.add(&g3.vehicle, without, at, id("ber0"), Out::FuelG, false);
        d.add(&g3.vehicle, with, at, id("ber60"), Out::FuelG, false);
    }
    Ok(d)
}

/// The job's ids and values on `setup`, DP at `grid_j` (or the job's own grid if coarser);
/// `quick` leaves FTP-75 out, as the quick study does.
pub fn run(
    job: &Job,
    setup: &Setup,
    grid_j: f64,
    quick: bool,
) -> Result<Vec<(String, f64)>, String> {
    let car = setup.car(&job.vehicle)?;
    let t = setup.toggles;
    Ok(match &job.kind {
        Kind::Conventional {
            cycle: c,
            prefix,
            phases: [city, highway],
        } => {
            let (r, _) = backward(&car, &cycle(c)?, &t)?;
            let phase = |p: &str| phase_fuel(&r, c, p);
            vec![
                (format!("{prefix}/city"), phase(city)?),
                (format!("{prefix}/highway"), phase(highway)?),
                (format!("{prefix}/combined"), r.fuel_l_per_100km),
            ]
        }
        Kind::Traction(name) => {
            let (r, _) = backward(&car, &cycle(name)?, &t)?;
            // The thesis's convention, as the traction experiment has it.
            let negative = car.body().ber_fraction * r.traction_energy_kj.negative;
            vec![
                (format!("traction/{name}/positive"), r.drive_energy_kj.positive),
                (format!("traction/{name}/negative"), negative),
            ]
        }
        Kind::Dp {
            cycle: c,
            grid_j: own,
            outputs,
        } => {
            let g = own.map_or(grid_j, |g| g.max(grid_j));
            let run = dp(&car, &cycle(c)?, t, g, &job.vehicle)?;
            let r = run.result();
            outputs
                .iter()
                .map(|(id, out)| {
                    let v = match out {
                        Out::FuelL => r.fuel_l_per_100km,
                        Out::FuelG => r.fuel_g,
                        Out::Battery => r.mean_battery_efficiency,
                        Out::Motor => r.mean_motor_efficiency,
                        Out::EtaS => r.mean_battery_efficiency * r.mean_motor_efficiency,
                    };
                    (id.clone(), v)
                })
                .collect()
        }
        Kind::PowerSplit(p) => power_split(&car, p, &t, quick)?,
        Kind::TorqueSplit(p) => torque_split(&car, p, &t, grid_j, quick)?,
    })
}

/// 6.1's thesis numbers on `car`, as `power_split_6_1::power_split_61` computes them.
fn power_split(
    car: &Powertrain,
    p: &PowerSplit,
    t: &Toggles,
    quick: bool,
) -> Result<Vec<(String, f64)>, String> {
    let nedc = cycle(&p.cycle)?;
    let (ps, cs) = (named(&p.controller)?, named(&p.charge_sustaining)?);
    let raw = rule_run(car, &nedc, &ps, t, 1)?;
    let with_cs = rule_run(car, &nedc, &cs, t, 1)?;
    let mut out = vec![
        ("6.1/power_split/nedc_raw".to_owned(), raw.fuel_l_per_100km),
        (
            "6.1/power_split/nedc_corrected".to_owned(),
            raw.fuel_corrected_l_per_100km,
        ),
        (
            "6.1/power_split/nedc_cs".to_owned(),
            with_cs.fuel_corrected_l_per_100km,
        ),
    ];
    for &n in &p.repeats {
        let r = rule_run(car, &nedc, &cs, t, n)?;
        out.push((
            format!("6.1/power_split_cs/{n}x_nedc/soc_min"),
            r.soc_min_reached,
        ));
    }
    if !quick {
        let ftp = cycle(&p.other_cycle)?;
        let f = rule_run(car, &ftp, &ps, t, 1)?;
        out.push((
            "6.1/power_split/ftp".to_owned(),
            f.fuel_corrected_l_per_100km,
        ));
    }
    Ok(out)
}

/// 6.2's thesis numbers on `car`, as `torque_split_6_2::torque_split_62` computes them.
fn torque_split(
    car: &Powertrain,
    p: &TorqueSplit,
    t: &Toggles,
    grid_j: f64,
    quick: bool,
) -> Result<Vec<(String, f64)>, String> {
    let nedc = cycle(&p.cycle)?;
    let d = dp(car, &nedc, *t, grid_j, &p.model)?;
    let derived = derive(car, &nedc, &d, t)?;
    let c = &derived.0;
    let r = rule_run(car, &nedc, c, t, 1)?;
    let above = |rule_g: f64, dp_g: f64| (rule_g / dp_g - 1.0) * 100.0;
    let mut out = vec![
        ("6.2/torque_split/nedc".to_owned(), r.fuel_l_per_100km),
        (
            "6.2/torque_split/nedc_corrected".to_owned(),
            r.fuel_corrected_l_per_100km,
        ),
        ("6.2/dp/nedc".to_owned(), d.result().fuel_l_per_100km),
        (
            "6.2/torque_split/nedc_vs_dp".to_owned(),
            above(r.fuel_corrected_g, d.result().fuel_g),
        ),
    ];
    if !quick {
        let ftp = cycle(&p.other_cycle)?;
        let d_ftp = dp(car, &ftp, *t, grid_j, &p.model)?;
        let rf = rule_run(car, &ftp, c, t, 1)?;
        out.push((
            "6.2/torque_split/ftp".to_owned(),
            rf.fuel_corrected_l_per_100km,
        ));
        out.push((
            "6.2/torque_split/ftp_vs_dp".to_owned(),
            above(rf.fuel_corrected_g, d_ftp.result().fuel_g),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ids of each DP job of `vehicle` under `model` on NEDC.
    fn dp_outputs(jobs: &[Job], vehicle: &str, model: &str) -> Vec<Vec<String>> {
        let t = toggles(model).unwrap();
        jobs.iter()
            .filter(|j| j.vehicle == vehicle && j.toggles == t)
            .filter_map(|j| match &j.kind {
                Kind::Dp { outputs, cycle, .. } if cycle == "nedc" => {
                    Some(outputs.iter().map(|o| o.0.clone()).collect())
                }
                _ => None,
            })
            .collect()
    }

    /// The jobs are the runs of the experiments' files: the same run of two tables is one
    /// job (5.5's V and 5.6's XI; 5.5's II and 5.7's II), a run at its own grid is its own
    /// (5.4's I), and no measured twin or Appendix F id is among them.
    #[test]
    fn runs_of_the_same_car_model_cycle_and_grid_are_one_job() {
        let jobs = all().unwrap();
        assert_eq!(
            dp_outputs(&jobs, "civic_ima_mt", "V"),
            [vec![
                "5.5/V",
                "5.5/V/mean_battery_efficiency",
                "5.5/V/mean_motor_efficiency",
                "5.6/XI"
            ]]
        );
        let ii = dp_outputs(&jobs, "civic_ima_mt", "II");
        assert_eq!(ii[0].last().map(String::as_str), Some("5.7/II/mean_eta_s"));
        assert_eq!(
            dp_outputs(&jobs, "civic_ima_mt", "I").len(),
            4,
            "5.4 ×3 and 5.5"
        );
        let ids: Vec<String> = jobs
            .iter()
            .flat_map(|j| match &j.kind {
                Kind::Dp { outputs, .. } => outputs.iter().map(|o| o.0.clone()).collect(),
                Kind::Conventional { prefix, .. } => vec![prefix.clone()],
                _ => Vec::new(),
            })
            .collect();
        let u: super::super::Uncertainty = plan("uncertainty").unwrap();
        assert!(ids.iter().all(|id| !u.exempt(id)), "{ids:?}");
        assert_eq!(
            jobs.iter().filter(|j| j.full_only).count(),
            2,
            "the FTP-75 rows"
        );
    }
}
