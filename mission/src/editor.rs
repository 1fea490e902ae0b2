//! What editors need from the mission schema beyond what the types say. yaml-language-server
//! is the reference editor (`tools/editor_check.mjs` drives it in CI); every rule here is
//! standard draft-07 or one of its documented keywords (`errorMessage`,
//! `patternErrorMessage`), so other editors lose nothing.
//!
//! - An optional quantity is `if: {type: null}, else: QUANTITY` rather than
//!   `anyOf: [QUANTITY, null]`: the editor merges the type errors of `anyOf` branches into
//!   "Expected string | null" and drops the quantity's own message (`needs a unit, for
//!   example …`); `null` stays valid, as it is for the loader (an absent field).
//! - Every one-key variant (node kinds, health checks, faults, seabeds, currents) carries a
//!   `title`, on the variant and on its property (hovers name the node, not the file's
//!   type), and the loader's message for an unknown variant as its `errorMessage`.
//! - Guidance modes offer the standard modes of their plane as `examples`, and a standard
//!   mode of another plane is an error in the loader's words.

use crate::units::{Metres, MetresPerSecond, Number, Radians, Seconds, Q};
use schemars::JsonSchema;
use serde_json::{json, Value};

/// The title of the mission file (the schema's root).
pub const TITLE: &str = "Seahelm mission";

/// The standard guidance modes, by plane: (the `modes:` key, the plane as the loader names
/// it, the modes' short names). Each is `seahelm.guidance.<name>`; a test compares this list
/// with the catalogue the standard plugins describe.
pub const STANDARD_MODES: &[(&str, &str, &[&str])] = &[
    (
        "frontal",
        "Frontal",
        &["frontal_disabled", "roll_passthrough"],
    ),
    (
        "vertical",
        "Vertical",
        &["flight_depth", "hover_depth", "vertical_disabled"],
    ),
    (
        "horizontal",
        "Horizontal",
        &[
            "track_following",
            "track_following_strafe",
            "integral_los",
            "adaptive_los",
            "horizontal_disabled",
        ],
    ),
];

/// What the node categories (`x-category`) are called in titles.
const CATEGORIES: &[(&str, &str)] = &[
    ("control", "control node"),
    ("decorator", "decorator"),
    ("condition", "condition"),
    ("behaviour", "behaviour"),
    ("reuse", "subtree call"),
];

/// What the variants of other one-key definitions are called in titles.
const NOUNS: &[(&str, &str)] = &[
    ("CheckSpec", "health check"),
    ("FaultKind", "fault"),
    ("SeabedSpec", "seabed"),
    ("CurrentSpec", "current"),
];

/// Applies every rule above to the generated schema.
pub fn annotate(schema: &mut Value) {
    if let Some(o) = schema.as_object_mut() {
        o.insert("title".into(), json!(TITLE));
    }
    let quantities: Vec<String> = [
        Q::<Seconds>::schema_name(),
        Q::<Radians>::schema_name(),
        Q::<Metres>::schema_name(),
        Q::<MetresPerSecond>::schema_name(),
        Q::<Number>::schema_name(),
    ]
    .iter()
    .map(|n| format!("#/definitions/{n}"))
    .collect();
    optional_quantities(schema, &quantities);
    if let Some(defs) = schema.get_mut("definitions").and_then(Value::as_object_mut) {
        for (name, def) in defs.iter_mut() {
            one_key_variants(name, def);
        }
        if let Some(modes) = defs
            .get_mut("ModesSpec")
            .and_then(|m| m.get_mut("properties"))
        {
            standard_modes(modes);
        }
    }
}

/// `anyOf: [{$ref: QUANTITY}, {type: null}]` → `if: {type: null}, else: {$ref: QUANTITY}`,
/// everywhere in the schema.
fn optional_quantities(v: &mut Value, quantities: &[String]) {
    match v {
        Value::Object(o) => {
            let target = match o.get("anyOf").and_then(Value::as_array).map(Vec::as_slice) {
                Some([q, n]) if n == &json!({"type": "null"}) => q
                    .get("$ref")
                    .and_then(Value::as_str)
                    .filter(|r| quantities.iter().any(|q| q == r))
                    .map(str::to_string),
                _ => None,
            };
            if let Some(r) = target {
                o.remove("anyOf");
                o.insert("if".into(), json!({"type": "null"}));
                o.insert("else".into(), json!({"$ref": r}));
            }
            o.values_mut()
                .for_each(|v| optional_quantities(v, quantities));
        }
        Value::Array(a) => a
            .iter_mut()
            .for_each(|v| optional_quantities(v, quantities)),
        _ => {}
    }
}

/// serde's "expected" list: `a`; `a` or `b`; one of `a`, `b`, `c`.
fn expected(keys: &[String]) -> String {
    let quoted: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
    match quoted.as_slice() {
        [one] => one.clone(),
        [a, b] => format!("{a} or {b}"),
        all => format!("one of {}", all.join(", ")),
    }
}

/// The key of a one-key variant `{properties: {KEY: …}, required: [KEY]}`.
fn variant_key(m: &Value) -> Option<String> {
    let props = m.get("properties")?.as_object()?;
    let required = m.get("required")?.as_array()?;
    match (props.keys().next(), props.len(), required.as_slice()) {
        (Some(k), 1, [r]) if r == k => Some(k.clone()),
        _ => None,
    }
}

/// Titles and the unknown-variant message on a definition whose `oneOf` members are all
/// one-key variants.
fn one_key_variants(name: &str, def: &mut Value) {
    let Some(members) = def.get_mut("oneOf").and_then(Value::as_array_mut) else {
        return;
    };
    let Some(keys) = members.iter().map(variant_key).collect::<Option<Vec<_>>>() else {
        return;
    };
    // The loader's words (serde's): "unknown variant `trak`, expected one of `sequence`, …".
    let message = format!("unknown variant, expected {}", expected(&keys));
    let noun = NOUNS.iter().find(|(d, _)| *d == name).map(|(_, n)| *n);
    for (m, key) in members.iter_mut().zip(&keys) {
        let Some(o) = m.as_object_mut() else { continue };
        let category = o
            .get("x-category")
            .and_then(Value::as_str)
            .and_then(|c| CATEGORIES.iter().find(|(k, _)| *k == c))
            .map(|(_, n)| *n);
        let title = match category.or(noun) {
            Some(n) => format!("{key} ({n})"),
            None => key.clone(),
        };
        let description = o.get("description").cloned();
        o.insert("title".into(), json!(title));
        o.insert("errorMessage".into(), json!(message));
        if let Some(p) = o
            .get_mut("properties")
            .and_then(|p| p.get_mut(key.as_str()))
        {
            titled(p, &title, description);
        }
    }
}

/// Gives a property schema a title (and the variant's description when it has none); a bare
/// `$ref` is wrapped in `allOf` first, since draft-07 ignores a `$ref`'s siblings.
fn titled(p: &mut Value, title: &str, description: Option<Value>) {
    let Some(o) = p.as_object_mut() else { return };
    if o.len() == 1 && o.contains_key("$ref") {
        let r = o.remove("$ref").unwrap_or(Value::Null);
        o.insert("allOf".into(), json!([{ "$ref": r }]));
    }
    o.insert("title".into(), json!(title));
    if let Some(d) = description {
        o.entry("description").or_insert(d);
    }
}

/// Each plane's standard modes as `examples`; another plane's standard mode, by id or short
/// name, an error worded as the loader words it.
fn standard_modes(props: &mut Value) {
    let ids = |names: &[&str]| -> Vec<Value> {
        names
            .iter()
            .flat_map(|n| [json!(n), json!(format!("seahelm.guidance.{n}"))])
            .collect()
    };
    for (key, plane, names) in STANDARD_MODES {
        let Some(o) = props.get_mut(*key).and_then(Value::as_object_mut) else {
            continue;
        };
        o.insert("examples".into(), json!(names));
        let others: Vec<Value> = STANDARD_MODES
            .iter()
            .filter(|(k, _, _)| k != key)
            .map(|(_, other, other_names)| {
                json!({
                    "if": { "enum": ids(other_names) },
                    "then": {
                        "enum": ids(names),
                        "errorMessage": format!(
                            "a {other} guidance mode, given for the {plane} plane (the standard \
                             {plane} modes: {})",
                            names.join(", ")
                        )
                    }
                })
            })
            .collect();
        o.insert("allOf".into(), Value::Array(others));
    }
}

/// The kinds a `Node` may be, in the schema's order (what an editor must complete under
/// `tree:`).
pub fn node_kinds(schema: &Value) -> Vec<String> {
    schema["definitions"]["Node"]["oneOf"]
        .as_array()
        .map(|a| a.iter().filter_map(variant_key).collect())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_node_kind_is_titled_and_an_unknown_kind_gets_the_loaders_message() {
        let schema = crate::schema();
        let kinds = node_kinds(&schema);
        assert_eq!(kinds.len(), 30, "{kinds:?}");
        // The loader's own message for an unknown kind, from serde.
        let src = "name: x\nvehicle: v\norigin: {lat: 1, lon: 2}\ndefaults: {speed: 1, \
                   depth_tolerance: 1, acceptance_radius: 1, pitch_min: -15 deg, \
                   pitch_max: 15 deg, modes: {}}\ntree: {trak: {}}\n";
        let e = crate::Mission::from_str(src, std::path::Path::new("t.yaml"))
            .unwrap_err()
            .to_string();
        for (m, kind) in schema["definitions"]["Node"]["oneOf"]
            .as_array()
            .unwrap()
            .iter()
            .zip(&kinds)
        {
            let title = m["title"].as_str().unwrap_or_default();
            assert!(
                title.starts_with(kind.as_str()) && title.ends_with(')'),
                "{title}"
            );
            assert_eq!(m["properties"][kind]["title"], m["title"]);
            let message = m["errorMessage"].as_str().unwrap_or_default();
            let tail = message
                .strip_prefix("unknown variant, ")
                .expect("the loader's words");
            assert!(e.contains(tail), "loader: {e}\nschema: {message}");
        }
        assert_eq!(schema["title"], TITLE);
    }

    #[test]
    fn optional_quantities_keep_null_valid_and_their_own_messages() {
        let schema = crate::schema();
        let depth = &schema["definitions"]["TrackSpec"]["properties"]["depth"];
        assert_eq!(depth["if"], json!({"type": "null"}));
        assert_eq!(depth["else"], json!({"$ref": "#/definitions/Distance"}));
        assert!(depth.get("anyOf").is_none());
        let v = jsonschema::draft7::new(&schema).unwrap();
        let mission = |depth: Value| {
            json!({"name": "x", "vehicle": "v", "origin": {"lat": 1, "lon": 2},
                "defaults": {"speed": 1, "depth_tolerance": 1, "acceptance_radius": 1,
                    "pitch_min": "-15 deg", "pitch_max": "15 deg", "modes": {}},
                "tree": {"track": {"to": {"north": 0, "east": 0}, "depth": depth}}})
        };
        assert!(v.is_valid(&mission(Value::Null)));
        assert!(v.is_valid(&mission(json!("30 m"))));
        assert!(v.is_valid(&mission(json!(30))));
        assert!(!v.is_valid(&mission(json!("30 ft"))));
        assert!(!v.is_valid(&mission(json!(20000))));
        assert!(!v.is_valid(&mission(json!("1.1.1"))));
    }

    #[test]
    fn a_standard_mode_of_another_plane_is_refused_and_its_own_are_offered() {
        let schema = crate::schema();
        let v = jsonschema::draft7::new(&schema).unwrap();
        let with = |plane: &str, mode: &str| {
            json!({"name": "x", "vehicle": "v", "origin": {"lat": 1, "lon": 2},
                "defaults": {"speed": 1, "depth_tolerance": 1, "acceptance_radius": 1,
                    "pitch_min": "-15 deg", "pitch_max": "15 deg", "modes": {plane: mode}},
                "tree": {"surface": {}}})
        };
        for (key, _, names) in STANDARD_MODES {
            let props = &schema["definitions"]["ModesSpec"]["properties"][*key];
            assert_eq!(props["examples"], json!(names));
            for (other, _, other_names) in STANDARD_MODES {
                for n in *other_names {
                    assert_eq!(v.is_valid(&with(key, n)), key == other, "{key}: {n}");
                    let id = format!("seahelm.guidance.{n}");
                    assert_eq!(v.is_valid(&with(key, &id)), key == other, "{key}: {id}");
                }
            }
            // A third party's mode is the loader's to judge.
            assert!(v.is_valid(&with(key, "acme.guidance.spiral")));
        }
    }

    #[test]
    fn control_nodes_need_a_child_in_the_schema_too() {
        let schema = crate::schema();
        for (def, prop) in crate::fields::control::LISTS {
            assert_eq!(
                schema["definitions"][*def]["properties"][*prop]["minItems"],
                json!(crate::fields::control::MIN_CHILDREN),
                "{def}.{prop}"
            );
        }
    }
}
