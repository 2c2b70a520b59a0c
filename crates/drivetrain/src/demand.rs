//! What one cycle step asks of the shaft: wheel power with lumped inertia, clutch state,
//! transmission and slip losses, the braking split and engine drag (thesis eq. 2.6, 2.30–2.33).

use crate::model::Toggles;
use crate::powertrain::Powertrain;
use crate::StepError;
use components::MotorAtSpeed;
use cycles::Step;
use serde::Serialize;

/// State of the launch clutch over a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ClutchState {
    /// Disengaged: standstill, neutral, or braking below the engagement speed.
    Open,
    /// Slipping at launch: the shaft is held at idle speed while the wheels turn slower.
    Slipping,
    /// Engaged.
    Closed,
}

/// One step's demand on the shaft for one gear (or CVT ratio); independent of the control.
#[derive(Debug, Clone)]
pub struct Demand {
    /// Step index.
    pub k: usize,
    /// Mean speed over the step.
    pub speed_m_s: f64,
    /// Acceleration over the step.
    pub accel_m_s2: f64,
    /// Gear (1-based), 0 when none is engaged or for a CVT.
    pub gear: u8,
    /// Gearbox ratio in use (0 when open).
    pub ratio: f64,
    /// Power at the wheels incl. lumped rotating inertia (> 0 driving).
    pub wheel_w: f64,
    /// Wheel speed.
    pub wheel_speed_rad_s: f64,
    /// Speed of engine and motor while the engine runs (idle speed when the clutch is open).
    pub shaft_speed_rad_s: f64,
    /// Clutch state.
    pub clutch: ClutchState,
    /// Power the engine and motor together must put on the shaft (< 0: braking power the
    /// motor may take back).
    pub shaft_demand_w: f64,
    /// Gearbox and final-drive loss.
    pub transmission_loss_w: f64,
    /// Clutch slip loss.
    pub clutch_loss_w: f64,
    /// Braking power absorbed by engine drag.
    pub drag_w: f64,
    /// Braking power taken by the friction brakes at the wheels before the drivetrain.
    pub wheel_brake_w: f64,
    /// Auxiliary load on the battery bus (hybrid).
    pub aux_electric_w: f64,
    /// Auxiliary load on the crank (conventional), included in `shaft_demand_w`.
    pub aux_shaft_w: f64,
    /// Whether the wheels brake (wheel power < 0 while moving).
    pub braking: bool,
    /// Whether the car stands still.
    pub standstill: bool,
    /// The motor prepared at the shaft speed (hybrid with motor losses on).
    pub motor_at: Option<MotorAtSpeed>,
}

impl Powertrain {
    /// The demand of `step` with gear `gear` (ratio from the gearbox) or a CVT `ratio`;
    /// `None` for the clutch open (neutral). Errors name the step and the limit.
    pub fn demand(
        &self,
        step: &Step,
        engaged: Option<(u8, f64)>,
        t: &Toggles,
    ) -> Result<Demand, StepError> {
        let b = &self.body;
        let r = b.wheel_radius_m;
        let fd = self.transmission.final_drive_ratio();
        let v = step.speed_m_s;
        let a = step.accel_m_s2;
        let w_wheel = v / r;
        let standstill = step.is_standstill();
        let load = b.road_load_n(v, step.grade);
        let wheel_power = |shaft_inertia: f64, ratio: f64| {
            let m_rot = (b.wheel_inertia_kg_m2 + shaft_inertia * (ratio * fd).powi(2)) / (r * r);
            ((b.mass_kg + m_rot) * a + load) * v
        };
        let hybrid = self.is_hybrid();
        let aux = if t.auxiliaries { b.aux_power_w } else { 0.0 };
        let (aux_electric_w, aux_shaft_w) = if hybrid { (aux, 0.0) } else { (0.0, aux) };
        let idle = self.engine.idle_speed_rad_s;
        let mut d = Demand {
            k: step.k,
            speed_m_s: v,
            accel_m_s2: a,
            gear: 0,
            ratio: 0.0,
            wheel_w: 0.0,
            wheel_speed_rad_s: w_wheel,
            shaft_speed_rad_s: idle,
            clutch: ClutchState::Open,
            shaft_demand_w: aux_shaft_w,
            transmission_loss_w: 0.0,
            clutch_loss_w: 0.0,
            drag_w: 0.0,
            wheel_brake_w: 0.0,
            aux_electric_w,
            aux_shaft_w,
            braking: false,
            standstill,
            motor_at: None,
        };
        let Some((gear, ratio)) = engaged.filter(|_| !standstill) else {
            // Neutral: the wheels alone; any positive demand cannot be met.
            d.wheel_w = if standstill {
                0.0
            } else {
                wheel_power(0.0, 0.0)
            };
            if d.wheel_w > 1e-9 {
                return Err(StepError::Neutral {
                    k: step.k,
                    wheel_w: d.wheel_w,
                });
            }
            d.wheel_brake_w = -d.wheel_w;
            d.braking = d.wheel_w < 0.0;
            return self.finish(d, t);
        };
        d.gear = gear;
        d.ratio = ratio;
        let w_shaft = w_wheel * ratio * fd;
        let j_shaft = self.shaft_inertia_kg_m2(ratio);
        let p_closed = wheel_power(j_shaft, ratio);
        if p_closed > 0.0 {
            let below = w_wheel < self.engage_wheel_speed_rad_s || w_shaft < idle;
            if below && self.has_clutch {
                // Launch: the engine side runs at idle speed and does not follow the wheels.
                let p = wheel_power(0.0, ratio);
                let p_in =
                    self.transmission
                        .input_power_w(p, w_shaft, ratio, t.transmission_losses);
                let torque = p_in / w_shaft.max(1e-9);
                let held = w_shaft.max(idle);
                d.clutch = ClutchState::Slipping;
                d.wheel_w = p;
                d.transmission_loss_w = p_in - p;
                d.clutch_loss_w = if t.clutch_slip {
                    torque * (held - w_shaft)
                } else {
                    0.0
                };
                d.shaft_speed_rad_s = held;
                d.shaft_demand_w = p_in + d.clutch_loss_w + aux_shaft_w;
            } else {
                let p_in = self.transmission.input_power_w(
                    p_closed,
                    w_shaft,
                    ratio,
                    t.transmission_losses,
                );
                d.clutch = ClutchState::Closed;
                d.wheel_w = p_closed;
                d.transmission_loss_w = p_in - p_closed;
                d.shaft_speed_rad_s = w_shaft;
                d.shaft_demand_w = p_in + aux_shaft_w;
            }
        } else if (w_wheel < self.engage_wheel_speed_rad_s
            || w_shaft < self.engine.min_speed_rad_s())
            && self.has_clutch
        {
            // Braking this slowly the driver declutches: the engine idles on its own.
            d.wheel_w = wheel_power(0.0, ratio);
            d.wheel_brake_w = -d.wheel_w;
            d.braking = true;
        } else {
            d.clutch = ClutchState::Closed;
            d.braking = true;
            d.wheel_w = p_closed;
            d.shaft_speed_rad_s = w_shaft;
            // A hybrid may send only `ber_fraction` back through the drivetrain (axle
            // stability); a conventional car's closed clutch lets drag and the crank's
            // auxiliaries take what they can, the friction brakes the rest.
            let ber = if !hybrid {
                1.0
            } else if t.ber {
                b.ber_fraction
            } else {
                0.0
            };
            let drag = if t.engine_drag {
                self.engine.drag_torque_nm(w_shaft, true) * w_shaft
            } else {
                0.0
            };
            let trans = |p: f64| {
                self.transmission
                    .input_power_w(p, w_shaft, ratio, t.transmission_losses)
            };
            let mut through = ber * p_closed;
            let mut shaft_in = trans(through);
            let cap = aux_shaft_w + drag;
            if !hybrid && shaft_in < 0.0 && -shaft_in > cap {
                through *= cap / -shaft_in;
                shaft_in = trans(through);
            }
            d.wheel_brake_w = through - p_closed;
            d.transmission_loss_w = shaft_in - through;
            let to_aux = (-shaft_in).clamp(0.0, aux_shaft_w);
            d.drag_w = (-shaft_in - to_aux).clamp(0.0, drag);
            d.shaft_demand_w = shaft_in + d.drag_w + aux_shaft_w;
        }
        if d.shaft_speed_rad_s > self.engine.max_speed_rad_s() {
            return Err(StepError::Overspeed {
                k: step.k,
                gear,
                speed_rad_s: d.shaft_speed_rad_s,
                max_rad_s: self.engine.max_speed_rad_s(),
            });
        }
        self.finish(d, t)
    }

    fn finish(&self, mut d: Demand, t: &Toggles) -> Result<Demand, StepError> {
        if let (Some(m), true) = (
            &self.motor,
            t.motor_efficiency && t.constant_eta_s.is_none(),
        ) {
            d.motor_at = m.at_speed(d.shaft_speed_rad_s, true).ok();
        }
        Ok(d)
    }
}
