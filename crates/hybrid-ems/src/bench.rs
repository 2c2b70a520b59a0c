//! What `cargo xtask bench` times: the library's parts themselves (building the cost matrix,
//! the DP solve, the forward simulation, the full-throttle run, a sweep's designs), named as
//! in the crates that own them so the bench reads as the code it times. A curated list of the
//! items the bench calls, not the crates: everything else goes through the typed API.

use std::sync::Arc;

/// A preset or vehicle file, assembled (its warnings are the loader's to print; the presets
/// the bench uses have none).
pub fn load(vehicle: &str) -> Result<Arc<::drivetrain::Powertrain>, String> {
    let v = crate::Vehicle::load(vehicle).map_err(|e| e.to_string())?;
    Ok(Arc::clone(&v.car))
}

/// The cycles the bench drives.
pub mod cycles {
    pub use ::cycles::by_name;
}

/// The problem's build and the mode and SOC-dependent optimisers.
pub mod problem {
    pub use ::problem::{
        build, optimize_modes, optimize_soc_dependent, EngineState, GearMode, GearState, ModeSpec,
        Spec,
    };
}

/// The DP solver and its step kernels.
pub mod dp {
    pub use ::dp::{solve, solve_with_kernel, Kernel};
}

/// The model toggles and gear choice.
pub mod drivetrain {
    pub use ::drivetrain::{GearMode, Toggles};
}

/// The online controllers and the forward simulation.
pub mod rules {
    pub use ::rules::{
        controller_by_name_or_path, simulate, AEcms, Controller, Ecms, HondaIma, HorizonDp,
        Prepared, SimOptions, TorqueSplit,
    };
}

/// The full-throttle run.
pub mod performance {
    pub use ::performance::{accelerate, AccelSettings};
}

/// A sweep's designs.
pub mod sweep {
    pub use ::sweep::{Status, Sweep};
}
