//! Physical scaling of a component, as ADVISOR scales its data: an engine to another
//! displacement at equal BMEP, a machine to another rated power by torque scaling, a battery
//! to a number of modules in series. Each kind scales itself (`Engine::scaled` and so on, in
//! the kind's own file); a kind that cannot be scaled so says which scale it refused.

use crate::error::FieldError;
use serde_json::{Map, Value};
use std::fmt;

/// Beyond these factors a scaled map is no longer the measured machine: an error.
pub const FACTOR_LIMITS: (f64, f64) = (0.1, 10.0);
/// Outside these factors a scaled map is a stretch: a warning.
pub const FACTOR_WARN: (f64, f64) = (0.33, 3.0);
/// Most modules in series a battery may be scaled to (2000 V of 1.2 V cells is ~280 modules of 6).
pub const MAX_MODULES: u32 = 1000;

/// One physical scale, as a vehicle file writes it (`{"displacement_l": 1.8}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// An engine to this displacement (l) at equal BMEP.
    DisplacementL(f64),
    /// A machine to this peak mechanical power (W) by torque scaling.
    RatedPowerW(f64),
    /// A battery of this many modules in series of the module the part describes.
    Modules(u32),
}

/// The keys a `scale` object may have, in the order of [`Scale`].
pub const SCALE_KEYS: [&str; 3] = ["displacement_l", "rated_power_w", "modules"];

impl Scale {
    /// The JSON key of this scale.
    pub fn key(&self) -> &'static str {
        match self {
            Scale::DisplacementL(_) => SCALE_KEYS[0],
            Scale::RatedPowerW(_) => SCALE_KEYS[1],
            Scale::Modules(_) => SCALE_KEYS[2],
        }
    }

    /// Reads a `scale` object: exactly one known key with a finite, positive value (a module
    /// count a whole number from 1 to [`MAX_MODULES`]). Paths are relative to the object.
    pub fn from_json(v: &Value) -> Result<Self, FieldError> {
        let obj: &Map<String, Value> = v.as_object().ok_or_else(|| {
            FieldError::new(
                "",
                "must be an object such as {\"rated_power_w\": 50000}",
                v,
            )
        })?;
        if let Some(k) = obj.keys().find(|k| !SCALE_KEYS.contains(&k.as_str())) {
            return Err(FieldError::new(
                k.as_str(),
                format!("unknown scale, expected one of {}", SCALE_KEYS.join(", ")),
                &obj[k],
            ));
        }
        if obj.len() != 1 {
            return Err(FieldError::new(
                "",
                format!("needs exactly one of {}", SCALE_KEYS.join(", ")),
                v,
            ));
        }
        let (k, x) = obj.iter().next().expect("one entry");
        let n = x
            .as_f64()
            .filter(|n| n.is_finite() && *n > 0.0)
            .ok_or_else(|| FieldError::new(k.as_str(), "must be a finite number > 0", x))?;
        Ok(match k.as_str() {
            "displacement_l" => Scale::DisplacementL(n),
            "rated_power_w" => Scale::RatedPowerW(n),
            _ => {
                if n.fract() != 0.0 || n < 1.0 || n > f64::from(MAX_MODULES) {
                    return Err(FieldError::new(
                        k.as_str(),
                        format!("must be a whole number of modules in [1, {MAX_MODULES}]"),
                        x,
                    ));
                }
                Scale::Modules(n as u32)
            }
        })
    }

    /// The error a kind gives for a scale it does not support.
    pub fn refused(&self, kind: &str) -> FieldError {
        FieldError::new(
            self.key(),
            format!("kind {kind} cannot be scaled by {}", self.key()),
            self,
        )
    }
}

impl fmt::Display for Scale {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scale::DisplacementL(x) => write!(f, "{x} l"),
            Scale::RatedPowerW(p) => write!(f, "{p} W"),
            Scale::Modules(n) => write!(f, "{n} modules"),
        }
    }
}

/// A scaled component and the factor its tables were multiplied by.
#[derive(Debug)]
pub struct Scaled<T> {
    /// The scaled component.
    pub part: T,
    /// The factor (new / old): torque for engines and machines, voltage for batteries.
    pub factor: f64,
    /// What was multiplied, in words, for the reader.
    pub what: &'static str,
}

/// Checks a torque factor against [`FACTOR_LIMITS`]: an error naming the limit beyond them.
pub fn check_factor(key: &str, factor: f64) -> Result<f64, FieldError> {
    let (lo, hi) = FACTOR_LIMITS;
    if factor.is_finite() && (lo..=hi).contains(&factor) {
        Ok(factor)
    } else {
        Err(FieldError::new(
            key,
            format!(
                "gives a scale factor outside [{lo}, {hi}], beyond what a scaled map stands for"
            ),
            factor,
        ))
    }
}

/// Multiplies every value.
pub(crate) fn times(xs: &[f64], s: f64) -> Vec<f64> {
    xs.iter().map(|x| x * s).collect()
}

/// Multiplies every cell.
pub(crate) fn times2(rows: &[Vec<f64>], s: f64) -> Vec<Vec<f64>> {
    rows.iter().map(|r| times(r, s)).collect()
}
