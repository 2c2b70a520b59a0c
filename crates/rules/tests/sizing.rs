//! Forward runs are sized before they start and their memory stays flat: a streamed run
//! (what `simulate` does) keeps no step models and no points, so its peak grows by a few
//! tens of bytes per step (the SOC series the result carries), whether the steps come from
//! repeats or from a long trace; the estimates bound the measured peaks from above within
//! a stated factor; a run longer than a trace may be is refused.

use drivetrain::{Powertrain, Toggles, VehicleFile};
use test_support::peak;

/// How far above the measured peak an estimate may lie.
const FACTOR: f64 = 5.0;
/// What a streamed run may keep per step: the SOC series (8 B), the laid-out cycle (17 B)
/// and the result's SOC series as JSON; measured about 38 B.
const FLAT_BYTES_PER_STEP: f64 = 80.0;

fn car() -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap()
}

fn opts(repeat: usize) -> rules::SimOptions {
    rules::SimOptions {
        repeat,
        ..Default::default()
    }
}

/// A trace of `n` seconds: trapezoids of 40 s up to 10 m/s and down again.
fn trace(n: usize) -> cycles::Cycle {
    let mut text = String::from("time_s,speed_m_s\n");
    for t in 0..n {
        let p = t % 40;
        text.push_str(&format!("{t},{}\n", (p.min(40 - p) / 2) as f64));
    }
    cycles::load_str(&text, "trace.csv", &Default::default()).unwrap()
}

/// The case's estimate, and the work when `run`.
fn size_and_run(case: &str, run: bool) -> rules::RunSize {
    let car = car();
    let t = Toggles::model("V").unwrap();
    let (cycle, repeat, pmp) = match case {
        "nedc_x20" => (cycles::by_name("nedc").unwrap(), 20, false),
        "nedc_x400" => (cycles::by_name("nedc").unwrap(), 400, false),
        "trace_40k" => (trace(40_000), 1, false),
        "trace_400k" => (trace(400_000), 1, false),
        "pmp_trace_20k" => (trace(20_000), 1, true),
        other => panic!("no case {other}"),
    };
    let steps = rules::steps_driven(&cycle, repeat).unwrap();
    // The trace as read is the loader's (about 200 bytes a row while it parses); the run
    // is what is sized here.
    if run && !peak::reset() {
        eprintln!("note: the peak cannot be reset here, so it includes the trace's loading");
    }
    if pmp {
        if run {
            let layout = car.layout(&t, drivetrain::GearMode::Cycle);
            let prep = rules::Prepared::new(&car, layout.as_ref(), &cycle, &opts(1)).unwrap();
            // A tolerance the first shot meets: one run, the memory of the shooting's
            // storage without its time.
            rules::pmp(&prep, 1e-3, 1.0).unwrap();
        }
        return rules::pmp_size(steps, None);
    }
    if run {
        let mut c = rules::controller_by_name_or_path("power-split-cs").unwrap();
        let r = rules::simulate_streamed(&car, &cycle, c.as_mut(), &t, &opts(repeat), &mut |_| {})
            .unwrap();
        // What `simulate` does with the result before it prints it.
        let json = serde_json::to_string_pretty(&r).unwrap();
        assert!(json.len() > steps);
    }
    rules::streamed_size(steps, None)
}

#[test]
fn child() {
    let Some(case) = peak::child_case() else {
        return;
    };
    size_and_run(&case, true);
    peak::report();
}

fn measured(case: &str) -> Option<(rules::RunSize, peak::Peak)> {
    let size = size_and_run(case, false);
    let p = peak::of("child", case)?;
    let m = p.peak;
    eprintln!(
        "{case}: {} steps: estimate {:.0} MB, measured peak {:.0} MB",
        size.steps,
        size.bytes / 1e6,
        m / 1e6
    );
    assert!(size.bytes >= m, "{case}: estimate below the peak");
    assert!(
        size.bytes <= FACTOR * m,
        "{case}: estimate over {FACTOR} x the peak"
    );
    Some((size, p))
}

#[test]
fn a_streamed_run_keeps_its_memory_flat_and_every_run_is_sized_from_above() {
    for (short, long) in [("nedc_x20", "nedc_x400"), ("trace_40k", "trace_400k")] {
        let Some((a, pa)) = measured(short) else {
            return;
        };
        let Some((b, pb)) = measured(long) else {
            return;
        };
        // What the runs added after the trace was read in.
        let added = |p: peak::Peak| p.peak - p.base;
        let per_step = (added(pb) - added(pa)) / (b.steps - a.steps) as f64;
        eprintln!("{short} -> {long}: {per_step:.1} bytes per step more");
        assert!(
            per_step <= FLAT_BYTES_PER_STEP,
            "{long}: {per_step:.0} bytes per step more than {short}"
        );
    }
    measured("pmp_trace_20k");
}

#[test]
fn a_run_longer_than_a_trace_may_be_is_refused() {
    let ftp = cycles::by_name("ftp75").unwrap();
    let e = rules::steps_driven(&ftp, 1000).unwrap_err().to_string();
    assert!(e.contains("at most 1000000 s"), "{e}");
    let mut c = rules::controller_by_name_or_path("power-split-cs").unwrap();
    let t = Toggles::model("V").unwrap();
    let e = rules::simulate(&car(), &ftp, c.as_mut(), &t, &opts(1000)).unwrap_err();
    assert!(e.to_string().contains("at most 1000000 s"), "{e}");
    assert_eq!(rules::steps_driven(&ftp, 500).unwrap(), 500 * ftp.n_steps());
}
