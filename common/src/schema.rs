//! Conventions shared by the JSON Schemas of mission and vehicle files.

use schemars::transform::Transform;
use schemars::Schema;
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

/// [`strip_null_defaults`] as a schemars transform: schemars writes the `"default": null`
/// of every optional field, this removes them as the schema is generated.
#[derive(Debug, Clone, Copy)]
pub struct NoNullDefaults;

impl Transform for NoNullDefaults {
    fn transform(&mut self, schema: &mut Schema) {
        if let Some(o) = schema.as_object_mut() {
            if o.get("default") == Some(&Value::Null) {
                o.remove("default");
            }
            o.values_mut().for_each(strip_null_defaults);
        }
    }
}

/// A schemars transform that applies `f` to the root schema as a JSON value (the whole
/// schema: its definitions are inside it when root transforms run).
pub fn on_value(f: fn(&mut Value)) -> impl Transform + Clone + Send + 'static {
    move |schema: &mut Schema| {
        if let Some(o) = schema.as_object_mut() {
            let mut v = Value::Object(std::mem::take(o));
            f(&mut v);
            if let Value::Object(m) = v {
                *o = m;
            }
        }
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

    #[derive(schemars::JsonSchema)]
    #[allow(dead_code)]
    struct Optional {
        /// An optional field: schemars gives it `"default": null`.
        #[serde(default)]
        a: Option<u32>,
        #[serde(default)]
        b: Option<String>,
    }

    #[test]
    fn the_transform_leaves_no_null_default_in_a_generated_schema() {
        let plain = schemars::generate::SchemaSettings::draft07()
            .into_generator()
            .into_root_schema_for::<Optional>()
            .to_value();
        assert!(plain.to_string().contains(r#""default":null"#), "{plain}");
        let fixed = schemars::generate::SchemaSettings::draft07()
            .with_transform(NoNullDefaults)
            .into_generator()
            .into_root_schema_for::<Optional>()
            .to_value();
        assert!(!fixed.to_string().contains(r#""default":null"#), "{fixed}");
        assert_eq!(
            fixed["properties"]["a"]["description"],
            plain["properties"]["a"]["description"]
        );
    }
}
