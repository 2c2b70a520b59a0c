//! `cargo xtask slurm-selftest`: a real one-node Slurm runs a small sweep.
pub fn run(_keep: bool) -> Result<(), String> {
    Err("not yet".into())
}
