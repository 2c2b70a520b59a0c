//! Honda's production strategy (thesis App. C): its rules hold step by step on the cycles.

mod common;

use common::{civic, cycle, model_v};
use drivetrain::Mode;

fn run(name: &str, c: &rules::HondaIma) -> rules::RuleRun {
    let opts = rules::SimOptions {
        best_effort: name == "us06",
        ..Default::default()
    };
    let mut c = c.clone();
    rules::simulate(&civic(), &cycle(name), &mut c, &model_v(), &opts).expect("runs")
}

#[test]
fn the_measured_rules_hold_at_every_step() {
    let h = rules::HondaIma::default();
    for name in ["nedc", "ftp75"] {
        let r = run(name, &h);
        let mut assisted = 0;
        for (p, n) in r.points.iter().zip(&r.notes) {
            let speed = r.speed_m_s[p.k];
            let m = p.machines.as_slice()[0];
            // No motor-only driving, ever (thesis §3.1).
            assert_ne!(n.intended, Mode::M, "{name} t = {}", p.k);
            if n.fallback.is_some() {
                continue;
            }
            if p.mode == Mode::MA {
                assisted += 1;
                // The assist is the 10 N·m of App. C.3, in gear 2 or higher, above 2.5 m/s.
                assert!(p.gear >= 2 && speed >= 2.5, "{name} t = {}", p.k);
                approx::assert_relative_eq!(m.torque_nm, 10.0, max_relative = 1e-6);
            }
            if p.mode == Mode::BER {
                assert!(
                    p.gear >= 2 && speed >= 2.5,
                    "{name} t = {}: regeneration",
                    p.k
                );
            }
        }
        assert!(assisted > 0, "{name}: never assisted");
        // The SOC stays in the window and near its start (within the assist band and the
        // recovery the braking adds).
        assert!(r.soc_min_reached >= 0.3 - 1e-9 && r.soc_max_reached <= 0.8 + 1e-9);
        assert!(r.delta_soc.abs() < 0.06, "{name}: ΔSOC {}", r.delta_soc);
        assert_eq!(r.mode_seconds.get("M"), None, "{name}");
        assert!(
            r.mode_seconds.get("IS").copied().unwrap_or(0) > 200,
            "{name}: idle stop"
        );
    }
}

#[test]
fn a_low_battery_is_recharged_by_the_engine() {
    // From the window's lower end the engine charges (App. C.1) instead of the motor assisting.
    let opts = rules::SimOptions {
        soc0: Some(0.3),
        ..Default::default()
    };
    let mut h = rules::HondaIma::default();
    let r = rules::simulate(&civic(), &cycle("nedc"), &mut h, &model_v(), &opts).unwrap();
    assert!(r.soc_end > 0.33, "SOC end {}", r.soc_end);
    assert!(r.intended_mode_seconds.get("CH").copied().unwrap_or(0) > 30);
}

#[test]
fn nonsense_thresholds_are_refused() {
    for bad in [
        r#"{"type": "honda_ima", "assist_torque_nm": -1}"#,
        r#"{"type": "honda_ima", "min_speed_m_s": 1e9}"#,
        r#"{"type": "honda_ima", "recharge_band": 2}"#,
        r#"{"type": "honda_ima", "assist_soc_band": -0.1}"#,
        r#"{"type": "honda_ima", "assist_above": 20}"#,
    ] {
        assert!(rules::controller_from_json(bad).is_err(), "{bad}");
    }
    let c = rules::controller_by_name_or_path("honda-ima").unwrap();
    let json = serde_json::to_string(&c).unwrap();
    assert!(rules::controller_from_json(&json).is_ok(), "{json}");
}
