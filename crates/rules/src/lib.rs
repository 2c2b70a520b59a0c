//! rules crate.
