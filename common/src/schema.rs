//! Conventions shared by the JSON Schemas of mission and vehicle files.

use serde_json::Value;

/// Removes every `"default": null` (schemars writes one for each optional field): `null` is
/// not a value a file may write, and what an absent field means is told in its description.
pub fn strip_null_defaults(v: &mut Value) {
    match v {
        Value::Object(o) => {
            if o.get("default") == Some(&Value::Null) {
                o.remove("default");
            }
            o.values_mut().for_each(strip_null_defaults);
        }
        Value::Array(a) => a.iter_mut().for_each(strip_null_defaults),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_defaults_go_and_other_defaults_stay() {
        let mut v = serde_json::json!({
            "default": null,
            "properties": {"a": {"default": null, "type": "string"}, "b": {"default": 3}},
            "anyOf": [{"default": null}]
        });
        strip_null_defaults(&mut v);
        assert_eq!(
            v,
            serde_json::json!({
                "properties": {"a": {"type": "string"}, "b": {"default": 3}},
                "anyOf": [{}]
            })
        );
    }
}
