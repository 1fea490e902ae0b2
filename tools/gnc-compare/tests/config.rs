//! docs/gnc-compare.yaml's format: located errors for bad configurations (exit status 2 from
//! the binary), and variants applied as patches on the vehicle and mission files.

use seahelm_gnc_compare::config::Loaded;
use seahelm_gnc_compare::fly;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// Configuration text with `MISSIONS` replaced by the repository's missions folder.
fn config(body: &str) -> String {
    body.replace("MISSIONS", &root().join("missions").display().to_string())
}

const GOOD: &str = "\
seed: 1
scenarios:
  - name: AS5M062
    mission: MISSIONS/as5m062.yaml
variants:
  - name: paper
    description: defaults
  - name: tuned
    description: bigger planes, WLS, integral LOS
    vehicle:
      - path: effectors.2.params.area_m2
        value: 0.3
      - path: allocation.plugin
        value: seahelm.allocation.wls
      - path: allocation.params
        value: {gamma: 1000.0}
        create: true
    mission:
      - path: defaults.modes.horizontal
        value: integral_los
runs:
  - scenario: AS5M062
    variants: [paper, tuned]
";

/// The binary on `cfg` and `doc`, without building the plugins.
fn compare(cfg: &Path, doc: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gnc-compare"))
        .args(["--no-build", "--config"])
        .arg(cfg)
        .arg("--doc")
        .arg(doc)
        .output()
        .unwrap()
}

fn load(text: &str) -> Result<Loaded, String> {
    Loaded::from_str(&config(text), Path::new("cmp.yaml")).map_err(|e| e.to_string())
}

#[test]
fn a_variant_patches_the_vehicle_and_the_mission() {
    let cfg = load(GOOD).unwrap();
    let rows = cfg.rows();
    assert_eq!(rows.len(), 2);
    let (m0, v0) = fly::load(&cfg, rows[0].0, rows[0].1).unwrap();
    let (m1, v1) = fly::load(&cfg, rows[1].0, rows[1].1).unwrap();
    // The unpatched files as they are.
    assert_eq!(
        v0.spec.allocation.plugin,
        "seahelm.allocation.pseudo_inverse"
    );
    assert!(m0
        .plan
        .modes
        .contains(&"seahelm.guidance.track_following".to_string()));
    // The patched ones: the values replaced, everything else kept.
    assert_eq!(v1.spec.allocation.plugin, "seahelm.allocation.wls");
    assert_eq!(
        v1.spec.allocation.params["gamma"],
        serde_json::json!(1000.0)
    );
    assert_eq!(
        v1.spec.effectors[2].params["area_m2"],
        serde_json::json!(0.3)
    );
    assert_eq!(
        v1.spec.effectors[3].params["area_m2"],
        serde_json::json!(0.15)
    );
    assert_eq!(v1.effectors.len(), v0.effectors.len());
    assert_eq!(v1.spec.name, v0.spec.name);
    assert!(m1
        .plan
        .modes
        .contains(&"seahelm.guidance.integral_los".to_string()));
    assert!(!m1
        .plan
        .modes
        .contains(&"seahelm.guidance.track_following".to_string()));
    assert_eq!(m1.plan.behaviours().len(), m0.plan.behaviours().len());
}

#[test]
fn an_unknown_patch_path_is_an_error_at_its_line() {
    let text = GOOD.replace("allocation.plugin", "alocation.plugin");
    let cfg = load(&text).unwrap();
    let rows = cfg.rows();
    let e = fly::load(&cfg, rows[1].0, rows[1].1).unwrap_err().0;
    // `path: alocation.plugin` is on line 13, column 9.
    assert!(
        e.starts_with("cmp.yaml:13:9: scenario `AS5M062`, variant `tuned`: patch on "),
        "{e}"
    );
    assert!(
        e.contains("no key `alocation` under the document root; it has: "),
        "{e}"
    );
    assert!(
        e.contains(", allocation,"),
        "the existing keys are listed: {e}"
    );
}

#[test]
fn a_patched_value_the_vehicle_rejects_is_a_vehicle_error() {
    let text = GOOD.replace("value: 0.3", "value: -0.3");
    let cfg = load(&text).unwrap();
    let rows = cfg.rows();
    let e = fly::load(&cfg, rows[1].0, rows[1].1).unwrap_err().0;
    assert!(e.contains("area_m2"), "{e}");
    assert!(e.contains("patched by variant `tuned`"), "{e}");
}

#[test]
fn references_and_names_are_checked_with_their_location() {
    let e = load(&GOOD.replace("[paper, tuned]", "[paper, tunned]")).unwrap_err();
    assert_eq!(
        e,
        "cmp.yaml:23:23: runs: scenario `AS5M062`: unknown variant `tunned`; the variants are: `paper`, `tuned`"
    );
    let e = load(&GOOD.replace("  - scenario: AS5M062", "  - scenario: AS5M06")).unwrap_err();
    assert!(
        e.starts_with("cmp.yaml:22:5: runs: unknown scenario `AS5M06`"),
        "{e}"
    );
    let e = load(&GOOD.replace("[paper, tuned]", "[paper, paper]")).unwrap_err();
    assert!(e.contains("`AS5M062` × `paper` is listed twice"), "{e}");
    let e = load(&GOOD.replace("name: tuned", "name: paper")).unwrap_err();
    assert!(e.contains("variant `paper` is defined twice"), "{e}");
    let e = load(&GOOD.replace("as5m062.yaml", "nope.yaml")).unwrap_err();
    assert!(
        e.starts_with("cmp.yaml:4:14: scenario `AS5M062`: file "),
        "{e}"
    );
    assert!(e.ends_with("nope.yaml not found"), "{e}");
}

#[test]
fn yaml_and_shape_errors_are_located() {
    // An unknown field, with serde-saphyr's location.
    let e =
        load(&GOOD.replace("    description: defaults", "    descripton: defaults")).unwrap_err();
    assert!(e.starts_with("cmp.yaml:7:5: "), "{e}");
    assert!(e.contains("descripton"), "{e}");
    // Broken YAML.
    let e = load("seed: [1\n").unwrap_err();
    assert!(e.starts_with("cmp.yaml:"), "{e}");
    // A missing field.
    let e = load("seed: 1\nscenarios: []\nvariants: []\n").unwrap_err();
    assert!(e.contains("runs"), "{e}");
}

#[test]
fn the_binary_exits_2_on_a_bad_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("cmp.yaml");
    std::fs::write(
        &cfg,
        config(&GOOD.replace("[paper, tuned]", "[paper, tunned]")),
    )
    .unwrap();
    let doc = dir.path().join("GNC.md");
    std::fs::write(&doc, "no markers\n").unwrap();
    let out = compare(&cfg, &doc);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cmp.yaml:23:23: runs: scenario `AS5M062`: unknown variant `tunned`"),
        "{err}"
    );
    // A good configuration but a doc without markers: also 2, naming the doc.
    std::fs::write(&cfg, config(GOOD)).unwrap();
    let out = compare(&cfg, &doc);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("GNC.md: no `<!-- gnc-compare:flights begin -->` marker"),
        "{err}"
    );
    // Nothing was written.
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), "no markers\n");
}

/// The configuration is read as every operator file is (seahelm-input): a device is refused
/// before a byte is read, and a file over the cap is refused rather than read whole.
#[test]
fn a_configuration_that_is_a_device_or_too_large_is_refused_unread() {
    let Err(e) = Loaded::load(Path::new("/dev/zero")) else {
        panic!("a device is refused");
    };
    assert!(
        e.to_string()
            .contains("it is a character device, not a regular file"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.yaml");
    // 1 MiB of comment and one byte more: valid YAML, over the 1 MiB cap.
    let mut text = "#".repeat(1024 * 1024);
    text.push('\n');
    std::fs::write(&big, text).unwrap();
    let Err(e) = Loaded::load(&big) else {
        panic!("an oversized file is refused");
    };
    assert!(
        e.to_string()
            .contains("larger than the 1 MiB a comparison configuration may be"),
        "{e}"
    );
}
