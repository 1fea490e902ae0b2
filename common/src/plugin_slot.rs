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
    /// Where the plugin (and its fallback) runs: `process` (a sandboxed host process of its
    /// own; a crash or a hang is a fault of this slot) or `in_process`. Omitted: `in_process`
    /// for the standard plugins installed beside the executive, `process` for every other
    /// plugin file.
    #[serde(default)]
    pub isolation: Option<Isolation>,
}

/// Where a slot's plugin runs (docs/PLUGIN_API.md, "Isolation").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Isolation {
    /// In the executive's own process.
    InProcess,
    /// In a sandboxed host process of its own.
    Process,
}
