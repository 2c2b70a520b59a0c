//! A streamed run (steps made a chunk at a time, none kept) is the run on a prepared cycle
//! (every step stored), to the bit: the same result, the same per-step CSV.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};

fn car(name: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(name).unwrap()).unwrap()
}

#[test]
fn a_streamed_run_equals_the_prepared_run_bit_for_bit() {
    let cases = [
        ("civic_ima_mt", "power-split-cs", "nedc", 3),
        ("civic_ima_mt", "honda-ima", "us06", 1),
        ("civic_ima_mt", "torque-split", "ftp75", 2),
        ("civic_ima_cvt", "power-split", "wltc_3b", 1),
        ("prius_ths", "ths", "udds", 1),
    ];
    let t = Toggles::model("V").unwrap();
    for (vehicle, controller, cycle, repeat) in cases {
        let car = car(vehicle);
        let cycle = cycles::by_name(cycle).unwrap();
        let opts = rules::SimOptions {
            repeat,
            best_effort: true,
            ..Default::default()
        };
        let layout = car.layout(&t, GearMode::Cycle);
        let prep = rules::Prepared::new(&car, layout.as_ref(), &cycle, &opts).unwrap();
        let mut c = rules::controller_by_name_or_path(controller).unwrap();
        let stored = prep.run(c.as_mut()).unwrap();
        let mut csv = rules::TrajectoryCsv::new(layout.machine_slots());
        let streamed =
            rules::simulate_streamed(&car, &cycle, c.as_mut(), &t, &opts, &mut |r| csv.push(&r))
                .unwrap();
        let kept = rules::simulate(&car, &cycle, c.as_mut(), &t, &opts).unwrap();
        let what = format!("{vehicle} {controller} {} x {repeat}", cycle.name);
        assert_eq!(kept, stored, "{what}: simulate against the prepared run");
        assert!(
            streamed.points.is_empty() && streamed.notes.is_empty(),
            "{what}"
        );
        let summary = |r: &rules::RuleRun| serde_json::to_string(r).unwrap();
        assert_eq!(summary(&streamed), summary(&stored), "{what}: the JSON");
        assert_eq!(
            csv.finish(),
            rules::trajectory_csv(&stored),
            "{what}: the CSV"
        );
    }
}
