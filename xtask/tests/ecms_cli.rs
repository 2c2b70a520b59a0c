//! `derive --kind ecms|a-ecms` and `optimize --method pmp` as a user meets them.

mod common;
use common::xtask;

/// This test's own temporary directory (removed at the test's end).
fn dir(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-ecms-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn derived_ecms_files_drive_the_car() {
    for (kind, tag) in [("ecms", "ecms"), ("a-ecms", "a_ecms")] {
        let file = dir("derive").join(format!("{tag}.json"));
        let (ok, out, err) = xtask(&[
            "derive",
            "--kind",
            kind,
            "--grid-j",
            "1000",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        assert!(out.contains("DP costate"), "{out}");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        assert_eq!(json["type"], tag);
        let s = json["equivalence_g_per_j"].as_f64().unwrap();
        // A price of stored energy: some 10⁻⁵ to 10⁻⁴ g of fuel per joule.
        assert!((1e-5..1e-3).contains(&s), "{s}");
        let (ok, out, err) = xtask(&[
            "simulate",
            "--vehicle",
            "civic_ima_mt",
            "--cycle",
            "nedc",
            "--controller",
            file.to_str().unwrap(),
            "--json",
        ]);
        assert!(ok, "{err}");
        let r: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(r["controller"], tag);
        assert_eq!(r["settings"]["controller"]["file"], file.to_str().unwrap());
    }
    let _ = std::fs::remove_dir_all(dir("derive"));
}

#[test]
fn pmp_reports_its_costate_and_settings() {
    let (ok, out, err) = xtask(&["optimize", "--method", "pmp", "--cycle", "nedc", "--json"]);
    assert!(ok, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "fuel_g",
        "fuel_l_per_100km",
        "fuel_corrected_g",
        "soc_end",
        "delta_soc",
        "costate_g_per_j",
        "iterations",
        "converged",
    ] {
        assert!(r.get(key).is_some(), "missing {key}");
    }
    assert_eq!(r["method"], "pmp");
    assert_eq!(r["converged"], true);
    let tol = r["settings"]["soc_tol"].as_f64().unwrap();
    assert!(r["delta_soc"].as_f64().unwrap().abs() <= tol);
    assert_eq!(r["settings"]["method"], "pmp");
    assert!(r["settings"]["s_max_g_per_j"].is_number());
    assert!(r["iterations"].as_u64().unwrap() >= 1);
    let traj = dir("pmp").join("pmp.csv");
    let (ok, _, err) = xtask(&[
        "optimize",
        "--method",
        "pmp",
        "--trajectory",
        traj.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(&traj).unwrap().lines().count(),
        1181
    );
    let _ = std::fs::remove_dir_all(dir("pmp"));
}

#[test]
fn options_of_the_other_method_are_errors() {
    for (args, says) in [
        (
            &["optimize", "--method", "pmp", "--grid-j", "50"][..],
            "--grid-j",
        ),
        (
            &[
                "optimize",
                "--method",
                "pmp",
                "--export-cost-matrix",
                "x.json",
            ][..],
            "--export-cost-matrix",
        ),
        (
            &["optimize", "--method", "pmp", "--gear", "optimal"][..],
            "--gear",
        ),
        (
            &[
                "optimize", "--method", "pmp", "--model", "VI", "--eta-s", "0.8",
            ][..],
            "--model VI",
        ),
        (
            &["optimize", "--method", "pmp", "--engine-state"][..],
            "--engine-state",
        ),
        (&["optimize", "--soc-tol", "0.01"][..], "--method pmp"),
        (&["optimize", "--method", "shooting"][..], "--method"),
        (
            &["optimize", "--method", "pmp", "--soc-tol", "0.5"][..],
            "--soc-tol",
        ),
        (
            &["optimize", "--method", "pmp", "--s-max-g-per-j", "NaN"][..],
            "--s-max-g-per-j",
        ),
        (&["derive", "--kind", "ecmss"][..], "a-ecms"),
    ] {
        let (ok, _, err) = xtask(args);
        assert!(!ok, "{args:?} should fail");
        assert!(
            err.contains(says) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}
