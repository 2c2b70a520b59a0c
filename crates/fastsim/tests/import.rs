//! FASTSim 3.1 files into vehicle files: FASTSim's values land where they belong, the shipped
//! copies are FASTSim's files, and what cannot be represented is refused with the field.

use serde_json::Value;

fn shipped(name: &str) -> String {
    std::fs::read_to_string(test_support::project_file(&format!("data/fastsim/{name}")))
        .expect("shipped FASTSim file")
}

fn fusion() -> Value {
    fastsim::vehicle_json(&shipped("2012_Ford_Fusion.yaml"), "2012_Ford_Fusion.yaml").unwrap()
}

#[test]
fn the_fusion_keeps_fastsims_values() {
    let v = fusion();
    let b = &v["body"];
    assert_eq!(b["mass_kg"], 1644.2724500334996, "FASTSim's mass_kilograms");
    assert_eq!(b["drag_coefficient"], 0.393);
    assert_eq!(b["frontal_area_m2"], 2.12);
    assert_eq!(b["rolling_resistance"], 0.007);
    assert_eq!(b["wheel_radius_m"], 0.326);
    assert_eq!(b["wheel_inertia_kg_m2"].as_f64().unwrap(), 0.82 * 4.0);
    assert_eq!(b["aux_power_w"], 700.0);
    assert_eq!(b["aux_drive"], "crank");
    assert_eq!(b["air_density_kg_m3"], 1.17285);
    assert_eq!(b["gravity_m_s2"], 9.8);
    let e = &v["engine"];
    assert_eq!(e["type"], "power_efficiency_engine");
    assert_eq!(e["max_power_w"], 130500.0);
    assert_eq!(e["lhv_j_g"], 43200.0);
    assert_eq!(e["efficiencies"][7], 0.36);
    assert_eq!(e["power_fractions"][11], 1.0);
    // Braking fuels the 700 W of auxiliaries: η(700 / 130 500) on the 0.005-0.015 segment.
    let eta = 0.12 + (700.0 / 130500.0 - 0.005) / 0.01 * 0.04;
    let idle = e["idle_fuel_g_s"].as_f64().unwrap();
    assert!(
        (idle * 43200.0 * eta / 700.0 - 1.0).abs() < 1e-12,
        "{idle} g/s"
    );
    assert_eq!(v["transmission"]["gearbox_efficiency"], 0.875);
    assert_eq!(v["transmission"]["gear_ratios"], serde_json::json!([1.0]));
    assert!(v.get("battery").is_none() && v.get("motor").is_none());
    let notes = v["notes"].as_array().unwrap();
    assert!(notes[0].as_str().unwrap().contains("2012_Ford_Fusion.yaml"));
    assert!(notes
        .iter()
        .any(|n| n.as_str().unwrap().contains("no speed")));
    assert_eq!(v["name"], "2012 Ford Fusion (FASTSim 3.1)");
}

#[test]
fn the_shipped_copies_are_fastsims_files() {
    for name in [
        "2012_Ford_Fusion.yaml",
        "2016_TOYOTA_Prius_Two.yaml",
        "LICENSE",
        "NOTICE",
    ] {
        let Some(path) = test_support::shared(&format!("fastsim/{name}")) else {
            return;
        };
        let theirs = std::fs::read(path).unwrap();
        let ours =
            std::fs::read(test_support::project_file(&format!("data/fastsim/{name}"))).unwrap();
        assert!(
            theirs == ours,
            "data/fastsim/{name} differs from ../shared/fastsim/{name}"
        );
    }
}

/// The Fusion's text with `from` replaced by `to` (which must occur once).
fn edited(from: &str, to: &str) -> String {
    let text = shipped("2012_Ford_Fusion.yaml");
    assert_eq!(text.matches(from).count(), 1, "{from}");
    text.replacen(from, to, 1)
}

fn error_of(yaml: &str) -> String {
    fastsim::vehicle_json(yaml, "x.yaml")
        .unwrap_err()
        .to_string()
}

#[test]
fn a_bev_is_refused_with_the_reason() {
    let bev = "name: tiny BEV\npt_type:\n  BEV:\n    res: {}\n    em: {}\n    transmission: {eff_interp: 0.98}\nchassis: {}\nmass_kilograms: 1000.0\npwr_aux_base_watts: 500.0\n";
    let e = error_of(bev);
    assert!(
        e.starts_with("x.yaml: `pt_type`")
            && e.contains("BEV")
            && e.contains("cannot be represented"),
        "{e}"
    );
}

/// Each edit of the Fusion (`from` -> `to`) and the words its error must hold.
fn refused_edits(edits: &[(&str, &str, &[&str])]) {
    for (from, to, wants) in edits {
        let e = error_of(&edited(from, to));
        assert!(wants.iter().all(|w| e.contains(w)), "{from} -> {to}: {e}");
    }
}

#[test]
fn unknown_powertrains_bad_yaml_and_missing_fields_name_the_field() {
    let e = error_of("name: [unclosed\n");
    assert!(
        e.starts_with("x.yaml: is not a FASTSim vehicle (YAML)"),
        "{e}"
    );
    let e = error_of("- a list\n");
    assert!(e.contains("not a mapping"), "{e}");
    let e = error_of(&edited("  drag_coef: 0.393\n", ""));
    assert_eq!(e, "x.yaml: `chassis.drag_coef` is missing (or null)");
    refused_edits(&[
        ("  Conv:\n", "  Steam:\n", &["`pt_type`", "Steam"]),
        (
            "  drag_coef: 0.393\n",
            "  drag_coef: fast\n",
            &["`chassis.drag_coef` must be a number, got fast"],
        ),
        (
            "pwr_out_max_watts: 130500.0",
            "pwr_out_max_watts: .nan",
            &["`pt_type.Conv.fc.pwr_out_max_watts` must be a finite number"],
        ),
        (
            "mass_kilograms: 1644.2724500334996",
            "mass_kilograms: ~",
            &["`mass_kilograms`", "total mass"],
        ),
        (
            "eff_interp: 0.875",
            "eff_interp: {data: {}}",
            &["`pt_type.Conv.transmission.eff_interp` must be one constant"],
        ),
        (
            "        strategy: Linear\n",
            "        strategy: Nearest\n",
            &["eff_interp_from_pwr_out.strategy` must be `Linear`"],
        ),
    ]);
}

#[test]
fn thermal_cabin_and_hvac_models_are_refused() {
    refused_edits(&[
        (
            "      thrml: None\n",
            "      thrml:\n        FuelConverterThermal: {}\n",
            &["`pt_type.Conv.fc.thrml`", "FuelConverterThermal"],
        ),
        (
            "cabin: None\n",
            "cabin:\n  LumpedCabin: {}\n",
            &["`cabin`", "cannot be represented"],
        ),
    ]);
}

#[test]
fn the_written_file_starts_with_its_name_and_each_part_with_its_kind() {
    let text =
        fastsim::vehicle_text(&shipped("2012_Ford_Fusion.yaml"), "2012_Ford_Fusion.yaml").unwrap();
    assert!(
        text.starts_with("{\n  \"name\": \"2012 Ford Fusion (FASTSim 3.1)\",\n  \"notes\": ["),
        "{text}"
    );
    assert!(
        text.contains("\"engine\": {\n    \"type\": \"power_efficiency_engine\",\n    \"source\":")
    );
    let order: Vec<usize> = [
        "\"body\"",
        "\"architecture\"",
        "\"engine\"",
        "\"transmission\"",
        "\"clutch\"",
    ]
    .iter()
    .map(|k| text.find(k).unwrap())
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
    let back: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(back, fusion(), "the same vehicle, only the keys reordered");
}

#[test]
fn the_prius_two_keeps_fastsims_values_on_the_parallel_layout() {
    let v = fastsim::vehicle_json(
        &shipped("2016_TOYOTA_Prius_Two.yaml"),
        "2016_TOYOTA_Prius_Two.yaml",
    )
    .unwrap();
    assert_eq!(v["architecture"]["type"], "parallel");
    assert_eq!(
        v["body"]["aux_drive"], "bus",
        "FASTSim's HEV feeds them from res"
    );
    assert_eq!(v["body"]["aux_power_w"], 1050.0);
    assert_eq!(v["body"]["mass_kg"], 1635.0);
    let b = &v["battery"];
    assert_eq!(b["type"], "constant_efficiency_battery");
    assert_eq!(b["energy_capacity_j"], 2700000.0);
    assert_eq!(b["efficiency"], 0.9848857801796105);
    assert_eq!((&b["soc_min"], &b["soc_max"]), (&0.25.into(), &0.95.into()));
    assert_eq!(b["soc_initial"], 0.5);
    assert_eq!(b["max_discharge_power_w"], 1000000.0);
    assert_eq!(b["max_charge_power_w"], 1000000.0);
    let m = &v["motor"];
    assert_eq!(m["type"], "power_efficiency_motor");
    assert_eq!(m["max_power_w"], 53000.0);
    assert_eq!(m["rated_voltage_v"], b["nominal_voltage_v"]);
    assert_eq!(v["engine"]["max_power_w"], 71000.0);
    assert_eq!(v["transmission"]["gearbox_efficiency"], 0.98);
    let notes: Vec<&str> = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    for says in [
        "Layout: FASTSim's HEV",
        "pt_cntrl",
        "201.6 V assumed",
        "ber_fraction 1",
    ] {
        assert!(notes.iter().any(|n| n.contains(says)), "{says}: {notes:?}");
    }
}

#[test]
fn a_battery_efficiency_that_is_not_constant_is_refused() {
    let text = shipped("2016_TOYOTA_Prius_Two.yaml");
    let from = "      eff_interp:\n        Constant: 0.9848857801796105\n";
    assert_eq!(text.matches(from).count(), 1);
    let e = error_of(&text.replacen(from, "      eff_interp:\n        Interp1D: {}\n", 1));
    assert!(
        e.contains("`pt_type.HEV.res.eff_interp`") && e.contains("must be `Constant`"),
        "{e}"
    );
}
