//! Reading FASTSim's YAML by field path: every value found says where it came from, so every
//! error names the file and the field.

use crate::ImportError;
use yaml_serde::Value;

/// A value of the file and its path from the root (`pt_type.Conv.fc.pwr_out_max_watts`).
#[derive(Debug, Clone)]
pub(crate) struct Found<'a> {
    pub(crate) value: &'a Value,
    pub(crate) path: String,
}

impl<'a> Found<'a> {
    pub(crate) fn root(value: &'a Value) -> Self {
        Self {
            value,
            path: String::new(),
        }
    }

    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// `key` if present and not null.
    pub(crate) fn opt(&self, key: &str) -> Option<Found<'a>> {
        match self.value.get(key) {
            None | Some(Value::Null) => None,
            Some(v) => Some(Found {
                value: v,
                path: self.child(key),
            }),
        }
    }

    /// `key`, an error naming it when absent or null.
    pub(crate) fn get(&self, key: &str) -> Result<Found<'a>, ImportError> {
        self.opt(key)
            .ok_or_else(|| ImportError::field(&self.child(key), "is missing (or null)"))
    }

    /// The `i`-th element of a list.
    pub(crate) fn index(&self, i: usize) -> Result<Found<'a>, ImportError> {
        match self.value.get(i) {
            Some(v) => Ok(Found {
                value: v,
                path: format!("{}[{i}]", self.path),
            }),
            None => Err(ImportError::field(
                &format!("{}[{i}]", self.path),
                "is missing (the list is shorter)",
            )),
        }
    }

    pub(crate) fn path(&self) -> &str {
        &self.path
    }

    /// A finite number.
    pub(crate) fn number(&self) -> Result<f64, ImportError> {
        match self.value.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            Some(x) => Err(ImportError::field(
                &self.path,
                &format!("must be a finite number, got {x}"),
            )),
            None => Err(ImportError::field(
                &self.path,
                &format!("must be a number, got {}", shown(self.value)),
            )),
        }
    }

    /// `key` as a finite number.
    pub(crate) fn num(&self, key: &str) -> Result<f64, ImportError> {
        self.get(key)?.number()
    }

    /// A list of finite numbers.
    pub(crate) fn numbers(&self) -> Result<Vec<f64>, ImportError> {
        let Some(items) = self.value.as_sequence() else {
            return Err(ImportError::field(
                &self.path,
                &format!("must be a list of numbers, got {}", shown(self.value)),
            ));
        };
        (0..items.len()).map(|i| self.index(i)?.number()).collect()
    }

    /// Text.
    pub(crate) fn text(&self) -> Result<&'a str, ImportError> {
        self.value.as_str().ok_or_else(|| {
            ImportError::field(
                &self.path,
                &format!("must be text, got {}", shown(self.value)),
            )
        })
    }

    /// The one key of a single-key mapping (FASTSim's enum variants: `pt_type: {Conv: ...}`),
    /// or the text of a unit variant (`thrml: None`).
    pub(crate) fn variant(&self) -> Result<(&'a str, Option<Found<'a>>), ImportError> {
        if let Some(s) = self.value.as_str() {
            return Ok((s, None));
        }
        match self.value.as_mapping() {
            Some(m) if m.len() == 1 => {
                let (k, _) = m.iter().next().expect("one entry");
                let name = k
                    .as_str()
                    .ok_or_else(|| ImportError::field(&self.path, "must be named by text"))?;
                Ok((name, Some(self.get(name)?)))
            }
            _ => Err(ImportError::field(
                &self.path,
                &format!("must name one variant, got {}", shown(self.value)),
            )),
        }
    }
}

/// A short rendering of a value for messages.
fn shown(v: &Value) -> String {
    let text = yaml_serde::to_string(v).unwrap_or_else(|_| "?".to_owned());
    let one_line = text.trim().replace('\n', " ");
    if one_line.chars().count() > 60 {
        format!("{}…", one_line.chars().take(60).collect::<String>())
    } else {
        one_line
    }
}
