//! problem crate.
