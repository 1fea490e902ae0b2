//! BehaviorTree.CPP v4 XML export of an expanded mission (`seahelm tree MISSION --format
//! btcpp-xml`), for Groot2 and other BT.CPP tools.
//!
//! Control nodes and decorators that mean the same as a BT.CPP builtin are written as that
//! builtin with its own ports: `sequence` → `Sequence`, `memory_sequence` →
//! `SequenceWithMemory`, `fallback` → `Fallback`, the reactive ones → `ReactiveSequence` /
//! `ReactiveFallback`, `parallel` → `Parallel` (`success_count`, `failure_count`), `timeout` →
//! `Timeout` (`msec`), `retry` → `RetryUntilSuccessful` (`num_attempts`), `repeat` → `Repeat`
//! (`num_cycles`), `invert` → `Inverter`, `force_success`/`force_failure` → `ForceSuccess` /
//! `ForceFailure`. Conditions and behaviours are Seahelm's own nodes (`Condition` and
//! `Action` in `<TreeNodesModel>`), their parameters input ports holding the values in the
//! units operators write. The mission tree is `BehaviorTree ID="MissionTree"` (the one to
//! execute), the abort branch `BehaviorTree ID="AbortBranch"`.

use crate::dot::parameters_of;
use seahelm_mission::plan::{Condition, PlanKind, PlanNode};
use seahelm_mission::Plan;
use std::fmt::Write;

/// The BT.CPP v4 builtins this export uses, with their ports.
pub const BUILTINS: &[(&str, &[&str])] = &[
    ("Sequence", &[]),
    ("SequenceWithMemory", &[]),
    ("Fallback", &[]),
    ("ReactiveSequence", &[]),
    ("ReactiveFallback", &[]),
    ("Parallel", &["success_count", "failure_count"]),
    ("Timeout", &["msec"]),
    ("RetryUntilSuccessful", &["num_attempts"]),
    ("Repeat", &["num_cycles"]),
    ("Inverter", &[]),
    ("ForceSuccess", &[]),
    ("ForceFailure", &[]),
];

/// Seahelm's own nodes: (ID, `Action` or `Condition`, input ports, what it does).
pub const MODEL: &[(&str, &str, &[&str], &str)] = &[
    (
        "Track",
        "Action",
        &["from", "to", "depth", "speed", "timeout"],
        "follow the track S→D at a depth",
    ),
    (
        "Waypoint",
        "Action",
        &["to", "depth", "speed", "timeout"],
        "go to a point",
    ),
    (
        "Profile",
        "Action",
        &["to", "depth", "speed", "timeout"],
        "yo-yo between two depths along S→D",
    ),
    (
        "Hover",
        "Action",
        &["at", "depth", "duration", "speed", "timeout"],
        "keep station at a point",
    ),
    (
        "HoldPosition",
        "Action",
        &["depth", "duration", "speed", "timeout"],
        "keep station where it starts",
    ),
    (
        "Dive",
        "Action",
        &["depth", "speed", "timeout"],
        "change depth on the spot",
    ),
    (
        "Surface",
        "Action",
        &["await_fix", "speed", "timeout"],
        "go to the surface and stay there for a GPS fix",
    ),
    (
        "WaitGpsFix",
        "Action",
        &["fix", "converged_within", "speed", "timeout"],
        "wait at the surface for GPS fixes until the estimate has converged onto them",
    ),
    ("Depth", "Condition", &["range"], "depth within bounds"),
    (
        "Altitude",
        "Condition",
        &["range"],
        "altitude within bounds",
    ),
    (
        "InsidePolygon",
        "Condition",
        &["polygon"],
        "position inside a polygon",
    ),
    (
        "DistanceFrom",
        "Condition",
        &["within"],
        "within a distance of a point",
    ),
    (
        "Elapsed",
        "Condition",
        &["range"],
        "mission time within bounds",
    ),
    (
        "NavSource",
        "Condition",
        &["any_of"],
        "navigation source one of",
    ),
    ("GpsFixAge", "Condition", &["max"], "GPS fix recent enough"),
    (
        "ActuatorsAvailable",
        "Condition",
        &["effectors"],
        "effectors available",
    ),
];

/// The element name of a node and its ports (name, value).
fn element(n: &PlanNode) -> (&'static str, Vec<(&'static str, String)>) {
    match &n.kind {
        PlanKind::Sequence => ("Sequence", vec![]),
        PlanKind::MemorySequence => ("SequenceWithMemory", vec![]),
        PlanKind::Fallback => ("Fallback", vec![]),
        PlanKind::ReactiveSequence => ("ReactiveSequence", vec![]),
        PlanKind::ReactiveFallback => ("ReactiveFallback", vec![]),
        PlanKind::Parallel {
            success_threshold,
            failure_threshold,
        } => (
            "Parallel",
            vec![
                ("success_count", success_threshold.to_string()),
                ("failure_count", failure_threshold.to_string()),
            ],
        ),
        PlanKind::Timeout { after_s } => (
            "Timeout",
            vec![("msec", format!("{}", (after_s * 1000.0).round() as u64))],
        ),
        PlanKind::Retry { times } => (
            "RetryUntilSuccessful",
            vec![("num_attempts", times.to_string())],
        ),
        PlanKind::Repeat { times } => ("Repeat", vec![("num_cycles", times.to_string())]),
        PlanKind::Invert => ("Inverter", vec![]),
        PlanKind::ForceSuccess => ("ForceSuccess", vec![]),
        PlanKind::ForceFailure => ("ForceFailure", vec![]),
        PlanKind::Condition(c) => {
            let port = match c {
                Condition::Depth { .. } | Condition::Altitude { .. } => "range",
                Condition::InsidePolygon { .. } => "polygon",
                Condition::DistanceFrom { .. } => "within",
                Condition::Elapsed { .. } => "range",
                Condition::NavSource { .. } => "any_of",
                Condition::GpsFixAge { .. } => "max",
                Condition::ActuatorsAvailable { .. } => "effectors",
            };
            let value = parameters_of(n)
                .into_iter()
                .next()
                .map(|(_, v)| v)
                .unwrap_or_default();
            (own(n), vec![(port, value)])
        }
        PlanKind::Behaviour(_) => (own(n), parameters_of(n)),
    }
}

/// The id in [`MODEL`] of a condition or behaviour: its YAML key in CamelCase, so a node is
/// exported as the kind the mission wrote (a `hover` without `at` is a `Hover`, not the
/// `HoldPosition` it flies the same as). `Seahelm` for a kind without a model entry, which
/// BT.CPP refuses to load (a test keeps every kind in the model).
fn own(n: &PlanNode) -> &'static str {
    MODEL
        .iter()
        .map(|m| m.0)
        .find(|id| snake(id) == n.key)
        .unwrap_or("Seahelm")
}

/// `WaitGpsFix` → `wait_gps_fix`.
fn snake(id: &str) -> String {
    let mut s = String::with_capacity(id.len() + 4);
    for (i, c) in id.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
    }
    s
}

// XML attribute text.
use seahelm_common::markup::escape as attr;

fn write_node(out: &mut String, n: &PlanNode, depth: usize) {
    let (id, ports) = element(n);
    let name = n.path.rsplit('/').next().unwrap_or("");
    let pad = "  ".repeat(depth);
    let _ = write!(out, "{pad}<{id} name=\"{}\"", attr(name));
    for (k, v) in &ports {
        let _ = write!(out, " {k}=\"{}\"", attr(v));
    }
    if n.children.is_empty() {
        out.push_str("/>\n");
    } else {
        out.push_str(">\n");
        for c in &n.children {
            write_node(out, c, depth + 1);
        }
        let _ = writeln!(out, "{pad}</{id}>");
    }
}

/// The mission as a BehaviorTree.CPP v4 XML document.
pub fn to_xml(plan: &Plan) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<root BTCPP_format=\"4\" main_tree_to_execute=\"MissionTree\">\n");
    for (id, node) in [("MissionTree", &plan.tree), ("AbortBranch", &plan.abort)] {
        let _ = writeln!(out, "  <BehaviorTree ID=\"{id}\">");
        write_node(&mut out, node, 2);
        out.push_str("  </BehaviorTree>\n");
    }
    out.push_str("  <TreeNodesModel>\n");
    for (id, kind, ports, what) in MODEL {
        let _ = writeln!(out, "    <{kind} ID=\"{id}\">");
        for p in *ports {
            let _ = writeln!(out, "      <input_port name=\"{p}\" type=\"std::string\"/>");
        }
        // Where BT.CPP's own model writer puts a node's description.
        let _ = writeln!(
            out,
            "      <MetadataFields>\n        <Metadata description=\"{}\"/>\n      </MetadataFields>",
            attr(what)
        );
        let _ = writeln!(out, "    </{kind}>");
    }
    out.push_str("  </TreeNodesModel>\n</root>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use seahelm_mission::Mission;
    use std::path::Path;

    /// Every condition and behaviour of the every-kind mission is exported as the model
    /// entry of the kind the mission wrote, and every attribute it gets is a declared port.
    #[test]
    fn every_leaf_is_its_written_kind_with_declared_ports() {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/btcpp/every-kind.yaml");
        let m = Mission::load(&file).unwrap_or_else(|e| panic!("{}", e.render()));
        let mut leaves = Vec::new();
        fn walk<'a>(n: &'a PlanNode, out: &mut Vec<&'a PlanNode>) {
            if matches!(n.kind, PlanKind::Condition(_) | PlanKind::Behaviour(_)) {
                out.push(n);
            }
            n.children.iter().for_each(|c| walk(c, out));
        }
        walk(&m.plan.tree, &mut leaves);
        let mut keys: Vec<&str> = leaves.iter().map(|n| n.key).collect();
        keys.sort_unstable();
        keys.dedup();
        // Eight conditions and eight behaviours (a lawnmower's legs are tracks).
        assert_eq!(keys.len(), 16, "{keys:?}");
        for n in leaves {
            let (id, ports) = element(n);
            let model = MODEL
                .iter()
                .find(|m| m.0 == id)
                .unwrap_or_else(|| panic!("`{}` has no model entry", n.key));
            assert_eq!(snake(id), n.key);
            for (port, _) in &ports {
                assert!(model.2.contains(port), "{id} has no port `{port}`");
            }
        }
        let xml = to_xml(&m.plan);
        assert!(xml.contains("<Hover name=\"0:hover\""), "{xml}");
        assert!(
            xml.contains("<HoldPosition name=\"0:hold_position\""),
            "{xml}"
        );
        assert!(!xml.contains("<Seahelm "), "{xml}");
    }
}
