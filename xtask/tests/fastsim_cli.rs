//! Issue 26, FASTSim vehicles through the front door: every `--vehicle` takes a FASTSim 3.1
//! YAML file, `import fastsim` writes the equivalent vehicle JSON, and the two give the same
//! result; what cannot be imported fails with the field and the reason.

mod common;

use approx::assert_abs_diff_eq;
use common::{xtask, xtask_at, xtask_json};
use serde_json::Value;
use std::path::PathBuf;

fn data(name: &str) -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    root.join("data/fastsim").join(name).display().to_string()
}

fn simulate(vehicle: &str, cycle: &str) -> Value {
    xtask_json(&[
        "simulate",
        "--vehicle",
        vehicle,
        "--cycle",
        cycle,
        "--json",
        "--set",
        "clutch_slip=off",
    ])
}

#[test]
fn the_imported_fusion_drives_nedc_udds_and_hwfet_sanely() {
    let fusion = data("2012_Ford_Fusion.yaml");
    // The cycles' distances (`cargo xtask cycles`), and the road-load energy a mid-size car
    // needs per km: about 0.4 MJ/km on these cycles.
    for (cycle, km) in [("nedc", 11.028), ("udds", 11.990), ("hwfet", 16.507)] {
        let r = simulate(&fusion, cycle);
        let d = r["distance_km"].as_f64().unwrap();
        assert!((d - km).abs() < 1e-3, "{cycle}: {d} km");
        let wheel_kj_km = r["traction_energy_kj"]["positive"].as_f64().unwrap() / d;
        assert!(
            (300.0..600.0).contains(&wheel_kj_km),
            "{cycle}: {wheel_kj_km} kJ/km"
        );
        let l = r["fuel_l_per_100km"].as_f64().unwrap();
        assert!((3.5..12.0).contains(&l), "{cycle}: {l} l/100km");
        assert_eq!(r["settings"]["vehicle"]["format"], "fastsim");
        assert_eq!(r["vehicle"], "2012 Ford Fusion (FASTSim 3.1)");
    }
}

/// The imported Prius Two's DP optimum on `cycle` (1000 J grid), as JSON.
fn prius_dp(cycle: &str) -> Value {
    let prius = data("2016_TOYOTA_Prius_Two.yaml");
    xtask_json(&[
        "optimize",
        "--vehicle",
        &prius,
        "--cycle",
        cycle,
        "--grid-j",
        "1000",
        "--json",
    ])
}

/// FASTSim's HEV on the `parallel` layout: its DP optimum runs on UDDS and HWFET, ends at its
/// start SOC, and burns less than the same car driven with its battery idle (the hybrid's
/// gain); each step's bound holds (the SOC inside FASTSim's window).
#[test]
fn the_imported_prius_two_has_a_dp_optimum_on_udds_and_hwfet() {
    let prius = data("2016_TOYOTA_Prius_Two.yaml");
    for cycle in ["udds", "hwfet"] {
        let dp = prius_dp(cycle);
        let fuel = dp["fuel_g"].as_f64().unwrap();
        assert_eq!(dp["soc_start"], 0.5, "FASTSim's res.state.soc");
        assert_abs_diff_eq!(dp["soc_end"].as_f64().unwrap(), 0.5, epsilon = 1e-9);
        let (lo, hi) = (
            dp["soc_min_reached"].as_f64().unwrap(),
            dp["soc_max_reached"].as_f64().unwrap(),
        );
        assert!(
            lo >= 0.25 - 1e-9 && hi <= 0.95 + 1e-9,
            "{cycle}: SOC {lo}-{hi}"
        );
        assert_eq!(dp["unmet_steps"], serde_json::json!([]), "{cycle}");
        let idle = xtask_json(&["simulate", "--vehicle", &prius, "--cycle", cycle, "--json"]);
        let without = idle["fuel_g"].as_f64().unwrap();
        assert!(
            fuel > 0.0 && fuel < without,
            "{cycle}: DP {fuel} g, battery idle {without} g"
        );
    }
}

/// Issue 26's requirement: the Prius Two's DP optimum lies below FASTSim's own rule-based fuel
/// on UDDS and HWFET (`studies/fastsim/fastsim_hev.json`, FASTSim's results). FASTSim ends
/// where it started within 3e-5 SOC; the charge-sustaining optimum is charged for that
/// difference at a fuel-to-battery efficiency of 0.1, a bound far below any engine's.
#[test]
fn the_prius_twos_optimum_is_below_fastsims_own_control() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let fixture = std::fs::read_to_string(root.join("studies/fastsim/fastsim_hev.json")).unwrap();
    let fixture: Value = serde_json::from_str(&fixture).unwrap();
    let prius = data("2016_TOYOTA_Prius_Two.yaml");
    let car: Value = serde_json::from_str(&xtask(&["import", "fastsim", &prius]).1).unwrap();
    let (lhv, e_cap) = (
        car["engine"]["lhv_j_g"].as_f64().unwrap(),
        car["battery"]["energy_capacity_j"].as_f64().unwrap(),
    );
    let runs = fixture["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for run in runs {
        let cycle = run["cycle"].as_str().unwrap();
        let theirs_g = run["fuel_energy_j"].as_f64().unwrap() / lhv;
        let d_soc = run["soc_end"].as_f64().unwrap() - run["soc_start"].as_f64().unwrap();
        let dp = prius_dp(cycle);
        let ours_g = dp["fuel_g"].as_f64().unwrap() + (d_soc * e_cap).max(0.0) / (0.1 * lhv);
        assert!(
            ours_g < theirs_g,
            "{cycle}: DP {ours_g} g, FASTSim {theirs_g} g"
        );
    }
}

#[test]
fn import_then_load_the_json_gives_the_same_result_as_the_yaml() {
    let dir = test_support::TempDir::new("fastsim-round-trip");
    let fusion = data("2012_Ford_Fusion.yaml");
    let (ok, stdout, err) = xtask(&["import", "fastsim", &fusion]);
    assert!(ok, "{err}");
    let printed: Value = serde_json::from_str(&stdout).expect("import prints the vehicle JSON");
    let json = dir.0.join("fusion.json").display().to_string();
    let (ok, _, err) = xtask_at(&dir.0, &["import", "fastsim", &fusion, "--out", &json]);
    assert!(ok && err.contains("wrote"), "{err}");
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(printed, written, "stdout and --out hold the same vehicle");
    let (mut a, mut b) = (simulate(&fusion, "udds"), simulate(&json, "udds"));
    for r in [&mut a, &mut b] {
        r["settings"]["vehicle"] = Value::Null;
    }
    assert_eq!(a, b, "the YAML and its import simulate alike");
}

#[test]
fn import_refuses_to_write_over_its_input_and_bad_files_say_why() {
    let dir = test_support::TempDir::new("fastsim-refusals");
    let yaml = dir.0.join("car.yaml");
    std::fs::copy(data("2012_Ford_Fusion.yaml"), &yaml).unwrap();
    let y = yaml.display().to_string();
    let (ok, _, err) = xtask_at(&dir.0, &["import", "fastsim", &y, "--out", &y]);
    assert!(!ok, "--out onto the input must be refused");
    assert_eq!(
        std::fs::read(&yaml).unwrap(),
        std::fs::read(data("2012_Ford_Fusion.yaml")).unwrap(),
        "{err}"
    );
    let bev = dir.0.join("bev.yml");
    std::fs::write(
        &bev,
        "name: tiny BEV\npt_type:\n  BEV:\n    res: {}\n    em: {}\nchassis: {}\nmass_kilograms: 1000.0\n",
    )
    .unwrap();
    let b = bev.display().to_string();
    for args in [
        vec!["import", "fastsim", b.as_str()],
        vec!["simulate", "--vehicle", b.as_str(), "--cycle", "nedc"],
        vec!["validate", b.as_str()],
    ] {
        let (ok, out, err) = xtask_at(&dir.0, &args);
        assert!(!ok && out.is_empty(), "{args:?}");
        assert!(
            err.contains("bev.yml: `pt_type`") && err.contains("BEV") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let (ok, out, err) = xtask(&["validate", &data("2012_Ford_Fusion.yaml")]);
    assert!(ok && err.contains("2012 Ford Fusion"), "{err}");
    // Its no-load fuel (the braking auxiliaries) lies above the curve's fuel at 13 W: a
    // power-only engine states it apart, so nothing is implausible.
    assert!(
        !out.contains("warning") && !err.contains("warning"),
        "{out}{err}"
    );
}
