//! A battery weaker than its motor is a valid car (issue 29): it assembles, and every step
//! holds the machine to what the battery gives or takes, so a weaker battery never lowers
//! the optimum and never exceeds its own limit.

use drivetrain::{Powertrain, VehicleFile};
use integration::{car, cycle, spec};

/// The Civic IMA with its battery's discharge limit cut to `max_w` (its 10 kW motor kept).
fn limited(max_w: f64) -> Powertrain {
    let text =
        std::fs::read_to_string(test_support::project_file("vehicles/civic_ima_mt.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["battery"]["max_discharge_power_w"] = serde_json::json!(max_w);
    let file = VehicleFile::from_json("weak.json", &v.to_string()).unwrap();
    Powertrain::assemble(file).expect("a battery weaker than its motor assembles")
}

#[test]
fn the_battery_binds_the_motor_and_the_optimum_only_rises() {
    let full = car("civic_ima_mt");
    assert_eq!(full.battery_limits_motor_w(), None);
    let s = spec("V", 100.0);
    let mut last = problem::optimize(&full, &cycle("ftp75"), &s).unwrap();
    let mut rose = false;
    for max_w in [6000.0, 3000.0, 1500.0] {
        let weak = limited(max_w);
        let (motor_w, battery_w, _) = weak.battery_limits_motor_w().expect("the battery binds");
        approx::assert_relative_eq!(motor_w, 10_000.0);
        approx::assert_relative_eq!(battery_w, max_w);
        let run = problem::optimize(&weak, &cycle("ftp75"), &s).unwrap();
        for p in &run.points {
            assert!(
                p.battery_terminal_w >= -max_w * (1.0 + 1e-9),
                "t = {} s: {} W out of a {max_w} W battery",
                p.k,
                -p.battery_terminal_w
            );
        }
        // The same grid with fewer feasible controls: the optimum cannot fall.
        assert!(run.result.fuel_g >= last.result.fuel_g - 1e-9, "{max_w} W");
        rose |= run.result.fuel_g > last.result.fuel_g * 1.001;
        last = run;
    }
    assert!(rose, "a 1.5 kW battery should cost fuel on FTP-75");
}

#[test]
fn rule_based_control_drives_a_weak_battery_within_its_limit() {
    let weak = limited(3000.0);
    let t = drivetrain::Toggles::model("V").unwrap();
    let mut c = rules::PowerSplit::default();
    let run = rules::simulate(&weak, &cycle("nedc"), &mut c, &t, &Default::default())
        .expect("drives NEDC");
    assert!(run
        .points
        .iter()
        .all(|p| p.battery_terminal_w >= -3000.0 * (1.0 + 1e-9)));
    assert!(run.fuel_g.is_finite() && run.fuel_g > 0.0);
}
