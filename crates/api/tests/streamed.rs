//! What `simulate` streams is what it used to keep: the battery-idle run's per-step CSV
//! written point by point equals the CSV of the kept points, and the running summary
//! (phases overlapping, empty, repeated) equals the sums over the kept points' slices.

use drivetrain::{Powertrain, Toggles, VehicleFile};

fn car(name: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(name).unwrap()).unwrap()
}

#[test]
fn the_streamed_battery_idle_csv_is_the_kept_one() {
    for vehicle in ["jazz_1.4_mt", "civic_ima_mt", "civic_ima_cvt", "prius_ths"] {
        for cycle in ["nedc", "ftp75"] {
            let (car, cycle) = (car(vehicle), cycles::by_name(cycle).unwrap());
            let Ok((kept, points)) =
                drivetrain::simulate_conventional(&car, &cycle, &Toggles::CONVENTIONAL)
            else {
                // The Prius without its battery cannot follow FTP-75: both say so.
                assert!(api::simulate::run_conventional(&car, &cycle, true).is_err());
                continue;
            };
            let prepared = car.prepare_cycle(&cycle).unwrap();
            let old = api::trajectory::trajectory_csv(&prepared, &points, None);
            let (res, csv) = api::simulate::run_conventional(&car, &cycle, true).unwrap();
            assert_eq!(res, kept, "{vehicle} {}", cycle.name);
            assert_eq!(csv.unwrap(), old, "{vehicle} {}", cycle.name);
        }
    }
}

#[test]
fn the_running_summary_is_the_sum_over_slices() {
    let car = car("civic_ima_mt");
    let mut cycle = cycles::by_name("nedc").unwrap().repeat(2);
    let n = cycle.n_steps();
    for (name, a, b) in [
        ("all", 0, n),
        ("middle", 100, 900),
        ("none", 50, 50),
        ("end", n - 7, n),
    ] {
        cycle.phases.push(cycles::Phase::new(name, a, b));
    }
    let (_, points) =
        drivetrain::simulate_conventional(&car, &cycle, &Toggles::CONVENTIONAL).unwrap();
    let s = drivetrain::summarize(&car, &cycle, &points);
    let fuel: Vec<f64> = points.iter().map(|p| p.fuel_g_s).collect();
    assert_eq!(s.fuel_g, fuel.iter().sum::<f64>());
    for ph in &cycle.phases {
        let want: f64 = fuel[ph.start_step..ph.end_step].iter().sum();
        assert_eq!(s.phases[&ph.name].fuel_g, want, "{}", ph.name);
    }
    assert_eq!(s.mode_seconds.values().sum::<usize>(), n);
}
