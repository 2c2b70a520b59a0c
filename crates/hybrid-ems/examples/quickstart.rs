//! The Rust API in a few lines: the Honda Civic IMA (5-speed manual) on NEDC, its DP optimum
//! with the CLI's defaults (model V, 100 J grid, the cycle's gears), the fuel in l/100 km.
//! The same number as `cargo xtask optimize --vehicle civic_ima_mt --cycle nedc`.
//!
//! `cargo run -p hybrid-ems --release --example quickstart`

use hybrid_ems::{Context, Cycle, OptimizeRequest, Vehicle};

fn main() -> Result<(), hybrid_ems::Error> {
    let civic = Vehicle::load("civic_ima_mt")?;
    let nedc = Cycle::load("nedc")?;
    let out = hybrid_ems::optimize(
        &civic,
        &nedc,
        &OptimizeRequest::default(),
        &Context::default(),
    )?;
    for note in &out.notes {
        eprintln!("{note}");
    }
    let dp = out
        .solved
        .dp()
        .expect("the default method is the one-state DP");
    let r = dp.result();
    println!(
        "{} on {}: {:.1} g, {:.3} l/100 km (SOC {:.3} -> {:.3})",
        r.vehicle, r.cycle, r.fuel_g, r.fuel_l_per_100km, r.soc_start, r.soc_end
    );
    Ok(())
}
