//! A plugin chosen for a slot of the chain, as a vehicle file or a mission writes it.
//!
//! One rule for every kind of slot that can have a fallback (guidance modes, regulators,
//! avoidance strategies, allocation): the fallback is written
//! `fallback: {plugin: ID, params: {...}}` and is constructed from **its own** `params` over
//! its own defaults, never from the primary's. `fallback: ID` is short for
//! `fallback: {plugin: ID}` (the fallback's defaults). Mission-level settings that the
//! executive passes to every plugin declaring them (a guidance mode's look-ahead, an
//! avoidance strategy's no-go zones) reach the fallback too.

use crate::spans::Keyed;
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::{Map, Value};
use serde_saphyr::{Location, Spanned};
use std::collections::BTreeMap;

/// A plugin's parameters as written, each with the place of its key.
pub type Params = Keyed<Map<String, Value>>;

// Also where its plugin id is written; equality compares what is chosen, not where. (The
// doc comment below is the schema's description.)
/// A plugin chosen for one slot, with its parameters (passed to the plugin as JSON).
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PluginSlot {
    pub plugin: String,
    /// Where `plugin`'s value is written (unknown for a slot built in code).
    #[serde(skip)]
    pub plugin_at: Location,
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, Value>")]
    pub params: Params,
    /// The plugin that takes over if this one faults, with its own parameters:
    /// `{plugin: ID, params: {...}}`, or just `ID` for its defaults. Never given the
    /// primary's parameters.
    #[serde(default)]
    pub fallback: Option<Fallback>,
    /// Where the plugin (and its fallback) runs: `process` (a sandboxed host process of its
    /// own; a crash or a hang is a fault of this slot) or `in_process`. Omitted: `in_process`
    /// for the standard plugins installed beside the executive, `process` for every other
    /// plugin file.
    #[serde(default)]
    pub isolation: Option<Isolation>,
}

/// Where a slot's plugin runs (docs/PLUGIN_API.md, "Isolation").
/// Only a plugin that runs in a host process of its own may be a `panic = "abort"` build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Isolation {
    /// In the executive's own process.
    #[default]
    InProcess,
    /// In a sandboxed host process of its own.
    Process,
}

impl Isolation {
    /// The spelling of the vehicle file.
    pub fn as_str(self) -> &'static str {
        match self {
            Isolation::InProcess => "in_process",
            Isolation::Process => "process",
        }
    }
}

/// The fallback of a slot: a plugin id and the fallback's own parameters (its defaults where
/// absent). Written as a mapping `{plugin, params}` or as the bare id.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[schemars(with = "FallbackForm")]
pub struct Fallback {
    pub plugin: String,
    /// Where the fallback's plugin id is written.
    #[serde(skip)]
    pub plugin_at: Location,
    pub params: Params,
    /// Where `params:` is written, when it is.
    #[serde(skip)]
    pub params_at: Option<Location>,
}

impl Fallback {
    /// A fallback on its own defaults.
    pub fn id(plugin: impl Into<String>) -> Fallback {
        Fallback {
            plugin: plugin.into(),
            plugin_at: Location::UNKNOWN,
            params: Params::default(),
            params_at: None,
        }
    }
}

/// The two ways of writing a [`Fallback`] (for the schema).
#[derive(Deserialize, JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)] // read through `Fallback`'s own deserializer
enum FallbackForm {
    /// The fallback's plugin id; it runs on its own defaults.
    Id(String),
    /// The fallback's plugin id and its own parameters.
    Full(FallbackSpec),
}

/// `{plugin, params}` of a fallback.
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct FallbackSpec {
    /// Plugin id of the fallback.
    #[schemars(with = "String")]
    plugin: Spanned<String>,
    /// The fallback's own parameters (its defaults where absent).
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, Value>")]
    params: Params,
}

impl PartialEq for PluginSlot {
    fn eq(&self, o: &Self) -> bool {
        (&self.plugin, &self.params, &self.fallback, self.isolation)
            == (&o.plugin, &o.params, &o.fallback, o.isolation)
    }
}

impl PartialEq for Fallback {
    fn eq(&self, o: &Self) -> bool {
        (&self.plugin, &self.params) == (&o.plugin, &o.params)
    }
}

/// [`PluginSlot`] as read, with the places of its plugin ids.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SlotForm {
    plugin: Spanned<String>,
    #[serde(default)]
    params: Params,
    #[serde(default)]
    fallback: Option<Spanned<Fallback>>,
    #[serde(default)]
    isolation: Option<Isolation>,
}

impl<'de> Deserialize<'de> for PluginSlot {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<PluginSlot, D::Error> {
        let f = SlotForm::deserialize(d)?;
        let fallback = f.fallback.map(|fb| {
            // A bare id is placed by its own node; a mapping by its `plugin:` value.
            let at = fb.referenced;
            let mut fb = fb.value;
            if fb.plugin_at.line() == 0 {
                fb.plugin_at = at;
            }
            fb
        });
        Ok(PluginSlot {
            plugin: f.plugin.value,
            plugin_at: f.plugin.referenced,
            params: f.params,
            fallback,
            isolation: f.isolation,
        })
    }
}

impl<'de> Deserialize<'de> for Fallback {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Fallback, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Fallback;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a plugin id, or a mapping {plugin: ID, params: {...}}")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Fallback, E> {
                Ok(Fallback::id(s))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, m: A) -> Result<Fallback, A::Error> {
                let s = Keyed::<FallbackSpec>::from_map(m)?;
                let params_at = s.key("params");
                let FallbackSpec { plugin, params } = s.into_inner();
                Ok(Fallback {
                    plugin: plugin.value,
                    plugin_at: plugin.referenced,
                    params,
                    params_at,
                })
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fallback_is_an_id_or_a_mapping_with_its_own_params() {
        let bare: PluginSlot =
            serde_saphyr::from_str("{plugin: a, params: {k: 1}, fallback: b}").unwrap();
        assert_eq!(bare.fallback, Some(Fallback::id("b")));
        let full: PluginSlot =
            serde_saphyr::from_str("plugin: a\nfallback: {plugin: b, params: {k: 2}}\n").unwrap();
        let fb = full.fallback.unwrap();
        assert_eq!(
            (fb.plugin.as_str(), &fb.params["k"]),
            ("b", &Value::from(2))
        );
        // where its parameters are written
        let at = |l: Option<Location>| l.map(|l| (l.line(), l.column()));
        assert_eq!(at(fb.params_at), Some((2, 23)));
        assert_eq!(at(Some(fb.plugin_at)), Some((2, 20)));
        assert_eq!(at(Some(full.plugin_at)), Some((1, 9)));
        let bare_at = bare.fallback.as_ref().map(|f| f.plugin_at);
        assert_eq!(at(bare_at), Some((1, 39)));
        assert_eq!(at(fb.params.key("k")), Some((2, 32)));
        let e =
            serde_saphyr::from_str::<PluginSlot>("{plugin: a, fallback: {plugin: b, param: {}}}")
                .unwrap_err();
        assert!(e.to_string().contains("param"), "{e}");
        let e = serde_saphyr::from_str::<PluginSlot>("{plugin: a, fallback: 3}").unwrap_err();
        assert!(e.to_string().contains("a plugin id, or a mapping"), "{e}");
    }
}
