//! A sweep sharded and merged equals the unsharded run; a run stopped midway resumes with
//! no duplicate rows; merge refuses duplicates and gaps; bad axes are named.

use std::path::Path;
use sweep::{PlainWriter, Shard, Sweep, SweepError};
use test_support::TempDir;

/// Six designs (motor 5/10 kW × 20/30/40 modules) on NEDC, DP at 2000 J and a controller.
const SWEEP: &str = r#"{
  "name": "test",
  "vehicle": "civic_ima_mt",
  "axes": [
    {"name": "motor_rated_w", "path": "/motor", "op": "motor_power", "values": [5000, 10000],
     "added_mass_kg_per_unit": 0.006},
    {"name": "modules", "path": "/battery", "op": "battery_modules", "base_modules": 20,
     "range": {"from": 20, "to": 40, "step": 10}, "added_mass_kg_per_unit": 1.445,
     "scale_also": ["/motor/rated_voltage_v"]}
  ],
  "cycles": ["nedc"],
  "methods": [{"type": "dp", "grid_j": 2000}, {"type": "controller", "controller": "power-split"}]
}"#;

fn load(text: &str) -> Result<Sweep, SweepError> {
    Sweep::from_json("test.json", text, Path::new("."))
}

fn quiet(_: usize, _: usize) {}

fn table(dir: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    sweep::table::without_timings(&text).unwrap()
}

#[test]
fn three_shards_merged_equal_the_unsharded_run() {
    let s = load(SWEEP).unwrap();
    assert_eq!(s.n_designs(), 6);
    let t = TempDir::new("shards");
    let whole = t.0.join("whole");
    let o = sweep::run(&s, &whole, Shard::ALL, &PlainWriter, &quiet).unwrap();
    assert_eq!((o.designs, o.ran, o.rows), (6, 6, 12));
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = t.0.join(format!("shard{k}"));
        let o = sweep::run(&s, &d, Shard { k, n: 3 }, &PlainWriter, &quiet).unwrap();
        assert_eq!(o.designs, 2);
        shard_dirs.push(d);
    }
    let merged = t.0.join("merged");
    let m = sweep::merge(&merged, &shard_dirs, &PlainWriter).unwrap();
    assert_eq!((m.designs, m.rows), (6, 12));
    let (a, b) = (table(&whole), table(&merged));
    assert_eq!(a, b);
    assert_eq!(a.len(), 13);
    // Every design ran: none infeasible or invalid in this grid.
    let status = a[0].iter().position(|h| h == "status").unwrap();
    assert!(a[1..].iter().all(|r| r[status] == "ok"), "{a:?}");
    // The JSON lines carry the same rows.
    let lines = std::fs::read_to_string(merged.join("results.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 12);
}

#[test]
fn a_run_stopped_midway_resumes_without_duplicates() {
    let s = load(SWEEP).unwrap();
    let t = TempDir::new("resume");
    let dir = t.0.join("out");
    // What a killed run leaves: some designs' files, no tables.
    let marker = sweep::store::marker_for(&s, &Shard::ALL.to_string());
    sweep::store::open(&dir, &marker, &PlainWriter).unwrap();
    for id in [0, 3] {
        sweep::store::write_design(&dir, &s.run_design(id), &PlainWriter).unwrap();
    }
    assert!(!dir.join("results.csv").exists());
    let o = sweep::run(&s, &dir, Shard::ALL, &PlainWriter, &quiet).unwrap();
    assert_eq!((o.ran, o.resumed, o.rows), (4, 2, 12));
    let rows = table(&dir);
    // Two rows (DP, controller) per design, each design once.
    let ids: Vec<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        ids,
        ["0", "0", "1", "1", "2", "2", "3", "3", "4", "4", "5", "5"]
    );
    // A rerun finds everything done and rewrites the same table.
    let o = sweep::run(&s, &dir, Shard::ALL, &PlainWriter, &quiet).unwrap();
    assert_eq!((o.ran, o.resumed), (0, 6));
    assert_eq!(table(&dir), rows);
}

#[test]
fn a_stopped_run_keeps_its_finished_designs_and_a_rerun_resumes() {
    let s = load(SWEEP).unwrap();
    let t = TempDir::new("stop");
    let dir = t.0.join("out");
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let count = |done: usize, _: usize| finished.store(done, std::sync::atomic::Ordering::SeqCst);
    // Stop once two designs are written: those running then finish, no new one starts.
    let stop = || finished.load(std::sync::atomic::Ordering::SeqCst) >= 2;
    let e = sweep::run_until(&s, &dir, Shard::ALL, &PlainWriter, &count, &stop).unwrap_err();
    assert!(matches!(e, SweepError::Stopped { total: 6, .. }), "{e}");
    assert!(!dir.join("results.csv").exists());
    let kept = std::fs::read_dir(dir.join("designs")).unwrap().count();
    assert!((2..6).contains(&kept), "{kept} design files");
    let o = sweep::run(&s, &dir, Shard::ALL, &PlainWriter, &quiet).unwrap();
    assert_eq!((o.ran + o.resumed, o.resumed, o.rows), (6, kept, 12));
    assert!(o.unusable.is_empty());
}

#[test]
fn merge_refuses_duplicates_gaps_and_other_sweeps() {
    let s = load(SWEEP).unwrap();
    let t = TempDir::new("merge");
    let d1 = t.0.join("s1");
    let d2 = t.0.join("s2");
    sweep::run(&s, &d1, Shard { k: 1, n: 2 }, &PlainWriter, &quiet).unwrap();
    let e = sweep::merge(&t.0.join("m"), std::slice::from_ref(&d1), &PlainWriter).unwrap_err();
    assert!(e.to_string().contains("3 of 6 designs missing"), "{e}");
    assert!(e.to_string().contains("shard(s) 2 of 2"), "{e}");
    let e = sweep::merge(&t.0.join("m"), &[d1.clone(), d1.clone()], &PlainWriter).unwrap_err();
    assert!(e.to_string().contains("design 0 is in both"), "{e}");
    let other = load(&SWEEP.replace("\"grid_j\": 2000", "\"grid_j\": 1000")).unwrap();
    sweep::run(&other, &d2, Shard { k: 2, n: 2 }, &PlainWriter, &quiet).unwrap();
    let e = sweep::merge(&t.0.join("m"), &[d1.clone(), d2.clone()], &PlainWriter).unwrap_err();
    assert!(e.to_string().contains("hold different sweeps"), "{e}");
    // Nor does a run resume into another sweep's directory.
    let e = sweep::run(&s, &d2, Shard { k: 2, n: 2 }, &PlainWriter, &quiet).unwrap_err();
    assert!(e.to_string().contains("another sweep"), "{e}");
    assert!(!t.0.join("m").exists());
}

#[test]
fn a_directory_with_foreign_files_is_refused_and_left_alone() {
    let s = load(SWEEP).unwrap();
    let t = TempDir::new("foreign");
    std::fs::write(t.0.join("thesis.docx"), b"mine").unwrap();
    let e = sweep::run(&s, &t.0, Shard::ALL, &PlainWriter, &quiet).unwrap_err();
    assert!(e.to_string().contains("did not write"), "{e}");
    assert_eq!(std::fs::read(t.0.join("thesis.docx")).unwrap(), b"mine");
    assert_eq!(std::fs::read_dir(&t.0).unwrap().count(), 1);
}

fn axis_error(axis_json: &str) -> String {
    let text = SWEEP.replace(
        r#"{"name": "motor_rated_w", "path": "/motor", "op": "motor_power", "values": [5000, 10000],
     "added_mass_kg_per_unit": 0.006}"#,
        axis_json,
    );
    assert_ne!(text, SWEEP, "the replacement must apply");
    load(&text).unwrap_err().to_string()
}

#[test]
fn bad_axis_paths_and_values_name_the_axis() {
    let cases = [
        (
            r#"{"name": "fd", "path": "/transmission/final_drive", "op": "set", "values": [3.0]}"#,
            "axis `fd`: path /transmission/final_drive is not in the vehicle; /transmission has: ",
        ),
        (
            r#"{"name": "fd", "path": "transmission/final_drive_ratio", "op": "set", "values": [3.0]}"#,
            "axis `fd`: path `transmission/final_drive_ratio` is not a JSON Pointer",
        ),
        (
            r#"{"name": "mass", "path": "/body/mass_kg", "op": "set", "values": [1200, 1e9]}"#,
            "axis `mass`: value 1000000000: preset civic_ima_mt: body.mass_kg",
        ),
        (
            r#"{"name": "mass", "path": "/body/mass_kg", "op": "scale", "values": [-1]}"#,
            "axis `mass`: values[0] = -1: must be above 0",
        ),
        (
            r#"{"name": "m", "path": "/motor", "op": "set", "values": [1]}"#,
            "axis `m`: /motor is not a number, which `set` needs",
        ),
        (
            r#"{"name": "n", "path": "/battery", "op": "battery_modules", "values": [20.5], "base_modules": 20}"#,
            "axis `n`: values[0] = 20.5: a module count must be a whole number",
        ),
        (
            r#"{"name": "fd", "path": "/transmission/final_drive_ratio", "op": "set", "range": {"from": 3, "to": 4, "step": 0.3}}"#,
            "axis `fd`: range: (4 − 3) / 0.3",
        ),
        (
            r#"{"name": "p", "path": "/motor", "op": "motor_power", "values": [1e12]}"#,
            "axis `p`: value 1000000000000: preset civic_ima_mt: motor.",
        ),
        (
            r#"{"name": "fd", "path": "/transmission/final_drive_ratio", "op": "set", "values": [3], "colour": 1}"#,
            "unknown field `colour`",
        ),
        (
            r#"{"name": "modules", "path": "/body/mass_kg", "op": "set", "values": [3]}"#,
            "axis `modules`: two axes have this name",
        ),
        (
            r#"{"name": "status", "path": "/body/mass_kg", "op": "set", "values": [3]}"#,
            "axis `status`: name `status`",
        ),
    ];
    for (axis, want) in cases {
        let e = axis_error(axis);
        assert!(e.contains(want), "{axis}\n  gave: {e}\n  want: {want}");
    }
}

#[test]
fn a_design_whose_parts_do_not_fit_is_an_invalid_row_not_an_error() {
    // Without `scale_also` the motor keeps its 144 V while 30 and 40 modules raise the
    // battery's nominal voltage by half and double: the loader refuses the mismatch (±20 %),
    // and the row says why.
    let text = SWEEP.replace(
        r#",
     "scale_also": ["/motor/rated_voltage_v"]"#,
        "",
    );
    let s = load(&text).unwrap();
    assert_eq!(s.design(1), vec![5000.0, 30.0]);
    let r = s.run_design(1);
    assert_eq!(r.rows[0].status, sweep::Status::Invalid);
    assert!(
        r.rows[0].reason.contains("does not match"),
        "{}",
        r.rows[0].reason
    );
    assert_eq!(s.run_design(0).rows[0].status, sweep::Status::Ok);
}

#[test]
fn a_battery_weaker_than_its_motor_is_a_design_that_runs() {
    // A 15 kW motor on 20 modules (0.5 kW each at the IMA's cells): the battery binds the
    // motor at every step, which the row's fuel shows, instead of an invalid row (issue 29).
    let text = SWEEP.replace("[5000, 10000]", "[15000]");
    let s = load(&text).unwrap();
    let r = s.run_design(0);
    assert_eq!(r.rows[0].status, sweep::Status::Ok, "{}", r.rows[0].reason);
}

#[test]
fn grid_numbering_is_row_major_and_shards_partition_it() {
    let s = load(SWEEP).unwrap();
    assert_eq!(s.design(0), vec![5000.0, 20.0]);
    assert_eq!(s.design(1), vec![5000.0, 30.0]);
    assert_eq!(s.design(5), vec![10000.0, 40.0]);
    let mut all: Vec<usize> = (1..=4).flat_map(|k| Shard { k, n: 4 }.ids(6)).collect();
    all.sort_unstable();
    assert_eq!(all, (0..6).collect::<Vec<_>>());
    assert!(Shard::parse("0/3").is_err());
    assert!(Shard::parse("4/3").is_err());
    assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
}

#[test]
fn added_mass_and_scaled_parts_reach_the_vehicle() {
    let s = load(SWEEP).unwrap();
    let (v, added) = s.vehicle(&[20000.0, 40.0]).unwrap();
    approx::assert_relative_eq!(added, 10_000.0 * 0.006 + 20.0 * 1.445);
    approx::assert_relative_eq!(v["body"]["mass_kg"].as_f64().unwrap(), 1189.0 + added);
    approx::assert_relative_eq!(v["motor"]["rated_voltage_v"].as_f64().unwrap(), 288.0);
    approx::assert_relative_eq!(v["battery"]["nominal_voltage_v"].as_f64().unwrap(), 288.0);
    approx::assert_relative_eq!(v["motor"]["max_torque_nm"][0].as_f64().unwrap(), 124.0);
}

#[test]
fn an_axis_may_not_take_a_result_columns_name() {
    for name in ["motor_power_w", "fuel_g", "design", "seconds", "soc_end"] {
        let e = axis_error(&format!(
            r#"{{"name": "{name}", "path": "/motor", "op": "motor_power", "values": [5000, 10000]}}"#
        ));
        assert!(
            e.contains(&format!("name `{name}`")) && e.contains("not one of the result columns"),
            "{e}"
        );
    }
    let s = load(SWEEP).unwrap();
    let axes: Vec<String> = s.file.axes.iter().map(|a| a.name.clone()).collect();
    let head = sweep::table::header(&axes);
    let unique: std::collections::BTreeSet<&String> = head.iter().collect();
    assert_eq!(unique.len(), head.len(), "{head:?}");
}
