//! How a number is shown in a message: the value a user gave, echoed so that it can be read.

use std::fmt;

/// A number as a message shows it: as Rust writes it (the shortest text that reads back as
/// the same double, `0.25`, `745`) where that is short, in scientific notation otherwise
/// (`1e300` rather than 301 digits, `1e-320` rather than 320 zeros).
///
/// ```
/// use interp::Shown;
/// assert_eq!(Shown(745.0).to_string(), "745");
/// assert_eq!(Shown(0.0125).to_string(), "0.0125");
/// assert_eq!(Shown(1e300).to_string(), "1e300");
/// assert_eq!(Shown(-2.5e-9).to_string(), "-2.5e-9");
/// assert_eq!(Shown(f64::NAN).to_string(), "NaN");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

/// Magnitudes written out in full: below them a number has many leading zeros, from the
/// upper one on many trailing digits.
const PLAIN: std::ops::Range<f64> = 1e-4..1e15;

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || PLAIN.contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

impl Shown {
    /// `x` with `decimals` decimals where that is short (`35.000`), else as [`Shown`].
    pub fn fixed(x: f64, decimals: usize) -> String {
        if x.abs() < PLAIN.end {
            format!("{x:.decimals$}")
        } else {
            Shown(x).to_string()
        }
    }

    /// Every number written out in `text` that [`Shown`] writes shorter, rewritten so
    /// (`must be in [1e155, 680.6784]`); the rest of the text unchanged. For rules whose
    /// bounds were formatted before they reached a message.
    ///
    /// ```
    /// use interp::Shown;
    /// let long = format!("must be in [{}, 680.6784]", 1e155);
    /// assert_eq!(Shown::tidy_numbers(&long), "must be in [1e155, 680.6784]");
    /// assert_eq!(Shown::tidy_numbers("[0.5, 12] m²"), "[0.5, 12] m²");
    /// ```
    pub fn tidy_numbers(text: &str) -> String {
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
            out.push_str(&rest[..start]);
            let tail = &rest[start..];
            let len = tail
                .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                .unwrap_or(tail.len());
            out.push_str(&Shown::tidy(&tail[..len]));
            rest = &tail[len..];
        }
        out.push_str(rest);
        out
    }

    /// `text` as [`Shown`] writes it if it is a number written out in more characters than a
    /// double's 17 significant digits need, and no shorter than [`Shown`] writes it; else
    /// unchanged (`10.0` stays `10.0`): for messages that receive a value already turned
    /// into text.
    ///
    /// ```
    /// use interp::Shown;
    /// assert_eq!(Shown::tidy("100000000000000000000"), "1e20");
    /// assert_eq!(Shown::tidy("0.1"), "0.1");
    /// assert_eq!(Shown::tidy("10.0"), "10.0");
    /// assert_eq!(Shown::tidy("18446744073709551616"), "18446744073709551616");
    /// assert_eq!(Shown::tidy("civic"), "civic");
    /// ```
    pub fn tidy(text: &str) -> String {
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => {
                let shown = Shown(x).to_string();
                if text.len() > 17 && shown.len() <= text.len() {
                    shown
                } else {
                    text.to_string()
                }
            }
            _ => text.to_string(),
        }
    }
}
