//! The methods of a sweep made ready to run: a DP spec, or a controller with its model.

use crate::file::{ControllerMethod, DpMethod, Method};
use crate::setup::{relative, sha256};
use drivetrain::{GearMode, Toggles};
use serde_json::Value;
use std::path::Path;

/// Where a controller comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A built-in name.
    Builtin(String),
    /// A controller file's JSON text.
    Json(String),
}

/// One method, checked and ready.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// The DP optimum.
    Dp {
        /// Row label.
        label: String,
        /// Model name.
        model: String,
        /// The problem spec.
        spec: problem::Spec,
    },
    /// A controller driven forward.
    Controller {
        /// Row label.
        label: String,
        /// The controller.
        source: Source,
        /// The model's toggles.
        toggles: Toggles,
        /// Repeats and best effort.
        opts: rules::SimOptions,
    },
}

impl Plan {
    /// Its row label.
    pub fn label(&self) -> &str {
        match self {
            Plan::Dp { label, .. } | Plan::Controller { label, .. } => label,
        }
    }

    /// What identifies its inputs beyond the sweep file: a controller file's hash.
    pub fn source_sha256(&self) -> String {
        match self {
            Plan::Dp { .. }
            | Plan::Controller {
                source: Source::Builtin(_),
                ..
            } => String::new(),
            Plan::Controller {
                source: Source::Json(t),
                ..
            } => sha256(t.as_bytes()),
        }
    }

    /// A fresh controller (controllers keep state over a run).
    pub fn controller(src: &Source) -> Result<Box<dyn rules::Controller>, String> {
        match src {
            Source::Builtin(n) => rules::controller_by_name_or_path(n),
            Source::Json(t) => rules::controller_from_json(t),
        }
        .map_err(|e| e.to_string())
    }
}

fn model(name: &str) -> Result<Toggles, String> {
    Toggles::model(name).ok_or_else(|| {
        format!(
            "model: unknown model `{name}` (known: {})",
            Toggles::MODELS.join(", ")
        )
    })
}

/// The model's toggles with `set` applied (a toggle is any boolean field of [`Toggles`]).
fn toggles(m: &DpMethod) -> Result<Toggles, String> {
    let mut t = model(&m.model)?;
    let is_vi = m.model.trim().eq_ignore_ascii_case("VI");
    match (m.eta_s, is_vi) {
        (Some(e), true) if (0.0..=1.0).contains(&e) => t.constant_eta_s = Some(e),
        (Some(e), true) => {
            return Err(format!(
                "eta_s: must be in [0, 1], got {}",
                interp::Shown(e)
            ))
        }
        (Some(_), false) => return Err("eta_s: only model VI takes it".into()),
        (None, true) => return Err("eta_s: model VI needs it".into()),
        (None, false) => {}
    }
    let mut v = serde_json::to_value(t).map_err(|e| e.to_string())?;
    for (name, on) in &m.set {
        match v.get_mut(name) {
            Some(slot @ Value::Bool(_)) => *slot = Value::Bool(*on),
            _ => {
                let names: Vec<String> = v
                    .as_object()
                    .map(|o| {
                        o.iter()
                            .filter(|(_, x)| x.is_boolean())
                            .map(|(k, _)| k.clone())
                            .collect()
                    })
                    .unwrap_or_default();
                return Err(format!(
                    "set.{name}: not a toggle (toggles: {})",
                    names.join(", ")
                ));
            }
        }
    }
    serde_json::from_value(v).map_err(|e| e.to_string())
}

fn dp(m: &DpMethod) -> Result<Plan, String> {
    if !(m.grid_j.is_finite() && (1.0..=1e6).contains(&m.grid_j)) {
        return Err(format!(
            "grid_j: must be 1 to 1e6 J, got {}",
            interp::Shown(m.grid_j)
        ));
    }
    let gear = match m.gear.as_str() {
        "cycle" => GearMode::Cycle,
        "optimal" => GearMode::Optimal,
        g => return Err(format!("gear: `cycle` or `optimal`, got `{g}`")),
    };
    Ok(Plan::Dp {
        label: Method::Dp(m.clone()).label(),
        model: m.model.trim().to_string(),
        spec: problem::Spec {
            toggles: toggles(m)?,
            grid_j: m.grid_j,
            gear,
            best_effort: m.best_effort,
        },
    })
}

fn controller(c: &ControllerMethod, dir: &Path) -> Result<Plan, String> {
    let builtin = rules::CONTROLLER_NAMES
        .iter()
        .any(|n| *n == c.controller.trim().to_ascii_lowercase().replace('_', "-"));
    let source = if builtin {
        Source::Builtin(c.controller.clone())
    } else {
        let path = relative(dir, &c.controller);
        if !path.exists() {
            return Err(format!(
                "controller: `{}` is neither built in ({}) nor a file ({} does not exist)",
                c.controller,
                rules::CONTROLLER_NAMES.join(", "),
                path.display()
            ));
        }
        let text = drivetrain::read_text(&path).map_err(|e| format!("controller: {e}"))?;
        Source::Json(text)
    };
    Plan::controller(&source).map_err(|e| format!("controller: {e}"))?;
    if !(1..=100).contains(&c.repeat) {
        return Err(format!("repeat: must be 1 to 100, got {}", c.repeat));
    }
    Ok(Plan::Controller {
        label: Method::Controller(c.clone()).label(),
        source,
        toggles: model(&c.model)?,
        opts: rules::SimOptions {
            repeat: c.repeat,
            soc0: None,
            best_effort: c.best_effort,
        },
    })
}

/// Every method checked; an error names `methods[i]` and the field.
pub fn plans(methods: &[Method], dir: &Path) -> Result<Vec<Plan>, (String, String)> {
    if methods.is_empty() {
        return Err(("methods".into(), "no methods: give at least one".into()));
    }
    let mut out: Vec<Plan> = Vec::new();
    for (i, m) in methods.iter().enumerate() {
        let f = format!("methods[{i}]");
        let plan = match m {
            Method::Dp(d) => dp(d),
            Method::Controller(c) => controller(c, dir),
        }
        .map_err(|e| (f.clone(), e))?;
        if out.iter().any(|p| p.label() == plan.label()) {
            return Err((
                f,
                format!(
                    "label `{}` is taken by another method: give a `label`",
                    plan.label()
                ),
            ));
        }
        out.push(plan);
    }
    Ok(out)
}
