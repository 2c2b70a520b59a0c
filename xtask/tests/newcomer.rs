//! What a newcomer meets first: the kinds list, each kind's fields (`kinds --schema`), the
//! shipped example with tabulated maps, and the built-in cycles beyond the thesis's.

mod common;
use common::xtask;

#[test]
fn kinds_columns_line_up_for_long_tags() {
    let (ok, out, err) = xtask(&["kinds"]);
    assert!(ok, "{err}");
    let rows: Vec<&str> = out.lines().take_while(|l| !l.is_empty()).collect();
    assert!(rows.len() >= 8, "{out}");
    // The summary starts in the same column on every line, after the longest tag.
    let col = |l: &str, tag: &str| l.find(tag).map(|i| i + tag.len());
    let summary_at: Vec<usize> = rows
        .iter()
        .map(|l| {
            let tag = l.split_whitespace().nth(1).unwrap();
            let after = col(l, tag).unwrap();
            after + l[after..].len() - l[after..].trim_start().len()
        })
        .collect();
    assert!(summary_at.windows(2).all(|w| w[0] == w[1]), "{out}");
    assert!(
        out.contains("--schema"),
        "the listing says how to see the fields"
    );
}

#[test]
fn schema_of_every_component_kind_names_fields_units_and_defaults() {
    let (ok, out, _) = xtask(&["kinds", "--json"]);
    assert!(ok);
    let kinds: Vec<serde_json::Value> = serde_json::from_str(&out).unwrap();
    let mut tables = 0;
    for k in &kinds {
        let (role, tag) = (k["role"].as_str().unwrap(), k["tag"].as_str().unwrap());
        let (ok, text, err) = xtask(&["kinds", "--schema", &format!("{role}/{tag}")]);
        assert!(ok, "{tag}: {err}");
        if text.contains("no field table") {
            assert!(
                matches!(role, "architecture" | "controller"),
                "{tag}: {text}"
            );
            continue;
        }
        let (ok, json, err) = xtask(&["kinds", "--schema", &format!("{role}/{tag}"), "--json"]);
        assert!(ok, "{tag}: {err}");
        let schema: serde_json::Value = serde_json::from_str(&json).expect("a JSON Schema");
        assert_eq!(schema["type"], "object");
        assert_eq!(schema["properties"]["type"]["const"], tag);
        for (name, p) in schema["properties"].as_object().unwrap() {
            assert!(text.contains(name.as_str()), "{tag}: text lacks {name}");
            if name != "type" {
                assert!(p["description"].as_str().is_some_and(|d| !d.is_empty()));
            }
            // A field whose name carries a unit says that unit.
            for (suffix, unit) in [
                ("_rad_s", "rad/s"),
                ("_nm", "N·m"),
                ("_g_s", "g/s"),
                ("_w", "W"),
            ] {
                if name.ends_with(suffix) {
                    assert!(
                        p["description"].as_str().unwrap().contains(unit),
                        "{tag}.{name}"
                    );
                }
            }
        }
        tables += 1;
    }
    assert!(tables >= 8, "{tables}");
    let (_, text, _) = xtask(&["kinds", "--schema", "tabulated_engine"]);
    for must in [
        "kg/l",
        "positive number",
        "one row per speed",
        "idle_fuel_g_s is needed",
    ] {
        assert!(
            text.contains(must),
            "tabulated_engine schema lacks {must:?}:\n{text}"
        );
    }
    for table in ["vehicle", "body"] {
        let (ok, text, err) = xtask(&["kinds", "--schema", table]);
        assert!(ok && text.contains("required"), "{table}: {err}");
    }
    let (ok, _, err) = xtask(&["kinds", "--schema", "warp_drive"]);
    assert!(!ok && err.contains("no kind `warp_drive`") && err.contains("tabulated_engine"));
}

#[test]
fn example_with_tabulated_maps_validates_and_optimizes() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../vehicles/civic_ima_insight_maps.json"
    );
    let text = std::fs::read_to_string(file).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["engine"]["type"], "tabulated_engine");
    assert_eq!(v["motor"]["type"], "tabulated_motor");
    let (ok, out, err) = xtask(&["validate", file]);
    assert!(ok && out.trim() == "ok", "{err}");
    let (ok, out, err) = xtask(&[
        "optimize",
        "--vehicle",
        "civic_ima_insight_maps",
        "--cycle",
        "nedc",
        "--grid-j",
        "1000",
        "--json",
    ]);
    assert!(ok, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    // What the command prints is the library's optimum of the same file, bit for bit, and
    // its l/100 km the grams over the engine's fuel density and the distance it reports.
    let car =
        drivetrain::Powertrain::assemble(drivetrain::VehicleFile::resolve(file).unwrap()).unwrap();
    let spec = problem::Spec {
        toggles: drivetrain::Toggles::model("V").unwrap(),
        grid_j: 1000.0,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    };
    let lib = problem::optimize(&car, &cycles::by_name("nedc").unwrap(), &spec).unwrap();
    assert_eq!(r["fuel_g"].as_f64(), Some(lib.result.fuel_g));
    let l = r["fuel_l_per_100km"].as_f64().unwrap();
    assert_eq!(l, lib.result.fuel_l_per_100km);
    let by_hand = lib.result.fuel_g
        / (car.engine().fuel_density_kg_l * 1000.0)
        / (r["distance_km"].as_f64().unwrap() / 100.0);
    approx::assert_relative_eq!(l, by_hand, max_relative = 1e-12);
    assert_eq!(r["soc_end"], r["soc_start"], "charge-sustaining");
}

#[test]
fn us06_and_wltc_are_built_in() {
    let (ok, out, err) = xtask(&["cycles"]);
    assert!(ok, "{err}");
    assert!(out.contains("us06") && out.contains("wltc_3b"), "{out}");
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-newcomer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The example vehicle with a density no fuel has and a transposed fuel map: still valid, but
/// `validate` and every command that loads it warn, naming the field and the mistake.
/// ADVISOR's 749 g/l itself is a range error naming the unit.
#[test]
fn plausibility_warnings_on_validate_and_on_every_load() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../vehicles/civic_ima_insight_maps.json"
    );
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    v["engine"]["fuel_density_kg_l"] = serde_json::json!(1.5);
    let z: Vec<Vec<f64>> = serde_json::from_value(v["engine"]["fuel_map_g_s"].clone()).unwrap();
    let t: Vec<Vec<f64>> = (0..z.len())
        .map(|i| z.iter().map(|r| r[i]).collect())
        .collect();
    v["engine"]["fuel_map_g_s"] = serde_json::json!(t);
    let bad = tmp("g_per_l.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let bad = bad.to_str().unwrap();
    let (ok, out, err) = xtask(&["validate", bad]);
    assert!(ok && out.trim() == "ok", "warnings are not errors: {err}");
    for must in [
        "warning: ",
        "engine.fuel_density_kg_l: 1.5 kg/l",
        "engine.fuel_map_g_s: looks transposed",
    ] {
        assert!(err.contains(must), "validate: {must:?} in {err}");
    }
    let (ok, _, err) = xtask(&["engine", "--vehicle", bad]);
    assert!(ok && err.contains("engine.fuel_density_kg_l"), "{err}");
    let (_, _, err) = xtask(&["simulate", "--vehicle", bad, "--cycle", "nedc", "--json"]);
    assert!(err.contains("engine.fuel_density_kg_l"), "{err}");
    // A component file on its own warns too; a preset warns nothing.
    let engine = tmp("engine.json");
    std::fs::write(&engine, v["engine"].to_string()).unwrap();
    let (ok, _, err) = xtask(&["validate", engine.to_str().unwrap()]);
    assert!(ok && err.contains("fuel_density_kg_l: 1.5"), "{err}");
    let mut g_per_l = v["engine"].clone();
    g_per_l["fuel_density_kg_l"] = serde_json::json!(749.0);
    std::fs::write(&engine, g_per_l.to_string()).unwrap();
    let (ok, _, err) = xtask(&["validate", engine.to_str().unwrap()]);
    assert!(
        !ok && err.contains("fuel_density_kg_l") && err.contains("kg/l"),
        "{err}"
    );
    let (ok, _, err) = xtask(&["validate", file]);
    assert!(ok && !err.contains("warning"), "{err}");
    // A battery weaker than its motor is a car (issue 29): one warning, with both powers.
    let mut weak = v.clone();
    weak["engine"] =
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(file).unwrap()).unwrap()
            ["engine"]
            .clone();
    weak["battery"]["max_discharge_power_w"] = serde_json::json!(4000.0);
    let weak_file = tmp("weak_battery.json");
    std::fs::write(&weak_file, weak.to_string()).unwrap();
    let (ok, _, err) = xtask(&["validate", weak_file.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(err.matches("warning").count(), 1, "{err}");
    assert!(
        err.contains("battery: delivers at most 4.0 kW") && err.contains("motor's"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(engine.parent().unwrap());
}

/// `optimize --gear optimal --engine-off --set auxiliaries=off` says so in text and in JSON.
#[test]
fn results_say_what_produced_them() {
    let args = [
        "optimize",
        "--grid-j",
        "1000",
        "--gear",
        "optimal",
        "--engine-off",
        "--set",
        "auxiliaries=off",
    ];
    let (ok, text, err) = xtask(&args);
    assert!(ok, "{err}");
    assert!(
        text.contains("model V + optimal gears + auxiliaries off + engine off in M and BER"),
        "{text}"
    );
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let (ok, out, err) = xtask(&json_args);
    assert!(ok, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    let s = &r["settings"];
    assert_eq!(s["model"], "V");
    assert_eq!(s["gear"], "optimal");
    assert_eq!(s["grid_j"], 1000.0);
    assert_eq!(s["toggles"]["auxiliaries"], false);
    assert_eq!(s["toggles_changed_from_model"]["engine_off_unloaded"], true);
    assert_eq!(s["vehicle"]["preset"], "civic_ima_mt");
    assert_eq!(s["vehicle"]["sha256"].as_str().map(str::len), Some(64));
    assert_eq!(s["cycle"]["built_in"], "nedc");
    assert_eq!(s["grid"]["n_x"], r["grid"]["n_x"]);
    assert_eq!(s["program"]["version"], env!("CARGO_PKG_VERSION"));
    assert!(
        r["fuel_l_per_100km"].is_number(),
        "the result itself is unchanged"
    );

    // A hybrid without a controller says its battery is idle; JSON says no controller.
    let (ok, text, err) = xtask(&["simulate", "--vehicle", "civic_ima_mt", "--cycle", "nedc"]);
    assert!(ok && text.contains("battery idle"), "{text}{err}");
    let (ok, out, _) = xtask(&[
        "simulate",
        "--vehicle",
        "civic_ima_mt",
        "--cycle",
        "nedc",
        "--json",
    ]);
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && r["settings"]["controller"].is_null());
    assert!(r["settings"]["mode"]
        .as_str()
        .unwrap()
        .contains("battery idle"));
    let (ok, out, _) = xtask(&[
        "simulate",
        "--vehicle",
        "civic_ima_mt",
        "--cycle",
        "nedc",
        "--controller",
        "power-split",
        "--json",
    ]);
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && r["settings"]["controller"]["built_in"] == "power-split");
    let (ok, out, _) = xtask(&["engine", "--vehicle", "civic_ima_mt", "--json"]);
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && r["settings"]["vehicle"]["preset"] == "civic_ima_mt");
}

#[test]
fn help_explains_models_and_simulate_once() {
    let (ok, out, _) = xtask(&["optimize", "--help"]);
    assert!(ok);
    for must in ["VII conventional", "IX V without charging", "XI = V"] {
        assert!(out.contains(must), "optimize --help lacks {must:?}");
    }
    let (_, out, _) = xtask(&["simulate", "--help"]);
    assert_eq!(out.matches("Drive a cycle forward").count(), 1, "{out}");
}
