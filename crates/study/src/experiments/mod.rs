//! The experiments of the study, one file each, each registering itself (`experiment!`). An
//! experiment is a function `fn(&Ctx<'_>, &Plan) -> Result<Section, String>` returning rows,
//! figures and CSVs, where `Plan` is the shape of the `runs` of its file
//! `studies/thesis/<id>.json` (serde, unknown fields refused); the study then compares its
//! rows with that file's published numbers (`crate::thesis`). [`entries()`] lists them in
//! report order; `ctx.rs` holds the calls into `hybrid_ems`, `shared.rs` what several
//! experiments share.

mod ctx;
mod shared;

pub use ctx::Ctx;
use ctx::{
    accelerate, backward, cycle, dp, dp_modes, dp_soc_dependent, dp_spec, dp_with, named,
    phase_fuel, rule_run, rule_run_with, steady_curve, toggles, toggles_set,
};

use crate::row::Section;
use crate::thesis::Data;

/// One experiment of the study, registered by its own file with [`experiment!`].
#[derive(Debug)]
pub struct Entry {
    /// Its place in the report: experiments appear in ascending rank (10, 20, ...; a new
    /// one takes a free rank between its neighbours').
    pub rank: u32,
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

inventory::collect!(Entry);

/// Whether `data` holds a plan of the experiment `_run` (whose type it reads).
fn plan_of<T: serde::de::DeserializeOwned>(
    _run: fn(&Ctx<'_>, &T) -> Result<Section, String>,
    data: &Data,
) -> Result<(), String> {
    data.plan::<T>().map(|_| ())
}

/// Registers the experiment of the file it is written in:
/// `experiment!(rank, "id", function, "title");` makes an [`Entry`] whose data file is
/// `studies/thesis/<id>.json` (embedded) and whose plan is `function`'s second argument.
macro_rules! experiment {
    ($rank:literal, $id:literal, $run:ident, $title:literal) => {
        inventory::submit! {
            crate::experiments::Entry {
                rank: $rank,
                id: $id,
                title: $title,
                data: include_str!(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../studies/thesis/",
                    $id,
                    ".json"
                )),
                run: |ctx| $run(ctx, &ctx.data.plan()?),
                check: |data| crate::experiments::plan_of($run, data),
            }
        }
    };
}

// Every `src/experiments/<name>.rs` (and `<name>/mod.rs`) but this file, ctx.rs and
// shared.rs, declared by build.rs: adding an experiment is its file and its data.
include!(concat!(env!("OUT_DIR"), "/experiment_modules.rs"));

/// Every experiment, in report order (ascending rank).
pub fn entries() -> &'static [&'static Entry] {
    static SORTED: std::sync::OnceLock<Vec<&'static Entry>> = std::sync::OnceLock::new();
    SORTED.get_or_init(|| {
        let mut all: Vec<&'static Entry> = inventory::iter::<Entry>.into_iter().collect();
        all.sort_by_key(|e| e.rank);
        all
    })
}

/// The experiment that runs after the others, on their rows.
pub const UNCERTAINTY: &str = "uncertainty";

/// Every experiment of the study in report order: (id, title).
pub fn list() -> Vec<(&'static str, &'static str)> {
    entries().iter().map(|e| (e.id, e.title)).collect()
}

/// The data file of every experiment, read and checked (its numbers, and its `runs` as the
/// experiment's plan), in [`entries()`] order: a broken file stops the study before any
/// experiment runs.
pub fn data() -> Result<Vec<Data>, String> {
    entries()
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
    let e = entries()
        .iter()
        .find(|e| e.id == id)
        .ok_or_else(|| format!("no experiment {id}"))?;
    Data::parse(e.id, e.data)?.plan()
}

/// The experiments `only` names (all without it; `option` is its name in messages); an
/// empty or unknown selection is an error.
pub fn select(only: Option<&str>, option: &str) -> Result<Vec<&'static Entry>, String> {
    let known = || {
        entries()
            .iter()
            .map(|e| e.id)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(only) = only else {
        return Ok(entries().to_vec());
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
        .find(|id| !entries().iter().any(|e| picks(id, e.id)))
    {
        return Err(format!(
            "{option}: unknown experiment `{id}` (known: {})",
            known()
        ));
    }
    Ok(entries()
        .iter()
        .copied()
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
        assert_eq!(select(None, "--only").unwrap().len(), entries().len());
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
        for e in entries() {
            assert!(seen.insert(e.id), "{} twice", e.id);
        }
        assert_eq!(data().unwrap().len(), entries().len());
    }

    /// Each module build.rs declared registers exactly one experiment, at a rank of its own.
    #[test]
    fn every_experiment_file_registers_one_experiment_at_its_own_rank() {
        assert_eq!(entries().len(), MODULES.len(), "modules {MODULES:?}");
        let ranks: std::collections::BTreeSet<u32> = entries().iter().map(|e| e.rank).collect();
        assert_eq!(ranks.len(), entries().len(), "two experiments share a rank");
        assert!(entries().windows(2).all(|w| w[0].rank < w[1].rank));
        assert_eq!(entries().last().map(|e| e.id), Some(UNCERTAINTY));
    }

    /// Every file reads as its experiment's plan, without running anything: a missing or
    /// unknown field of `runs` fails here, naming the file.
    #[test]
    fn every_data_file_holds_its_experiments_plan() {
        for (e, d) in entries().iter().zip(data().unwrap()) {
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
                entries().iter().any(|e| e.id == id),
                "{name}: no experiment {id}"
            );
        }
    }
}
