//! Graphviz DOT export of an expanded mission (`seahelm tree MISSION`), through petgraph.

use petgraph::dot::{Config, Dot};
use petgraph::graph::{DiGraph, NodeIndex};
use seahelm_mission::plan::{PlanKind, PlanNode};
use seahelm_mission::Plan;

fn label(n: &PlanNode) -> String {
    let name = n.path.rsplit('/').next().unwrap_or("");
    let kind = n.kind.name();
    if name.ends_with(kind) {
        name.to_string()
    } else {
        format!("{kind}: {name}")
    }
}

fn shape(n: &PlanNode) -> &'static str {
    match &n.kind {
        PlanKind::Behaviour(_) => "box",
        PlanKind::Condition(_) => "ellipse",
        _ => "octagon",
    }
}

fn add(g: &mut DiGraph<(String, &'static str), ()>, n: &PlanNode) -> NodeIndex {
    let i = g.add_node((label(n), shape(n)));
    for c in &n.children {
        let j = add(g, c);
        g.add_edge(i, j, ());
    }
    i
}

/// The mission tree and the abort branch as one DOT digraph.
pub fn to_dot(plan: &Plan) -> String {
    let mut g = DiGraph::<(String, &'static str), ()>::new();
    let root = g.add_node(("mission".to_string(), "doublecircle"));
    let t = add(&mut g, &plan.tree);
    g.add_edge(root, t, ());
    let a = add(&mut g, &plan.abort);
    g.add_edge(root, a, ());
    format!(
        "{:?}",
        Dot::with_attr_getters(
            &g,
            &[Config::EdgeNoLabel, Config::NodeNoLabel],
            &|_, _| String::new(),
            &|_, (_, (l, shape))| format!(
                "label=\"{}\" shape={shape}",
                l.replace(['"', '\\'], "'")
            ),
        )
    )
}
