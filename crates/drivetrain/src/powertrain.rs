//! The assembled drivetrain: validated parts in their concrete, fast forms.

use crate::architecture::SpeedPolicy;
use crate::body::Body;
use crate::vehicle::VehicleFile;
use components::{BatteryModel, EngineMap, FieldError, MotorMap, Ool, Ratios, Transmission};

/// A vehicle ready for power-flow queries. Built once from a [`VehicleFile`]; the hot loops
/// use the concrete maps held here, not the trait objects.
#[derive(Debug)]
pub struct Powertrain {
    /// Display name.
    pub name: String,
    /// Road load and wheels.
    pub body: Body,
    /// How shaft speed is chosen.
    pub policy: SpeedPolicy,
    /// Engine tables.
    pub engine: EngineMap,
    /// Engine optimal operating line (for CVT control and the SOC correction).
    pub ool: Ool,
    /// Motor, if hybrid.
    pub motor: Option<MotorMap>,
    /// Battery, if hybrid.
    pub battery: Option<BatteryModel>,
    /// Gearbox and final drive.
    pub transmission: Box<dyn Transmission>,
    /// The gearbox ratios.
    pub ratios: Ratios,
    /// Wheel speed from which the clutch closes (0 without a clutch).
    pub engage_wheel_speed_rad_s: f64,
    /// Whether the car has a launch clutch.
    pub has_clutch: bool,
}

impl Powertrain {
    /// Assembles and cross-checks a vehicle: each error names the slot it concerns.
    pub fn assemble(v: VehicleFile) -> Result<Self, FieldError> {
        v.validate()?;
        let engine = v.engine.map().map_err(|e| e.within("engine"))?;
        let motor = v
            .motor
            .as_ref()
            .map(|m| m.map().map_err(|e| e.within("motor")))
            .transpose()?;
        let battery = v
            .battery
            .as_ref()
            .map(|b| b.model().map_err(|e| e.within("battery")))
            .transpose()?;
        match (&v.motor, &battery) {
            (Some(_), None) => {
                return Err(FieldError::new(
                    "drivetrain.battery",
                    "a motor needs a battery",
                    "none",
                ))
            }
            (None, Some(_)) => {
                return Err(FieldError::new(
                    "drivetrain.motor",
                    "a battery needs a motor to reach the shaft",
                    "none",
                ))
            }
            _ => {}
        }
        if let (Some(m), Some(mm), Some(b)) = (&v.motor, &motor, &battery) {
            let (vm, vb) = (m.rated_voltage_v(), b.nominal_voltage_v);
            if (vm - vb).abs() > 0.2 * vb {
                return Err(FieldError::new(
                    "drivetrain.motor",
                    format!("rated {vm} V does not match the battery's nominal {vb} V (±20 %)"),
                    vm,
                ));
            }
            let p_motor = mm.max_power_w;
            let v_lo = b.voc_v.eval(b.soc_min);
            let r_lo = b.r_discharge_ohm.eval(b.soc_min);
            let p_batt = b.max_discharge_power_w.min(v_lo * v_lo / (4.0 * r_lo));
            if p_motor.is_finite() && p_batt < p_motor * (1.0 - 1e-9) {
                return Err(FieldError::new(
                    "drivetrain.motor",
                    format!(
                        "battery cannot deliver the motor's {:.1} kW: max {:.1} kW at SOC {}",
                        p_motor / 1e3,
                        p_batt / 1e3,
                        b.soc_min
                    ),
                    p_motor,
                ));
            }
        }
        let ratios = v.transmission.ratios();
        let r = v.body.wheel_radius_m;
        let fd = v.transmission.final_drive_ratio();
        let kmh = |w: f64, i: f64| w / (i * fd) * r * 3.6;
        match &ratios {
            Ratios::Discrete(g) => {
                if v.clutch.is_none() {
                    return Err(FieldError::new(
                        "drivetrain.clutch",
                        "a stepped gearbox needs a launch clutch",
                        "none",
                    ));
                }
                let first = g[0];
                let top = g[g.len() - 1];
                let launch = kmh(engine.min_speed_rad_s(), first);
                if launch > 25.0 {
                    return Err(FieldError::new("drivetrain.transmission.gear_ratios[0]", format!("first gear holds the engine's minimum speed only above {launch:.1} km/h (must be <= 25)"), first));
                }
                let vmax = kmh(engine.max_speed_rad_s(), top);
                if vmax < 50.0 {
                    return Err(FieldError::new(
                        format!("drivetrain.transmission.gear_ratios[{}]", g.len() - 1),
                        format!(
                            "top gear reaches only {vmax:.1} km/h at the engine's maximum speed"
                        ),
                        top,
                    ));
                }
            }
            Ratios::Continuous { max, .. } => {
                let launch = kmh(engine.min_speed_rad_s(), *max);
                if launch > 25.0 {
                    return Err(FieldError::new(
                        "drivetrain.transmission.ratio_max",
                        format!("holds the engine's minimum speed only above {launch:.1} km/h"),
                        max,
                    ));
                }
            }
            _ => {}
        }
        let ool = engine.ool(400, 300);
        Ok(Self {
            name: v.name,
            policy: v.architecture.speed_policy(),
            body: v.body,
            engine,
            ool,
            motor,
            battery,
            ratios,
            engage_wheel_speed_rad_s: v
                .clutch
                .as_ref()
                .map_or(0.0, |c| c.engage_wheel_speed_rad_s()),
            has_clutch: v.clutch.is_some(),
            transmission: v.transmission,
        })
    }

    /// Whether this is a hybrid (motor and battery).
    pub fn is_hybrid(&self) -> bool {
        self.motor.is_some() && self.battery.is_some()
    }

    /// Number of gears of a stepped gearbox (0 for a CVT).
    pub fn n_gears(&self) -> u8 {
        match &self.ratios {
            Ratios::Discrete(g) => u8::try_from(g.len()).unwrap_or(u8::MAX),
            _ => 0,
        }
    }

    /// Gearbox ratio of gear `g` (1-based).
    pub fn gear_ratio(&self, g: u8) -> Option<f64> {
        match &self.ratios {
            Ratios::Discrete(r) if g >= 1 => r.get(usize::from(g) - 1).copied(),
            _ => None,
        }
    }

    /// Inertia on the engine side of the clutch (engine, motor, transmission input parts).
    pub fn shaft_inertia_kg_m2(&self, ratio: f64) -> f64 {
        self.engine.inertia_kg_m2
            + self.motor.as_ref().map_or(0.0, |m| m.inertia_kg_m2)
            + self.transmission.input_inertia_kg_m2(ratio)
    }
}
