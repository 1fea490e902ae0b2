//! docs/REFERENCE.md is exactly what `seahelm reference` prints: the
//! reference is generated from the mission schema and the standard plugins' self-description,
//! so a change to either without regenerating the file fails here.

mod common;

use seahelm::cli::reference::REGENERATE;

#[test]
fn committed_reference_is_what_seahelm_reference_prints() {
    let o = common::seahelm(&["reference"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let fresh = common::stdout(&o);
    let path = common::root().join("docs/REFERENCE.md");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let first = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| committed.lines().count().min(fresh.lines().count()));
        panic!(
            "docs/REFERENCE.md is out of date (first difference at line {}: committed {:?}, \
             generated {:?}). Regenerate it from the workspace root with:\n    {REGENERATE}",
            first + 1,
            committed.lines().nth(first).unwrap_or("<end of file>"),
            fresh.lines().nth(first).unwrap_or("<end of file>"),
        );
    }
}

#[test]
fn reference_lists_every_standard_plugin_with_its_parameters() {
    let o = common::seahelm(&["plugins", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let list: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON catalogue");
    let md = common::stdout(&common::seahelm(&["reference"]));
    let mut standard = 0;
    for p in list.as_array().expect("a list") {
        let id = p["id"].as_str().expect("an id");
        if !id.starts_with("seahelm.") {
            continue;
        }
        standard += 1;
        let section = md
            .split(&format!("### `{id}`\n"))
            .nth(1)
            .unwrap_or_else(|| panic!("no section for {id}"));
        let section = section.split("\n### ").next().unwrap_or(section);
        for param in p["parameters"].as_array().expect("parameters") {
            let name = param["name"].as_str().expect("a name");
            let unit = param["unit"].as_str().unwrap_or("");
            assert!(
                section.contains(&format!("| `{name}` | {unit} |")),
                "{id}: parameter {name} ({unit}) missing:\n{section}"
            );
        }
    }
    // The seven standard plugin files export at least the paper's set (Sec. 4.3-4.5).
    assert!(standard >= 15, "only {standard} standard plugins found");
}
