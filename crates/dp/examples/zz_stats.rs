fn main() {
    let step: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let (g, c) = dp::bench_support::nedc_like_for_grid_step(step, 1);
    let s = dp::solve(&g, &c).unwrap();
    println!("{} {}", s.total_cost, dp::block::stats());
}
