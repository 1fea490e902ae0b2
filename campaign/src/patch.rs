//! Patches on a YAML document: replace the value at a dotted path.
//!
//! A path is keys and array indices joined by `.`: `guidance.horizontal.plugin`,
//! `effectors.2.params.area_m2`. Every step must exist — a misspelt key is an error naming
//! the keys that do exist — except that with `create: true` the last key may be new in an
//! existing mapping (to give a plugin slot `params` it did not have, or a mission's
//! `simulation` the `faults` it did not have).

use serde::Deserialize;
use serde_json::Value;

/// One patch: a campaign variation's value for one run (docs/CAMPAIGNS.md), or a variant or
/// scenario of the GNC comparison (docs/gnc-compare.yaml).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Patch {
    /// Dotted path from the document root.
    pub path: String,
    /// The new value, any YAML.
    pub value: Value,
    /// The last key may be added to an existing mapping.
    #[serde(default)]
    pub create: bool,
}

/// Replaces the value at `patch.path` in `doc`. The error says which step of the path failed
/// and what was there instead.
pub fn apply(doc: &mut Value, patch: &Patch) -> Result<(), String> {
    let steps: Vec<&str> = patch.path.split('.').collect();
    if steps.iter().any(|s| s.is_empty()) {
        return Err(format!(
            "`{}` is not a path (keys and indices joined by `.`)",
            patch.path
        ));
    }
    let mut here = doc;
    for (k, step) in steps.iter().enumerate() {
        let last = k + 1 == steps.len();
        let at = if k == 0 {
            "the document root".to_string()
        } else {
            format!("`{}`", steps[..k].join("."))
        };
        here = match here {
            Value::Object(map) => {
                if !map.contains_key(*step) {
                    if last && patch.create {
                        map.insert((*step).to_string(), patch.value.clone());
                        return Ok(());
                    }
                    let keys: Vec<&str> = map.keys().map(String::as_str).collect();
                    let hint = if last {
                        " (add `create: true` to add it)"
                    } else {
                        ""
                    };
                    return Err(format!(
                        "no key `{step}` under {at}{hint}; it has: {}",
                        keys.join(", ")
                    ));
                }
                // Checked just above.
                let Some(v) = map.get_mut(*step) else {
                    return Err(format!("no key `{step}` under {at}"));
                };
                v
            }
            Value::Array(items) => {
                let len = items.len();
                match step.parse::<usize>() {
                    Ok(i) if i < len => &mut items[i],
                    _ => {
                        return Err(format!(
                            "`{step}` under {at}: a list of {len} needs an index 0…{}",
                            len.saturating_sub(1)
                        ))
                    }
                }
            }
            other => {
                return Err(format!(
                    "`{step}` under {at}: that is a {}, not a mapping or a list",
                    kind(other)
                ))
            }
        };
    }
    *here = patch.value.clone();
    Ok(())
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "list",
        Value::Object(_) => "mapping",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn patch(path: &str, value: Value) -> Patch {
        Patch {
            path: path.into(),
            value,
            create: false,
        }
    }

    fn doc() -> Value {
        json!({
            "guidance": {"horizontal": {"plugin": "seahelm.guidance.track_following",
                                         "params": {"look_ahead_m": 50.0}}},
            "allocation": {"plugin": "seahelm.allocation.pseudo_inverse"},
            "effectors": [{"name": "a", "params": {"k": 1.0}}, {"name": "b", "params": {"k": 2.0}}]
        })
    }

    #[test]
    fn replaces_a_value_in_mappings_and_lists() {
        let mut d = doc();
        apply(
            &mut d,
            &patch(
                "guidance.horizontal.plugin",
                json!("seahelm.guidance.integral_los"),
            ),
        )
        .unwrap();
        apply(&mut d, &patch("effectors.1.params.k", json!(5.0))).unwrap();
        apply(&mut d, &patch("guidance.horizontal.params", json!({}))).unwrap();
        assert_eq!(
            d["guidance"]["horizontal"],
            json!({"plugin": "seahelm.guidance.integral_los", "params": {}})
        );
        assert_eq!(d["effectors"][1]["params"]["k"], json!(5.0));
        assert_eq!(d["effectors"][0]["params"]["k"], json!(1.0));
    }

    #[test]
    fn an_unknown_key_is_an_error_naming_the_keys_that_exist() {
        let mut d = doc();
        let e = apply(&mut d, &patch("guidance.horizontl.plugin", json!("x"))).unwrap_err();
        assert_eq!(e, "no key `horizontl` under `guidance`; it has: horizontal");
        // Nothing was changed.
        assert_eq!(d, doc());
    }

    #[test]
    fn a_new_last_key_needs_create() {
        let mut d = doc();
        let p = patch("allocation.params", json!({"gamma": 1e6}));
        let e = apply(&mut d, &p).unwrap_err();
        assert!(e.contains("add `create: true`"), "{e}");
        apply(&mut d, &Patch { create: true, ..p }).unwrap();
        assert_eq!(d["allocation"]["params"]["gamma"], json!(1e6));
        // create never makes intermediate mappings.
        let e = apply(
            &mut d,
            &Patch {
                create: true,
                ..patch("regulators.velocity.plugin", json!("x"))
            },
        )
        .unwrap_err();
        assert!(
            e.starts_with("no key `regulators` under the document root"),
            "{e}"
        );
    }

    #[test]
    fn bad_indices_and_scalars_in_the_way_are_errors() {
        let mut d = doc();
        let e = apply(&mut d, &patch("effectors.2.name", json!("c"))).unwrap_err();
        assert_eq!(e, "`2` under `effectors`: a list of 2 needs an index 0…1");
        let e = apply(&mut d, &patch("allocation.plugin.id", json!("c"))).unwrap_err();
        assert_eq!(
            e,
            "`id` under `allocation.plugin`: that is a string, not a mapping or a list"
        );
        let e = apply(&mut d, &patch("guidance..plugin", json!("c"))).unwrap_err();
        assert!(e.contains("is not a path"), "{e}");
    }
}
