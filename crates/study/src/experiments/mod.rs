//! The experiments of the study, one file each, and their list. An experiment is a function
//! `fn(&Ctx<'_>, &Plan) -> Result<Section, String>` returning rows, figures and CSVs, where
//! `Plan` is the shape of the `runs` of its file `studies/thesis/<id>.json` (serde, unknown
//! fields refused); the study then compares its rows with that file's published numbers
//! (`crate::thesis`). [`EXPERIMENTS`] lists them with their ids and titles, in report order;
//! `ctx.rs` holds the calls into the lower crates, `shared.rs` what several experiments share.

mod ctx;
mod shared;

pub use ctx::Ctx;
use ctx::{
    accelerate, backward, cycle, dp, dp_modes, dp_soc_dependent, dp_spec, dp_with, named,
    phase_fuel, rule_run, rule_run_with, steady_curve, toggles, toggles_set,
};

use crate::row::Section;
use crate::thesis::Data;

/// One experiment of the study.
#[derive(Debug)]
pub struct Entry {
    /// Its id (`5.5`): the prefix of its rows, `--only`'s name for it, its data file's name.
    pub id: &'static str,
    /// Its title in the report.
    pub title: &'static str,
    /// Its file `studies/thesis/<id>.json`.
    pub data: &'static str,
    /// Runs it (its plan read from `ctx.data`).
    pub run: fn(&Ctx<'_>) -> Result<Section, String>,
    /// Reads its plan without running it ([`data`] checks every file before a run).
    pub check: fn(&Data) -> Result<(), String>,
}

/// Whether `data` holds a plan of the experiment `_run` (whose type it reads).
fn plan_of<T: serde::de::DeserializeOwned>(
    _run: fn(&Ctx<'_>, &T) -> Result<Section, String>,
    data: &Data,
) -> Result<(), String> {
    data.plan::<T>().map(|_| ())
}

/// The list of experiments: for each line `id, module::function, title`, the module (the
/// experiment's file `<module>.rs`) and an [`Entry`] in [`EXPERIMENTS`], whose data file is
/// `studies/thesis/<id>.json` (embedded).
macro_rules! experiments {
    ($($id:literal, $module:ident :: $run:ident, $title:literal;)*) => {
        $(mod $module;)*

        /// Every experiment, in report order.
        pub const EXPERIMENTS: &[Entry] = &[$(Entry {
            id: $id,
            title: $title,
            data: include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../studies/thesis/",
                $id,
                ".json"
            )),
            run: |ctx| $module::$run(ctx, &ctx.data.plan()?),
            check: |data| plan_of($module::$run, data),
        }),*];
    };
}

// One line per experiment, in report order: its id, its file's module and function, its
// title. Adding an experiment is a line here, its file, and its `studies/thesis/<id>.json`.
#[rustfmt::skip]
experiments! {
    "3.1",         conventional_3_1::conventional_31, "Conventional Jazz and Civic 1.3, manual (table 3.1)";
    "3.2",         downsizing_3_2::conventional_32, "Engine downsizing: Civic 1.6 (table 3.2)";
    "G.1",         cvt_conventional_g1::conventional_g1, "Conventional cars with CVT (table G.1)";
    "traction",    traction::traction, "Traction energy of the Civic (§5.6)";
    "5.4",         grid_5_4::grid_54, "Grid step, model I (table 5.4)";
    "5.5",         components_5_5::components_55, "Influence of the components, models I–V (table 5.5)";
    "5.7",         eta_s_5_7::eta_s_57, "Constant efficiency of battery + motor, model VI (figure 5.7)";
    "5.6",         modes_5_6::modes_56, "Hybrid modes, models VII–XI, and FTP-75 (tables 5.2, 5.6)";
    "6.3",         engine_off_6_3::engine_off_63, "Engine off in motor-only and braking modes (§6.3)";
    "G.2",         cvt_hybrid_g2::cvt_g2, "CVT hybrid, DP (table G.2)";
    "G.3",         cvt_no_ber_g3::cvt_g3, "CVT hybrid without BER (table G.3)";
    "grid",        grid_series::grid_series, "Grid convergence, model V";
    "beyond",      beyond::beyond, "Beyond the thesis: optimal gears";
    "states",      states::states, "Beyond the thesis: engine and gear as DP states";
    "robustness",  robustness::robustness_dp, "DP optimum on other cycles";
    "6.1",         power_split_6_1::power_split_61, "Power-split rule-based controller (§6.1)";
    "6.2",         torque_split_6_2::torque_split_62, "Torque-split rules derived from DP (§6.2) and their robustness";
    "F.ths",       prius::prius, "The Toyota Prius power split (Appendix F): DP, THS baseline, E-CVT efficiency";
    "F.table3",    appendix_f::table3, "Appendix F's cross-technology exchange (Table 3): fuel steps 1–6 and 0–100 km/h";
    "sizing",      sizing::sizing, "Component sizing: motor power x battery modules (DP, NEDC)";
    "strategies",  strategies::strategies, "Strategy comparison: DP, PMP, ECMS, A-ECMS and rules on six cycles";
    "uncertainty", uncertainty::uncertainty, "What each unknown of the thesis does to each of its numbers";
}

/// The experiment that runs after the others, on their rows.
pub const UNCERTAINTY: &str = "uncertainty";

/// Every experiment of the study in report order: (id, title).
pub fn list() -> Vec<(&'static str, &'static str)> {
    EXPERIMENTS.iter().map(|e| (e.id, e.title)).collect()
}

/// The data file of every experiment, read and checked (its numbers, and its `runs` as the
/// experiment's plan), in [`EXPERIMENTS`] order: a broken file stops the study before any
/// experiment runs.
pub fn data() -> Result<Vec<Data>, String> {
    EXPERIMENTS
        .iter()
        .map(|e| {
            let d = Data::parse(e.id, e.data)?;
            (e.check)(&d)?;
            Ok(d)
        })
        .collect()
}

/// The plan of another experiment (the uncertainty experiment reruns the others' runs).
fn plan<T: serde::de::DeserializeOwned>(id: &str) -> Result<T, String> {
    let e = EXPERIMENTS
        .iter()
        .find(|e| e.id == id)
        .ok_or_else(|| format!("no experiment {id}"))?;
    Data::parse(e.id, e.data)?.plan()
}

/// The experiments `only` names (all without it; `option` is its name in messages); an
/// empty or unknown selection is an error.
pub fn select(only: Option<&str>, option: &str) -> Result<Vec<&'static Entry>, String> {
    let known = || {
        EXPERIMENTS
            .iter()
            .map(|e| e.id)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(only) = only else {
        return Ok(EXPERIMENTS.iter().collect());
    };
    let wanted: Vec<&str> = only
        .split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .collect();
    if wanted.is_empty() {
        return Err(format!(
            "{option} `{only}` names no experiment (known: {})",
            known()
        ));
    }
    // A chapter's letter names all of its experiments: `F` is `F.ths` and `F.table3`.
    let picks = |w: &str, e: &str| e == w || e.strip_prefix(w).is_some_and(|r| r.starts_with('.'));
    if let Some(id) = wanted
        .iter()
        .find(|id| !EXPERIMENTS.iter().any(|e| picks(id, e.id)))
    {
        return Err(format!(
            "{option}: unknown experiment `{id}` (known: {})",
            known()
        ));
    }
    Ok(EXPERIMENTS
        .iter()
        .filter(|e| wanted.iter().any(|w| picks(w, e.id)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(only: &str) -> Result<Vec<&'static str>, String> {
        select(Some(only), "--only").map(|v| v.iter().map(|e| e.id).collect())
    }

    #[test]
    fn selection_by_id_by_chapter_letter_and_in_report_order() {
        assert_eq!(select(None, "--only").unwrap().len(), EXPERIMENTS.len());
        assert_eq!(ids("6.2, 5.5").unwrap(), ["5.5", "6.2"]);
        assert_eq!(ids("F").unwrap(), ["F.ths", "F.table3"]);
        assert_eq!(ids("G").unwrap(), ["G.1", "G.2", "G.3"]);
        assert_eq!(ids("5.5,5.5").unwrap(), ["5.5"]);
        assert_eq!(ids("uncertainty").unwrap(), [UNCERTAINTY]);
    }

    #[test]
    fn an_empty_or_unknown_selection_is_refused_with_the_known_ids() {
        let e = ids(" , ").unwrap_err();
        assert!(
            e.starts_with("--only ` , ` names no experiment (known: 3.1, 3.2, G.1"),
            "{e}"
        );
        let e = select(Some("9.9"), "only=").unwrap_err();
        assert!(e.starts_with("only=: unknown experiment `9.9`"), "{e}");
        // A prefix that is not a chapter picks nothing.
        assert!(ids("F.t").unwrap_err().contains("`F.t`"));
        assert_eq!(ids("5").unwrap(), ["5.4", "5.5", "5.7", "5.6"]);
    }

    #[test]
    fn ids_are_unique_and_each_names_its_data_file() {
        let mut seen = std::collections::BTreeSet::new();
        for e in EXPERIMENTS {
            assert!(seen.insert(e.id), "{} twice", e.id);
        }
        assert_eq!(data().unwrap().len(), EXPERIMENTS.len());
    }

    /// Every file reads as its experiment's plan, without running anything: a missing or
    /// unknown field of `runs` fails here, naming the file.
    #[test]
    fn every_data_file_holds_its_experiments_plan() {
        for (e, d) in EXPERIMENTS.iter().zip(data().unwrap()) {
            (e.check)(&d).unwrap_or_else(|why| panic!("{}: {why}", e.id));
        }
    }

    /// Every file in studies/thesis/ belongs to an experiment (a file no experiment reads
    /// would be data nobody uses).
    #[test]
    fn every_file_of_studies_thesis_is_an_experiments() {
        let dir = crate::outdir::repository().join("studies/thesis");
        for entry in std::fs::read_dir(&dir).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            let Some(id) = name.strip_suffix(".json") else {
                assert_eq!(name, "README.md", "{} holds {name}", dir.display());
                continue;
            };
            assert!(
                EXPERIMENTS.iter().any(|e| e.id == id),
                "{name}: no experiment {id}"
            );
        }
    }
}
