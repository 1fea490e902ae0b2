//! `subtree`: a call of a reusable subtree from `subtrees:`, expanded in place at load.

use super::{Declared, NodeKind};
use crate::error::MissionError;
use crate::expand::{Args, Expander, MAX_SUBTREE_DEPTH};
use crate::fields::Desc;
use crate::plan::{PlanKind, PlanNode};
use crate::spec::ArgValue;
use crate::units::Scalar;
use schemars::JsonSchema;
use serde::Deserialize;
use serde_saphyr::{Location, Spanned};
use std::collections::BTreeMap;

/// A call of a reusable subtree.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubtreeCall {
    /// Name under `subtrees:`.
    #[serde(rename = "ref")]
    #[schemars(with = "String")]
    pub reference: Spanned<String>,
    /// Name shown in logs and the tree (default: the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// Values of the subtree's parameters (numbers or strings with units, or `$outer`).
    #[serde(default)]
    pub args: BTreeMap<String, ArgValue>,
}

impl Declared for SubtreeCall {
    const FIELDS: &'static [Desc] = &[];
}

impl NodeKind for SubtreeCall {
    /// An unnamed call is named after the subtree it calls.
    fn default_name(&self) -> Option<&str> {
        Some(&self.reference.value)
    }

    fn expand(
        &self,
        x: &mut Expander<'_>,
        args: &Args,
        path: &str,
        _at: Location,
    ) -> Result<(PlanKind, Vec<PlanNode>), MissionError> {
        let name = &self.reference.value;
        let at = self.reference.referenced;
        let m = x.m;
        let def = m.subtrees.get(name).ok_or_else(|| {
            let known: Vec<&str> = m.subtrees.keys().map(|s| s.as_str()).collect();
            x.err(
                at,
                format!(
                    "no subtree named `{name}` (defined: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            )
        })?;
        if let Some(i) = x.stack.iter().position(|s| s == name) {
            let mut cycle: Vec<&str> = x.stack[i..].iter().map(|s| s.as_str()).collect();
            cycle.push(name);
            return Err(x.err(at, format!("subtrees form a cycle: {}", cycle.join(" → "))));
        }
        if x.stack.len() >= MAX_SUBTREE_DEPTH {
            return Err(x.err(at, format!("subtrees nest deeper than {MAX_SUBTREE_DEPTH}")));
        }
        // Arguments: substitute outer parameters now, so the callee sees literals only.
        let mut inner = Args::new();
        for (k, v) in &self.args {
            if !def.params.contains(k) {
                return Err(x.err(
                    v.at,
                    format!(
                        "subtree `{name}` has no parameter `{k}` (parameters: {})",
                        def.params.join(", ")
                    ),
                ));
            }
            let v = match &v.value {
                Scalar::Text(s) if s.starts_with('$') => {
                    args.get(&s[1..]).cloned().ok_or_else(|| {
                        x.err(
                            v.at,
                            format!("parameter `{s}` is not given to this subtree"),
                        )
                    })?
                }
                _ => v.clone(),
            };
            inner.insert(k.clone(), v);
        }
        if let Some(missing) = def.params.iter().find(|p| !inner.contains_key(*p)) {
            return Err(x.err(at, format!("subtree `{name}` needs parameter `{missing}`")));
        }
        x.stack.push(name.clone());
        let r = x.node_at(&def.tree, &inner, path, 0);
        x.stack.pop();
        // The call is a transparent wrapper: a one-child sequence keeps the call's name.
        Ok((PlanKind::Sequence, vec![r?]))
    }
}
