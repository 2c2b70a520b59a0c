//! A controller from a command-line argument: a built-in name or a JSON file.

use crate::controller::Controller;
use crate::error::RulesError;
use crate::power_split::PowerSplit;
use crate::sustain::ChargeSustaining;
use crate::torque_split::TorqueSplit;
use std::path::Path;

/// Built-in names [`controller_by_name_or_path`] knows.
pub const CONTROLLER_NAMES: [&str; 6] = [
    "power-split",
    "torque-split",
    "power-split-cs",
    "torque-split-cs",
    "ths",
    "honda-ima",
];

/// `power-split` (the thesis's table), `torque-split` (the default derived table), either
/// with `-cs` for the charge-sustaining guard around it (`_` works for `-`), `ths` (the
/// Prius's own strategy as ADVISOR models it), `honda-ima` (Honda's production strategy,
/// thesis App. C), else a JSON file
/// such as the `rules.json` that `derive` writes. A built-in name wins over a file of that
/// name; write `./power-split` for the file. The controller is validated.
///
/// ```
/// let c = rules::controller_by_name_or_path("torque-split-cs").unwrap();
/// assert_eq!(c.tag(), "charge_sustaining");
/// ```
pub fn controller_by_name_or_path(arg: &str) -> Result<Box<dyn Controller>, RulesError> {
    let c: Box<dyn Controller> = match arg.trim().to_ascii_lowercase().replace('_', "-").as_str() {
        "power-split" => Box::new(PowerSplit::default()),
        "torque-split" => Box::new(TorqueSplit::default()),
        "power-split-cs" => Box::new(ChargeSustaining::new(Box::new(PowerSplit::default()))),
        "torque-split-cs" => Box::new(ChargeSustaining::new(Box::new(TorqueSplit::default()))),
        "ths" => Box::new(crate::ths::Ths::default()),
        "honda-ima" => Box::new(crate::honda::HondaIma::default()),
        _ => {
            let path = Path::new(arg);
            let load = |detail: String| RulesError::Load {
                origin: arg.to_string(),
                detail,
            };
            if !path.exists() {
                return Err(load(format!(
                    "no such file, and not a built-in controller ({})",
                    CONTROLLER_NAMES.join(", ")
                )));
            }
            let text = drivetrain::read_text(path).map_err(|e| load(e.detail()))?;
            drivetrain::expect_json(arg, &text).map_err(|e| load(e.detail()))?;
            controller_from_json(&text).map_err(|e| match e {
                RulesError::Load { detail, .. } => load(detail),
                other => other,
            })?
        }
    };
    c.validate()?;
    Ok(c)
}

/// A controller from JSON text (`{"type": "power_split", ...}`), validated.
pub fn controller_from_json(text: &str) -> Result<Box<dyn Controller>, RulesError> {
    let c: Box<dyn Controller> = serde_json::from_str(text).map_err(|e| RulesError::Load {
        origin: "JSON".to_string(),
        detail: components::serde_message(&e.to_string()),
    })?;
    c.validate()?;
    Ok(c)
}
