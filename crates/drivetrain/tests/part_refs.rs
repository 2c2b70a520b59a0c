//! Part references in vehicle files: library parts and part files, physical scaling, `set`,
//! and a clear error for every way a reference can be wrong.

mod common;

use approx::assert_relative_eq;
use components::{Battery, Engine, Motor, TabulatedMotor};
use drivetrain::{LoadError, Powertrain, VehicleFile, LIBRARY};
use serde_json::{json, Value};
use test_support::TempDir;

/// A library part's JSON.
fn library(name: &str) -> Value {
    let (_, text) = LIBRARY
        .iter()
        .find(|(n, _)| *n == name)
        .expect("in the library");
    serde_json::from_str(text).expect("JSON")
}

/// The Insight motor's peak mechanical power, from its own table.
fn insight_motor_peak_w() -> f64 {
    let mut m = library("advisor/MC_INSIGHT_draft");
    m.as_object_mut().map(|o| o.remove("type"));
    serde_json::from_value::<TabulatedMotor>(m)
        .expect("motor")
        .peak_power_w()
}

/// The test vehicle: the Civic IMA with the Insight's maps, every component a scaled part.
fn vehicle(motor_part: &str) -> Value {
    let mut v = common::json("civic_ima_insight_maps");
    v["engine"] = json!({"part": "advisor/FC_INSIGHT", "scale": {"displacement_l": 1.339}});
    v["motor"] =
        json!({"part": motor_part, "scale": {"rated_power_w": 2.0 * insight_motor_peak_w()}});
    v["battery"] = json!({"part": "advisor/ESS_NIMH6", "scale": {"modules": 20},
        "set": {"soc_min": 0.35, "energy_capacity_j": 3.1e6}});
    v
}

fn load(v: &Value) -> VehicleFile {
    VehicleFile::from_json("parts.json", &v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

fn part<T: serde::de::DeserializeOwned>(name: &str) -> T {
    serde_json::from_value(library(name)).expect("library part")
}

#[test]
fn a_machine_scaled_to_twice_its_power_has_twice_the_torque_at_the_same_efficiency() {
    let v = load(&vehicle("advisor/MC_INSIGHT_draft"));
    let scaled = v.motor.as_ref().expect("motor").map().expect("map");
    let base = part::<Box<dyn Motor>>("advisor/MC_INSIGHT_draft")
        .map()
        .expect("map");
    for w in [0.0, 100.0, 250.0, 400.0, 600.0, 850.0] {
        let (lo, hi) = base.torque_range_nm(w).expect("in range");
        let (lo2, hi2) = scaled.torque_range_nm(w).expect("in range");
        assert_relative_eq!(hi2, 2.0 * hi, max_relative = 1e-12);
        assert_relative_eq!(lo2, 2.0 * lo, max_relative = 1e-12);
        if w == 0.0 {
            continue;
        }
        for f in [-0.9, -0.4, 0.2, 0.5, 0.95] {
            let t = if f < 0.0 { -f * lo } else { f * hi };
            let e = base.efficiency(w, t).expect("feasible");
            let e2 = scaled.efficiency(w, 2.0 * t).expect("feasible");
            assert_relative_eq!(e2, e, max_relative = 1e-9);
        }
    }
    let used = &v.parts[1];
    assert_eq!(used.slot, "motor");
    assert_relative_eq!(used.factor.expect("scaled").0, 2.0, max_relative = 1e-12);
}

#[test]
fn an_engine_scaled_in_displacement_burns_s_times_the_fuel_at_s_times_the_torque() {
    let v = load(&vehicle("advisor/MC_INSIGHT_draft"));
    let scaled = v.engine.map().expect("map");
    let base = part::<Box<dyn Engine>>("advisor/FC_INSIGHT")
        .map()
        .expect("map");
    let s = 1.339;
    for w in [90.0, 200.0, 333.0, 500.0, 620.0] {
        for t in [10.0, 30.0, 55.0, 75.0] {
            let f = base.fuel_rate_g_s(w, t).expect("inside the map");
            let f2 = scaled.fuel_rate_g_s(w, s * t).expect("inside the map");
            assert_relative_eq!(f2, s * f, max_relative = 1e-12);
        }
        assert_relative_eq!(
            scaled.max_torque_nm(w).expect("speed"),
            s * base.max_torque_nm(w).expect("speed"),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            scaled.drag_torque_nm(w, false),
            s * base.drag_torque_nm(w, false),
            max_relative = 1e-12
        );
    }
    assert_relative_eq!(
        scaled.idle_fuel_g_s,
        s * base.idle_fuel_g_s,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        scaled.max_power_w(),
        s * base.max_power_w(),
        max_relative = 1e-12
    );
}

#[test]
fn a_battery_of_n_modules_has_n_times_the_voltage_and_resistance() {
    let v = load(&vehicle("advisor/MC_INSIGHT_draft"));
    let pack = v.battery.as_ref().expect("battery").model().expect("model");
    let module = part::<Box<dyn Battery>>("advisor/ESS_NIMH6")
        .model()
        .expect("model");
    for soc in [0.3, 0.45, 0.5, 0.62, 0.8] {
        assert_relative_eq!(
            pack.voc_v.eval(soc),
            20.0 * module.voc_v.eval(soc),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            pack.r_discharge_ohm.eval(soc),
            20.0 * module.r_discharge_ohm.eval(soc),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            pack.r_charge_ohm.eval(soc),
            20.0 * module.r_charge_ohm.eval(soc),
            max_relative = 1e-12
        );
    }
    assert_relative_eq!(
        pack.max_discharge_power_w,
        20.0 * module.max_discharge_power_w,
        max_relative = 1e-12
    );
    assert_relative_eq!(pack.nominal_voltage_v, 144.0, max_relative = 1e-12);
    // `set` applies after scaling, to the pack.
    assert_eq!((pack.soc_min, pack.energy_capacity_j), (0.35, 3.1e6));
    assert_eq!(v.parts[2].set, ["energy_capacity_j", "soc_min"]);
}

#[test]
fn the_scaled_vehicle_assembles() {
    let car = Powertrain::assemble(load(&vehicle("advisor/MC_INSIGHT_draft"))).expect("assembles");
    assert!(car.is_hybrid());
}

/// A test's own directory with a `parts/` folder in it.
fn parts_dir(name: &str) -> TempDir {
    let d = TempDir::new(&format!("parts-{name}"));
    std::fs::create_dir_all(d.0.join("parts")).expect("parts dir");
    d
}

#[test]
fn a_part_file_resolves_against_the_vehicle_files_directory() {
    let dir = parts_dir("relative");
    let motor = LIBRARY
        .iter()
        .find(|(n, _)| *n == "advisor/MC_INSIGHT_draft")
        .expect("part")
        .1;
    std::fs::write(dir.0.join("parts/motor.json"), motor).expect("write part");
    let path = dir.0.join("vehicle.json");
    std::fs::write(&path, vehicle("parts/motor.json").to_string()).expect("write vehicle");
    // Read from wherever the test runs: the part is found beside the vehicle, not in the
    // current directory.
    let from_file = VehicleFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let from_library = load(&vehicle("advisor/MC_INSIGHT_draft"));
    assert_eq!(
        from_file.motor.as_ref().expect("motor").map().expect("map"),
        from_library
            .motor
            .as_ref()
            .expect("motor")
            .map()
            .expect("map")
    );
    assert!(
        from_file.parts[1].part.ends_with("motor.json"),
        "{}",
        from_file.parts[1].part
    );
    // A missing file names the path it looked for.
    std::fs::write(&path, vehicle("parts/none.json").to_string()).expect("write vehicle");
    let err = VehicleFile::load(&path).unwrap_err().to_string();
    assert!(
        err.contains("no such file") && err.contains("parts/none.json"),
        "{err}"
    );
    // Without a file there is nothing to resolve a path against: an error, not the cwd.
    let err =
        VehicleFile::from_json("text.json", &vehicle("parts/motor.json").to_string()).unwrap_err();
    assert!(
        err.to_string().contains("needs the vehicle's file"),
        "{err}"
    );
}

/// The error of a vehicle whose `slot` reference is `r`.
fn part_error(slot: &str, r: Value) -> (String, String, String) {
    let mut v = vehicle("advisor/MC_INSIGHT_draft");
    v[slot] = r;
    match VehicleFile::from_json("bad.json", &v.to_string()) {
        Err(LoadError::Part {
            file,
            slot,
            part,
            message,
        }) => {
            assert_eq!(file, "bad.json");
            (slot, part, message)
        }
        other => panic!("expected a part error, got {other:?}"),
    }
}

#[test]
fn every_wrong_reference_is_an_error_naming_slot_part_and_field() {
    let (slot, part, m) = part_error("engine", json!({"part": "advisor/FC_WARP"}));
    assert_eq!(
        (slot.as_str(), part.as_str()),
        ("engine", "advisor/FC_WARP")
    );
    assert!(
        m.contains("no library part") && m.contains("advisor/FC_PRIUS_JPN"),
        "{m}"
    );
    let (_, part, m) = part_error(
        "motor",
        json!({"part": "advisor/MC_PRIUS_JPN", "set": {"max_torque": [1]}}),
    );
    assert_eq!(part, "advisor/MC_PRIUS_JPN (library)");
    assert!(m.contains("after set") && m.contains("max_torque"), "{m}");
    let (_, _, m) = part_error(
        "motor",
        json!({"part": "advisor/MC_PRIUS_JPN", "set": {"inertia_kg_m2": -1}}),
    );
    assert!(m.contains("inertia_kg_m2"), "{m}");
    let (_, _, m) = part_error(
        "motor",
        json!({"part": "advisor/MC_PRIUS_JPN", "set": {"type": "loss_model_motor"}}),
    );
    assert!(m.contains("set.type"), "{m}");
    let (_, _, m) = part_error("motor", json!({"part": "advisor/MC_PRIUS_JPN", "sets": {}}));
    assert!(m.contains("sets: unknown key"), "{m}");
    // A part in the wrong slot fails as that slot's role would.
    let (slot, _, m) = part_error("battery", json!({"part": "advisor/FC_PRIUS_JPN"}));
    assert_eq!(slot, "battery");
    assert!(m.contains("tabulated_engine"), "{m}");
}

#[test]
fn bad_scales_are_errors_naming_the_limit() {
    let motor = |scale: Value| {
        part_error(
            "motor",
            json!({"part": "advisor/MC_PRIUS_JPN", "scale": scale}),
        )
        .2
    };
    for (scale, says) in [
        (json!({"rated_power_w": 0}), "finite number > 0"),
        (json!({"rated_power_w": -5}), "finite number > 0"),
        (json!({"rated_power_w": "50 kW"}), "finite number > 0"),
        (json!({"rated_power_w": 1e9}), "outside [0.1, 10]"),
        (json!({"rated_power_w": 1000}), "outside [0.1, 10]"),
        (json!({"torque": 2}), "unknown scale"),
        (json!({}), "exactly one"),
        (json!({"rated_power_w": 5e4, "modules": 2}), "exactly one"),
        (
            json!({"displacement_l": 2}),
            "cannot be scaled by displacement_l",
        ),
        (json!(3), "must be an object"),
    ] {
        let m = motor(scale.clone());
        assert!(m.contains(says), "{scale}: {m}");
        assert!(m.starts_with("scale"), "{scale}: {m}");
    }
    let battery = |n: Value| {
        part_error(
            "battery",
            json!({"part": "advisor/ESS_NIMH6", "scale": {"modules": n}}),
        )
        .2
    };
    assert!(battery(json!(2.5)).contains("whole number"));
    assert!(battery(json!(0)).contains("finite number > 0"));
    assert!(battery(json!(100_000)).contains("[1, 1000]"));
    // 1000 modules of 8 V exceed what the battery accepts: the kind's own range, after scaling.
    assert!(
        battery(json!(1000)).contains("after scaling"),
        "{}",
        battery(json!(1000))
    );
}

#[test]
fn a_part_file_may_not_reference_another() {
    let dir = parts_dir("nested");
    std::fs::write(
        dir.0.join("parts/a.json"),
        r#"{"type": "tabulated_motor", "part": "b.json"}"#,
    )
    .expect("write");
    std::fs::write(dir.0.join("parts/b.json"), r#"{"part": "a.json"}"#).expect("write");
    for name in ["parts/a.json", "parts/b.json"] {
        let path = dir.0.join("vehicle.json");
        std::fs::write(&path, vehicle(name).to_string()).expect("write vehicle");
        let err = VehicleFile::load(&path).unwrap_err().to_string();
        assert!(
            err.contains("may not itself reference a part") || err.contains("one component"),
            "{err}"
        );
    }
}

#[test]
fn a_stretched_scale_is_a_warning() {
    let mut v = vehicle("advisor/MC_INSIGHT_draft");
    v["motor"]["scale"] = json!({"rated_power_w": 3.5 * insight_motor_peak_w()});
    let f = load(&v);
    assert_eq!(f.parts[1].warnings.len(), 1);
    assert!(f.parts[1].warnings[0].contains("outside [0.33, 3]"));
    assert!(load(&vehicle("advisor/MC_INSIGHT_draft"))
        .parts
        .iter()
        .all(|p| p.warnings.is_empty()));
}

#[test]
fn every_library_part_loads_in_its_slot() {
    for (name, text) in LIBRARY {
        let role = match serde_json::from_str::<Value>(text).expect("JSON")["type"].as_str() {
            Some("tabulated_engine") => "engine",
            Some("tabulated_motor") => "motor",
            Some("tabulated_cvt") => "transmission",
            _ => "battery",
        };
        let mut v = vehicle("advisor/MC_INSIGHT_draft");
        v[role] = json!({"part": name});
        if role == "motor" {
            v[role]["set"] = json!({"rated_voltage_v": 144.0});
        }
        let f = load(&v);
        assert!(
            f.parts
                .iter()
                .any(|p| p.part == format!("{name} (library)")),
            "{name}"
        );
    }
}

#[test]
fn a_body_part_file_is_read_as_the_body_with_set_over_it_and_no_scale() {
    let dir = parts_dir("body");
    let inline = vehicle("advisor/MC_INSIGHT_draft");
    std::fs::write(dir.0.join("parts/body.json"), inline["body"].to_string()).expect("write");
    let path = dir.0.join("vehicle.json");
    let mut v = inline.clone();
    v["body"] = json!({"part": "parts/body.json", "set": {"mass_kg": 1300.0}});
    std::fs::write(&path, v.to_string()).expect("write vehicle");
    let from_file = VehicleFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut want = load(&inline).body;
    assert_ne!(from_file.body, want);
    want.mass_kg = 1300.0;
    assert_eq!(from_file.body, want);
    assert_eq!(from_file.parts[0].slot, "body");
    assert_eq!(from_file.parts[0].set, vec!["mass_kg".to_string()]);
    // A body has no physical scale, and its file's fields are checked like an inline body's.
    let mut bad = |r: Value, wants: &[&str]| {
        v["body"] = r;
        std::fs::write(&path, v.to_string()).expect("write vehicle");
        let e = VehicleFile::load(&path).unwrap_err().to_string();
        for w in wants {
            assert!(e.contains(w), "{w:?} not in {e}");
        }
    };
    bad(
        json!({"part": "parts/body.json", "scale": {"modules": 2}}),
        &["body", "not scaled"],
    );
    bad(
        json!({"part": "parts/body.json", "set": {"mass_kg": -1.0}}),
        &["body", "mass_kg"],
    );
    bad(
        json!({"part": "parts/body.json", "set": {"wings": 2}}),
        &["body", "wings"],
    );
}
