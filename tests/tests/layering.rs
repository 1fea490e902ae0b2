//! The crates are layered along the tick's data flow (docs/ARCHITECTURE.md): a crate may depend
//! only on crates of strictly lower layers. This test reads the real dependency graph from
//! `cargo metadata` and fails on any edge that points sideways or up, on a workspace crate that
//! has no layer, and on a layer table that disagrees with docs/ARCHITECTURE.md.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// The intended layers of the crates in docs/ARCHITECTURE.md's table.
const CORE: &[(&str, u32)] = &[
    ("seahelm-plugin-api", 0),
    ("seahelm-gnc", 1),
    ("seahelm-common", 1),
    ("seahelm-input", 1),
    ("seahelm-vehicle", 2),
    ("seahelm-mission", 2),
    ("seahelm-vehicle-io", 2),
    ("seahelm-navigation", 3),
    ("seahelm-helm", 3),
    ("seahelm-host", 3),
    ("seahelm-link", 3),
    ("seahelm-campaign", 3),
    ("seahelm-chain", 4),
    ("seahelm-telemetry", 4),
    ("seahelm-zenoh-link", 4),
    ("seahelm-sim", 5),
    ("seahelm-flight", 5),
    ("seahelm-report", 5),
    ("seahelm-conformance", 5),
    ("seahelm", 6),
];

/// The crates beside them: the standard plugins (and the test kit of their tests) sit just
/// above the ABI and the math, like a third party's; the tools and the workspace-level tests
/// are above everything.
const BESIDE: &[(&str, u32)] = &[
    ("seahelm-guidance", 2),
    ("seahelm-control", 2),
    ("seahelm-avoidance", 2),
    ("seahelm-allocation", 2),
    ("seahelm-effectors", 2),
    ("seahelm-wls-allocation", 2),
    ("seahelm-los-guidance", 2),
    // the standard link plugin: a link over the ROS 2 link's transport
    ("seahelm-ros2-link", 5),
    // the test kit the plugins' tests share (it uses only the ABI and nalgebra)
    ("seahelm-testkit", 2),
    // tools and workspace tests
    ("seahelm-alloc-probe", 7),
    ("seahelm-gnc-compare", 7),
    ("seahelm-tests", 8),
];

/// Whether a dependency edge is a normal (build) one or only for tests, benches or build
/// scripts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EdgeKind {
    Normal,
    Dev,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Edge {
    from: String,
    to: String,
    kind: EdgeKind,
}

/// Every rule the graph breaks, one line each. Normal edges must go to a strictly lower layer.
/// Dev edges (tests and benches) may go to the same layer, never up: a test may fly the
/// simulator beside the crate it tests, but no crate's tests may need a crate built on it.
fn violations(layers: &BTreeMap<String, u32>, packages: &[String], edges: &[Edge]) -> Vec<String> {
    let mut out = Vec::new();
    for p in packages {
        if !layers.contains_key(p) {
            out.push(format!(
                "`{p}` is a workspace crate with no layer: add it to the layering test and docs/ARCHITECTURE.md"
            ));
        }
    }
    for e in edges {
        let (Some(&a), Some(&b)) = (layers.get(&e.from), layers.get(&e.to)) else {
            continue;
        };
        let ok = match e.kind {
            EdgeKind::Normal => b < a,
            EdgeKind::Dev => b <= a,
        };
        if !ok {
            out.push(format!(
                "`{}` (layer {a}) depends on `{}` (layer {b}){}: a lower layer must not use a higher one",
                e.from,
                e.to,
                if e.kind == EdgeKind::Dev { " for its tests" } else { "" }
            ));
        }
    }
    out
}

fn layers(of: &[&[(&str, u32)]]) -> BTreeMap<String, u32> {
    of.iter()
        .flat_map(|t| t.iter())
        .map(|&(n, l)| (n.to_string(), l))
        .collect()
}

fn table() -> BTreeMap<String, u32> {
    layers(&[CORE, BESIDE])
}

/// The workspace's packages and the dependency edges between them, from `cargo metadata`.
fn workspace_graph() -> (Vec<String>, Vec<Edge>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(&root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata is JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let names: Vec<String> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("name").to_string())
        .collect();
    let mut edges = Vec::new();
    for p in packages {
        let from = p["name"].as_str().expect("name");
        for d in p["dependencies"].as_array().expect("dependencies") {
            let to = d["name"].as_str().expect("dependency name");
            if !names.iter().any(|n| n == to) {
                continue;
            }
            let kind = match d["kind"].as_str() {
                None => EdgeKind::Normal,
                Some(_) => EdgeKind::Dev,
            };
            edges.push(Edge {
                from: from.to_string(),
                to: to.to_string(),
                kind,
            });
        }
    }
    (names, edges)
}

#[test]
fn the_workspace_keeps_its_layers() {
    let (names, edges) = workspace_graph();
    assert!(
        edges.len() > 20,
        "the graph was read: {} edges between {} crates",
        edges.len(),
        names.len()
    );
    let v = violations(&table(), &names, &edges);
    assert!(v.is_empty(), "the layering is broken:\n{}", v.join("\n"));
}

#[test]
fn the_flight_never_sees_the_simulator() {
    let (_, edges) = workspace_graph();
    for crate_name in [
        "seahelm-flight",
        "seahelm-navigation",
        "seahelm-chain",
        "seahelm-helm",
    ] {
        assert!(
            !edges.iter().any(|e| e.from == crate_name
                && e.to == "seahelm-sim"
                && e.kind == EdgeKind::Normal),
            "{crate_name} must reach the vehicle through seahelm-vehicle-io only"
        );
    }
}

#[test]
fn the_checker_catches_a_back_edge_on_a_fabricated_graph() {
    let layers: BTreeMap<String, u32> = [("low", 0), ("mid", 1), ("high", 2), ("peer", 1)]
        .into_iter()
        .map(|(n, l)| (n.to_string(), l))
        .collect();
    let names: Vec<String> = ["low", "mid", "high", "peer"].map(String::from).to_vec();
    let edge = |from: &str, to: &str, kind| Edge {
        from: from.into(),
        to: to.into(),
        kind,
    };
    let good = vec![
        edge("mid", "low", EdgeKind::Normal),
        edge("high", "mid", EdgeKind::Normal),
        edge("high", "low", EdgeKind::Normal),
        edge("mid", "peer", EdgeKind::Dev),
    ];
    assert!(violations(&layers, &names, &good).is_empty());

    let mut back = good.clone();
    back.push(edge("low", "high", EdgeKind::Normal));
    let v = violations(&layers, &names, &back);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(
        v[0].contains("`low` (layer 0) depends on `high` (layer 2)"),
        "{v:?}"
    );

    let sideways = vec![edge("mid", "peer", EdgeKind::Normal)];
    assert_eq!(violations(&layers, &names, &sideways).len(), 1);

    let dev_up = vec![edge("mid", "high", EdgeKind::Dev)];
    assert_eq!(violations(&layers, &names, &dev_up).len(), 1);

    let mut unplaced = names.clone();
    unplaced.push("new-crate".into());
    let v = violations(&layers, &unplaced, &good);
    assert_eq!(v.len(), 1);
    assert!(v[0].contains("`new-crate`"), "{v:?}");
}

#[test]
fn the_architecture_doc_lists_exactly_the_layered_crates() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/ARCHITECTURE.md"),
    )
    .expect("docs/ARCHITECTURE.md");
    // Rows of the crate table: | layer | `folder/` | `crate` | job |
    let mut listed: BTreeMap<String, u32> = BTreeMap::new();
    for line in doc.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let (Some(layer), Some(name)) = (cells.get(1), cells.get(3)) else {
            continue;
        };
        if let Ok(layer) = layer.parse::<u32>() {
            listed.insert(name.trim_matches('`').to_string(), layer);
        }
    }
    let (names, _) = workspace_graph();
    assert_eq!(
        listed,
        layers(&[CORE]),
        "docs/ARCHITECTURE.md's crate table and the layering test disagree"
    );
    for n in listed.keys() {
        assert!(
            names.contains(n),
            "docs/ARCHITECTURE.md lists `{n}`, which is not a workspace crate"
        );
    }
}
