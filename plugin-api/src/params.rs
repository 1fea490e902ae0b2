//! Declaring, describing and validating plugin parameters.
//!
//! A plugin lists its parameters once as [`ParamSpec`]s. From that one list come its JSON
//! Schema (the self-description printed by `seahelm plugins`) and the validation that runs at
//! construction, so the two can never disagree. Parameters cross the boundary once, as JSON
//! text, at construction; nothing here runs on the tick path.

use crate::describe::{ErrorKind, PluginError};
use serde_json::{Map, Value};

/// What values a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamType {
    /// A real number in [min, max].
    Number { default: f64, min: f64, max: f64 },
    /// An integer in [min, max].
    Integer { default: i64, min: i64, max: i64 },
    /// true or false.
    Bool { default: bool },
    /// An array of `min_len..=max_len` numbers, each in [min, max]. The default is given as
    /// one value repeated `default_len` times.
    Numbers {
        default: f64,
        default_len: usize,
        min_len: usize,
        max_len: usize,
        min: f64,
        max: f64,
    },
    /// One of a fixed set of words.
    Choice {
        default: &'static str,
        choices: &'static [&'static str],
    },
    /// Any JSON value matching the schema fragment `schema` (a JSON object, as text), with
    /// `default` (JSON text). The plugin validates the structure itself.
    Json {
        default: &'static str,
        schema: &'static str,
    },
}

/// One parameter: its name, SI unit, meaning and values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// snake_case, ending in the unit where it has one (`look_ahead_m`).
    pub name: &'static str,
    /// SI unit, or "1" when dimensionless.
    pub unit: &'static str,
    pub description: &'static str,
    pub ty: ParamType,
}

impl ParamSpec {
    pub const fn number(
        name: &'static str,
        unit: &'static str,
        default: f64,
        min: f64,
        max: f64,
        description: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            unit,
            description,
            ty: ParamType::Number { default, min, max },
        }
    }

    pub const fn boolean(
        name: &'static str,
        default: bool,
        description: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            unit: "1",
            description,
            ty: ParamType::Bool { default },
        }
    }

    /// The JSON default of this parameter.
    pub fn default_value(&self) -> Value {
        match self.ty {
            ParamType::Number { default, .. } => json_number(default),
            ParamType::Integer { default, .. } => Value::from(default),
            ParamType::Bool { default } => Value::Bool(default),
            ParamType::Numbers {
                default,
                default_len,
                ..
            } => Value::Array(vec![json_number(default); default_len]),
            ParamType::Choice { default, .. } => Value::String(default.to_string()),
            ParamType::Json { default, .. } => serde_json::from_str(default).unwrap_or(Value::Null),
        }
    }

    fn schema(&self) -> Value {
        let mut o = Map::new();
        o.insert("description".into(), Value::String(self.description.into()));
        o.insert("x-unit".into(), Value::String(self.unit.into()));
        o.insert("default".into(), self.default_value());
        match self.ty {
            ParamType::Number { min, max, .. } => {
                o.insert("type".into(), "number".into());
                o.insert("minimum".into(), json_number(min));
                o.insert("maximum".into(), json_number(max));
            }
            ParamType::Integer { min, max, .. } => {
                o.insert("type".into(), "integer".into());
                o.insert("minimum".into(), Value::from(min));
                o.insert("maximum".into(), Value::from(max));
            }
            ParamType::Bool { .. } => {
                o.insert("type".into(), "boolean".into());
            }
            ParamType::Numbers {
                min_len,
                max_len,
                min,
                max,
                ..
            } => {
                o.insert("type".into(), "array".into());
                o.insert("minItems".into(), Value::from(min_len));
                o.insert("maxItems".into(), Value::from(max_len));
                let mut items = Map::new();
                items.insert("type".into(), "number".into());
                items.insert("minimum".into(), json_number(min));
                items.insert("maximum".into(), json_number(max));
                o.insert("items".into(), Value::Object(items));
            }
            ParamType::Choice { choices, .. } => {
                o.insert("type".into(), "string".into());
                o.insert("enum".into(), Value::from(choices.to_vec()));
            }
            ParamType::Json { schema, .. } => {
                if let Ok(Value::Object(extra)) = serde_json::from_str::<Value>(schema) {
                    for (k, v) in extra {
                        o.entry(k).or_insert(v);
                    }
                }
            }
        }
        Value::Object(o)
    }

    /// Checks one value against this spec; the error names the parameter, unit and range.
    fn check(&self, v: &Value) -> Result<(), PluginError> {
        let bad = |what: String| {
            PluginError::invalid_parameter(format!(
                "parameter `{}`: {what} (unit {})",
                self.name, self.unit
            ))
        };
        match self.ty {
            ParamType::Number { min, max, .. } => {
                let x = v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                    bad(format!(
                        "expected a finite number in [{min}, {max}], found {v}"
                    ))
                })?;
                if !(min..=max).contains(&x) {
                    return Err(bad(format!("{x} is outside [{min}, {max}]")));
                }
            }
            ParamType::Integer { min, max, .. } => {
                let x = v.as_i64().ok_or_else(|| {
                    bad(format!("expected an integer in [{min}, {max}], found {v}"))
                })?;
                if !(min..=max).contains(&x) {
                    return Err(bad(format!("{x} is outside [{min}, {max}]")));
                }
            }
            ParamType::Bool { .. } => {
                if !v.is_boolean() {
                    return Err(bad(format!("expected true or false, found {v}")));
                }
            }
            ParamType::Numbers {
                min_len,
                max_len,
                min,
                max,
                ..
            } => {
                let a = v.as_array().ok_or_else(|| {
                    bad(format!(
                        "expected an array of {min_len} to {max_len} numbers, found {v}"
                    ))
                })?;
                if a.len() < min_len || a.len() > max_len {
                    return Err(bad(format!(
                        "expected {min_len} to {max_len} numbers, found {}",
                        a.len()
                    )));
                }
                for (i, e) in a.iter().enumerate() {
                    let x = e.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                        bad(format!("element {i}: expected a finite number, found {e}"))
                    })?;
                    if !(min..=max).contains(&x) {
                        return Err(bad(format!("element {i}: {x} is outside [{min}, {max}]")));
                    }
                }
            }
            ParamType::Choice { choices, .. } => {
                let s = v
                    .as_str()
                    .ok_or_else(|| bad(format!("expected one of {choices:?}")))?;
                if !choices.contains(&s) {
                    return Err(bad(format!("`{s}` is not one of {choices:?}")));
                }
            }
            ParamType::Json { .. } => {}
        }
        Ok(())
    }
}

fn json_number(x: f64) -> Value {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

/// The JSON Schema (draft-07) text of a parameter list.
pub fn schema_json(specs: &[ParamSpec]) -> String {
    let mut props = Map::new();
    for s in specs {
        props.insert(s.name.into(), s.schema());
    }
    let mut root = Map::new();
    root.insert(
        "$schema".into(),
        "http://json-schema.org/draft-07/schema#".into(),
    );
    root.insert("type".into(), "object".into());
    root.insert("properties".into(), Value::Object(props));
    root.insert("additionalProperties".into(), Value::Bool(false));
    Value::Object(root).to_string()
}

/// Parameters after validation: every declared parameter present, defaults filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    values: Map<String, Value>,
}

impl Params {
    /// Parses `json` (an object; empty text means `{}`), rejects unknown names, checks every
    /// value against its spec and fills in defaults.
    pub fn parse(json: &str, specs: &[ParamSpec]) -> Result<Params, PluginError> {
        let given: Value = if json.trim().is_empty() {
            Value::Object(Map::new())
        } else {
            serde_json::from_str(json).map_err(|e| {
                PluginError::invalid_parameter(format!("parameters are not valid JSON: {e}"))
            })?
        };
        let Value::Object(given) = given else {
            return Err(PluginError::invalid_parameter(
                "parameters must be a JSON object of name: value",
            ));
        };
        for name in given.keys() {
            if !specs.iter().any(|s| s.name == name) {
                let known: Vec<_> = specs.iter().map(|s| s.name).collect();
                return Err(PluginError::invalid_parameter(format!(
                    "unknown parameter `{name}`; expected one of {known:?}"
                )));
            }
        }
        let mut values = Map::new();
        for s in specs {
            let v = given
                .get(s.name)
                .cloned()
                .unwrap_or_else(|| s.default_value());
            s.check(&v)?;
            values.insert(s.name.into(), v);
        }
        Ok(Params { values })
    }

    /// The raw JSON value of a declared parameter. A name the plugin did not declare in its
    /// [`ParamSpec`] list is an error naming it: a misspelt name fails construction loudly
    /// instead of reading a default.
    pub fn value(&self, name: &str) -> Result<&Value, PluginError> {
        self.values.get(name).ok_or_else(|| {
            let declared: Vec<_> = self.values.keys().map(String::as_str).collect();
            PluginError::new(
                ErrorKind::Internal,
                format!(
                    "the plugin read parameter `{name}`, which it does not declare; \
                     declared: {declared:?}"
                ),
            )
        })
    }

    /// A declared parameter read as the wrong type (a `Bool` read as a number, ...).
    fn typed<T>(
        &self,
        name: &str,
        ty: &str,
        get: impl Fn(&Value) -> Option<T>,
    ) -> Result<T, PluginError> {
        let v = self.value(name)?;
        get(v).ok_or_else(|| {
            PluginError::new(
                ErrorKind::Internal,
                format!("the plugin read parameter `{name}` as {ty}, but its value is {v}"),
            )
        })
    }

    /// A declared `Number` (or `Integer`) parameter.
    pub fn f64(&self, name: &str) -> Result<f64, PluginError> {
        self.typed(name, "a number", Value::as_f64)
    }

    /// A declared `Integer` parameter.
    pub fn i64(&self, name: &str) -> Result<i64, PluginError> {
        self.typed(name, "an integer", Value::as_i64)
    }

    /// A declared `Bool` parameter.
    pub fn bool(&self, name: &str) -> Result<bool, PluginError> {
        self.typed(name, "true or false", Value::as_bool)
    }

    /// A declared `Choice` parameter.
    pub fn str(&self, name: &str) -> Result<&str, PluginError> {
        let v = self.value(name)?;
        v.as_str().ok_or_else(|| {
            PluginError::new(
                ErrorKind::Internal,
                format!("the plugin read parameter `{name}` as a word, but its value is {v}"),
            )
        })
    }

    /// A declared `Numbers` parameter.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, PluginError> {
        self.typed(name, "an array of numbers", |v| {
            v.as_array()?.iter().map(Value::as_f64).collect()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: &[ParamSpec] = &[
        ParamSpec::number(
            "look_ahead_m",
            "m",
            50.0,
            0.1,
            1000.0,
            "look-ahead distance l of (8)",
        ),
        ParamSpec::boolean("integral", false, "enable (9)"),
    ];

    #[test]
    fn defaults_fill_in_and_schema_lists_them() {
        let p = Params::parse("", SPECS).unwrap();
        assert_eq!(p.f64("look_ahead_m"), Ok(50.0));
        assert_eq!(p.bool("integral"), Ok(false));
        let s: Value = serde_json::from_str(&schema_json(SPECS)).unwrap();
        assert_eq!(s["properties"]["look_ahead_m"]["default"], 50.0);
        assert_eq!(s["properties"]["look_ahead_m"]["x-unit"], "m");
    }

    #[test]
    fn out_of_range_names_the_parameter_unit_and_range() {
        let e = Params::parse(r#"{"look_ahead_m": -5}"#, SPECS).unwrap_err();
        let m = e.message.to_string();
        assert!(
            m.contains("look_ahead_m") && m.contains("[0.1, 1000]") && m.contains("unit m"),
            "{m}"
        );
    }

    #[test]
    fn unknown_names_and_wrong_types_are_rejected() {
        assert!(Params::parse(r#"{"lookahead": 5}"#, SPECS).is_err());
        assert!(Params::parse(r#"{"integral": 1}"#, SPECS).is_err());
        assert!(Params::parse("[1]", SPECS).is_err());
        assert!(Params::parse("{", SPECS).is_err());
    }

    #[test]
    fn reading_an_undeclared_name_is_an_error_naming_it() {
        let p = Params::parse("", SPECS).unwrap();
        let e = p.f64("look_ahead").unwrap_err();
        assert_eq!(e.kind, ErrorKind::Internal);
        assert_eq!(
            e.message.as_str(),
            "the plugin read parameter `look_ahead`, which it does not declare; \
             declared: [\"integral\", \"look_ahead_m\"]"
        );
        for e in [
            p.str("mode").unwrap_err(),
            p.bool("integrl").unwrap_err(),
            p.numbers("gains").unwrap_err(),
            p.i64("n").unwrap_err(),
        ] {
            assert!(e.message.contains("does not declare"), "{e}");
        }
    }

    #[test]
    fn reading_a_declared_name_as_another_type_is_an_error_naming_it() {
        let p = Params::parse("", SPECS).unwrap();
        let e = p.f64("integral").unwrap_err();
        assert_eq!(
            e.message.as_str(),
            "the plugin read parameter `integral` as a number, but its value is false"
        );
        assert!(p.str("look_ahead_m").is_err());
        assert!(p.numbers("look_ahead_m").is_err());
    }
}
