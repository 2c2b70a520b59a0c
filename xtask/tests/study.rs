//! The reduced study (`--quick`) end to end: report, every summary id, valid SVG figures.

use std::process::Command;

#[test]
fn quick_study_writes_a_complete_report() {
    let out = std::env::temp_dir().join(format!("study-quick-{}", std::process::id()));
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--quick", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert!(res.status.success(), "{stderr}");
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for heading in [
        "## 3.1", "## 5.5", "## 5.6", "## G.2", "## grid", "## 6.1", "## 6.2",
    ] {
        assert!(report.contains(heading), "report lacks {heading}");
    }
    assert!(
        !report.contains("**Failed:**"),
        "an experiment failed:\n{report}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        doc["settings"]["quick"], true,
        "summary.json says what made it"
    );
    let summary: Vec<serde_json::Value> = serde_json::from_value(doc["rows"].clone()).unwrap();
    let ids: Vec<&str> = summary.iter().map(|r| r["id"].as_str().unwrap()).collect();
    let mut expected: Vec<String> = Vec::new();
    for car in [
        "3.1/jazz_mt",
        "3.1/civic_1.3",
        "3.2/civic_1.6",
        "G.1/jazz_cvt",
        "G.1/ima_cvt",
    ] {
        for part in ["city", "highway", "combined"] {
            expected.push(format!("{car}/{part}"));
        }
    }
    for m in ["I", "II", "III", "IV", "IV+drag", "IV+drag+aux", "V"] {
        expected.push(format!("5.5/{m}"));
    }
    for i in 0..=8 {
        expected.push(format!("5.7/VI/eta={:.3}", f64::from(i) * 0.125));
    }
    for m in ["VII", "VIII", "IX", "X", "XI"] {
        expected.push(format!("5.6/{m}"));
    }
    for id in [
        "5.2/VII",
        "5.4/I/1000J",
        "5.4/I/500J",
        "5.4/I/100J",
        "6.3/engine_off/nedc",
        "G.2/basic",
        "G.2/battery",
        "G.2/em",
        "G.2/battery_em",
        "G.3/basic/ber0",
        "G.3/basic/ber60",
        "G.3/battery_em/ber0",
        "G.3/battery_em/ber60",
        "grid/1000J",
        "grid/500J",
    ] {
        expected.push(id.to_string());
    }
    for method in [
        "dp",
        "pmp",
        "ecms",
        "a_ecms",
        "torque_split",
        "power_split",
        "honda_ima",
    ] {
        for what in ["fuel", "delta_soc", "engine_starts", "engine_on"] {
            expected.push(format!("strategies/civic_ima_mt/nedc/{method}/{what}"));
        }
        if method != "dp" {
            expected.push(format!("strategies/civic_ima_mt/nedc/{method}/vs_dp_exact"));
        }
    }
    for id in &expected {
        assert!(ids.contains(&id.as_str()), "summary lacks {id}");
    }
    for row in &summary {
        assert!(row["ours"].as_f64().is_some_and(f64::is_finite), "{row}");
        assert!(row["quantity"].is_string() && row["unit"].is_string());
        assert!(row["thesis"].is_null() || row["thesis"].is_number());
    }
    for link in report.split("](figures/").skip(1) {
        let file = link.split(')').next().unwrap();
        assert!(
            out.join("figures").join(file).exists(),
            "REPORT.md links a missing figure {file}"
        );
    }
    for csv in report.split("`csv/").skip(1) {
        let file = csv.split('`').next().unwrap();
        assert!(
            out.join("csv").join(file).exists(),
            "REPORT.md names a missing file csv/{file}"
        );
    }
    let figures: Vec<_> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(figures.len() >= 8, "{figures:?}");
    for f in figures {
        let svg = std::fs::read_to_string(&f).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{}",
            f.display()
        );
        assert_eq!(svg.matches("<svg").count(), svg.matches("</svg>").count());
        assert!(
            svg.contains("<circle") || svg.contains("<polyline") || svg.contains("<path"),
            "{} draws nothing",
            f.display()
        );
    }
    assert!(
        !std::fs::read_dir(out.parent().unwrap()).unwrap().any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with(&format!(".study-quick-{}.", std::process::id()))),
        "temporary directory left behind"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unknown_experiment_is_an_error() {
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--only", "9.9"])
        .output()
        .unwrap();
    assert!(!res.status.success());
    assert!(String::from_utf8_lossy(&res.stderr).contains("unknown experiment"));
}

#[test]
fn a_chapter_letter_runs_every_experiment_of_that_chapter_and_no_other() {
    let out = std::env::temp_dir().join(format!("study-chapter-f-{}", std::process::id()));
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--quick", "--only", "F", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let ids: Vec<&str> = summary["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    assert!(ids.iter().all(|id| id.starts_with("F.")), "{ids:?}");
    for want in [
        "F.ths/nedc/dp",
        "F.fuel/reference",
        "F.fuel/6_ber",
        "F.ecvt/mean_gain_pct",
        "F.accel/prius",
        "F.accel/ima",
    ] {
        assert!(ids.contains(&want), "{want} missing from {ids:?}");
    }
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(report.contains("## F.ths") && report.contains("## F.table3"));
    for fig in [
        "appendix_f_fuel_steps.svg",
        "appendix_f_accel_times.svg",
        "appendix_f_power_prius.svg",
    ] {
        assert!(out.join("figures").join(fig).is_file(), "{fig}");
    }
    // A letter that starts an id but is not a chapter of it picks nothing.
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--only", "F.t"])
        .output()
        .unwrap();
    assert!(!res.status.success());
    let _ = std::fs::remove_dir_all(&out);
}
