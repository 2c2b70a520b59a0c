//! How each thesis number of the study is made, as a job that can run on an altered vehicle:
//! the same car, cycle, model and quantity as its experiment (a run whose grid equals the
//! experiment's must give the summary's value; `mod.rs` checks that).

use super::super::{cvt_toggles, dp, named, rule_run, toggles};
use super::factors::Setup;
use drivetrain::{Powertrain, Toggles};

/// What a job runs.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// Backward simulation of NEDC: `<prefix>/city`, `/highway`, `/combined`.
    Conventional(&'static str),
    /// Drive energy of the cycle: `traction/<cycle>/positive`, `/negative`.
    Traction(&'static str),
    /// A DP run on the cycle at a grid (`None`: the study's); its ids are `outputs`.
    Dp {
        cycle: &'static str,
        grid_j: Option<f64>,
        outputs: &'static [(&'static str, Out)],
    },
    /// The power-split rules of §6.1.
    PowerSplit,
    /// The torque split derived from DP, §6.2.
    TorqueSplit,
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
    pub vehicle: &'static str,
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
            Kind::TorqueSplit => Some(study_grid_j),
            Kind::Conventional(_) | Kind::Traction(_) | Kind::PowerSplit => None,
        }
    }
}

const L: Out = Out::FuelL;

/// Every job of the thesis numbers.
pub fn all() -> Result<Vec<Job>, String> {
    let conv = |vehicle, prefix| Job {
        vehicle,
        toggles: Toggles::CONVENTIONAL,
        kind: Kind::Conventional(prefix),
        full_only: false,
    };
    let mut jobs = vec![
        conv("jazz_1.4_mt", "3.1/jazz_mt"),
        conv("civic_1.3_conventional", "3.1/civic_1.3"),
        conv("civic_1.6_conventional", "3.2/civic_1.6"),
        conv("jazz_1.4_cvt", "G.1/jazz_cvt"),
        conv("civic_cvt_conventional", "G.1/ima_cvt"),
    ];
    for (cycle, full_only) in [("nedc", false), ("ftp75", true)] {
        jobs.push(Job {
            kind: Kind::Traction(cycle),
            full_only,
            ..conv("civic_1.3_conventional", "")
        });
    }
    let mt = |model: &str, kind| -> Result<Job, String> {
        Ok(Job {
            vehicle: "civic_ima_mt",
            toggles: toggles(model)?,
            kind,
            full_only: false,
        })
    };
    let nedc = |grid_j, outputs| Kind::Dp {
        cycle: "nedc",
        grid_j,
        outputs,
    };
    jobs.push(mt("I", nedc(Some(1000.0), &[("5.4/I/1000J", L)]))?);
    jobs.push(mt("I", nedc(Some(500.0), &[("5.4/I/500J", L)]))?);
    jobs.push(mt("I", nedc(Some(100.0), &[("5.4/I/100J", L)]))?);
    for (model, outputs) in MODELS_55 {
        jobs.push(mt(model, nedc(None, outputs))?);
    }
    for (model, outputs) in MODES_56 {
        jobs.push(mt(model, nedc(None, outputs))?);
    }
    jobs.push(Job {
        full_only: true,
        ..mt(
            "V",
            Kind::Dp {
                cycle: "ftp75",
                grid_j: None,
                outputs: &[("5.6/ftp/V", L)],
            },
        )?
    });
    jobs.push(Job {
        toggles: Toggles {
            engine_off_unloaded: true,
            ..toggles("V")?
        },
        ..mt("V", nedc(None, &[("6.3/engine_off/nedc", L)]))?
    });
    jobs.push(mt("V", Kind::PowerSplit)?);
    jobs.push(mt("V", Kind::TorqueSplit)?);
    for (model, ber, outputs) in CVT_G {
        jobs.push(Job {
            vehicle: "civic_ima_cvt",
            toggles: Toggles {
                ber,
                ..cvt_toggles(model)?
            },
            kind: nedc(None, outputs),
            full_only: false,
        });
    }
    Ok(jobs)
}

type Outputs = &'static [(&'static str, Out)];

const MODELS_55: [(&str, Outputs); 7] = [
    ("I", &[("5.5/I", L)]),
    (
        "II",
        &[
            ("5.5/II", L),
            ("5.5/II/mean_battery_efficiency", Out::Battery),
            ("5.5/II/mean_motor_efficiency", Out::Motor),
            ("5.7/II/mean_eta_s", Out::EtaS),
        ],
    ),
    (
        "III",
        &[
            ("5.5/III", L),
            ("5.5/III/mean_battery_efficiency", Out::Battery),
            ("5.5/III/mean_motor_efficiency", Out::Motor),
            ("5.7/III/mean_eta_s", Out::EtaS),
        ],
    ),
    (
        "IV",
        &[
            ("5.5/IV", L),
            ("5.5/IV/mean_battery_efficiency", Out::Battery),
            ("5.5/IV/mean_motor_efficiency", Out::Motor),
            ("5.7/IV/mean_eta_s", Out::EtaS),
        ],
    ),
    ("IV+drag", &[("5.5/IV+drag", L)]),
    ("IV+drag+aux", &[("5.5/IV+drag+aux", L)]),
    (
        "V",
        &[
            ("5.5/V", L),
            ("5.5/V/mean_battery_efficiency", Out::Battery),
            ("5.5/V/mean_motor_efficiency", Out::Motor),
            ("5.6/XI", L),
        ],
    ),
];

const MODES_56: [(&str, Outputs); 4] = [
    ("VII", &[("5.6/VII", L), ("5.2/VII", L)]),
    ("VIII", &[("5.6/VIII", L)]),
    ("IX", &[("5.6/IX", L)]),
    ("X", &[("5.6/X", L)]),
];

const CVT_G: [(&str, bool, Outputs); 6] = [
    (
        "I",
        true,
        &[("G.2/basic", Out::FuelG), ("G.3/basic/ber60", Out::FuelG)],
    ),
    ("II", true, &[("G.2/battery", Out::FuelG)]),
    ("III", true, &[("G.2/em", Out::FuelG)]),
    (
        "IV",
        true,
        &[
            ("G.2/battery_em", Out::FuelG),
            ("G.3/battery_em/ber60", Out::FuelG),
        ],
    ),
    ("I", false, &[("G.3/basic/ber0", Out::FuelG)]),
    ("IV", false, &[("G.3/battery_em/ber0", Out::FuelG)]),
];

/// The job's ids and values on `setup`, DP at `grid_j` (or the job's own grid if coarser);
/// `quick` leaves FTP-75 out, as the quick study does.
pub fn run(
    job: &Job,
    setup: &Setup,
    grid_j: f64,
    quick: bool,
) -> Result<Vec<(String, f64)>, String> {
    let car = setup.car(job.vehicle)?;
    let t = setup.toggles;
    let cycle = |name: &str| cycles::resolve(name).map_err(|e| e.to_string());
    Ok(match job.kind {
        Kind::Conventional(prefix) => {
            let (r, _) = drivetrain::simulate_conventional(&car, &cycle("nedc")?, &t)
                .map_err(|e| e.to_string())?;
            let phase = |p: &str| r.phases.get(p).map_or(f64::NAN, |p| p.fuel_l_per_100km);
            vec![
                (format!("{prefix}/city"), phase("ece")),
                (format!("{prefix}/highway"), phase("eudc")),
                (format!("{prefix}/combined"), r.fuel_l_per_100km),
            ]
        }
        Kind::Traction(name) => {
            let (r, _) = drivetrain::simulate_conventional(&car, &cycle(name)?, &t)
                .map_err(|e| e.to_string())?;
            vec![
                (
                    format!("traction/{name}/positive"),
                    r.drive_energy_kj.positive,
                ),
                (
                    format!("traction/{name}/negative"),
                    r.drive_energy_kj.negative,
                ),
            ]
        }
        Kind::Dp {
            cycle: c,
            grid_j: own,
            outputs,
        } => {
            let g = own.map_or(grid_j, |g| g.max(grid_j));
            let r = dp(&car, &cycle(c)?, t, g, job.vehicle)?.result;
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
                    ((*id).to_owned(), v)
                })
                .collect()
        }
        Kind::PowerSplit => power_split(&car, &t, quick)?,
        Kind::TorqueSplit => torque_split(&car, &t, grid_j, quick)?,
    })
}

fn power_split(car: &Powertrain, t: &Toggles, quick: bool) -> Result<Vec<(String, f64)>, String> {
    let nedc = cycles::resolve("nedc").map_err(|e| e.to_string())?;
    let (ps, cs) = (named("power-split")?, named("power-split-cs")?);
    let raw = rule_run(car, &nedc, ps.as_ref(), t, 1)?;
    let with_cs = rule_run(car, &nedc, cs.as_ref(), t, 1)?;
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
    for n in [3usize, 5] {
        let r = rule_run(car, &nedc, cs.as_ref(), t, n)?;
        out.push((
            format!("6.1/power_split_cs/{n}x_nedc/soc_min"),
            r.soc_min_reached,
        ));
    }
    if !quick {
        let ftp = cycles::resolve("ftp75").map_err(|e| e.to_string())?;
        let f = rule_run(car, &ftp, ps.as_ref(), t, 1)?;
        out.push((
            "6.1/power_split/ftp".to_owned(),
            f.fuel_corrected_l_per_100km,
        ));
    }
    Ok(out)
}

fn torque_split(
    car: &Powertrain,
    t: &Toggles,
    grid_j: f64,
    quick: bool,
) -> Result<Vec<(String, f64)>, String> {
    let nedc = cycles::resolve("nedc").map_err(|e| e.to_string())?;
    let d = dp(car, &nedc, *t, grid_j, "V")?;
    let derived = rules::derive(
        car,
        &nedc,
        &d,
        rules::RuleKind::TorqueSplit,
        t,
        &rules::DeriveOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let c = derived.controller.as_ref();
    let r = rule_run(car, &nedc, c, t, 1)?;
    let above = |rule_g: f64, dp_g: f64| (rule_g / dp_g - 1.0) * 100.0;
    let mut out = vec![
        ("6.2/torque_split/nedc".to_owned(), r.fuel_l_per_100km),
        (
            "6.2/torque_split/nedc_corrected".to_owned(),
            r.fuel_corrected_l_per_100km,
        ),
        ("6.2/dp/nedc".to_owned(), d.result.fuel_l_per_100km),
        (
            "6.2/torque_split/nedc_vs_dp".to_owned(),
            above(r.fuel_corrected_g, d.result.fuel_g),
        ),
    ];
    if !quick {
        let ftp = cycles::resolve("ftp75").map_err(|e| e.to_string())?;
        let d_ftp = dp(car, &ftp, *t, grid_j, "V")?;
        let rf = rule_run(car, &ftp, c, t, 1)?;
        out.push((
            "6.2/torque_split/ftp".to_owned(),
            rf.fuel_corrected_l_per_100km,
        ));
        out.push((
            "6.2/torque_split/ftp_vs_dp".to_owned(),
            above(rf.fuel_corrected_g, d_ftp.result.fuel_g),
        ));
    }
    Ok(out)
}
