//! Field tables of each kind (name, shape, unit, range, default, meaning), for
//! `cargo xtask kinds --schema KIND` and the JSON Schema `--json` prints.
//!
//! A kind registers its table with [`inventory::submit!`] next to its [`crate::Kind`]; the test
//! `crates/components/tests/schema.rs` checks every table against what the kind really
//! deserializes (the same names, required exactly where serde requires them).

mod tables;

use serde_json::{json, Map, Value};
use std::fmt::Write as _;

/// The JSON shape of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Number,
    /// One non-negative integer.
    Integer,
    /// Free text.
    Text,
    /// A list of numbers (one per breakpoint).
    Numbers,
    /// Exactly this many numbers.
    FixedNumbers(usize),
    /// Exactly this many non-negative integers.
    FixedIntegers(usize),
    /// A list of rows of numbers (`rows[i][j]`).
    Table,
    /// A list of tables (`maps[k][i][j]`).
    Tables,
    /// A list of text lines.
    Lines,
    /// A nested object (another table, or a component with its own `type`).
    Object,
}

/// The values a number (or each number of a list) may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Any finite value.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0.
    NonNegative,
    /// An efficiency or share in (0, 1].
    Fraction,
    /// In the closed interval `[lo, hi]`.
    Closed(f64, f64),
    /// Not a number.
    None,
}

/// When a field may be left out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Presence {
    /// Must be given.
    Required,
    /// Optional; the JSON literal it defaults to.
    Value(&'static str),
    /// Optional; what is used instead, in words.
    Computed(&'static str),
}

/// One field of a kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// The JSON key.
    pub name: &'static str,
    /// Its JSON shape.
    pub shape: Shape,
    /// Its unit (`rad/s`, `N·m`, `-` for none).
    pub unit: &'static str,
    /// Its numeric range (each element of a list).
    pub bound: Bound,
    /// A further rule in words (`strictly increasing`), or empty.
    pub rule: &'static str,
    /// Whether it may be left out.
    pub presence: Presence,
    /// What it means.
    pub meaning: &'static str,
}

/// The field table of one kind (`role` + `tag`, as in [`crate::Kind`]).
#[derive(Debug, Clone, Copy)]
pub struct Schema {
    /// The role (`engine`, `motor`, ...; `vehicle` and `body` for the file itself).
    pub role: &'static str,
    /// The `"type"` tag; for `vehicle` and `body`, the same as the role.
    pub tag: &'static str,
    /// Notes that concern the whole kind (orientation of tables, signs, why a field exists).
    pub notes: &'static [&'static str],
    /// Its fields, `type` left out.
    pub fields: &'static [Field],
}

inventory::collect!(Schema);

/// The ranges above are the kind of value a field takes; loading also checks each number
/// against a wider plausible range (a unit off by 1000 is an error that names it).
const PLAUSIBLE: &str = "Ranges here are the rule of each field; loading also rejects a number outside its plausible range (the error names the range and unit), and warns about values that are inside it but unusual.";

/// Every registered field table, sorted by role then tag.
pub fn schemas() -> Vec<&'static Schema> {
    let mut all: Vec<&'static Schema> = inventory::iter::<Schema>.into_iter().collect();
    all.sort_by(|a, b| (a.role, a.tag).cmp(&(b.role, b.tag)));
    all
}

/// The tables whose tag is `tag`, or whose `role/tag` is (`cvt` is both an architecture and a
/// transmission; `transmission/cvt` picks one).
pub fn schemas_for(tag: &str) -> Vec<&'static Schema> {
    schemas()
        .into_iter()
        .filter(|s| s.tag == tag || format!("{}/{}", s.role, s.tag) == tag)
        .collect()
}

impl Field {
    /// The range in words: `> 0`, `(0, 1]`, `[0, 1]`, plus the rule.
    pub fn range_text(&self) -> String {
        let b = match self.bound {
            Bound::Finite => "finite".to_owned(),
            Bound::Positive => "> 0".to_owned(),
            Bound::NonNegative => ">= 0".to_owned(),
            Bound::Fraction => "(0, 1]".to_owned(),
            Bound::Closed(lo, hi) => format!("[{lo}, {hi}]"),
            Bound::None => String::new(),
        };
        match (b.is_empty(), self.rule.is_empty()) {
            (true, _) => self.rule.to_owned(),
            (false, true) => b,
            (false, false) => format!("{b}, {}", self.rule),
        }
    }

    /// The default in words: `required`, the literal, or what is used instead.
    pub fn default_text(&self) -> String {
        match self.presence {
            Presence::Required => "required".to_owned(),
            Presence::Value(v) => format!("default {v}"),
            Presence::Computed(how) => format!("default: {how}"),
        }
    }

    fn number_schema(&self, integer: bool) -> Value {
        let mut m = Map::new();
        m.insert(
            "type".into(),
            json!(if integer { "integer" } else { "number" }),
        );
        match self.bound {
            Bound::Positive => {
                m.insert("exclusiveMinimum".into(), json!(0.0));
            }
            Bound::NonNegative => {
                m.insert("minimum".into(), json!(0.0));
            }
            Bound::Fraction => {
                m.insert("exclusiveMinimum".into(), json!(0.0));
                m.insert("maximum".into(), json!(1.0));
            }
            Bound::Closed(lo, hi) => {
                m.insert("minimum".into(), json!(lo));
                m.insert("maximum".into(), json!(hi));
            }
            Bound::Finite | Bound::None => {}
        }
        if integer && !m.contains_key("minimum") {
            m.insert("minimum".into(), json!(0));
        }
        Value::Object(m)
    }

    /// This field as a JSON Schema property.
    pub fn json_schema(&self) -> Value {
        let mut p = match self.shape {
            Shape::Number => self.number_schema(false),
            Shape::Integer => self.number_schema(true),
            Shape::Text => json!({"type": "string"}),
            Shape::Lines => json!({"type": "array", "items": {"type": "string"}}),
            Shape::Object => json!({"type": "object"}),
            Shape::Numbers => json!({"type": "array", "items": self.number_schema(false)}),
            Shape::FixedNumbers(n) => json!({"type": "array", "items": self.number_schema(false),
                "minItems": n, "maxItems": n}),
            Shape::FixedIntegers(n) => json!({"type": "array", "items": self.number_schema(true),
                "minItems": n, "maxItems": n}),
            Shape::Table => json!({"type": "array",
                "items": {"type": "array", "items": self.number_schema(false)}}),
            Shape::Tables => json!({"type": "array", "items": {"type": "array",
                "items": {"type": "array", "items": self.number_schema(false)}}}),
        };
        let mut text = self.meaning.to_owned();
        if self.unit != "-" {
            let _ = write!(text, " Unit: {}.", self.unit);
        }
        let range = self.range_text();
        if !range.is_empty() {
            let _ = write!(text, " Range: {range}.");
        }
        if let Presence::Computed(how) = self.presence {
            let _ = write!(text, " Default: {how}.");
        }
        p["description"] = json!(text);
        if let Presence::Value(v) = self.presence {
            if let Ok(v) = serde_json::from_str::<Value>(v) {
                p["default"] = v;
            }
        }
        p
    }
}

impl Schema {
    /// A JSON Schema (draft 2020-12) of this kind, `type` included.
    pub fn json_schema(&self) -> Value {
        let mut props = Map::new();
        let mut required = Vec::new();
        let component = self.role != self.tag;
        if component {
            props.insert("type".into(), json!({"const": self.tag}));
            required.push(json!("type"));
        }
        for f in self.fields {
            props.insert(f.name.into(), f.json_schema());
            if f.presence == Presence::Required {
                required.push(json!(f.name));
            }
        }
        json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": format!("{} {}", self.role, self.tag),
            "description": format!("{} {PLAUSIBLE}", self.notes.join(" ")).trim().to_owned(),
            "type": "object",
            "properties": props,
            "required": required,
            "additionalProperties": false,
        })
    }

    /// The table `kinds --schema` prints: one line per field, notes below.
    pub fn text(&self) -> String {
        let mut out = format!("{} `{}`\n", self.role, self.tag);
        let w = self.fields.iter().map(|f| f.name.len()).max().unwrap_or(4);
        if self.role != self.tag {
            let _ = writeln!(out, "  {:<w$}  \"{}\" (required)", "type", self.tag);
        }
        for f in self.fields {
            let range = f.range_text();
            let _ = writeln!(
                out,
                "  {:<w$}  {:<9}  {}\n  {:<w$}  {}{}{}",
                f.name,
                f.unit,
                f.default_text(),
                "",
                range,
                if range.is_empty() { "" } else { ". " },
                f.meaning,
            );
        }
        for n in self.notes {
            let _ = writeln!(out, "  note: {n}");
        }
        let _ = writeln!(out, "  note: {PLAUSIBLE}");
        out
    }
}

impl Field {
    /// A field with no extra rule; see [`Field::rule`].
    pub const fn new(
        name: &'static str,
        shape: Shape,
        unit: &'static str,
        bound: Bound,
        presence: Presence,
        meaning: &'static str,
    ) -> Self {
        Self {
            name,
            shape,
            unit,
            bound,
            rule: "",
            presence,
            meaning,
        }
    }

    /// The same field with a further rule in words.
    #[must_use]
    pub const fn rule(mut self, rule: &'static str) -> Self {
        self.rule = rule;
        self
    }
}
