//! ECMS, A-ECMS and PMP on the step models: measured against the DP optimum.

mod common;

use common::{civic, cycle, model_v};
use drivetrain::GearMode;

/// The DP optimum of model V on `c` on a `grid_j` grid, best effort where the car cannot
/// follow the trace (US06).
fn dp_on(car: &drivetrain::Powertrain, c: &cycles::Cycle, grid_j: f64) -> problem::Run {
    let spec = problem::Spec {
        toggles: model_v(),
        grid_j,
        best_effort: c.name == "us06",
        ..problem::Spec::default()
    };
    problem::optimize_named(car, c, &spec, "V").expect("DP")
}

/// What the DP on its grid may miss of the continuous optimum, relative, to first order:
/// every step's control rounded by up to half a grid step of power (`grid_j` / 2 over 1 s),
/// priced at the DP's own marginal price of stored energy `price`. For the 25 J grid on NEDC
/// that is 0.29 %; a continuous controller may come out that much below the DP.
fn grid_error(opt: &problem::Run, price: f64) -> f64 {
    let n = opt.problem.cycle.n_steps() as f64;
    0.5 * opt.problem.grid_j * price * n / opt.result.fuel_g
}

/// The DP optimum on a 25 J grid: the controllers choose machine powers continuously, and the
/// 100 J grid's own rounding costs about 0.4 % on NEDC (`grid/100J` against `grid/50J`).
fn dp_fine(car: &drivetrain::Powertrain, c: &cycles::Cycle) -> problem::Run {
    dp_on(car, c, 25.0)
}

#[test]
fn pmp_meets_its_soc_tolerance_and_half_a_percent_of_the_dp_on_nedc_and_ftp75() {
    let car = civic();
    for name in ["nedc", "ftp75"] {
        let c = cycle(name);
        let opt = dp_fine(&car, &c);
        let layout = car.layout(&model_v(), GearMode::Cycle);
        let prep = rules::Prepared::new(&car, layout.as_ref(), &c, &Default::default()).unwrap();
        // The costate `derive --kind ecms` reads off the DP: one forward pass for every end
        // SOC gives what two exact-end solves give.
        let price = rules::equivalence_from_dp(&opt).unwrap();
        approx::assert_relative_eq!(
            price,
            rules::dp_energy_price(&opt, rules::COSTATE_DELTA_SOC).unwrap(),
            max_relative = 1e-12
        );
        let tol = 0.002;
        let pmp = rules::pmp(&prep, 10.0 * price, tol).unwrap();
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
            pmp.run.delta_soc.abs() <= tol,
            "{name}: ΔSOC {}",
            pmp.run.delta_soc
        );
        assert!(gap > -0.005, "{name}: PMP below the DP optimum by {gap}");
        assert!(gap < 0.005, "{name}: PMP {:.2} % above the DP", gap * 100.0);
    }
}

/// ECMS with s the DP costate of the same cycle (what `derive --kind ecms` writes), held to
/// what follows from the methods. Weak duality: for any price s, L(s) = Σ_k min_u (fuel_k(u)
/// − s·u) over the DP's controls bounds from below fuel − s·ΔE of every run, so ECMS, which
/// minimises fuel − s·(stored power) at each step over its own 41 machine powers, cannot come
/// out below L(s) by more than its powers falling between the DP's grid points may gain
/// ([`grid_error`]); its distance above L(s) is what its coarser candidate set costs. And no
/// run beats the DP ending at the same SOC by more than the grid error. The 1 % target on the
/// thesis's SOC-corrected fuel (priced at the charging optimum, not at s) is met on NEDC and
/// asserted there; on FTP-75 it is missed (+1.49 %, ΔSOC −0.057: the costate by central
/// difference, 7.005e-5 g/J, lies below the factor that sustains the charge there, 7.063e-5),
/// and the study's strategy section reports it against `studies/targets.json`.
#[test]
fn ecms_at_the_dp_costate_keeps_the_dps_bounds_and_meets_one_percent_on_nedc() {
    let car = civic();
    for name in ["nedc", "ftp75"] {
        let c = cycle(name);
        let opt = dp_fine(&car, &c);
        let layout = car.layout(&model_v(), GearMode::Cycle);
        let prep = rules::Prepared::new(&car, layout.as_ref(), &c, &Default::default()).unwrap();
        let price = rules::equivalence_from_dp(&opt).unwrap();
        let mut ecms = rules::Ecms {
            equivalence_g_per_j: price,
        };
        let r = prep.run(&mut ecms).unwrap();
        let dp_g = opt.result.fuel_g;
        let err = grid_error(&opt, price);
        let dual = dual_bound(&opt.problem, price);
        let priced = r.fuel_g - price * r.delta_energy_j;
        let same = r.fuel_g
            / rules::dp_fuel_by_end_soc(&opt)
                .unwrap()
                .at(r.soc_end)
                .unwrap()
            - 1.0;
        let corrected = r.fuel_corrected_g / dp_g - 1.0;
        eprintln!(
            "{name}: DP {dp_g:.2} g, L(s) {dual:.2} g, grid error {:.3} %; ECMS: ΔSOC {:+.4}, fuel − s·ΔE {:+.3} % above L(s), {:+.3} % against the DP ending there, thesis-corrected {:+.3} %",
            err * 100.0,
            r.delta_soc,
            (priced / dual - 1.0) * 100.0,
            same * 100.0,
            corrected * 100.0
        );
        assert!(
            r.soc_min_reached > 0.3 && r.soc_max_reached < 0.8,
            "{name}: the run stays off the SOC window, so s alone steers it"
        );
        assert!(
            dual <= dp_g,
            "{name}: the dual bound {dual} above the DP {dp_g}"
        );
        assert!(
            priced >= dual - err * dp_g,
            "{name}: ECMS's fuel − s·ΔE {priced} g below the dual bound {dual} g"
        );
        assert!(
            same >= -err,
            "{name}: {same:+.4} below the DP at the same SOC"
        );
        if name == "nedc" {
            assert!(
                corrected.abs() < 0.01,
                "NEDC: ECMS {corrected:+.4} from the DP"
            );
        }
    }
}

/// Weak duality over the DP's controls (1 s steps): Σ_k min_u (fuel_k(u) − s·u).
fn dual_bound(p: &problem::EmsProblem, s: f64) -> f64 {
    (0..p.cost.n_steps())
        .map(|k| {
            p.controls_w
                .iter()
                .enumerate()
                .map(|(j, u)| p.cost.get(k, j) - s * u)
                .fold(f64::INFINITY, f64::min)
        })
        .sum()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "DP at 100 J on six cycles: run with --release"
)]
fn a_ecms_with_s0_from_the_nedc_dp_is_within_three_percent_of_the_dp_on_six_cycles() {
    let car = civic();
    let nedc = dp_on(&car, &cycle("nedc"), 100.0);
    let s0 = rules::equivalence_from_dp(&nedc).unwrap();
    let end = rules::dp_fuel_by_end_soc(&nedc).unwrap();
    for soc in [0.45, 0.52] {
        // Bit-identical to an exact-end solve.
        assert_eq!(
            end.at(soc).unwrap(),
            rules::dp_fuel_at_end_soc(&nedc, soc).unwrap()
        );
    }
    for name in ["nedc", "ftp75", "udds", "hwfet", "wltc_3b", "us06"] {
        let c = cycle(name);
        let opt = if name == "nedc" {
            nedc.clone()
        } else {
            dp_on(&car, &c, 100.0)
        };
        let layout = car.layout(&model_v(), GearMode::Cycle);
        let opts = rules::SimOptions {
            best_effort: name == "us06",
            ..Default::default()
        };
        let prep = rules::Prepared::new(&car, layout.as_ref(), &c, &opts).unwrap();
        let r = prep.run(&mut rules::AEcms::new(s0)).unwrap();
        let corrected = r.fuel_corrected_g / opt.result.fuel_g - 1.0;
        let same = rules::dp_fuel_by_end_soc(&opt)
            .unwrap()
            .at(r.soc_end)
            .unwrap();
        let exact = r.fuel_g / same - 1.0;
        eprintln!(
            "{name}: A-ECMS ΔSOC {:+.4}, {:+.2} % corrected, {:+.2} % against the DP ending there",
            r.delta_soc,
            corrected * 100.0,
            exact * 100.0
        );
        // The 3 % target, both ways, on every cycle without per-cycle tuning; and no run
        // beats the DP ending at the same SOC by more than its (100 J) grid error.
        assert!(corrected.abs() < 0.03, "{name}: {corrected}");
        assert!(exact.abs() < 0.03, "{name}: {exact}");
        assert!(
            exact >= -grid_error(&opt, s0),
            "{name}: {exact} below the DP"
        );
        // The simulator keeps every controller inside the battery's window.
        assert!(r.soc_min_reached >= 0.3 - 1e-12 && r.soc_max_reached <= 0.8 + 1e-12);
        // No |ΔSOC| bound here: nothing in A-ECMS's PI law bounds where a cycle ends (it
        // ends NEDC +0.046 after the EUDC's last stop, against the 0.02 target); the study's
        // strategy section reports each cycle's ΔSOC against `studies/targets.json`, and the
        // controller that sustains the charge by design is issue 28's.
    }
}
