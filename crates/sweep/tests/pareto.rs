//! `pareto_front` against a brute force: a point is on the front when no other point is no
//! worse on both coordinates and better on one.

use sweep::pareto_front;

/// The front by definition, each point once, by rising x.
fn brute_force(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let dominated = |p: &(f64, f64)| {
        points
            .iter()
            .any(|q| q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
    };
    let mut front: Vec<(f64, f64)> = points.iter().copied().filter(|p| !dominated(p)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    front.dedup();
    front
}

#[test]
fn five_sizing_designs_by_hand() {
    // (added mass kg, fuel l/100 km): the thesis's design, a lighter thirstier one, a heavier
    // one that saves fuel, one dominated by it, and one as heavy but thirstier.
    let designs = [
        (0.0, 4.687),
        (-14.5, 4.71),
        (28.9, 4.676),
        (30.0, 4.70),
        (28.9, 4.69),
    ];
    let front = pareto_front(&designs);
    assert_eq!(front, [(-14.5, 4.71), (0.0, 4.687), (28.9, 4.676)]);
    assert_eq!(front, brute_force(&designs));
}

#[test]
fn every_set_of_five_points_on_a_small_grid_matches_the_brute_force() {
    // 9^5 sets of five points from a 3 × 3 grid: ties in x, in y, duplicates, all of them.
    let grid: Vec<(f64, f64)> = (0..9)
        .map(|i| (f64::from(i % 3), f64::from(i / 3)))
        .collect();
    let mut checked = 0;
    for code in 0..9usize.pow(5) {
        let pts: Vec<(f64, f64)> = (0..5).map(|d| grid[code / 9usize.pow(d) % 9]).collect();
        assert_eq!(pareto_front(&pts), brute_force(&pts), "{pts:?}");
        checked += 1;
    }
    assert_eq!(checked, 59_049);
}

#[test]
fn nan_is_never_on_the_front() {
    let front = pareto_front(&[(f64::NAN, 1.0), (1.0, f64::NAN), (2.0, 3.0)]);
    assert_eq!(front, [(2.0, 3.0)]);
    assert!(pareto_front(&[]).is_empty());
}
