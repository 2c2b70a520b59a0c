//! An online controller: a built-in one, one read from JSON (what `derive` writes), or an
//! equivalent-consumption one priced by a costate.

use crate::{settings, Result};
use serde_json::{json, Value};

/// Built-in controller names ([`Controller::load`] takes them).
pub const CONTROLLER_NAMES: [&str; 6] = rules::CONTROLLER_NAMES;

/// A validated controller, ready to decide a cycle's steps.
#[derive(Debug, Clone)]
pub struct Controller(pub(crate) Box<dyn rules::Controller>);

impl Controller {
    /// What the CLI's `--controller` takes: a built-in name ([`CONTROLLER_NAMES`]; `_` for
    /// `-` works), else a controller JSON file.
    pub fn load(name_or_path: &str) -> Result<Self> {
        Ok(Self(rules::controller_by_name_or_path(name_or_path)?))
    }

    /// A controller from its JSON (`{"type": "ecms", ...}`).
    pub fn from_json(text: &str) -> Result<Self> {
        Ok(Self(rules::controller_from_json(text)?))
    }

    /// ECMS with the equivalence factor `s` (g/J), e.g. a DP costate
    /// ([`equivalence_from_dp`](crate::equivalence_from_dp)).
    pub fn ecms(s_g_per_j: f64) -> Self {
        Self(Box::new(rules::Ecms {
            equivalence_g_per_j: s_g_per_j,
        }))
    }

    /// Adaptive ECMS starting from the factor `s0` (g/J).
    pub fn a_ecms(s0_g_per_j: f64) -> Self {
        Self(Box::new(rules::AEcms::new(s0_g_per_j)))
    }

    /// Honda's production IMA strategy (thesis App. C).
    pub fn honda_ima() -> Self {
        Self(Box::new(rules::HondaIma::default()))
    }

    /// The default derived torque split.
    pub fn torque_split() -> Self {
        Self(Box::new(rules::TorqueSplit::default()))
    }

    /// The controller's JSON, pretty (what `derive --out` writes).
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(&self.0)?)
    }

    /// Its kind's JSON tag.
    pub fn tag(&self) -> &'static str {
        self.0.tag()
    }

    /// Its rules in words.
    pub fn describe(&self) -> String {
        self.0.describe()
    }
}

/// A controller as a run is given it, and as its settings name it.
#[derive(Debug, Clone)]
pub enum ControllerChoice {
    /// What the CLI's `--controller` takes: a built-in name, else a file (hashed in the
    /// settings).
    Named(String),
    /// Controller JSON text (a Python dict, what `derive` returned).
    Json(String),
    /// A controller at hand (a derived one, an ECMS), named in the settings by the hash of
    /// its JSON.
    Given(Controller),
}

impl ControllerChoice {
    /// The controller and what the settings say of it.
    pub(crate) fn resolve(&self) -> Result<(Controller, Value)> {
        Ok(match self {
            ControllerChoice::Named(name) => (Controller::load(name)?, named_settings(name)),
            ControllerChoice::Json(text) => (
                Controller::from_json(text)?,
                json!({"json": settings::sha256(text.as_bytes())}),
            ),
            ControllerChoice::Given(c) => {
                let text = c.to_json()?;
                (
                    c.clone(),
                    json!({"json": settings::sha256(text.as_bytes())}),
                )
            }
        })
    }
}

/// A controller as given: a built-in name, or a file with its hash.
fn named_settings(given: &str) -> Value {
    if rules::CONTROLLER_NAMES.contains(&given) {
        return json!({ "built_in": given });
    }
    match std::fs::read(given) {
        Ok(bytes) => json!({"file": given, "sha256": settings::sha256(&bytes)}),
        Err(_) => json!({ "file": given }),
    }
}
