//! A cycle's prescribed gears apply to a gearbox with as many gears; any other gearbox gets
//! the default schedule capped at its top gear, so a single fixed ratio drives the cycles.

use integration::{car, cycle, spec};

fn with_gears(ratios: &[f64]) -> drivetrain::Powertrain {
    let (_, text) = drivetrain::PRESETS
        .iter()
        .find(|(n, _)| *n == "civic_ima_mt")
        .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["transmission"]["gear_ratios"] = serde_json::json!(ratios);
    let file = drivetrain::parse_json::<drivetrain::VehicleFile>("test.json", &v.to_string());
    drivetrain::Powertrain::assemble(file.unwrap()).unwrap()
}

#[test]
fn a_single_fixed_ratio_drives_nedc_in_its_one_gear() {
    let one = with_gears(&[1.241]);
    let nedc = one.prepare_cycle(&cycle("nedc")).unwrap();
    assert!(nedc.gear.as_ref().unwrap().iter().all(|g| *g <= 1));
    let run = problem::optimize(&one, &cycle("nedc"), &spec("V", 1000.0)).unwrap();
    assert!(run.points.iter().all(|p| p.gear <= 1));
    assert!(run.result.fuel_l_per_100km.is_finite());
}

#[test]
fn the_cycles_own_gears_apply_to_a_five_speed_and_a_schedule_to_a_four_speed() {
    let five = car("civic_ima_mt");
    let nedc = cycle("nedc");
    assert_eq!(five.prepare_cycle(&nedc).unwrap().gear, nedc.gear);
    let four = with_gears(&[3.461, 1.896, 1.241, 0.911]);
    let c = four.prepare_cycle(&nedc).unwrap();
    let gears = c.gear.unwrap();
    assert_eq!(gears.iter().copied().max(), Some(4));
    assert_ne!(Some(gears), nedc.gear);
}
