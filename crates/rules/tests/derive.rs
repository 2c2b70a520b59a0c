//! Deriving rules from the DP optimum. The 100 J DP is slow in debug builds: these tests run
//! with `cargo test -p rules --release` (ignored in debug).

mod common;

use rules::{
    derive, dp_fuel_at_end_soc, simulate, Controller, DeriveOptions, RuleKind, SimOptions,
    TorqueSplit,
};

#[test]
#[cfg_attr(debug_assertions, ignore = "DP at 100 J: run with --release")]
fn derived_torque_split_is_within_two_percent_of_dp_on_nedc_both_ways_and_on_ftp_corrected() {
    let car = common::civic();
    let t = common::model_v();
    let nedc = common::cycle("nedc");
    let dp = common::dp(&car, &nedc);
    let d = derive(
        &car,
        &nedc,
        &dp,
        RuleKind::TorqueSplit,
        &t,
        &DeriveOptions::default(),
    )
    .unwrap();
    println!("{}", d.report);
    assert!(
        d.fit.gap_to_dp < 0.02,
        "NEDC SOC-corrected gap {:.4}",
        d.fit.gap_to_dp
    );
    assert!(
        d.fit.gap_to_dp > -0.01,
        "better than DP by more than rounding: {:.4}",
        d.fit.gap_to_dp
    );
    assert!(
        d.fit.gap_same_soc < 0.02,
        "NEDC gap at same end SOC {:.4}",
        d.fit.gap_same_soc
    );
    assert!(d.fit.delta_soc.abs() <= 0.02 + 1e-9);
    assert!(d.fit.mode_agreement > 0.6, "{}", d.fit.mode_agreement);
    assert!(d.fit.fuel_corrected_g <= d.initial_fit.fuel_corrected_g + 1e-9);
    // Written and read back, the rules give the same run.
    let json = serde_json::to_string(&d.controller).unwrap();
    let mut back = rules::controller_from_json(&json).unwrap();
    let again = simulate(&car, &nedc, back.as_mut(), &t, &SimOptions::default()).unwrap();
    assert_eq!(again.fuel_g, d.run.fuel_g);
    // Tested on FTP-75 against its own DP optimum (thesis: 4.8 = DP).
    let ftp = common::cycle("ftp75");
    let dp_ftp = common::dp(&car, &ftp);
    let mut c: Box<dyn Controller> = d.controller.clone();
    let r = simulate(&car, &ftp, c.as_mut(), &t, &SimOptions::default()).unwrap();
    let gap = r.fuel_corrected_g / dp_ftp.result.fuel_g - 1.0;
    let same = r.fuel_g / dp_fuel_at_end_soc(&dp_ftp, r.soc_end).unwrap() - 1.0;
    println!(
        "FTP-75: corrected gap {gap:+.4}, raw gap at the same end SOC {same:+.4}, dSOC {:+.4}",
        r.delta_soc
    );
    assert!(gap < 0.02, "FTP SOC-corrected gap {gap:.4}");
    // Against the DP ending at the same SOC the 2 % target is missed on FTP-75 (measured
    // +2.8 %): REPORT.md's 6.2 section lists it against `studies/targets.json`. What holds
    // by the method: no run beats the DP ending where it ends by more than the grid's error,
    // to first order half a grid step of power at every step priced at the DP's marginal
    // price of stored energy (1.1 % at 100 J on FTP-75).
    let price = rules::equivalence_from_dp(&dp_ftp).unwrap();
    let grid_error = 0.5 * 100.0 * price * ftp.n_steps() as f64 / dp_ftp.result.fuel_g;
    assert!(
        same > -grid_error,
        "FTP: {same:.4} below the DP at the same end SOC"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "DP at 100 J: run with --release")]
fn default_torque_split_is_the_derived_one() {
    let car = common::civic();
    let t = common::model_v();
    let nedc = common::cycle("nedc");
    let dp = common::dp(&car, &nedc);
    let r = simulate(
        &car,
        &nedc,
        &mut TorqueSplit::default(),
        &t,
        &SimOptions::default(),
    )
    .unwrap();
    let gap = r.fuel_corrected_g / dp.result.fuel_g - 1.0;
    assert!(gap < 0.02, "{gap}");
}

#[test]
fn derivation_works_on_a_coarse_grid() {
    // A 1000 J grid keeps this quick in debug; the method is the same.
    let car = common::civic();
    let t = common::model_v();
    let ece = common::cycle("ece");
    let spec = problem::Spec {
        toggles: t,
        grid_j: 1000.0,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    };
    let dp = problem::optimize_named(&car, &ece, &spec, "V").unwrap();
    let opts = DeriveOptions {
        max_evaluations: 60,
        ..Default::default()
    };
    for kind in [RuleKind::PowerSplit, RuleKind::TorqueSplit] {
        let d = derive(&car, &ece, &dp, kind, &t, &opts).unwrap();
        assert_eq!(d.controller.tag(), kind.tag());
        assert!(d.controller.validate().is_ok());
        assert!(d.evaluations <= 60);
        assert!(d.fit.mode_agreement > 0.3 && d.fit.mode_agreement <= 1.0);
        assert!(d.report.contains("final rules"));
        assert!(!d.histogram.is_empty());
    }
    // A DP run of another cycle is refused.
    let other = common::cycle("eudc");
    assert!(derive(&car, &other, &dp, RuleKind::TorqueSplit, &t, &opts).is_err());
}
