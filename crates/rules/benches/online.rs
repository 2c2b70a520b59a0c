//! Criterion benchmarks of the online controllers deciding a whole NEDC on a prepared cycle
//! (step models built once): `cargo bench -p rules --bench online`.
//!
//! The target is ECMS and A-ECMS at most 4 ms a NEDC on the 2-core development
//! machine; the rule-based torque split is the yardstick (about 0.3 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};
use std::hint::black_box;
use std::time::Duration;

/// The NEDC costate of the 100 J DP on the Civic IMA (`derive --kind ecms`), for ECMS's s
/// and A-ECMS's s₀; the Prius's is near it (6.9·10⁻⁵ g/J), and the timing hardly depends on it.
const S_G_PER_J: f64 = 6.99e-5;

fn controllers() -> Vec<(&'static str, Box<dyn rules::Controller>)> {
    vec![
        (
            "ecms",
            Box::new(rules::Ecms {
                equivalence_g_per_j: S_G_PER_J,
            }),
        ),
        ("a_ecms", Box::new(rules::AEcms::new(S_G_PER_J))),
        ("torque_split", Box::new(rules::TorqueSplit::default())),
    ]
}

fn nedc(c: &mut Criterion) {
    let t = Toggles::model("V").expect("model V");
    let nedc = cycles::by_name("nedc").expect("NEDC");
    for preset in ["civic_ima_mt", "prius_ths"] {
        let car =
            Powertrain::assemble(VehicleFile::resolve(preset).expect("preset")).expect("assemble");
        let layout = car.layout(&t, GearMode::Cycle);
        let prep = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default())
            .expect("prepare");
        let mut g = c.benchmark_group(format!("nedc_{preset}"));
        g.sample_size(20).measurement_time(Duration::from_secs(4));
        for (name, ctl) in controllers() {
            g.bench_function(name, |b| {
                let mut ctl = ctl.clone();
                b.iter(|| prep.run(black_box(ctl.as_mut())).expect("run"))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, nedc);
criterion_main!(benches);
