//! The thesis's trends on the full models (coarse grids keep it quick; nested grids make the
//! grid-refinement comparison exact).

use integration::dp_fuel;

#[test]
fn fuel_rises_as_losses_are_added_from_model_i_to_v() {
    let g = 500.0;
    let i = dp_fuel("I", g);
    let ii = dp_fuel("II", g);
    let iii = dp_fuel("III", g);
    let iv = dp_fuel("IV", g);
    let v = dp_fuel("V", g);
    assert!(i < ii && i < iii, "I {i} II {ii} III {iii}");
    assert!(iv > ii && iv > iii, "IV {iv} II {ii} III {iii}");
    assert!(v > iv, "V {v} IV {iv}");
}

#[test]
fn fuel_falls_as_hybrid_modes_are_added_from_vii_to_xi() {
    let g = 500.0;
    let vii = dp_fuel("VII", g);
    let viii = dp_fuel("VIII", g);
    let ix = dp_fuel("IX", g);
    let x = dp_fuel("X", g);
    let xi = dp_fuel("XI", g);
    assert!(viii <= vii + 1e-9, "VIII {viii} VII {vii}");
    assert!(ix < viii && x < viii, "IX {ix} X {x} VIII {viii}");
    assert!(xi < ix && xi < x, "XI {xi} IX {ix} X {x}");
}

#[test]
fn fuel_falls_as_constant_eta_s_rises() {
    let car = integration::car("civic_ima_mt");
    let nedc = integration::cycle("nedc");
    let mut last = f64::INFINITY;
    for eta in [0.25, 0.5, 0.75, 1.0] {
        let mut s = integration::spec("VI", 1000.0);
        s.toggles.constant_eta_s = Some(eta);
        let f = problem::optimize(&car, &nedc, &s).unwrap().result.fuel_g;
        assert!(f < last, "eta_s {eta}: {f} not below {last}");
        last = f;
    }
}

#[test]
fn fuel_falls_or_stays_as_the_grid_is_refined() {
    let coarse = dp_fuel("I", 1000.0);
    let mid = dp_fuel("I", 500.0);
    let fine = dp_fuel("I", 100.0);
    assert!(
        mid <= coarse + 1e-9 && fine <= mid + 1e-9,
        "{coarse} {mid} {fine}"
    );
}
