//! Validation errors that name the JSON path, the rule and the offending value.

use std::fmt;

/// One violated rule in a component description.
///
/// `path` is relative to the component (`fuel_map_g_s[3][7]`) until a caller that knows where
/// the component sits prefixes it (`engine.fuel_map_g_s[3][7]`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {rule}, got {value}")]
pub struct FieldError {
    /// JSON path of the field, e.g. `engine.fuel_map_g_s[3][7]`.
    pub path: String,
    /// The rule in words, e.g. `fuel rate must be finite and >= 0`.
    pub rule: String,
    /// The value that broke it, as text.
    pub value: String,
}

impl FieldError {
    /// A new error at `path`.
    pub fn new(path: impl Into<String>, rule: impl Into<String>, value: impl fmt::Display) -> Self {
        Self {
            path: path.into(),
            rule: interp::Shown::tidy_numbers(&rule.into()),
            value: interp::Shown::tidy(&value.to_string()),
        }
    }

    /// The same error one level further out: `prefix.path`.
    #[must_use]
    pub fn within(mut self, prefix: &str) -> Self {
        if prefix.is_empty() {
            return self;
        }
        self.path = if self.path.is_empty() {
            prefix.to_string()
        } else if self.path.starts_with('[') {
            format!("{prefix}{}", self.path)
        } else {
            format!("{prefix}.{}", self.path)
        };
        self
    }
}

/// Checks shared by every component kind. Each returns the first violation.
pub mod check {
    use super::FieldError;

    /// `x` must be finite and strictly positive.
    pub fn positive(path: &str, x: f64) -> Result<(), FieldError> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(FieldError::new(path, "must be finite and > 0", x))
        }
    }

    /// `x` must be finite and >= 0.
    pub fn non_negative(path: &str, x: f64) -> Result<(), FieldError> {
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err(FieldError::new(path, "must be finite and >= 0", x))
        }
    }

    /// `x` must be finite.
    pub fn finite(path: &str, x: f64) -> Result<(), FieldError> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(FieldError::new(path, "must be finite", x))
        }
    }

    /// An efficiency must lie in (0, 1].
    pub fn efficiency(path: &str, x: f64) -> Result<(), FieldError> {
        if x.is_finite() && x > 0.0 && x <= 1.0 {
            Ok(())
        } else {
            Err(FieldError::new(path, "efficiency must be in (0, 1]", x))
        }
    }

    /// `x` must lie in the closed interval `[lo, hi]`.
    pub fn within(path: &str, x: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(())
        } else {
            Err(FieldError::new(path, format!("must be in [{lo}, {hi}]"), x))
        }
    }

    /// `x` must lie in the plausible range `[lo, hi]` (in `unit`): beyond it a value is a typo
    /// or a unit mix-up, and downstream arithmetic would give nonsense (inf, NaN) instead of
    /// an error. The message gives the range and its unit.
    pub fn range(path: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(())
        } else {
            Err(FieldError::new(
                path,
                format!("must be in the plausible range [{lo}, {hi}] {unit}")
                    .trim_end()
                    .to_string(),
                x,
            ))
        }
    }

    /// `x` must be > 0 and at most the plausible `hi` (in `unit`).
    pub fn positive_up_to(path: &str, x: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
        if x.is_finite() && x > 0.0 && x <= hi {
            Ok(())
        } else {
            Err(FieldError::new(
                path,
                format!("must be in the plausible range (0, {hi}] {unit}")
                    .trim_end()
                    .to_string(),
                x,
            ))
        }
    }

    /// Every entry of `xs` by [`range`], its index in the path.
    pub fn all_in(path: &str, xs: &[f64], lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
        for (i, x) in xs.iter().enumerate() {
            range(&format!("{path}[{i}]"), *x, lo, hi, unit)?;
        }
        Ok(())
    }

    /// Breakpoints: at least two, finite, strictly increasing.
    pub fn breakpoints(path: &str, xs: &[f64]) -> Result<(), FieldError> {
        if xs.len() < 2 {
            return Err(FieldError::new(
                path,
                "needs at least 2 breakpoints",
                format!("{} values", xs.len()),
            ));
        }
        for (i, x) in xs.iter().enumerate() {
            finite(&format!("{path}[{i}]"), *x)?;
            if i > 0 && *x <= xs[i - 1] {
                return Err(FieldError::new(
                    format!("{path}[{i}]"),
                    format!(
                        "breakpoints must be strictly increasing (previous is {})",
                        interp::Shown(xs[i - 1])
                    ),
                    x,
                ));
            }
        }
        Ok(())
    }

    /// A vector must have exactly `n` entries (one per breakpoint of `of`).
    pub fn len(path: &str, got: usize, n: usize, of: &str) -> Result<(), FieldError> {
        if got == n {
            Ok(())
        } else {
            Err(FieldError::new(
                path,
                format!("needs one value per {of} ({n})"),
                format!("{got} values"),
            ))
        }
    }
}

/// serde's message on a JSON file, reworded where it misleads: an object that names its kind
/// twice (`"type"` repeated) reads to serde as "unknown field `type`", since the first `type`
/// chose the kind and no kind has a field of that name.
pub fn serde_message(message: &str) -> String {
    match message.strip_prefix("unknown field `type`") {
        Some(rest) => {
            let at = rest.find(" at line").map_or("", |i| &rest[i..]);
            format!("duplicate key `type` (an object names its kind once){at}")
        }
        None => message.to_string(),
    }
}
