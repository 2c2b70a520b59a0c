//! `optimize`'s options as a command line or a keyword call gives them: flat, as typed, with
//! the CLI's defaults; [`OptimizeFlags::request`] checks them in the CLI's order with its
//! messages and gives the typed [`OptimizeRequest`].

use super::{
    check_grid_j, check_pmp, DpOptions, EngineStateOptions, GearStateOptions, Method, ModeOptions,
    OptimizeRequest, PmpOptions,
};
use crate::options::parse_overrides;
use crate::{defaults, EngineSpeedMode, Error, GearMode, Model, Result};

/// Why `--export-cost-matrix` is refused with mode states.
pub(crate) const EXPORT_WITH_MODES: &str =
    "--export-cost-matrix writes the one-state matrix: not with --engine-state or --gear-state";

/// Every option of `optimize` as given; `Default` is the CLI's.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeFlags {
    /// `--model`: a thesis model, I–XI.
    pub model: String,
    /// `--eta-s`: the constant battery + motor efficiency of model VI.
    pub eta_s: Option<f64>,
    /// `--grid-j`: the energy grid step (J).
    pub grid_j: f64,
    /// `--gear`: `cycle` or `optimal`.
    pub gear: String,
    /// `--engine-speed`: `ool` or `optimal`.
    pub engine_speed: String,
    /// `--engine-off`.
    pub engine_off: bool,
    /// `--set NAME=on|off`, each as given.
    pub set: Vec<String>,
    /// `--best-effort`.
    pub best_effort: bool,
    /// The engine and the gear as DP states.
    pub modes: ModeFlags,
    /// `--method`: `dp` or `pmp`.
    pub method: String,
    /// `--soc-tol` (PMP).
    pub soc_tol: Option<f64>,
    /// `--s-max-g-per-j` (PMP).
    pub s_max_g_per_j: Option<f64>,
    /// Whether `--export-cost-matrix` is given.
    pub export_cost_matrix: bool,
    /// Whether `--trajectory` is given (PMP makes its per-step CSV only then).
    pub trajectory: bool,
}

impl Default for OptimizeFlags {
    fn default() -> Self {
        Self {
            model: defaults::MODEL.into(),
            eta_s: None,
            grid_j: defaults::GRID_J,
            gear: defaults::GEAR.into(),
            engine_speed: defaults::ENGINE_SPEED.into(),
            engine_off: false,
            set: Vec::new(),
            best_effort: false,
            modes: ModeFlags::default(),
            method: defaults::METHOD.into(),
            soc_tol: None,
            s_max_g_per_j: None,
            export_cost_matrix: false,
            trajectory: false,
        }
    }
}

/// `--engine-state`, `--gear-state` and their options, as given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeFlags {
    /// `--engine-state`.
    pub engine_state: bool,
    /// `--start-cost-g`.
    pub start_cost_g: Option<f64>,
    /// `--min-on-s`.
    pub min_on_s: Option<usize>,
    /// `--min-off-s`.
    pub min_off_s: Option<usize>,
    /// `--gear-state`.
    pub gear_state: bool,
    /// `--shift-cost-g`.
    pub shift_cost_g: Option<f64>,
    /// `--adjacent-shifts`.
    pub adjacent_shifts: bool,
}

impl ModeFlags {
    /// Whether any state beyond the battery energy is asked for.
    pub fn active(&self) -> bool {
        self.engine_state || self.gear_state
    }
}

/// The parts every method shares, checked in the CLI's order.
struct Common {
    model: Model,
    set: Vec<crate::Override>,
    gear: GearMode,
    engine_speed: EngineSpeedMode,
}

impl OptimizeFlags {
    /// The typed request; the first option that is wrong (in the order the CLI checks
    /// them: the method and the other method's options, the model, `--eta-s`, `--set`,
    /// `--grid-j`, `--gear`, `--engine-speed`) is the error.
    pub fn request(&self) -> Result<OptimizeRequest> {
        let method = match self.method.trim().to_ascii_lowercase().as_str() {
            "dp" => {
                if self.soc_tol.is_some() || self.s_max_g_per_j.is_some() {
                    return Err(Error::Option(
                        "--soc-tol and --s-max-g-per-j apply only to --method pmp".into(),
                    ));
                }
                None
            }
            "pmp" => {
                self.refuse_dp_options()?;
                let p = PmpOptions {
                    soc_tol: self.soc_tol.unwrap_or(defaults::SOC_TOL),
                    s_max_g_per_j: self.s_max_g_per_j.unwrap_or(defaults::S_MAX_G_PER_J),
                    trajectory: self.trajectory,
                };
                check_pmp(&p)?;
                Some(Method::Pmp(p))
            }
            m => {
                return Err(Error::Option(format!(
                    "--method: must be `dp` or `pmp`, got `{m}`"
                )))
            }
        };
        let c = self.common()?;
        let method = match method {
            Some(pmp) => pmp,
            None if self.modes.active() => {
                if self.export_cost_matrix {
                    return Err(Error::Option(EXPORT_WITH_MODES.into()));
                }
                Method::DpModes(self.mode_options(c.gear))
            }
            None => Method::Dp(DpOptions {
                grid_j: self.grid_j,
                gear: c.gear,
                cost_matrix: self.export_cost_matrix,
            }),
        };
        Ok(OptimizeRequest {
            model: c.model,
            label: Some(self.model.clone()),
            engine_off: self.engine_off,
            set: c.set,
            engine_speed: c.engine_speed,
            best_effort: self.best_effort,
            method,
        })
    }

    fn common(&self) -> Result<Common> {
        let model = Model::parse_with_eta(&self.model, self.eta_s)?;
        let set = parse_overrides(&self.set, self.engine_off)?;
        check_grid_j(self.grid_j)?;
        Ok(Common {
            model,
            set,
            gear: self.gear.parse()?,
            engine_speed: self.engine_speed.parse()?,
        })
    }

    fn mode_options(&self, gear: GearMode) -> ModeOptions {
        let m = &self.modes;
        ModeOptions {
            grid_j: self.grid_j,
            gear,
            engine: m.engine_state.then_some(EngineStateOptions {
                start_cost_g: m.start_cost_g,
                min_on_s: m.min_on_s,
                min_off_s: m.min_off_s,
            }),
            gear_state: m.gear_state.then_some(GearStateOptions {
                shift_cost_g: m.shift_cost_g,
                adjacent_only: m.adjacent_shifts,
            }),
        }
    }

    /// The DP options PMP has no use for, named in the error.
    fn refuse_dp_options(&self) -> Result<()> {
        let mut bad = Vec::new();
        if self.grid_j != defaults::GRID_J {
            bad.push("--grid-j (PMP has no energy grid: it tries 41 machine powers per step)");
        }
        if self.export_cost_matrix {
            bad.push("--export-cost-matrix (PMP builds no cost matrix)");
        }
        if self.gear.trim() != "cycle" {
            bad.push("--gear (PMP drives the cycle's prescribed gears, as the controllers do)");
        }
        if self.modes.active() {
            bad.push("--engine-state / --gear-state (states of the DP's grid)");
        }
        if self.eta_s.is_some() || self.model.trim().eq_ignore_ascii_case("VI") {
            bad.push("--model VI / --eta-s (a constant η_s is the DP's model only)");
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(Error::Option(format!(
                "--method pmp: does not apply: {}",
                bad.join("; ")
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_model_v_on_the_100_j_grid() {
        let r = OptimizeFlags::default().request().unwrap();
        assert_eq!(
            r,
            OptimizeRequest {
                label: Some("V".into()),
                ..OptimizeRequest::default()
            }
        );
    }

    #[test]
    fn the_first_wrong_option_in_the_clis_order_is_the_error() {
        let f = |g: &dyn Fn(&mut OptimizeFlags)| {
            let mut o = OptimizeFlags::default();
            g(&mut o);
            o.request().unwrap_err().to_string()
        };
        let e = f(&|o| {
            o.method = "foo".into();
            o.model = "XII".into();
        });
        assert_eq!(e, "--method: must be `dp` or `pmp`, got `foo`");
        let e = f(&|o| {
            o.model = "XII".into();
            o.gear = "best".into();
        });
        assert!(e.starts_with("--model: unknown model `XII`"), "{e}");
        let e = f(&|o| {
            o.method = "pmp".into();
            o.grid_j = 50.0;
            o.modes.engine_state = true;
        });
        assert!(
            e.starts_with("--method pmp: does not apply: --grid-j"),
            "{e}"
        );
        assert!(e.contains("; --engine-state / --gear-state"), "{e}");
        let e = f(&|o| {
            o.modes.gear_state = true;
            o.export_cost_matrix = true;
        });
        assert_eq!(e, EXPORT_WITH_MODES);
    }

    #[test]
    fn mode_states_and_pmp_become_their_methods() {
        let mut o = OptimizeFlags::default();
        o.modes.gear_state = true;
        o.modes.adjacent_shifts = true;
        let r = o.request().unwrap();
        assert_eq!(r.method.gear(), GearMode::Optimal);
        assert!(
            matches!(r.method, Method::DpModes(ModeOptions { gear_state: Some(g), .. }) if g.adjacent_only)
        );
        let p = OptimizeFlags {
            method: "PMP".into(),
            ..OptimizeFlags::default()
        };
        assert_eq!(
            p.request().unwrap().method,
            Method::Pmp(PmpOptions::default())
        );
    }
}
