//! A plugin's parameters as its JSON Schema describes them: the catalogue's parameter table,
//! and validation in the host before the plugin sees them.
//!
//! The schema comes from the plugin's own [`PluginInfo`](seahelm_plugin_api::PluginInfo)
//! (draft-07, with `x-unit`, `default`, `minimum`, `maximum` per property). The host
//! validates with `jsonschema` so that a third-party plugin that forgets to check a range is
//! still protected, and so that every message has the same shape: the parameter, its unit and
//! its range. The plugin validates again and may reject combinations the schema cannot
//! express; that rejection is passed through.

use seahelm_common::suggest;
use serde_json::Value;

/// One parameter, as listed by `seahelm plugins`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDescription {
    pub name: String,
    /// SI unit (`x-unit`), "1" when dimensionless.
    pub unit: Option<String>,
    pub description: Option<String>,
    /// JSON Schema type: number, integer, boolean, array, string.
    pub ty: Option<String>,
    pub default: Option<Value>,
    /// Lower bound (of each element, for arrays).
    pub minimum: Option<Value>,
    /// Upper bound (of each element, for arrays).
    pub maximum: Option<Value>,
    /// Allowed words, for a choice.
    pub choices: Option<Vec<Value>>,
    /// JSON Schema type of the elements, for arrays.
    pub item_ty: Option<String>,
}

impl ParamDescription {
    fn from_schema(name: &str, s: &Value) -> ParamDescription {
        let text = |k: &str| s.get(k).and_then(Value::as_str).map(str::to_string);
        let ty = text("type");
        let bounds = if ty.as_deref() == Some("array") {
            s.get("items").unwrap_or(&Value::Null)
        } else {
            s
        };
        ParamDescription {
            name: name.to_string(),
            unit: text("x-unit"),
            description: text("description"),
            ty,
            default: s.get("default").cloned(),
            minimum: bounds.get("minimum").cloned(),
            maximum: bounds.get("maximum").cloned(),
            choices: s.get("enum").and_then(Value::as_array).cloned(),
            item_ty: s
                .get("items")
                .and_then(|i| i.get("type"))
                .and_then(Value::as_str)
                .map(str::to_string),
        }
    }

    /// What values are expected, for messages and the catalogue: "a number in [0.1, 1000] m".
    pub fn expected(&self) -> String {
        let unit = match self.unit.as_deref() {
            None | Some("1") | Some("") => String::new(),
            Some(u) => format!(" {u}"),
        };
        let range = match (&self.minimum, &self.maximum) {
            (Some(lo), Some(hi)) => format!(" in [{lo}, {hi}]"),
            (Some(lo), None) => format!(" ≥ {lo}"),
            (None, Some(hi)) => format!(" ≤ {hi}"),
            (None, None) => String::new(),
        };
        match (self.ty.as_deref(), &self.choices) {
            (_, Some(c)) => {
                let words: Vec<String> = c.iter().map(Value::to_string).collect();
                format!("one of {}", words.join(", "))
            }
            (Some("boolean"), _) => "true or false".to_string(),
            (Some("array"), _) => match self.item_ty.as_deref() {
                None | Some("number") | Some("integer") => {
                    format!("an array of numbers{range}{unit}")
                }
                Some(t) if unit.is_empty() => format!("an array of {t}s"),
                Some(t) => format!("an array of {t}s (unit{unit})"),
            },
            (Some("integer"), _) => format!("an integer{range}{unit}"),
            (Some("number"), _) => format!("a number{range}{unit}"),
            (Some(t), _) => format!("a {t}{range}{unit}"),
            (None, _) => format!("a value{range}{unit}"),
        }
    }
}

/// The parameter table of a schema, sorted by name (serde_json maps are ordered).
pub fn describe(schema: &Value) -> Vec<ParamDescription> {
    schema
        .get("properties")
        .and_then(Value::as_object)
        .map(|props| {
            props
                .iter()
                .map(|(name, s)| ParamDescription::from_schema(name, s))
                .collect()
        })
        .unwrap_or_default()
}

/// A compiled parameter schema.
pub struct ParamValidator {
    params: Vec<ParamDescription>,
    validator: jsonschema::Validator,
}

impl std::fmt::Debug for ParamValidator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParamValidator")
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

/// Parameters a plugin's schema refused: the message, and the first parameter it is about
/// (`None` when the object as a whole is wrong).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rejected {
    pub message: String,
    pub parameter: Option<String>,
}

impl ParamValidator {
    /// Compiles `schema`; the error says what is wrong with it.
    pub fn new(schema: &Value) -> Result<ParamValidator, String> {
        if !schema.is_object() {
            return Err("the parameter schema is not a JSON object".to_string());
        }
        let validator = jsonschema::draft7::new(schema).map_err(|e| e.to_string())?;
        Ok(ParamValidator {
            params: describe(schema),
            validator,
        })
    }

    pub fn params(&self) -> &[ParamDescription] {
        &self.params
    }

    /// Checks `given` (an object of name: value; `null` means `{}`). The error has one line
    /// per problem, each naming the parameter, its unit and its range.
    pub fn check(&self, given: &Value) -> Result<(), Rejected> {
        let empty = Value::Object(Default::default());
        let given = if given.is_null() { &empty } else { given };
        let mut problems: Vec<String> = Vec::new();
        let mut first: Option<String> = None;
        for e in self.validator.iter_errors(given) {
            let path = e.instance_path.as_str();
            let name = path.trim_start_matches('/').split('/').next().unwrap_or("");
            if first.is_none() {
                first = match &e.kind {
                    jsonschema::error::ValidationErrorKind::AdditionalProperties { unexpected } => {
                        unexpected.first().cloned()
                    }
                    _ if name.is_empty() => None,
                    _ => Some(name.to_string()),
                };
            }
            let line = match &e.kind {
                jsonschema::error::ValidationErrorKind::AdditionalProperties { unexpected } => {
                    unexpected
                        .iter()
                        .map(|u| self.unknown(u))
                        .collect::<Vec<_>>()
                        .join("\n")
                }
                _ if name.is_empty() => format!(
                    "parameters must be a JSON object of name: value, found {}",
                    e.instance
                ),
                _ => match self.params.iter().find(|p| p.name == name) {
                    Some(p) => format!(
                        "parameter `{name}`{}: {e}; expected {}",
                        element(path),
                        p.expected()
                    ),
                    None => format!("parameter `{name}`: {e}"),
                },
            };
            problems.push(line);
        }
        let message = match problems.len() {
            0 => return Ok(()),
            1 => problems.remove(0),
            n => format!(
                "{n} problems with the parameters:\n  - {}",
                problems.join("\n  - ")
            ),
        };
        Err(Rejected {
            message,
            parameter: first,
        })
    }

    fn unknown(&self, name: &str) -> String {
        let names = self.params.iter().map(|p| p.name.as_str());
        let near = suggest::nearest(name, names.clone(), 1);
        let all: Vec<&str> = names.collect();
        match near.first() {
            Some(n) if suggest::edit_distance(name, n) <= (name.len().max(n.len()) / 3).max(1) => {
                format!(
                    "unknown parameter `{name}`; did you mean `{n}`? (parameters: {})",
                    all.join(", ")
                )
            }
            _ if all.is_empty() => format!("unknown parameter `{name}`; this plugin takes none"),
            _ => format!(
                "unknown parameter `{name}` (parameters: {})",
                all.join(", ")
            ),
        }
    }
}

/// " element 2" for "/gains/2", nothing for "/gain".
fn element(path: &str) -> String {
    match path.trim_start_matches('/').split_once('/') {
        Some((_, rest)) => format!(" element {rest}"),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_plugin_api::{ParamSpec, ParamType};

    const SPECS: &[ParamSpec] = &[
        ParamSpec::number(
            "look_ahead_m",
            "m",
            50.0,
            0.1,
            1000.0,
            "look-ahead distance",
        ),
        ParamSpec::boolean("integral", false, "enable the integral term"),
        ParamSpec {
            name: "gains",
            unit: "1/s",
            description: "diagonal gains",
            ty: ParamType::Numbers {
                default: 1.0,
                default_len: 3,
                min_len: 3,
                max_len: 3,
                min: 0.0,
                max: 10.0,
            },
        },
    ];

    fn validator() -> ParamValidator {
        let schema: Value = serde_json::from_str(&seahelm_plugin_api::schema_json(SPECS)).unwrap();
        ParamValidator::new(&schema).unwrap()
    }

    #[test]
    fn describes_name_unit_default_and_range() {
        let v = validator();
        let names: Vec<&str> = v.params().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["gains", "integral", "look_ahead_m"]);
        let p = &v.params()[2];
        assert_eq!(p.unit.as_deref(), Some("m"));
        assert_eq!(p.default, Some(Value::from(50.0)));
        assert_eq!(p.expected(), "a number in [0.1, 1000.0] m");
        assert_eq!(
            v.params()[0].expected(),
            "an array of numbers in [0.0, 10.0] 1/s"
        );
        // A JSON parameter whose elements are objects (the no-go zones) is not "numbers".
        let zones = ParamSpec {
            name: "no_go_zones",
            unit: "m",
            description: "zones",
            ty: ParamType::Json {
                default: "[]",
                schema: r#"{"type": "array", "items": {"type": "object"}}"#,
            },
        };
        let schema: Value =
            serde_json::from_str(&seahelm_plugin_api::schema_json(&[zones])).unwrap();
        let v = ParamValidator::new(&schema).unwrap();
        assert_eq!(v.params()[0].expected(), "an array of objects (unit m)");
    }

    #[test]
    fn out_of_range_names_parameter_unit_and_range() {
        let v = validator();
        let e = v
            .check(&serde_json::json!({"look_ahead_m": -5}))
            .unwrap_err();
        assert_eq!(e.parameter.as_deref(), Some("look_ahead_m"));
        let e = e.message;
        assert!(e.contains("`look_ahead_m`"), "{e}");
        assert!(e.contains("[0.1, 1000.0] m"), "{e}");
        let e = v
            .check(&serde_json::json!({"gains": [1, 2, 30]}))
            .unwrap_err()
            .message;
        assert!(e.contains("`gains` element 2") && e.contains("1/s"), "{e}");
    }

    #[test]
    fn unknown_parameter_suggests_the_nearest() {
        let v = validator();
        let e = v.check(&serde_json::json!({"look_ahead": 5})).unwrap_err();
        // An unknown parameter is the one the error is about.
        assert_eq!(e.parameter.as_deref(), Some("look_ahead"));
        let e = e.message;
        assert!(e.contains("did you mean `look_ahead_m`"), "{e}");
        // Nothing is near "zz": list the parameters instead of guessing.
        let e = v.check(&serde_json::json!({"zz": 5})).unwrap_err().message;
        assert_eq!(
            e,
            "unknown parameter `zz` (parameters: gains, integral, look_ahead_m)"
        );
    }

    #[test]
    fn several_problems_are_listed_one_per_line() {
        let v = validator();
        let e = v
            .check(&serde_json::json!({"look_ahead_m": -5, "integral": 3}))
            .unwrap_err()
            .message;
        let lines: Vec<&str> = e.lines().collect();
        assert_eq!(lines[0], "2 problems with the parameters:");
        assert!(lines[1].starts_with("  - parameter `integral`"), "{e}");
        assert!(lines[2].starts_with("  - parameter `look_ahead_m`"), "{e}");
    }

    #[test]
    fn valid_and_null_parameters_pass_and_non_objects_fail() {
        let v = validator();
        v.check(&serde_json::json!({"look_ahead_m": 20, "integral": true}))
            .unwrap();
        v.check(&Value::Null).unwrap();
        let e = v.check(&serde_json::json!([1])).unwrap_err();
        assert!(e.message.contains("JSON object"));
        assert_eq!(e.parameter, None);
    }
}
