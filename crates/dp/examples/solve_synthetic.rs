//! Solves the synthetic NEDC-like problem once and prints the time: for timing and for
//! peak-memory measurements with `/usr/bin/time -v`.
//!
//! `cargo run --release -p dp --example solve_synthetic -- [GRID_STEP_J] [KIND] [REPEATS]`
//! (default 100 J: 15 500 states, 213 controls, 1180 steps; KIND `nedc` (default),
//! `dense` (every control feasible), `random` (dense, unstructured costs) or `linear`
//! (dense, all controls tie: nothing to prune)).

use std::time::Instant;

use dp::bench_support::{
    synthetic_dense, synthetic_linear, synthetic_nedc_like, synthetic_unstructured,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let step: usize = args.first().map(|s| s.parse()).transpose()?.unwrap_or(100);
    let kind = args.get(1).map_or("nedc", String::as_str);
    let repeats: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let (n, m, steps) = (1_550_000 / step, 21_300 / step, 1180);
    let (grid, cost) = match kind {
        "dense" => synthetic_dense(n, m, steps, 1),
        "random" => synthetic_unstructured(n, m, steps, 1),
        "linear" => synthetic_linear(n, m, steps),
        _ => synthetic_nedc_like(n, m, steps, 1),
    };
    let feasible = cost.as_slice().iter().filter(|c| c.is_finite()).count();
    let mut times = Vec::new();
    let mut sol = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        sol = Some(dp::solve(&grid, &cost)?);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let sol = sol.expect("at least one run");
    println!(
        "grid {step} J, {kind}: {n} states x {m} controls x {steps} steps, {:.1} % of (step, control) feasible",
        100.0 * feasible as f64 / (m * steps) as f64
    );
    println!(
        "median solve {median:.3} s over {} runs (min {:.3}, max {:.3}); total cost {:.6}",
        times.len(),
        times[0],
        times[times.len() - 1],
        sol.total_cost
    );
    println!(
        "{:.2e} states x controls x steps per second (nominal), {:.2e} feasible add-and-compare per second",
        (n * m * steps) as f64 / median,
        (n * feasible) as f64 / median
    );
    Ok(())
}
