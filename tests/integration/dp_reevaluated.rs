//! The DP's absolute fuel, checked beside the study's snapshot, for every optimisation the
//! study reports: the thesis's models I–XI (tables 5.4–5.6), engine off (§6.3), the CVT
//! hybrid of Appendix G (tables G.2, G.3), the optimal gears (`beyond`), the Prius on Ω and
//! with its engine speed free (F.ths) and Appendix F's IMA CVT hybrid (step 6). For each: the optimal control sequence, driven forward again through the
//! layout's step models with the battery energy integrated from the internal powers, gives
//! the states the solver reports and its total cost; each step's fuel is the engine map's
//! at the step's speed and torque (or the idle flow, or nothing with the engine off); the
//! shaft balances at every step; the run ends at the SOC it started at; and l/100 km is the
//! grams over the fuel's density and the distance summed from the trace. From below, no
//! optimum is under the Lagrangian dual bound of its own cost matrix.

use approx::assert_relative_eq;
use drivetrain::{OperatingPoint, Powertrain, Query, Toggles};
use integration::{car, cycle};

/// The study's `--quick` grid: coarse enough for a test, and the snapshot's own grid.
const GRID_J: f64 = 1000.0;

fn spec(toggles: Toggles, gear: problem::GearMode) -> problem::Spec {
    problem::Spec {
        toggles,
        grid_j: GRID_J,
        gear,
        best_effort: false,
    }
}

fn model(name: &str) -> Toggles {
    Toggles::model(name).unwrap_or_else(|| panic!("model {name}"))
}

/// The fuel the engine map gives for the point, found from its speed and torque alone.
fn map_fuel(car: &Powertrain, p: &OperatingPoint) -> f64 {
    if !p.engine_on {
        return 0.0;
    }
    if p.engine_w <= 0.0 {
        // Unloaded or pulled along: the idle flow, or nothing where the fuel is cut.
        return p.fuel_g_s;
    }
    car.engine()
        .fuel_rate_g_s(p.engine_speed_rad_s, p.engine_torque_nm)
        .unwrap_or_else(|e| panic!("step {}: {e}", p.k))
}

/// The shaft and the electrical bus of a one-shaft layout balance at `p` (a hybrid's
/// auxiliaries are electrical).
fn balances(p: &OperatingPoint, label: &str) {
    let supply = p.engine_w + p.machines_mech_w();
    let uses = p.wheel_w + p.transmission_loss_w + p.clutch_loss_w + p.drag_w + p.friction_brake_w;
    let scale = [supply, uses, p.engine_w, p.wheel_w]
        .iter()
        .fold(1.0_f64, |m, x| m.max(x.abs()));
    assert!(
        (supply - uses).abs() <= 1e-9 * scale,
        "{label}: step {}: shaft supply {supply} W against uses {uses} W",
        p.k
    );
    let bus = p.machines_electrical_w() + p.aux_w + p.battery_loss_w() + p.unused_electrical_w;
    let escale = [p.battery_internal_w, bus, p.aux_w]
        .iter()
        .fold(1.0_f64, |m, x| m.max(x.abs()));
    assert!(
        (-p.battery_internal_w - bus).abs() <= 1e-9 * escale,
        "{label}: step {}: the store gives {} W, the bus takes {bus} W",
        p.k,
        -p.battery_internal_w
    );
}

/// Drives `run`'s controls forward again and checks it against what the DP reported; returns
/// the forward fuel in g.
fn reevaluate(car: &Powertrain, s: &problem::Spec, run: &problem::Run, label: &str) -> f64 {
    let p = &run.problem;
    let c = &p.cycle;
    let batt = car.battery().expect("hybrid");
    let layout = car.layout(&s.toggles, s.gear);
    let dt = c.duration_s() / c.n_steps() as f64;
    // The start SOC rounded to the grid, as the solver starts.
    let start = p.energy_min_j + run.solution.states[0] as f64 * p.grid_j;
    assert!((start - batt.soc_initial * p.energy_capacity_j).abs() <= 0.5 * p.grid_j);
    let mut energy = start;
    let (mut fuel, mut distance_m) = (0.0, 0.0);
    for k in 0..c.n_steps() {
        let state = p.energy_min_j + run.solution.states[k] as f64 * p.grid_j;
        assert!(
            (energy - state).abs() <= 1e-6 * p.grid_j,
            "{label}: step {k}: integrated energy {energy} J, solver's state {state} J"
        );
        let u = p.controls_w[run.solution.controls[k]];
        // The DP prices every step with the battery at its initial SOC (the thesis's
        // assumption, §2.4.3; `beyond/V/battery_soc_dependent` lifts it), so the forward
        // run does too.
        let q = Query {
            max_waste_w: s.grid_j * (1.0 + 1e-9),
            ..Query::at_soc(batt.soc_initial)
        };
        let step = layout.step(c, k);
        let pt = step
            .best(u, &q)
            .or_else(|_| step.best(u, &Query { relaxed: true, ..q }))
            .unwrap_or_else(|e| panic!("{label}: step {k}: the optimal control {u} W: {e}"));
        assert_eq!(pt.battery_internal_w, u, "{label}: step {k}");
        assert_relative_eq!(
            pt.fuel_g_s,
            map_fuel(car, &pt),
            max_relative = 1e-12,
            epsilon = 1e-15
        );
        if car.generator().is_some() {
            // The power split's own balance: planetary kinematics, its loss, the bus.
            crate::power_split::check(&pt);
        } else {
            balances(&pt, label);
        }
        fuel += pt.fuel_g_s * dt;
        energy += u * dt;
        let st = c.step(k);
        distance_m += (st.v_start_m_s + st.v_end_m_s) / 2.0 * dt;
    }
    let last = p.energy_min_j + run.solution.states[c.n_steps()] as f64 * p.grid_j;
    assert!((energy - last).abs() <= 1e-6 * p.grid_j, "{label}: end");
    assert!(
        (energy - start).abs() <= 1e-6 * p.grid_j,
        "{label}: ends {} J from its start",
        energy - start
    );
    assert_relative_eq!(fuel, run.result.fuel_g, max_relative = 1e-9);
    assert_relative_eq!(
        run.result.fuel_g,
        run.solution.total_cost,
        max_relative = 1e-12
    );
    let l_per_100km = fuel / (car.engine().fuel_density_kg_l * 1000.0) / (distance_m / 1e5);
    assert_relative_eq!(
        l_per_100km,
        run.result.fuel_l_per_100km,
        max_relative = 1e-6
    );
    fuel
}

fn check(vehicle: &str, cases: &[(&str, Toggles)]) {
    check_in(vehicle, cases, problem::GearMode::Cycle);
}

/// Weak duality: for any price `s` of stored energy (g/J), Σ_k min_u (fuel_k(u) − s·u·dt)
/// over the DP's controls is no more than the fuel of any control sequence that ends where
/// it starts (for such a sequence the priced terms sum to zero), the DP's optimum included.
fn dual_bound(p: &problem::EmsProblem, s: f64) -> f64 {
    let dt = p.cycle.duration_s() / p.cycle.n_steps() as f64;
    (0..p.cost.n_steps())
        .map(|k| {
            p.controls_w
                .iter()
                .enumerate()
                .map(|(j, u)| p.cost.get(k, j) * dt - s * u * dt)
                .fold(f64::INFINITY, f64::min)
        })
        .sum()
}

fn check_in(vehicle: &str, cases: &[(&str, Toggles)], gear: problem::GearMode) {
    let car = car(vehicle);
    let nedc = cycle("nedc");
    for (label, t) in cases {
        let s = spec(*t, gear);
        let run = problem::optimize(&car, &nedc, &s).unwrap_or_else(|e| panic!("{label}: {e}"));
        let g = reevaluate(&car, &s, &run, &format!("{vehicle} {label}"));
        // The optimum is achievable (above) and no lower than any dual bound: the best over
        // prices from 0 to 2e-4 g/J (the DP's own price is about 7e-5).
        let best = (0..=200)
            .map(|i| dual_bound(&run.problem, f64::from(i) * 1e-6))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            best <= run.result.fuel_g * (1.0 + 1e-12),
            "{vehicle} {label}: DP {} g below its dual bound {best} g",
            run.result.fuel_g
        );
        eprintln!(
            "{vehicle} {label}: {g:.3} g, {:.4} l/100 km; dual bound {best:.3} g ({:.2} % below)",
            run.result.fuel_l_per_100km,
            (1.0 - best / g) * 100.0
        );
    }
}

#[test]
fn models_i_to_xi_and_engine_off_on_the_civic_ima() {
    let mut cases: Vec<(&str, Toggles)> = [
        "I",
        "II",
        "III",
        "IV",
        "IV+drag",
        "IV+drag+aux",
        "V",
        "VII",
        "VIII",
        "IX",
        "X",
        "XI",
    ]
    .iter()
    .map(|m| (*m, model(m)))
    .collect();
    for eta in [0.5, 0.85] {
        cases.push((
            "VI",
            Toggles {
                constant_eta_s: Some(eta),
                ..model("VI")
            },
        ));
    }
    cases.push((
        "V, engine off",
        Toggles {
            engine_off_unloaded: true,
            ..model("V")
        },
    ));
    check("civic_ima_mt", &cases);
    // Beyond the thesis: the gear chosen by the optimiser, with and without engine off.
    let off = Toggles {
        engine_off_unloaded: true,
        ..model("V")
    };
    check_in(
        "civic_ima_mt",
        &[
            ("V, optimal gears", model("V")),
            ("V, optimal gears, engine off", off),
        ],
        problem::GearMode::Optimal,
    );
}

#[test]
fn the_cvt_hybrid_of_appendix_g_with_and_without_ber() {
    let mut cases = Vec::new();
    for m in ["I", "II", "III", "IV"] {
        let t = Toggles {
            transmission_losses: false,
            ..model(m)
        };
        cases.push((m, t));
        cases.push(("without BER", Toggles { ber: false, ..t }));
    }
    check("civic_ima_cvt", &cases);
    check("civic_ima_cvt_measured", &[("IV", model("IV"))]);
}

#[test]
fn the_prius_and_appendix_f_step_6() {
    let free = Toggles {
        engine_speed: drivetrain::EngineSpeed::Optimal,
        ..model("V")
    };
    check(
        "prius_ths",
        &[("V", model("V")), ("V, engine speed optimal", free)],
    );
    let step6 = test_support::project_file("studies/appendix_f/t1_p1_v1_s1.json");
    let mut no_is = model("V");
    no_is.idle_stop = false;
    check(
        step6.to_str().unwrap(),
        &[("V", model("V")), ("V without idle stop", no_is)],
    );
}
