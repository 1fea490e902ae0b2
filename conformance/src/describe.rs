//! Checks on a plugin's self-description (no plugin code runs here), and the invalid
//! parameter sets derived from its schema for `rejects_invalid_parameters`.

use serde_json::{json, Map, Value};

/// `^[a-z0-9_]+(\.[a-z0-9_]+)+$`: lowercase dotted words, at least two.
pub fn id_is_valid(id: &str) -> bool {
    let parts: Vec<&str> = id.split('.').collect();
    parts.len() >= 2
        && parts.iter().all(|p| {
            !p.is_empty()
                && p.bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        })
}

/// Semantic Versioning 2.0.0: MAJOR.MINOR.PATCH, numbers without leading zeros, optional
/// `-pre.release` and `+build` of `[0-9A-Za-z-]` dot-separated identifiers.
pub fn semver_is_valid(v: &str) -> bool {
    fn ident_ok(s: &str) -> bool {
        !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
    }
    fn numeric_ok(s: &str) -> bool {
        !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) && (s == "0" || !s.starts_with('0'))
    }
    let (rest, build) = match v.split_once('+') {
        Some((r, b)) => (r, Some(b)),
        None => (v, None),
    };
    let (core, pre) = match rest.split_once('-') {
        Some((c, p)) => (c, Some(p)),
        None => (rest, None),
    };
    let nums: Vec<&str> = core.split('.').collect();
    nums.len() == 3
        && nums.iter().all(|n| numeric_ok(n))
        && pre.is_none_or(|p| {
            p.split('.')
                .all(|i| ident_ok(i) && (!i.bytes().all(|b| b.is_ascii_digit()) || numeric_ok(i)))
        })
        && build.is_none_or(|b| b.split('.').all(ident_ok))
}

/// Everything wrong with a self-description, one line each; empty when it is valid:
/// id syntax, semver, the schema a valid draft-07 schema of an object, every property with a
/// default, and the object of all defaults valid against the schema.
pub fn self_description_problems(id: &str, version: &str, schema_text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    if !id_is_valid(id) {
        problems.push(format!(
            "id `{id}` does not match ^[a-z0-9_]+(\\.[a-z0-9_]+)+$ (lowercase dotted words, e.g. `acme.guidance.pure_pursuit`)"
        ));
    }
    if !semver_is_valid(version) {
        problems.push(format!(
            "version `{version}` is not a semantic version (MAJOR.MINOR.PATCH)"
        ));
    }
    let schema: Value = match serde_json::from_str(schema_text) {
        Ok(s) => s,
        Err(e) => {
            problems.push(format!("parameter schema is not JSON: {e}"));
            return problems;
        }
    };
    if let Err(e) = jsonschema::draft7::meta::validate(&schema) {
        problems.push(format!(
            "parameter schema is not a valid draft-07 JSON Schema: {e}"
        ));
        return problems;
    }
    let validator = match jsonschema::draft7::new(&schema) {
        Ok(v) => v,
        Err(e) => {
            problems.push(format!("parameter schema cannot be compiled: {e}"));
            return problems;
        }
    };
    if schema.get("type").and_then(Value::as_str) != Some("object") {
        problems.push("parameter schema must describe an object (\"type\": \"object\")".into());
    }
    let mut defaults = Map::new();
    for (name, prop) in properties(&schema) {
        match prop.get("default") {
            Some(d) => {
                if let Err(e) = jsonschema::draft7::validate(prop, d) {
                    problems.push(format!(
                        "parameter `{name}`: its default {d} does not satisfy its own schema: {e}"
                    ));
                }
                defaults.insert(name.clone(), d.clone());
            }
            None => problems.push(format!("parameter `{name}` has no default")),
        }
    }
    let defaults = Value::Object(defaults);
    for e in validator.iter_errors(&defaults) {
        let line = format!("the defaults do not satisfy the schema: {e}");
        if !problems.contains(&line) {
            problems.push(line);
        }
    }
    problems
}

fn properties(schema: &Value) -> Vec<(String, &Value)> {
    schema
        .get("properties")
        .and_then(Value::as_object)
        .map(|p| p.iter().map(|(k, v)| (k.clone(), v)).collect())
        .unwrap_or_default()
}

/// One invalid parameter object, what makes it invalid, and the parameter it is about
/// (the rejection message must name it).
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidCase {
    pub what: String,
    pub params: Value,
    pub names: Option<String>,
}

/// Invalid parameter objects generated from a schema: for each property, values out of its
/// range, of the wrong type, arrays of the wrong length or with an element out of range, and
/// words outside an enum; then an unknown name and a non-object. Only values that the schema
/// itself rejects are generated.
pub fn invalid_cases(schema_text: &str) -> Vec<InvalidCase> {
    let schema: Value = serde_json::from_str(schema_text).unwrap_or(Value::Null);
    let validator = jsonschema::draft7::new(&schema).ok();
    let mut out = Vec::new();
    for (name, prop) in properties(&schema) {
        let ty = prop.get("type").and_then(Value::as_str).unwrap_or("");
        let mut values: Vec<(String, Value)> = Vec::new();
        let num = |k: &str, p: &Value| p.get(k).and_then(Value::as_f64);
        match ty {
            "number" | "integer" => {
                if let Some(lo) = num("minimum", prop) {
                    values.push((format!("below its minimum {lo}"), json!(below(lo, ty))));
                }
                if let Some(hi) = num("maximum", prop) {
                    values.push((format!("above its maximum {hi}"), json!(above(hi, ty))));
                }
                values.push(("a string instead of a number".into(), json!("not a number")));
                if ty == "integer" {
                    values.push(("a fraction instead of an integer".into(), json!(0.5)));
                }
            }
            "boolean" => {
                values.push(("a number instead of a boolean".into(), json!(1)));
                values.push(("a string instead of a boolean".into(), json!("yes")));
            }
            "array" => {
                let items = prop.get("items").unwrap_or(&Value::Null);
                let min_items = prop.get("minItems").and_then(Value::as_u64).unwrap_or(0) as usize;
                let max_items = prop.get("maxItems").and_then(Value::as_u64);
                let ok_elem = element_value(items);
                values.push(("a number instead of an array".into(), json!(1.0)));
                if min_items > 0 {
                    values.push((
                        format!("{} element(s), fewer than {min_items}", min_items - 1),
                        Value::Array(vec![ok_elem.clone(); min_items - 1]),
                    ));
                }
                if let Some(m) = max_items {
                    values.push((
                        format!("{} elements, more than {m}", m + 1),
                        Value::Array(vec![ok_elem.clone(); m as usize + 1]),
                    ));
                }
                let len = min_items.max(1);
                if let Some(hi) = num("maximum", items) {
                    let mut a = vec![ok_elem.clone(); len];
                    a[len - 1] = json!(above(hi, "number"));
                    values.push((
                        format!("an element above its maximum {hi}"),
                        Value::Array(a),
                    ));
                }
                if let Some(lo) = num("minimum", items) {
                    let mut a = vec![ok_elem.clone(); len];
                    a[0] = json!(below(lo, "number"));
                    values.push((
                        format!("an element below its minimum {lo}"),
                        Value::Array(a),
                    ));
                }
            }
            "string" => {
                if prop.get("enum").is_some() {
                    values.push((
                        "a word outside its choices".into(),
                        json!("__not_a_choice__"),
                    ));
                }
                values.push(("a number instead of a string".into(), json!(3)));
            }
            _ => {}
        }
        for (what, v) in values {
            let mut o = Map::new();
            o.insert(name.clone(), v.clone());
            let params = Value::Object(o);
            // Keep only what the schema itself rejects (e.g. `minimum` on a non-number).
            if validator.as_ref().is_some_and(|val| val.is_valid(&params)) {
                continue;
            }
            out.push(InvalidCase {
                what: format!("`{name}` = {v} ({what})"),
                params,
                names: Some(name.clone()),
            });
        }
    }
    out.push(InvalidCase {
        what: "an unknown parameter `__conformance_unknown__`".into(),
        params: json!({"__conformance_unknown__": 1}),
        names: Some("__conformance_unknown__".into()),
    });
    out.push(InvalidCase {
        what: "an array instead of an object".into(),
        params: json!([1]),
        names: None,
    });
    out
}

fn below(lo: f64, ty: &str) -> f64 {
    let x = lo - (lo.abs() * 0.5 + 1.0);
    if ty == "integer" {
        x.floor()
    } else {
        x
    }
}

fn above(hi: f64, ty: &str) -> f64 {
    let x = hi + (hi.abs() * 0.5 + 1.0);
    if ty == "integer" {
        x.ceil()
    } else {
        x
    }
}

/// A valid element for an array schema: its minimum, or 0 clamped into [minimum, maximum].
fn element_value(items: &Value) -> Value {
    let lo = items.get("minimum").and_then(Value::as_f64);
    let hi = items.get("maximum").and_then(Value::as_f64);
    let x = match (lo, hi) {
        (Some(l), Some(h)) => 0.0_f64.max(l).min(h),
        (Some(l), None) => 0.0_f64.max(l),
        (None, Some(h)) => 0.0_f64.min(h),
        (None, None) => 0.0,
    };
    json!(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn id_syntax() {
        for ok in ["seahelm.guidance.track_following", "acme.x", "a1.b_2.c3"] {
            assert!(id_is_valid(ok), "{ok}");
        }
        for bad in [
            "track",
            "Acme.guidance",
            "acme..x",
            "acme.",
            ".acme",
            "acme.guid-ance",
            "",
        ] {
            assert!(!id_is_valid(bad), "{bad}");
        }
    }

    #[test]
    fn semver_syntax() {
        for ok in [
            "1.0.0",
            "0.1.0",
            "10.20.30",
            "1.0.0-alpha.1",
            "1.0.0+build.5",
            "1.0.0-rc.1+x",
        ] {
            assert!(semver_is_valid(ok), "{ok}");
        }
        for bad in [
            "1.0", "01.0.0", "1.0.0-", "1.0.0-01", "v1.0.0", "1.0.0+", "1.a.0",
        ] {
            assert!(!semver_is_valid(bad), "{bad}");
        }
    }

    fn schema(props: Value) -> String {
        json!({
            "$schema": "http://json-schema.org/draft-07/schema#",
            "type": "object",
            "properties": props,
            "additionalProperties": false
        })
        .to_string()
    }

    #[test]
    fn a_default_outside_its_own_range_is_reported_by_name() {
        let s =
            schema(json!({"gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 5}}));
        let p = self_description_problems("acme.regulator.x", "1.0.0", &s);
        assert!(
            p.iter()
                .any(|l| l.contains("`gain`") && l.contains("default 5")),
            "{p:?}"
        );
    }

    #[test]
    fn an_invalid_schema_and_a_missing_default_are_reported() {
        let bad = schema(json!({"gain": {"type": "no-such-type", "default": 1}}));
        let p = self_description_problems("acme.regulator.x", "1.0.0", &bad);
        assert!(
            p.iter().any(|l| l.contains("not a valid draft-07")),
            "{p:?}"
        );
        let nodefault = schema(json!({"gain": {"type": "number"}}));
        let p = self_description_problems("acme.regulator.x", "1.0.0", &nodefault);
        assert_eq!(p, vec!["parameter `gain` has no default".to_string()]);
        let good =
            schema(json!({"gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.5}}));
        assert!(self_description_problems("acme.regulator.x", "1.0.0", &good).is_empty());
    }

    #[test]
    fn invalid_cases_are_all_rejected_by_the_schema_and_cover_each_shape() {
        let s = schema(json!({
            "k": {"type": "number", "minimum": 0.1, "maximum": 10, "default": 1},
            "on": {"type": "boolean", "default": false},
            "g": {"type": "array", "minItems": 3, "maxItems": 3,
                  "items": {"type": "number", "minimum": 0, "maximum": 5}, "default": [1, 1, 1]},
            "mode": {"type": "string", "enum": ["a", "b"], "default": "a"}
        }));
        let v: Value = serde_json::from_str(&s).unwrap();
        let cases = invalid_cases(&s);
        for c in &cases {
            assert!(!jsonschema::draft7::is_valid(&v, &c.params), "{c:?}");
        }
        let has = |p: &str| cases.iter().any(|c| c.what.contains(p));
        assert!(
            has("`k` = -0.95") && has("(below its minimum 0.1)"),
            "{cases:#?}"
        );
        assert!(has("`k` = 16.0 (above its maximum 10"), "{cases:#?}");
        assert!(
            has("`g` = [0.0,0.0] (2 element(s), fewer than 3)"),
            "{cases:#?}"
        );
        assert!(
            has("`g` = [0.0,0.0,8.5] (an element above its maximum 5"),
            "{cases:#?}"
        );
        assert!(has("`on` = 1 (a number instead of a boolean)"));
        assert!(has("`mode` = \"__not_a_choice__\""));
        assert!(has("unknown parameter"));
    }
}
