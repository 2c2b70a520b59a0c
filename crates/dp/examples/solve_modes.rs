//! Times the multi-mode solver on the synthetic NEDC-shaped mode problems:
//! `cargo run --release -p dp --example solve_modes -- [grid_j] [n_gears]`.

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let grid_j = args.first().copied().unwrap_or(100);
    let n_gears = args.get(1).copied().unwrap_or(5);
    let (grid, modes, cost) =
        dp::bench_support::synthetic_modes(grid_j, n_gears, 0.5, 0.2, true, 1);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let s = dp::solve_modes(&grid, &modes, &cost).expect("feasible");
        best = best.min(t.elapsed().as_secs_f64());
        std::hint::black_box(s);
    }
    println!(
        "{} modes, {} states, {} controls: {best:.3} s",
        modes.n_modes(),
        grid.n_states,
        grid.n_controls()
    );
}
