//! Part references in a vehicle file: a component slot (or the body) may name a library part
//! or a component file instead of inlining it, scale it physically and override its fields:
//! `"motor": {"part": "advisor/MC_PRIUS_JPN", "scale": {"rated_power_w": 50000}, "set": {...}}`.
//!
//! The part is read and checked as its kind, scaled by the kind itself (`Engine::scaled` and
//! so on), then `set` is merged over the scaled part's JSON and the result checked again; the
//! slot then holds that JSON, and the vehicle is read as if it had been written inline.

use crate::body::Body;
use crate::vehicle::{parse_json, read_text, LoadError};
use components::scale::FACTOR_WARN;
use components::{Battery, Clutch, Engine, FieldError, Motor, Scale, Scaled, Transmission};
use serde::{de::DeserializeOwned, Serialize};
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

macro_rules! library {
    ($($name:literal),* $(,)?) => {
        /// The component library shipped in the binary: `advisor/NAME` is
        /// `data/advisor/NAME.json` (ADVISOR 2003 data, see `data/advisor/LICENSE-ADVISOR.txt`).
        pub const LIBRARY: &[(&str, &str)] = &[$((
            concat!("advisor/", $name),
            include_str!(concat!("../../../data/advisor/", $name, ".json")),
        )),*];
    };
}

library!(
    "FC_INSIGHT",
    "FC_PRIUS_JPN",
    "FC_CI37",
    "FC_CI67",
    "FC_SI41_emis",
    "FC_SI63_emis",
    "FC_SI95",
    "MC_INSIGHT_draft",
    "MC_PRIUS_JPN",
    "MC_PM49",
    "GC_PRIUS_JPN",
    "ESS_NIMH6",
    "ESS_NiMH7_rc_temp",
    "TX_CVT50_SUBARU",
    "TX_CVT50_FOLSOM",
);

/// The slots that may hold a part reference (the body too: a body file holds a plain body,
/// which has no `type` and no scale).
pub const SLOTS: [&str; 7] = [
    "body",
    "engine",
    "motor",
    "generator",
    "battery",
    "transmission",
    "clutch",
];

/// One resolved reference, for `validate` and the warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct PartUse {
    /// The slot (`engine`).
    pub slot: String,
    /// Where the part came from: `advisor/FC_PRIUS_JPN (library)` or the file's path.
    pub part: String,
    /// The scale as written (`50000 W`), if any.
    pub scale: Option<String>,
    /// The factor the part's tables were multiplied by, and what was multiplied.
    pub factor: Option<(f64, &'static str)>,
    /// The fields `set` overrode.
    pub set: Vec<String>,
    /// Plausible but odd: a factor outside [`FACTOR_WARN`].
    pub warnings: Vec<String>,
}

impl std::fmt::Display for PartUse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: part {}", self.slot, self.part)?;
        if let (Some(s), Some((x, what))) = (&self.scale, &self.factor) {
            write!(f, ", scaled to {s}: factor {x:.4} ({what})")?;
        }
        if !self.set.is_empty() {
            write!(f, ", set {}", self.set.join(", "))?;
        }
        Ok(())
    }
}

/// Whether any slot of a vehicle's JSON holds a reference.
pub fn has_refs(v: &Value) -> bool {
    SLOTS.iter().any(|s| v.get(*s).is_some_and(is_ref))
}

fn is_ref(v: &Value) -> bool {
    v.get("part").is_some()
}

/// Replaces every reference in `vehicle` by the part it names (scaled, `set` merged);
/// relative paths resolve against `dir`, the vehicle file's directory (`None`: the vehicle
/// has no file, and only library parts can be named).
pub fn resolve(
    file: &str,
    vehicle: &mut Value,
    dir: Option<&Path>,
) -> Result<Vec<PartUse>, LoadError> {
    let mut uses = Vec::new();
    for slot in SLOTS {
        let Some(r) = vehicle.get(slot).filter(|v| is_ref(v)) else {
            continue;
        };
        let (value, used) = one(file, slot, r, dir)?;
        vehicle[slot] = value;
        uses.push(used);
    }
    Ok(uses)
}

/// An error about a reference: vehicle file, slot, part, what.
fn err(file: &str, slot: &str, part: &str, message: impl Into<String>) -> LoadError {
    LoadError::Part {
        file: file.to_string(),
        slot: slot.to_string(),
        part: part.to_string(),
        message: message.into(),
    }
}

fn one(
    file: &str,
    slot: &str,
    r: &Value,
    dir: Option<&Path>,
) -> Result<(Value, PartUse), LoadError> {
    let obj = r
        .as_object()
        .ok_or_else(|| err(file, slot, "?", "a part reference is an object"))?;
    let name = obj["part"].as_str().ok_or_else(|| {
        err(
            file,
            slot,
            "?",
            format!(
                "part: must be a library name or a file path, got {}",
                obj["part"]
            ),
        )
    })?;
    if let Some(k) = obj
        .keys()
        .find(|k| !["part", "scale", "set"].contains(&k.as_str()))
    {
        return Err(err(
            file,
            slot,
            name,
            format!("{k}: unknown key of a part reference, expected part, scale, set"),
        ));
    }
    let (label, text) = locate(name, dir).map_err(|m| err(file, slot, name, m))?;
    let part: Value =
        parse_json(&label, &text).map_err(|e| err(file, slot, &label, e.to_string()))?;
    let typed = slot != "body";
    if !part.is_object() || (typed && part.get("type").is_none()) {
        return Err(err(
            file,
            slot,
            &label,
            if typed {
                "a part file is one component with a \"type\""
            } else {
                "a body part file is one object of body fields"
            },
        ));
    }
    if is_ref(&part) {
        return Err(err(
            file,
            slot,
            &label,
            "part: a part file may not itself reference a part (no nested or cyclic references)",
        ));
    }
    let scale = obj
        .get("scale")
        .map(Scale::from_json)
        .transpose()
        .map_err(|e| err(file, slot, &label, e.within("scale").to_string()))?;
    let set = match obj.get("set") {
        None => None,
        Some(Value::Object(m)) if !(typed && m.contains_key("type")) => Some(m),
        Some(Value::Object(_)) => {
            return Err(err(
                file,
                slot,
                &label,
                "set.type: a part's type cannot be set; name another part",
            ))
        }
        Some(other) => {
            return Err(err(
                file,
                slot,
                &label,
                format!("set: must be an object of fields, got {other}"),
            ))
        }
    };
    let at = Where {
        file,
        slot,
        part: &label,
    };
    let (value, factor) = match slot {
        "body" => build::<Body>(&at, part, scale, set)?,
        "engine" => build::<Box<dyn Engine>>(&at, part, scale, set)?,
        "motor" | "generator" => build::<Box<dyn Motor>>(&at, part, scale, set)?,
        "battery" => build::<Box<dyn Battery>>(&at, part, scale, set)?,
        "transmission" => build::<Box<dyn Transmission>>(&at, part, scale, set)?,
        _ => build::<Box<dyn Clutch>>(&at, part, scale, set)?,
    };
    let mut warnings = Vec::new();
    if let (Some(s), Some((x, _))) = (scale, factor) {
        let (lo, hi) = FACTOR_WARN;
        if !matches!(s, Scale::Modules(_)) && !(lo..=hi).contains(&x) {
            warnings.push(format!(
                "scale factor {x:.3} is outside [{lo}, {hi}]: the measured maps are stretched far from the machine they describe"
            ));
        }
    }
    let used = PartUse {
        slot: slot.to_string(),
        part: label,
        scale: scale.map(|s| s.to_string()),
        factor,
        set: set.map(|m| m.keys().cloned().collect()).unwrap_or_default(),
        warnings,
    };
    Ok((value, used))
}

/// A library name, else a file path against `dir`: the part's label and its text.
fn locate(name: &str, dir: Option<&Path>) -> Result<(String, String), String> {
    if let Some((n, text)) = LIBRARY.iter().find(|(n, _)| *n == name) {
        return Ok((format!("{n} (library)"), (*text).to_string()));
    }
    let names = || {
        LIBRARY
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(dir) = dir else {
        return Err(format!(
            "no library part `{name}`, and a part file path needs the vehicle's file to resolve against (library: {})",
            names()
        ));
    };
    let path: PathBuf = dir.join(name);
    if !path.is_file() {
        let why = if Path::new(name).extension().is_none() {
            format!("no library part `{name}` (library: {})", names())
        } else {
            "no such file".to_string()
        };
        return Err(format!(
            "{why}; as a file: {} (relative to the vehicle file's directory)",
            path.display()
        ));
    }
    let text = read_text(&path).map_err(|e| e.to_string())?;
    Ok((path.display().to_string(), text))
}

/// Where a part is used, for its errors.
struct Where<'a> {
    file: &'a str,
    slot: &'a str,
    part: &'a str,
}

/// What a part reference needs of a component role.
trait Part: Serialize + DeserializeOwned + Sized {
    fn check(&self) -> Result<(), FieldError>;
    fn scale(&self, s: &Scale) -> Result<Scaled<Self>, FieldError>;
}

macro_rules! part {
    ($($t:ident),*) => {$(
        impl Part for Box<dyn $t> {
            fn check(&self) -> Result<(), FieldError> {
                self.validate()
            }
            fn scale(&self, s: &Scale) -> Result<Scaled<Self>, FieldError> {
                self.as_ref().scaled(s)
            }
        }
    )*};
}
part!(Engine, Motor, Battery, Transmission, Clutch);

impl Part for Body {
    fn check(&self) -> Result<(), FieldError> {
        self.validate()
    }
    /// A body has no physical scaling a part reference could name: its fields are set.
    fn scale(&self, s: &Scale) -> Result<Scaled<Self>, FieldError> {
        Err(FieldError::new(
            "",
            "a body is not scaled; change its fields with \"set\"",
            s,
        ))
    }
}

type Built = (Value, Option<(f64, &'static str)>);

/// Reads the part as its role, scales it, merges `set` over it and checks the result.
fn build<P: Part>(
    at: &Where<'_>,
    part: Value,
    scale: Option<Scale>,
    set: Option<&Map<String, Value>>,
) -> Result<Built, LoadError> {
    let e = |m: String| err(at.file, at.slot, at.part, m);
    let p: P = read(part).map_err(&e)?;
    p.check().map_err(|f| e(f.to_string()))?;
    let (p, factor) = match scale {
        Some(s) => {
            let scaled = p.scale(&s).map_err(|f| e(f.within("scale").to_string()))?;
            (scaled.part, Some((scaled.factor, scaled.what)))
        }
        None => (p, None),
    };
    let mut value = serde_json::to_value(&p).map_err(|x| e(x.to_string()))?;
    if let Some(set) = set {
        merge(&mut value, set);
        let q: P = read(value.clone()).map_err(|m| e(format!("after set: {m}")))?;
        q.check().map_err(|f| e(format!("after set: {f}")))?;
    } else if scale.is_some() {
        p.check().map_err(|f| e(format!("after scaling: {f}")))?;
    }
    Ok((value, factor))
}

fn read<P: DeserializeOwned>(v: Value) -> Result<P, String> {
    serde_path_to_error::deserialize(v).map_err(|x| {
        let path = x.path().to_string();
        format!(
            "{}: {}",
            if path == "." {
                "(top level)".into()
            } else {
                path
            },
            components::serde_message(&x.into_inner().to_string())
        )
    })
}

/// `set` over `base`: objects merge key by key, anything else replaces.
fn merge(base: &mut Value, set: &Map<String, Value>) {
    for (k, v) in set {
        match (base.get_mut(k), v) {
            (Some(b @ Value::Object(_)), Value::Object(m)) => merge(b, m),
            _ => base[k] = v.clone(),
        }
    }
}
