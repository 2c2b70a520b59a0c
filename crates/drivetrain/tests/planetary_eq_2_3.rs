//! The Prius's planetary set by the paper's eq. 2.3, T_sun + T_ring = η·T_carrier with the
//! lever ratio T_ring = z·T_sun: at every step of NEDC where the engine drives on its line,
//! EM1 holds η·T_e/(1+z), and the set's power balance loses (1−η)·P_e, also while power
//! recirculates (EM1 motoring, the sun's power negative), which the run must contain.

mod common;

use approx::assert_relative_eq;
use common::toggled::{run, v};

#[test]
fn the_planetary_set_loses_one_minus_eta_of_the_engine_power_in_every_direction() {
    let car = common::car("prius_ths");
    let j = common::json("prius_ths");
    let tr = &j["transmission"];
    let teeth = |f: &str| tr[f].as_f64().unwrap();
    let z = teeth("ring_teeth") / teeth("sun_teeth");
    let eta = tr["planetary_efficiency"].as_f64().unwrap();
    let (mut loaded, mut recirculating) = (0, 0);
    for (d, p) in run(&car, &v(), 0.0) {
        let Ok(p) = p else { continue };
        if p.engine_w <= 0.0 {
            continue;
        }
        let g = p
            .machines
            .as_slice()
            .iter()
            .find(|m| m.slot == "generator")
            .unwrap();
        let (w_e, t_e) = (p.engine_speed_rad_s, p.engine_torque_nm);
        let t_sun = -g.torque_nm;
        let (t_ring, w_ring) = (z * t_sun, ((1.0 + z) * w_e - g.speed_rad_s) / z);
        // Eq. 2.3 and the set's power balance.
        assert_relative_eq!(t_sun + t_ring, eta * t_e, max_relative = 1e-12);
        let loss = t_e * w_e - t_sun * g.speed_rad_s - t_ring * w_ring;
        assert_relative_eq!(
            loss,
            (1.0 - eta) * p.engine_w,
            max_relative = 1e-9,
            epsilon = 1e-6
        );
        // The step's transmission loss holds the set's and the final drive's.
        assert!(p.transmission_loss_w >= loss - 1e-6, "step {}", d.k);
        loaded += 1;
        if t_sun * g.speed_rad_s < 0.0 {
            recirculating += 1;
        }
    }
    assert!(loaded > 300, "{loaded} steps with the engine loaded");
    assert!(recirculating > 20, "{recirculating} recirculating steps");
}
