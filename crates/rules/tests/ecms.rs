//! ECMS, A-ECMS and PMP on the step models: measured against the DP optimum.

mod common;

use common::{civic, cycle, model_v};
use drivetrain::GearMode;

/// The DP optimum on a 25 J grid: the controllers choose machine powers continuously, and the
/// 100 J grid's own rounding costs about 0.4 % on NEDC (`grid/100J` against `grid/50J`).
fn dp_fine(car: &drivetrain::Powertrain, c: &cycles::Cycle) -> problem::Run {
    let spec = problem::Spec {
        toggles: model_v(),
        grid_j: 25.0,
        ..problem::Spec::default()
    };
    problem::optimize_named(car, c, &spec, "V").expect("DP")
}

#[test]
fn pmp_and_ecms_against_the_dp() {
    let car = civic();
    for name in ["nedc", "ftp75"] {
        let c = cycle(name);
        let opt = dp_fine(&car, &c);
        let layout = car.layout(&model_v(), GearMode::Cycle);
        let prep = rules::Prepared::new(&car, layout.as_ref(), &c, &Default::default()).unwrap();
        let price = rules::dp_energy_price(&opt, 0.01).unwrap();
        let pmp = rules::pmp(&prep, 10.0 * price, 0.002).unwrap();
        let gap = pmp.run.fuel_corrected_g / opt.result.fuel_g - 1.0;
        eprintln!(
            "{name}: DP {:.2} g, price {price:.3e} g/J; PMP s = {:.3e} g/J after {} runs, ΔSOC {:+.4}, {:.2} g corrected ({:+.2} %)",
            opt.result.fuel_g,
            pmp.equivalence_g_per_j,
            pmp.iterations,
            pmp.run.delta_soc,
            pmp.run.fuel_corrected_g,
            gap * 100.0
        );
        assert!(
            pmp.run.delta_soc.abs() <= 0.01,
            "{name}: ΔSOC {}",
            pmp.run.delta_soc
        );
        assert!(gap > -0.005, "{name}: PMP below the DP optimum by {gap}");
        assert!(gap < 0.005, "{name}: PMP {:.2} % above the DP", gap * 100.0);
        let mut ecms = rules::Ecms {
            equivalence_g_per_j: price,
        };
        let r = prep.run(&mut ecms).unwrap();
        let ecms_gap = r.fuel_corrected_g / opt.result.fuel_g - 1.0;
        eprintln!(
            "{name}: ECMS at the DP price: ΔSOC {:+.4}, {:.2} g corrected ({:+.2} %)",
            r.delta_soc,
            r.fuel_corrected_g,
            ecms_gap * 100.0
        );
        // The price by central difference is not the tuned factor: ECMS at the factor tuned
        // on the cycle is the PMP run above. Measured: NEDC −0.27 %, FTP-75 +1.49 % (ΔSOC −0.057).
        assert!(ecms_gap.abs() < 0.03, "{name}: ECMS {ecms_gap}");
        let mut a = rules::AEcms::new(price);
        let r = prep.run(&mut a).unwrap();
        let a_gap = r.fuel_corrected_g / opt.result.fuel_g - 1.0;
        eprintln!(
            "{name}: A-ECMS: ΔSOC {:+.4}, {:.2} g corrected ({:+.2} %)",
            r.delta_soc,
            r.fuel_corrected_g,
            a_gap * 100.0
        );
        assert!(a_gap.abs() < 0.03, "{name}: A-ECMS {a_gap}");
        // NEDC ends with the EUDC's long stop from 120 km/h, whose recovered energy a
        // controller without knowledge of the cycle cannot plan for: measured +0.046 there.
        if name == "ftp75" {
            assert!(
                r.delta_soc.abs() <= 0.02,
                "{name}: A-ECMS ΔSOC {}",
                r.delta_soc
            );
        }
    }
}
