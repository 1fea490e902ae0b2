//! Graphviz DOT export of an expanded mission (`seahelm tree MISSION`).
//!
//! - Every node is labelled `kind: name`, then its parameters in the units operators write
//!   ("timeout 30 min", "depth 50 m", "to (300 m, 0 m)").
//! - Shapes and colours by category: control nodes are rounded boxes marked by what they do
//!   (→ sequence, ? fallback, ⇉ parallel; reactive ones bold with a double border),
//!   decorators hexagons, conditions ellipses, behaviours plain boxes.
//! - The mission tree and the abort branch are separate labelled clusters, the abort one
//!   dashed and red, so the abort branch does not read as one more step.
//! - `rankdir=LR`: the tree grows to the right and siblings stack downwards, so a lawnmower of
//!   many legs is a readable column rather than a page-wide row.

use seahelm_mission::plan::{BehaviourKind, Condition, PlanKind, PlanNode};
use seahelm_mission::Plan;
use std::fmt::Write;

/// A number without trailing zeros (at most 3 decimals).
fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A duration as operators write it: seconds below 2 min, minutes below 2 h, else hours.
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        "∞".to_string()
    } else if s < 120.0 {
        format!("{} s", num(s))
    } else if s < 7200.0 {
        format!("{} min", num(s / 60.0))
    } else {
        format!("{} h", num(s / 3600.0))
    }
}

fn metres(m: f64) -> String {
    format!("{} m", num(m))
}

fn degrees(rad: f64) -> String {
    format!("{} deg", num(rad.to_degrees()))
}

fn point(p: &[f64; 2]) -> String {
    format!("({}, {})", metres(p[0]), metres(p[1]))
}

/// The parameters of a node, one line each.
pub fn parameters(n: &PlanNode) -> Vec<String> {
    match &n.kind {
        PlanKind::Parallel {
            success_threshold,
            failure_threshold,
        } => vec![format!(
            "success {success_threshold}, failure {failure_threshold}"
        )],
        PlanKind::Timeout { after_s } => vec![format!("after {}", duration(*after_s))],
        PlanKind::Retry { times } | PlanKind::Repeat { times } => vec![format!("{times} times")],
        PlanKind::Condition(c) => vec![match c {
            Condition::Depth { min_m, max_m } | Condition::Altitude { min_m, max_m } => {
                if max_m.is_finite() {
                    format!("{} … {}", metres(*min_m), metres(*max_m))
                } else {
                    format!("≥ {}", metres(*min_m))
                }
            }
            Condition::InsidePolygon { points } => format!("{} vertices", points.len()),
            Condition::DistanceFrom { point: p, max_m } => {
                format!("≤ {} from {}", metres(*max_m), point(p))
            }
            Condition::Elapsed {
                at_least_s,
                less_than_s,
            } => format!("{} … {}", duration(*at_least_s), duration(*less_than_s)),
            Condition::NavSource { any_of } => format!("{any_of:?}"),
            Condition::GpsFixAge { max_s } => format!("≤ {}", duration(*max_s)),
            Condition::ActuatorsAvailable { indices } => format!("effectors {indices:?}"),
        }],
        PlanKind::Behaviour(b) => {
            let mut lines = Vec::new();
            match &b.kind {
                BehaviourKind::Track { from, to } => {
                    if let Some(f) = from.filter(|f| f != to) {
                        lines.push(format!("from {}", point(&f)));
                    }
                    lines.push(format!("to {}", point(to)));
                    lines.push(format!("depth {}", metres(b.depth_m)));
                }
                BehaviourKind::Profile {
                    to,
                    upper_m,
                    lower_m,
                    hold_s,
                    pitch_rad,
                    ..
                } => {
                    lines.push(format!("to {}", point(to)));
                    lines.push(format!(
                        "depth {} … {}, hold {}, pitch {}",
                        metres(*upper_m),
                        metres(*lower_m),
                        duration(*hold_s),
                        degrees(*pitch_rad)
                    ));
                }
                BehaviourKind::Hover { at, duration_s } => {
                    if let Some(a) = at {
                        lines.push(format!("at {}", point(a)));
                    }
                    lines.push(format!(
                        "depth {}, for {}",
                        metres(b.depth_m),
                        duration(*duration_s)
                    ));
                }
                BehaviourKind::Dive => lines.push(format!("depth {}", metres(b.depth_m))),
                BehaviourKind::Surface { await_fix_s } => {
                    if *await_fix_s > 0.0 {
                        lines.push(format!("awaits a fix for {}", duration(*await_fix_s)));
                    }
                }
                BehaviourKind::WaitGpsFix {
                    max_age_s,
                    converged_within_m,
                } => {
                    lines.push(format!(
                        "fix ≤ {} old, within {}",
                        duration(*max_age_s),
                        metres(*converged_within_m)
                    ));
                }
            }
            lines.push(format!("speed {} m/s", num(b.speed_mps)));
            if b.constraints.timeout_s.is_finite() {
                lines.push(format!("timeout {}", duration(b.constraints.timeout_s)));
            }
            lines
        }
        _ => Vec::new(),
    }
}

/// The parameters of a condition or behaviour as named values (the BehaviorTree.CPP
/// export's ports); a condition's one value is unnamed.
pub fn parameters_of(n: &PlanNode) -> Vec<(&'static str, String)> {
    match &n.kind {
        PlanKind::Condition(_) => parameters(n).into_iter().map(|v| ("", v)).collect(),
        PlanKind::Behaviour(b) => {
            let mut p = Vec::new();
            match &b.kind {
                BehaviourKind::Track { from, to } => {
                    if let Some(f) = from.filter(|f| f != to) {
                        p.push(("from", point(&f)));
                    }
                    p.push(("to", point(to)));
                    p.push(("depth", metres(b.depth_m)));
                }
                BehaviourKind::Profile {
                    to,
                    upper_m,
                    lower_m,
                    ..
                } => {
                    p.push(("to", point(to)));
                    p.push((
                        "depth",
                        format!("{} … {}", metres(*upper_m), metres(*lower_m)),
                    ));
                }
                BehaviourKind::Hover { at, duration_s } => {
                    if let Some(a) = at {
                        p.push(("at", point(a)));
                    }
                    p.push(("depth", metres(b.depth_m)));
                    p.push(("duration", duration(*duration_s)));
                }
                BehaviourKind::Dive => p.push(("depth", metres(b.depth_m))),
                BehaviourKind::Surface { await_fix_s } => {
                    p.push(("await_fix", duration(*await_fix_s)));
                }
                BehaviourKind::WaitGpsFix {
                    max_age_s,
                    converged_within_m,
                } => {
                    p.push(("fix", format!("≤ {} old", duration(*max_age_s))));
                    p.push(("converged_within", metres(*converged_within_m)));
                }
            }
            p.push(("speed", format!("{} m/s", num(b.speed_mps))));
            if b.constraints.timeout_s.is_finite() {
                p.push(("timeout", duration(b.constraints.timeout_s)));
            }
            p
        }
        _ => Vec::new(),
    }
}

/// The category of a node and its DOT attributes (shape, style, colours).
fn style(k: &PlanKind) -> (&'static str, &'static str) {
    match k {
        PlanKind::Sequence | PlanKind::MemorySequence => (
            "→ ",
            "shape=box style=\"rounded,filled\" fillcolor=\"#cfe2f3\"",
        ),
        PlanKind::ReactiveSequence => (
            "→ ",
            "shape=box style=\"rounded,filled,bold\" peripheries=2 fillcolor=\"#cfe2f3\"",
        ),
        PlanKind::Fallback => (
            "? ",
            "shape=box style=\"rounded,filled\" fillcolor=\"#fce5cd\"",
        ),
        PlanKind::ReactiveFallback => (
            "? ",
            "shape=box style=\"rounded,filled,bold\" peripheries=2 fillcolor=\"#fce5cd\"",
        ),
        PlanKind::Parallel { .. } => (
            "⇉ ",
            "shape=box style=\"rounded,filled\" fillcolor=\"#d9d2e9\"",
        ),
        PlanKind::Timeout { .. }
        | PlanKind::Retry { .. }
        | PlanKind::Repeat { .. }
        | PlanKind::Invert
        | PlanKind::ForceSuccess
        | PlanKind::ForceFailure => ("", "shape=hexagon style=filled fillcolor=\"#fff2cc\""),
        PlanKind::Condition(_) => ("", "shape=ellipse style=filled fillcolor=\"#d9ead3\""),
        PlanKind::Behaviour(_) => ("", "shape=box style=filled fillcolor=\"#f3f3f3\""),
    }
}

/// Text inside a DOT string: quotes and backslashes made harmless, lines joined with `\n`.
fn escape(s: &str) -> String {
    s.replace('\\', "/").replace('"', "'")
}

fn label(n: &PlanNode) -> String {
    let name = n.path.rsplit('/').next().unwrap_or("");
    let kind = n.key;
    let (mark, _) = style(&n.kind);
    let head = if name.ends_with(kind) {
        format!("{mark}{name}")
    } else {
        format!("{mark}{kind}: {name}")
    };
    std::iter::once(head)
        .chain(parameters(n))
        .map(|l| escape(&l))
        .collect::<Vec<_>>()
        .join("\\n")
}

/// Writes `n` and its subtree as DOT nodes `n<i>`; returns the id of `n`.
fn add(out: &mut String, next: &mut usize, n: &PlanNode, edges: &mut Vec<(usize, usize)>) -> usize {
    let id = *next;
    *next += 1;
    let _ = writeln!(
        out,
        "    n{id} [label=\"{}\" {}];",
        label(n),
        style(&n.kind).1
    );
    for c in &n.children {
        let j = add(out, next, c, edges);
        edges.push((id, j));
    }
    id
}

/// The mission tree and the abort branch as one DOT digraph.
pub fn to_dot(plan: &Plan) -> String {
    let mut out = String::from("digraph {\n");
    out.push_str("  rankdir=LR;\n  node [fontname=\"Helvetica\" fontsize=10];\n");
    out.push_str("  mission [label=\"mission\" shape=doublecircle];\n");
    let mut next = 0;
    let mut edges = Vec::new();
    out.push_str("  subgraph cluster_tree {\n    label=\"mission tree\";\n");
    let tree = add(&mut out, &mut next, &plan.tree, &mut edges);
    out.push_str("  }\n");
    out.push_str(
        "  subgraph cluster_abort {\n    label=\"abort branch: flown when a countermeasure \
         aborts or the tree fails\";\n    style=dashed;\n    color=\"#cc0000\";\n",
    );
    let abort = add(&mut out, &mut next, &plan.abort, &mut edges);
    out.push_str("  }\n");
    let _ = writeln!(out, "  mission -> n{tree} [label=\"tree\"];");
    let _ = writeln!(
        out,
        "  mission -> n{abort} [label=\"abort\" style=dashed color=\"#cc0000\"];"
    );
    for (a, b) in edges {
        let _ = writeln!(out, "  n{a} -> n{b};");
    }
    out.push_str("}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_the_units_operators_write() {
        assert_eq!(duration(30.0), "30 s");
        assert_eq!(duration(1800.0), "30 min");
        assert_eq!(duration(5400.0), "90 min");
        assert_eq!(duration(10800.0), "3 h");
        assert_eq!(duration(f64::INFINITY), "∞");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(-0.0001), "0");
    }
}
