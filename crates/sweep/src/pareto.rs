//! The Pareto front of a sweep's results: the designs no other design beats on both counts.

/// The non-dominated points of `points` (lower x and lower y both better), by rising x: a
/// point is kept unless another is no worse on both coordinates and better on one; of equal
/// points one is kept. Points with a NaN coordinate are never on the front.
///
/// ```
/// let front = sweep::pareto_front(&[(1.0, 5.0), (2.0, 3.0), (2.0, 4.0), (3.0, 3.0)]);
/// assert_eq!(front, [(1.0, 5.0), (2.0, 3.0)]);
/// ```
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| !p.0.is_nan() && !p.1.is_nan())
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        // Sorted by x then y, a point is dominated exactly when some earlier one has a y no
        // higher; the last point kept has the lowest y so far.
        if front.last().is_none_or(|l| p.1 < l.1) {
            front.push(p);
        }
    }
    front
}
