//! A plugin chosen for a slot of the chain, as a vehicle file or a mission writes it.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// A plugin chosen for one slot, with its parameters (passed to the plugin as JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PluginSlot {
    pub plugin: String,
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, Value>")]
    pub params: Map<String, Value>,
    /// Plugin id to use if this one faults.
    #[serde(default)]
    pub fallback: Option<String>,
}
