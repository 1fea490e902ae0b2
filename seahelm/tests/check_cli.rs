//! `seahelm check`, `tree` and `schema` through the real binary: the malformed-mission corpus
//! (exit 2, a `file:line:column` location, the expected message, no panic), hostile inputs
//! generated on the fly, and every mission in `missions/` passing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn vehicles() -> PathBuf {
    root().join("vehicles")
}

fn seahelm(args: &[&std::ffi::OsStr]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_seahelm"))
        .args(args)
        .output()
    {
        Ok(o) => o,
        Err(e) => panic!("cannot run seahelm: {e}"),
    }
}

fn check(file: &Path) -> Output {
    seahelm(&[
        "check".as_ref(),
        file.as_os_str(),
        "--vehicle-dir".as_ref(),
        vehicles().as_os_str(),
    ])
}

/// The `line:column` right after `file:` on the first line of stderr.
fn location(stderr: &str, file: &Path) -> Option<(u64, u64)> {
    let first = stderr.lines().next()?;
    let rest = first.strip_prefix(&format!("{}:", file.display()))?;
    let mut it = rest.splitn(3, ':');
    let line = it.next()?.parse().ok()?;
    let col = it.next()?.parse().ok()?;
    Some((line, col))
}

fn assert_rejected(file: &Path, expect: &str) {
    let out = check(file);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}: exit status\n{stderr}",
        file.display()
    );
    assert!(
        !stderr.contains("panicked"),
        "{}: panic\n{stderr}",
        file.display()
    );
    let loc = location(&stderr, file);
    assert!(
        matches!(loc, Some((l, c)) if l >= 1 && c >= 1),
        "{}: no file:line:column in\n{stderr}",
        file.display()
    );
    assert!(
        stderr.contains(expect),
        "{}: expected `{expect}` in\n{stderr}",
        file.display()
    );
}

#[test]
fn malformed_corpus_is_rejected_with_located_errors() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed");
    let mut n = 0;
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("the corpus folder exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    entries.sort();
    for p in entries {
        let text = std::fs::read_to_string(&p).expect("corpus files are text");
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect:"))
            .unwrap_or_else(|| panic!("{}: first line must be `# expect: <message>`", p.display()))
            .trim();
        assert_rejected(&p, expect);
        n += 1;
    }
    assert!(
        n >= 30,
        "the corpus has {n} files, it must hold at least 30 malformed missions"
    );
}

/// [`assert_rejected`], and the error is at `line:column`.
fn assert_rejected_at(file: &Path, expect: &str, at: (u64, u64)) {
    assert_rejected(file, expect);
    let out = check(file);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        location(&stderr, file),
        Some(at),
        "{}\n{stderr}",
        file.display()
    );
}

#[test]
fn hostile_inputs_never_panic() {
    // This test's own folder: nothing another test makes or removes.
    let dir = tempfile::tempdir().expect("temp dir");
    let scratch = |name: &str, bytes: &[u8]| -> PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).expect("write scratch file");
        p
    };
    // Nesting thousands deep, as flow and as block collections: the first level that does
    // not fit the mission format is reported, where it is.
    let deep_flow = format!("name: x\ntree: {}{}\n", "[".repeat(5000), "]".repeat(5000));
    assert_rejected_at(
        &scratch("deep-flow.yaml", deep_flow.as_bytes()),
        "expected scalar or mapping",
        (2, 7),
    );
    let mut deep_block = String::from("name: x\ntree:\n");
    for i in 0..1000 {
        deep_block.push_str(&" ".repeat(2 * i + 2));
        deep_block.push_str("sequence:\n");
    }
    assert_rejected_at(
        &scratch("deep-block.yaml", deep_block.as_bytes()),
        "unknown field `sequence`, expected `name` or `children`",
        (4, 5),
    );
    // A 20 MB string.
    let big = format!("name: \"{}\"\n", "x".repeat(20 * 1024 * 1024));
    let out = check(&scratch("big.yaml", big.as_bytes()));
    assert_eq!(out.status.code(), Some(2));
    assert_rejected(&scratch("big.yaml", big.as_bytes()), "larger than");
    // Binary bytes: invalid UTF-8 on line 3.
    let mut bin = b"name: x\nvehicle: y\n".to_vec();
    bin.extend_from_slice(&[0xff, 0xfe, 0x00, 0x9c, 0x80, 0x01]);
    assert_rejected(&scratch("binary.yaml", &bin), "not UTF-8");
    let loc = location(
        &String::from_utf8_lossy(&check(&scratch("binary2.yaml", &bin)).stderr),
        &scratch("binary2.yaml", &bin),
    );
    assert_eq!(loc, Some((3, 1)));
    // NUL and control characters in otherwise valid UTF-8.
    assert_rejected_at(
        &scratch("nul.yaml", b"name: \x00\x01\x02\nvehicle: \x07\n"),
        "unexpected character",
        (1, 7),
    );
    // A billion-laughs bomb in a vehicle file (read as untyped YAML, so the aliases would
    // really expand without the budget).
    let mut bomb = String::from("a: &a [lol,lol,lol,lol,lol,lol,lol,lol,lol]\n");
    for i in 0..8u8 {
        let (p, c) = ((b'a' + i) as char, (b'b' + i) as char);
        bomb.push_str(&format!(
            "{c}: &{c} [*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p}]\n"
        ));
    }
    let vehicle = scratch("bomb-vehicle.yaml", bomb.as_bytes());
    let mission = root().join("missions/as5m062.yaml");
    let out = seahelm(&[
        "check".as_ref(),
        mission.as_os_str(),
        "--vehicle".as_ref(),
        vehicle.as_os_str(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

/// Every `.yaml` file under `missions/`, in every subfolder.
fn missions() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .flatten()
        {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "yaml") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&root().join("missions"), &mut v);
    v.sort();
    v
}

#[test]
fn every_mission_passes_check() {
    let all = missions();
    for name in [
        "as5m062.yaml",
        "alr4m130.yaml",
        "ah1m007.yaml",
        "as5-plane-loss.yaml",
        "alr-depth-sensor.yaml",
        "ah1-thruster-loss.yaml",
        "plugin-fault.yaml",
        "as5-plane-stuck.yaml",
        "three-legs.yaml",
        "no-go-detour.yaml",
    ] {
        assert!(
            all.iter().any(|p| p.ends_with(name)),
            "missing mission {name}"
        );
    }
    for p in all {
        // The real vehicle files: check builds every plugin of the chain.
        let out = seahelm(&["check".as_ref(), p.as_os_str()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}:\n{}",
            p.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&p).expect("mission text");
        let depth = p
            .strip_prefix(root().join("missions"))
            .map(|r| r.components().count())
            .unwrap_or(1);
        let want = format!(
            "# yaml-language-server: $schema={}schemas/mission.schema.json",
            "../".repeat(depth)
        );
        assert!(
            text.starts_with(&want),
            "{} must start with `{want}`",
            p.display()
        );
    }
}

#[test]
fn tree_prints_the_expanded_lawnmower_as_dot() {
    let out = seahelm(&[
        "tree".as_ref(),
        root().join("missions/as5m062.yaml").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let dot = String::from_utf8_lossy(&out.stdout);
    assert!(dot.starts_with("digraph {"));
    // Five legs and the four crossing tracks between them.
    assert_eq!(dot.matches("track: leg ").count(), 5);
    assert_eq!(dot.matches("track: turn ").count(), 4);
    // Behaviours are plain boxes: the dive track, the 9 lawnmower tracks, the return, the
    // surfacing track and the fix, then the default abort's surface.
    assert_eq!(dot.matches("shape=box style=filled ").count(), 14, "{dot}");
    // Parameters in the units the mission writes them in.
    assert!(
        dot.contains("track: dive to survey start\\nto (300 m, 0 m)\\ndepth 200 m\\nspeed 1.1 m/s"),
        "{dot}"
    );
    assert!(
        dot.contains(
            "wait_gps_fix: recovery fix\\nfix ≤ 5 s old, within 5 m\\nspeed 1.1 m/s\\ntimeout 10 min"
        ),
        "{dot}"
    );
    assert!(
        dot.contains("track: surface at recovery\\nto (2000 m, 1300 m)\\ndepth 0 m"),
        "{dot}"
    );
    // The tree's sequence is marked as one; the abort branch is its own dashed cluster.
    assert!(
        dot.contains("label=\"→ sequence: AS5M062\" shape=box style=\"rounded,filled\""),
        "{dot}"
    );
    assert!(dot.contains("subgraph cluster_abort {"), "{dot}");
    assert!(dot.contains("[label=\"abort\" style=dashed"), "{dot}");
    assert!(dot.contains("rankdir=LR;"), "{dot}");
    let bad = seahelm(&[
        "tree".as_ref(),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/malformed/subtree-cycle.yaml")
            .as_os_str(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn committed_schema_matches_seahelm_schema_mission() {
    let out = seahelm(&["schema".as_ref(), "mission".as_ref()]);
    assert_eq!(out.status.code(), Some(0));
    let committed =
        std::fs::read_to_string(root().join("schemas/mission.schema.json")).expect("schema file");
    assert!(
        committed == String::from_utf8_lossy(&out.stdout),
        "schemas/mission.schema.json is stale: run `seahelm schema mission > schemas/mission.schema.json`"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the schema is JSON");
    assert_eq!(v["$schema"], "http://json-schema.org/draft-07/schema#");
}

#[test]
fn committed_vehicle_schema_matches_and_every_vehicle_validates() {
    let out = seahelm(&["schema".as_ref(), "vehicle".as_ref()]);
    assert_eq!(out.status.code(), Some(0));
    let committed =
        std::fs::read_to_string(root().join("schemas/vehicle.schema.json")).expect("schema file");
    assert!(
        committed == String::from_utf8_lossy(&out.stdout),
        "schemas/vehicle.schema.json is stale: run `seahelm schema vehicle > schemas/vehicle.schema.json`"
    );
    let schema: serde_json::Value = serde_json::from_str(&committed).unwrap();
    let validator = jsonschema::draft7::new(&schema).expect("a valid draft-07 schema");
    for entry in std::fs::read_dir(root().join("vehicles")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("yaml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("# yaml-language-server: $schema=../schemas/vehicle.schema.json"),
            "{} lacks the schema modeline",
            path.display()
        );
        let value: serde_json::Value = serde_saphyr::from_str(&text).unwrap();
        let errors: Vec<String> = validator
            .iter_errors(&value)
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", path.display());
    }
}

#[test]
fn every_mission_validates_against_the_published_schema() {
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("schemas/mission.schema.json")).expect("schema"),
    )
    .expect("schema is JSON");
    let validator = jsonschema::validator_for(&schema).expect("the schema compiles");
    for p in missions() {
        let text = std::fs::read_to_string(&p).expect("mission text");
        let doc: serde_json::Value = serde_saphyr::from_str(&text).expect("missions are YAML");
        let errors: Vec<String> = validator
            .iter_errors(&doc)
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", p.display());
    }
    // And the schema rejects what the loader rejects, e.g. an angle without a unit.
    let bad = serde_json::json!({"name": "x", "vehicle": "v", "origin": {"lat": 1, "lon": 2},
        "defaults": {"speed": 1, "depth_tolerance": 1, "acceptance_radius": 1, "pitch_min": -15,
        "pitch_max": "15 deg", "modes": {}}, "tree": {"surface": {}}});
    assert!(!validator.is_valid(&bad));
}

#[test]
fn check_builds_every_plugin_and_names_a_rejected_parameter() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(root().join("vehicles/autosub5.yaml")).unwrap();
    let bad = text.replace(
        "integral_limit_rad_s: [0.0, 0.3, 0.3]",
        "integral_limit_rads: [0.0, 0.3, 0.3]",
    );
    assert_ne!(
        bad, text,
        "the vehicle file changed shape; update this test"
    );
    let vehicle = dir.path().join("autosub5-typo.yaml");
    std::fs::write(&vehicle, bad).unwrap();
    let mission = root().join("missions/as5m062.yaml");
    let out = seahelm(&[
        "check".as_ref(),
        mission.as_os_str(),
        "--vehicle".as_ref(),
        vehicle.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("integral_limit_rads") && err.contains("integral_limit_rad_s"),
        "{err}"
    );
}

/// The broken missions the editor check runs (tests/editor-corpus): the loader refuses every
/// one, with exit code 2 and an error naming the file, line and column, on the line the file
/// says the editor marks when the schema can express the mistake.
#[test]
fn the_loader_refuses_every_broken_mission_of_the_editor_corpus() {
    let dir = root().join("tests/editor-corpus");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("tests/editor-corpus") {
        let path = entry.expect("dir entry").path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        n += 1;
        let text = std::fs::read_to_string(&path).expect("corpus file");
        let out = check(&path);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}:\n{err}", path.display());
        assert!(!err.contains("panicked"), "{err}");
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let at = err
            .find(&format!("{name}:"))
            .map(|i| &err[i + name.len() + 1..])
            .unwrap_or_else(|| panic!("{name}: the error names no location:\n{err}"));
        let line: usize = at
            .split(':')
            .next()
            .and_then(|l| l.parse().ok())
            .unwrap_or_else(|| panic!("{name}: no line in {at}"));
        let col: Option<usize> = at.split(':').nth(1).and_then(|c| c.parse().ok());
        assert!(line > 0 && col.is_some_and(|c| c > 0), "{name}: {at}");
        let stated = text
            .lines()
            .find_map(|l| l.strip_prefix("# editor: line "))
            .and_then(|l| l.trim().parse::<usize>().ok());
        assert!(
            stated.is_some() || text.contains("\n# editor: none"),
            "{name} states no expectation"
        );
        // The loader places a missing child list on its node, one line above the editor's
        // mark on the empty list; everywhere else the two agree.
        if let Some(s) = stated.filter(|_| name != "no-children.yaml") {
            assert_eq!(
                line, s,
                "{name}: the loader's line differs from the editor's:\n{err}"
            );
        }
    }
    assert!(n >= 25, "only {n} corpus files");
}

/// The standard guidance modes the mission schema offers per plane are the ones the standard
/// plugins describe.
#[test]
fn the_schemas_standard_modes_are_the_catalogues() {
    let out = seahelm(&["plugins".as_ref(), "--json".as_ref()]);
    assert_eq!(out.status.code(), Some(0));
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for (key, _, names) in seahelm_mission::editor::STANDARD_MODES {
        let mut want: Vec<String> = list
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["kind"] == "guidance" && p["role"] == *key)
            .filter_map(|p| p["id"].as_str()?.strip_prefix("seahelm.guidance."))
            .map(str::to_string)
            .collect();
        let mut have: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        want.sort();
        have.sort();
        assert!(!want.is_empty(), "no standard {key} mode in the catalogue");
        assert_eq!(have, want, "{key}");
    }
}

/// BehaviorTree.CPP v4's builtin nodes this export may use, with their ports (from BT.CPP's
/// factory and each node's `providedPorts()`), written out here independently of the
/// exporter.
const BTCPP_BUILTINS: &[(&str, &[&str])] = &[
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

fn plan_counts(n: &seahelm_mission::plan::PlanNode) -> (usize, usize) {
    let own = usize::from(matches!(
        n.kind,
        seahelm_mission::plan::PlanKind::Behaviour(_)
    ));
    n.children.iter().fold((1, own), |(a, b), c| {
        let (x, y) = plan_counts(c);
        (a + x, b + y)
    })
}

#[test]
fn tree_exports_every_mission_as_behaviortree_cpp_v4_xml() {
    for path in missions() {
        let out = seahelm(&[
            "tree".as_ref(),
            path.as_os_str(),
            "--format".as_ref(),
            "btcpp-xml".as_ref(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", path.display());
        let text = String::from_utf8(out.stdout).expect("UTF-8");
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{}: not XML: {e}\n{text}", path.display()));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "root");
        assert_eq!(root.attribute("BTCPP_format"), Some("4"));
        let trees: Vec<_> = root
            .children()
            .filter(|n| n.has_tag_name("BehaviorTree"))
            .collect();
        let main = root.attribute("main_tree_to_execute").expect("main tree");
        let main_tree = trees
            .iter()
            .find(|t| t.attribute("ID") == Some(main))
            .unwrap_or_else(|| panic!("{}: no BehaviorTree `{main}`", path.display()));
        // The model: every declared node with its ports.
        let model = root
            .children()
            .find(|n| n.has_tag_name("TreeNodesModel"))
            .expect("TreeNodesModel");
        let mut declared: std::collections::HashMap<String, (String, Vec<String>)> =
            Default::default();
        for n in model.children().filter(roxmltree::Node::is_element) {
            assert!(
                ["Action", "Condition", "Control", "Decorator", "SubTree"]
                    .contains(&n.tag_name().name()),
                "{}: model entry `{}`",
                path.display(),
                n.tag_name().name()
            );
            // BT.CPP's model format: ports, then metadata.
            for c in n.children().filter(roxmltree::Node::is_element) {
                assert!(
                    ["input_port", "output_port", "inout_port", "MetadataFields"]
                        .contains(&c.tag_name().name()),
                    "{}: `{}` in a model entry",
                    path.display(),
                    c.tag_name().name()
                );
            }
            let ports = n
                .children()
                .filter(|p| p.has_tag_name("input_port"))
                .filter_map(|p| p.attribute("name").map(str::to_string))
                .collect();
            let id = n
                .attribute("ID")
                .expect("a model entry has an ID")
                .to_string();
            declared.insert(id, (n.tag_name().name().to_string(), ports));
        }
        let mission = seahelm_mission::Mission::load(&path).expect("the mission loads");
        for tree in &trees {
            let mut nodes = 0;
            let mut actions = 0;
            for n in tree.descendants().filter(|n| n.is_element() && n != tree) {
                nodes += 1;
                let tag = n.tag_name().name();
                let ports: Vec<String> = match BTCPP_BUILTINS.iter().find(|(b, _)| *b == tag) {
                    Some((_, ports)) => ports.iter().map(|p| p.to_string()).collect(),
                    None => {
                        let (kind, ports) = declared.get(tag).unwrap_or_else(|| {
                            panic!(
                                "{}: `{tag}` is neither a builtin nor declared",
                                path.display()
                            )
                        });
                        assert!(n.children().all(|c| !c.is_element()), "{tag} is a leaf");
                        actions += usize::from(kind == "Action");
                        ports.clone()
                    }
                };
                for a in n.attributes() {
                    assert!(
                        a.name() == "name" || ports.iter().any(|p| p == a.name()),
                        "{}: `{tag}` has undeclared attribute `{}`",
                        path.display(),
                        a.name()
                    );
                }
            }
            let plan = if tree == main_tree {
                &mission.plan.tree
            } else {
                &mission.plan.abort
            };
            assert_eq!((nodes, actions), plan_counts(plan), "{}", path.display());
        }
        assert_eq!(trees.len(), 2, "the mission tree and the abort branch");
    }
}
