//! Recognising a trace's columns by their header names, and speed units.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The unit a trace's speeds are written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpeedUnit {
    /// m/s.
    #[serde(rename = "m_s")]
    MetresPerSecond,
    /// km/h.
    #[serde(rename = "kmh")]
    KilometresPerHour,
    /// mph (international mile, 1609.344 m).
    #[serde(rename = "mph")]
    MilesPerHour,
}

impl SpeedUnit {
    /// Metres per second in one of this unit.
    pub fn to_m_s(self) -> f64 {
        match self {
            Self::MetresPerSecond => 1.0,
            Self::KilometresPerHour => 1.0 / 3.6,
            Self::MilesPerHour => 0.44704,
        }
    }

    /// The unit's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::MetresPerSecond => "m/s",
            Self::KilometresPerHour => "km/h",
            Self::MilesPerHour => "mph",
        }
    }
}

impl fmt::Display for SpeedUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for SpeedUnit {
    type Err = String;

    /// Accepts the spellings a header may carry: `m/s`, `m_s`, `mps`, `km/h`, `kmh`, `kph`,
    /// `mph`, in any case.
    fn from_str(s: &str) -> Result<Self, String> {
        unit_of(&compact(s)).ok_or_else(|| format!("'{s}' is not a speed unit (m/s, km/h or mph)"))
    }
}

/// Lowercase letters, digits and `%` only, so `Speed [km/h]` and `speed_kmh` read alike.
fn compact(header: &str) -> String {
    header
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == '%')
        .flat_map(char::to_lowercase)
        .collect()
}

fn unit_of(compact: &str) -> Option<SpeedUnit> {
    match compact {
        "ms" | "mps" | "meterspersecond" | "metrespersecond" => Some(SpeedUnit::MetresPerSecond),
        "kmh" | "kph" | "kmph" | "kilometersperhour" | "kilometresperhour" => {
            Some(SpeedUnit::KilometresPerHour)
        }
        "mph" | "mih" | "milesperhour" => Some(SpeedUnit::MilesPerHour),
        _ => None,
    }
}

/// Accepted time column names (seconds), as they compact.
const TIME_NAMES: [&str; 8] = [
    "time",
    "t",
    "cycsecs",
    "times",
    "timesec",
    "timeseconds",
    "secs",
    "seconds",
];

/// The names listed in error messages.
pub(crate) const TIME_HINT: &str = "time, t, time_s, secs, seconds, cycSecs, time_seconds";
pub(crate) const SPEED_HINT: &str = "speed_m_s, speed_kmh, speed_mph, cycMps, speed [km/h], v";

/// Longest first, so `velocity_kmh` is not read as `v` + `elocitykmh`.
const SPEED_PREFIXES: [&str; 4] = ["velocity", "speed", "vel", "v"];

/// What a speed header says about its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HeaderUnit {
    Known(SpeedUnit),
    Unstated,
}

/// Whether `header` names a time column.
pub(crate) fn is_time(header: &str) -> bool {
    TIME_NAMES.contains(&compact(header).as_str())
}

/// Whether `header` names a speed column, and with which unit.
pub(crate) fn speed_unit(header: &str) -> Option<HeaderUnit> {
    let c = compact(header);
    if c == "cycmps" {
        return Some(HeaderUnit::Known(SpeedUnit::MetresPerSecond));
    }
    let rest = SPEED_PREFIXES.iter().find_map(|p| c.strip_prefix(p))?;
    if rest.is_empty() {
        return Some(HeaderUnit::Unstated);
    }
    unit_of(rest).map(HeaderUnit::Known)
}

/// Whether `header` names a gear column.
pub(crate) fn is_gear(header: &str) -> bool {
    matches!(compact(header).as_str(), "gear" | "cycgear" | "gearnumber")
}

/// Whether `header` names a grade column: `Some(scale)` turning its values into rise/run.
pub(crate) fn grade_scale(header: &str) -> Option<f64> {
    match compact(header).as_str() {
        "grade" | "cycgrade" | "gradefraction" | "slope" => Some(1.0),
        "grade%" | "gradepercent" | "gradepct" | "slope%" => Some(0.01),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_recognised_in_their_common_spellings() {
        for h in ["time", "t", "cycSecs", "time_s", "Time [s]", "time_seconds"] {
            assert!(is_time(h), "{h}");
        }
        assert!(!is_time("timestamp"));
        let known = |u| Some(HeaderUnit::Known(u));
        assert_eq!(speed_unit("cycMps"), known(SpeedUnit::MetresPerSecond));
        assert_eq!(speed_unit("speed_m_s"), known(SpeedUnit::MetresPerSecond));
        assert_eq!(
            speed_unit("speed_meters_per_second"),
            known(SpeedUnit::MetresPerSecond)
        );
        assert_eq!(
            speed_unit("Speed [km/h]"),
            known(SpeedUnit::KilometresPerHour)
        );
        assert_eq!(speed_unit("speed_mph"), known(SpeedUnit::MilesPerHour));
        assert_eq!(speed_unit("speed"), Some(HeaderUnit::Unstated));
        assert_eq!(speed_unit("vehicle"), None);
        assert_eq!(grade_scale("grade_%"), Some(0.01));
        assert!(is_gear("Gear"));
    }

    #[test]
    fn units_parse_from_text() {
        assert_eq!("km/h".parse(), Ok(SpeedUnit::KilometresPerHour));
        assert_eq!("MPH".parse(), Ok(SpeedUnit::MilesPerHour));
        assert!("knots".parse::<SpeedUnit>().is_err());
    }
}
