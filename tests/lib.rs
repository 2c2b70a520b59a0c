//! Shared helpers for the integration tests: where the repository and `../shared` live.
