//! The study's sizing rows (`sizing/*`) by other means: every design's DP fuel in the sweep's
//! results is the library's optimum of the vehicle the sweep builds for it, the base design's
//! is the preset's own, the lowest-fuel design is the minimum of the rows, and the Pareto
//! front of fuel against added mass is the brute force's.

use std::path::Path;
use sweep::{PlainWriter, Row, Shard, Status, Sweep};
use test_support::TempDir;

/// Six designs on the study's sizing sweep's axes (one whose battery cannot feed its motor) (`sweeps/ima_sizing.json`'s axes), DP at 1000 J.
const SWEEP: &str = r#"{
  "name": "sizing-check",
  "vehicle": "civic_ima_mt",
  "axes": [
    {"name": "motor_rated_w", "path": "/motor", "op": "motor_power",
     "added_mass_kg_per_unit": 0.006},
    {"name": "battery_modules", "path": "/battery", "op": "battery_modules", "base_modules": 20,
     "added_mass_kg_per_unit": 1.445, "scale_also": ["/motor/rated_voltage_v"]}
  ],
  "designs": [
    {"motor_rated_w": 10000, "battery_modules": 20}, {"motor_rated_w": 5000, "battery_modules": 20},
    {"motor_rated_w": 15000, "battery_modules": 20}, {"motor_rated_w": 10000, "battery_modules": 10},
    {"motor_rated_w": 10000, "battery_modules": 30}, {"motor_rated_w": 15000, "battery_modules": 30}
  ],
  "cycles": ["nedc"],
  "methods": [{"type": "dp", "model": "V", "grid_j": 1000}]
}"#;

fn spec() -> problem::Spec {
    problem::Spec {
        toggles: drivetrain::Toggles::model("V").unwrap(),
        grid_j: 1000.0,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    }
}

/// The library's optimum of a design's vehicle, or why the vehicle does not assemble.
fn optimum(v: &serde_json::Value) -> Result<problem::Run, String> {
    let file = drivetrain::VehicleFile::from_json("design.json", &v.to_string())
        .map_err(|e| e.to_string())?;
    let car = drivetrain::Powertrain::assemble(file).map_err(|e| e.to_string())?;
    Ok(problem::optimize(&car, &cycles::by_name("nedc").unwrap(), &spec()).unwrap())
}

#[test]
fn each_designs_fuel_is_the_librarys_optimum_of_its_vehicle() {
    let s = Sweep::from_json("sizing.json", SWEEP, Path::new(".")).unwrap();
    let t = TempDir::new("sizing-check");
    let o = sweep::run(&s, &t.0, Shard::ALL, &PlainWriter, &|_, _| {}).unwrap();
    assert_eq!(o.rows, 6);
    let text = std::fs::read_to_string(t.0.join("results.jsonl")).unwrap();
    let rows: Vec<Row> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let base = drivetrain::VehicleFile::resolve("civic_ima_mt").unwrap();
    let base = drivetrain::Powertrain::assemble(base).unwrap();
    let preset = problem::optimize(&base, &cycles::by_name("nedc").unwrap(), &spec()).unwrap();
    let mut points = Vec::new();
    for r in &rows {
        let values = [r.inputs["motor_rated_w"], r.inputs["battery_modules"]];
        let (v, added) = s.vehicle(&values).unwrap();
        if r.status != Status::Ok {
            // 15 kW from 20 modules: the library refuses the vehicle as the sweep did.
            assert_eq!(r.status, Status::Invalid, "{values:?}: {}", r.reason);
            let why = optimum(&v).unwrap_err();
            assert!(r.reason.contains(&why), "{values:?}: {} / {why}", r.reason);
            continue;
        }
        let lib = optimum(&v).unwrap();
        assert_eq!(r.fuel_g, Some(lib.result.fuel_g), "design {values:?}");
        assert_eq!(r.fuel_l_per_100km, Some(lib.result.fuel_l_per_100km));
        assert_eq!(r.added_mass_kg, added);
        if values == [10_000.0, 20.0] {
            // The thesis's design is the preset: `sizing/thesis_design` is `5.5/V`.
            assert_eq!(added, 0.0);
            assert_eq!(r.fuel_g, Some(preset.result.fuel_g));
        }
        points.push((r.added_mass_kg, r.fuel_l_per_100km.unwrap()));
    }
    // `sizing/best`: the lowest fuel of the rows, by a plain scan.
    let best = rows
        .iter()
        .filter(|r| r.status == Status::Ok)
        .min_by(|a, b| a.fuel_g.unwrap().total_cmp(&b.fuel_g.unwrap()))
        .unwrap();
    assert!(rows
        .iter()
        .all(|r| r.fuel_g.is_none_or(|g| g >= best.fuel_g.unwrap())));
    // `sizing/pareto_designs`: the front by definition.
    let front = sweep::pareto_front(&points);
    for p in &points {
        let dominated = points
            .iter()
            .any(|q| q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1));
        assert_eq!(front.contains(p), !dominated, "{p:?} in {front:?}");
    }
    eprintln!("designs (added kg, l/100 km): {points:?}; front {front:?}");
}
