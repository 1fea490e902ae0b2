//! The campaign file's checks and the variants, on the shipped mission.

use crate::runner::{selected, Shard};
use crate::{Campaign, Variant};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// A campaign file path in the repository's `campaigns/` folder (it need not exist: only the
/// mission it names is opened).
fn file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../campaigns/test.yaml")
}

fn parse(text: &str) -> Result<Campaign, seahelm_mission::MissionError> {
    Campaign::checked(text, &file())
}

fn param(v: &Variant, name: &str) -> Value {
    v.params
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, x)| x.clone())
        .unwrap_or(Value::Null)
}

const FOUR: &str = "\
mission: ../missions/as5m062.yaml
runs: 40
seed: 42
vary:
  - name: speed
    path: simulation.current.constant.speed
    unit: m/s
    uniform: [0.1, 0.5]
  - name: depth
    path: defaults.depth
    unit: m
    normal: {mean: 10, sd: 2, min: 9, max: 30}
  - name: pick
    path: simulation.current.constant.towards
    choice: [0 deg, 90 deg, 180 deg]
  - name: leg
    path: tree.sequence.children.1.lawnmower.legs
    values: [3, 5]
  - seed: per_run
";

#[test]
fn a_run_s_variant_depends_only_on_its_index() {
    let c = parse(FOUR).unwrap();
    let forward: Vec<Variant> = (0..40).map(|i| c.variant(i)).collect();
    let backward: Vec<Variant> = (0..40).rev().map(|i| c.variant(i)).collect();
    for (i, v) in forward.iter().enumerate() {
        assert_eq!(v, &backward[39 - i]);
        assert_eq!(v.index, i as u64);
    }
    // Another thread, another campaign value read from the same text: the same variant.
    let again = parse(FOUR).unwrap();
    let v17 = std::thread::spawn(move || again.variant(17))
        .join()
        .unwrap();
    assert_eq!(v17, forward[17]);
    // Different runs differ in their draws and seeds.
    for w in forward.windows(2) {
        assert_ne!(param(&w[0], "speed"), param(&w[1], "speed"));
        assert_ne!(w[0].seed, w[1].seed);
    }
}

#[test]
fn the_draws_match_an_independent_transcription() {
    // From an independent Python transcription of the source (SplitMix64 seeding,
    // xoshiro256++, Box–Muller) and of the stream rule (FNV-1a of the index's eight LE bytes,
    // 0xFF, the name): campaign seed 42.
    let c = parse(FOUR).unwrap();
    assert_eq!(crate::variant::stream(3, "speed"), 0x7870_b261_a4b9_d406);
    // Run 3, uniform [0.1, 0.5]: u = 0.32378299416328393, 0.1 + 0.4·u.
    let v3 = c.variant(3);
    assert_eq!(param(&v3, "speed"), json!(0.22951319766531358));
    // Written into the mission with its unit, in a form that reads back to the same number.
    assert_eq!(v3.written[0], json!("0.22951319766531358 m/s"));
    // Run 5, normal(10, 2) clamped to [9, 30]: z = 0.12975421603719467 → 10.2595084320744.
    let d = param(&c.variant(5), "depth").as_f64().unwrap();
    assert!((d - 10.259508432074389).abs() < 1e-12, "{d}");
    assert_eq!(c.variant(5).written[1], json!(format!("{d} m")));
    // Run 7's flight seed: the first word of its `seed` stream.
    assert_eq!(c.variant(7).seed, 8_242_190_913_640_108_236);
    // Run 2 draws index 2 of three.
    assert_eq!(param(&c.variant(2), "pick"), json!("180 deg"));
    // `values` cycle with the index.
    assert_eq!(param(&c.variant(0), "leg"), json!(3));
    assert_eq!(param(&c.variant(1), "leg"), json!(5));
    assert_eq!(param(&c.variant(2), "leg"), json!(3));
}

#[test]
fn a_normal_is_clamped_to_its_bounds() {
    let c = parse(FOUR).unwrap();
    let depths: Vec<f64> = (0..40)
        .map(|i| param(&c.variant(i), "depth").as_f64().unwrap())
        .collect();
    assert!(
        depths.iter().all(|d| (9.0..=30.0).contains(d)),
        "{depths:?}"
    );
    // mean 10, sd 2, min 9: P(x < 9) = Φ(−0.5) ≈ 31 %, so some of 40 draws sit at 9 exactly.
    assert!(depths.contains(&9.0), "{depths:?}");
}

#[test]
fn without_per_run_seeds_every_run_flies_the_campaign_seed() {
    let c = parse(&FOUR.replace("  - seed: per_run\n", "")).unwrap();
    assert!((0..10).all(|i| c.variant(i).seed == 42));
}

#[test]
fn a_matrix_walks_the_cartesian_product_last_axis_fastest() {
    let text = "\
mission: ../missions/as5m062.yaml
seed: 1
matrix: [speed, towards]
vary:
  - name: speed
    path: simulation.current.constant.speed
    unit: m/s
    values: [0.1, 0.2, 0.3]
  - name: towards
    path: simulation.current.constant.towards
    values: [0 deg, 90 deg]
";
    let c = parse(text).unwrap();
    assert_eq!(c.runs, 6);
    let cells: Vec<(Value, Value)> = (0..6)
        .map(|i| {
            let v = c.variant(i);
            (param(&v, "speed"), param(&v, "towards"))
        })
        .collect();
    assert_eq!(
        cells,
        vec![
            (json!(0.1), json!("0 deg")),
            (json!(0.1), json!("90 deg")),
            (json!(0.2), json!("0 deg")),
            (json!(0.2), json!("90 deg")),
            (json!(0.3), json!("0 deg")),
            (json!(0.3), json!("90 deg")),
        ]
    );
    // With `runs`, run i flies cell i mod 6.
    let c = parse(&text.replace("seed: 1\n", "seed: 1\nruns: 14\n")).unwrap();
    assert_eq!(c.runs, 14);
    assert_eq!(c.variant(13).params, c.variant(1).params);
}

#[test]
fn the_runs_of_a_pair_share_their_draws_and_seed_and_differ_in_the_pair_axis_only() {
    let text = "\
mission: ../missions/as5m062.yaml
seed: 9
runs: 12
matrix: [towards, gain]
pair: gain
vary:
  - name: speed
    path: simulation.current.constant.speed
    unit: m/s
    uniform: [0.0, 0.6]
  - name: towards
    path: simulation.current.constant.towards
    values: [0 deg, 90 deg]
  - name: gain
    path: simulation.current.constant.speed
    values: [0.1 m/s, 0.2 m/s, 0.3 m/s]
  - seed: per_run
";
    let c = parse(text).unwrap();
    // Six cells (towards × gain, gain fastest): runs 0, 1, 2 are one cell of `towards` with
    // each `gain`, and one pair; 3, 4, 5 the next; 6 … 11 the second repetition.
    let draws: Vec<u64> = (0..12).map(|i| c.draw_index(i)).collect();
    assert_eq!(draws, [0, 0, 0, 3, 3, 3, 6, 6, 6, 9, 9, 9]);
    for group in [[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]] {
        let v: Vec<Variant> = group.iter().map(|&i| c.variant(i)).collect();
        assert!(v.iter().all(|x| x.seed == v[0].seed));
        assert!(v.iter().all(|x| param(x, "speed") == param(&v[0], "speed")));
        assert!(v
            .iter()
            .all(|x| param(x, "towards") == param(&v[0], "towards")));
        let gains: Vec<Value> = v.iter().map(|x| param(x, "gain")).collect();
        assert_eq!(
            gains,
            [json!("0.1 m/s"), json!("0.2 m/s"), json!("0.3 m/s")]
        );
    }
    // Different pairs draw differently.
    assert_ne!(c.variant(0).seed, c.variant(3).seed);
    assert_ne!(c.variant(0).seed, c.variant(6).seed);
    assert_ne!(param(&c.variant(0), "speed"), param(&c.variant(6), "speed"));
    // Without `pair`, every run draws on its own.
    let unpaired = parse(&text.replace("pair: gain\n", "")).unwrap();
    assert_ne!(unpaired.variant(0).seed, unpaired.variant(1).seed);
    assert_eq!(unpaired.draw_index(7), 7);
    // The pair axis must be one of the matrix's.
    let e = parse(&text.replace("pair: gain", "pair: speed")).unwrap_err();
    assert_eq!(e.line, 5);
    assert!(
        e.message.contains("`speed` is not a matrix axis"),
        "{}",
        e.message
    );
}

/// The error's `line:column` and message.
fn error(text: &str) -> (u64, u64, String) {
    let e = parse(text).unwrap_err();
    (e.line, e.column, e.message)
}

#[test]
fn a_misspelt_field_is_an_error_at_its_line() {
    let (l, c, m) = error(&FOUR.replace("    uniform: [0.1", "    uniformm: [0.1"));
    assert_eq!((l, c), (8, 5), "{m}");
    assert!(m.contains("uniformm"), "{m}");
}

#[test]
fn a_misspelt_patch_path_is_an_error_at_the_line_of_the_path() {
    let (l, c, m) = error(&FOUR.replace("current.constant.speed", "current.constnt.speed"));
    assert_eq!((l, c), (6, 11), "{m}");
    assert!(
        m.contains("no key `constnt` under `simulation.current`; it has: constant"),
        "{m}"
    );
}

#[test]
fn uniform_with_lo_above_hi_is_an_error_at_the_list() {
    let (l, c, m) = error(&FOUR.replace("[0.1, 0.5]", "[0.5, 0.1]"));
    assert_eq!((l, c), (8, 14), "{m}");
    assert!(m.contains("lo 0.5 is above hi 0.1"), "{m}");
}

#[test]
fn a_variation_needs_exactly_one_source() {
    let (l, _, m) =
        error(&FOUR.replace("    choice: [0 deg", "    values: [1]\n    choice: [0 deg"));
    assert_eq!(l, 13, "{m}");
    assert!(m.contains("has values, choice"), "{m}");
}

#[test]
fn reserved_and_duplicate_names_and_unknown_axes_are_errors() {
    let (l, _, m) = error(&FOUR.replace("name: pick", "name: outcome"));
    assert_eq!(l, 13);
    assert!(m.contains("is a column of the results table"), "{m}");
    let (l, _, m) = error(&FOUR.replace("name: pick", "name: speed"));
    assert_eq!(l, 13);
    assert!(m.contains("already defined at line 5"), "{m}");
    let (l, _, m) = error(&FOUR.replace("seed: 42\n", "seed: 42\nmatrix: [lge]\n"));
    assert_eq!(l, 4);
    assert!(m.contains("did you mean `leg`"), "{m}");
    let (_, _, m) = error(&FOUR.replace("runs: 40\n", ""));
    assert!(m.contains("needs `runs: N` or a `matrix`"), "{m}");
}

#[test]
fn a_missing_mission_is_an_error_at_its_name() {
    let (l, c, m) = error(&FOUR.replace("as5m062.yaml", "as5m026.yaml"));
    assert_eq!((l, c), (1, 10), "{m}");
    assert!(m.contains("not found"), "{m}");
}

#[test]
fn a_patch_that_only_fails_on_a_later_run_names_that_run() {
    // Run 1 replaces the mission's children by a list too short for the second patch.
    let text = "\
mission: ../missions/as5m062.yaml
runs: 2
seed: 1
vary:
  - name: kids
    path: tree.sequence.children
    values: [[{track: {name: a, to: {north: 1 m, east: 0 m}}}, {track: {name: b, to: {north: 2 m, east: 0 m}}}], [{track: {name: a, to: {north: 1 m, east: 0 m}}}]]
  - name: second
    path: tree.sequence.children.1.track.name
    values: [x]
";
    let e = parse(text).unwrap_err();
    assert_eq!((e.line, e.column), (9, 11), "{}", e.message);
    assert!(
        e.message
            .starts_with("run 1: `second` cannot patch the mission"),
        "{}",
        e.message
    );
}

#[test]
fn shards_take_every_nth_run_and_must_be_in_range() {
    assert_eq!(
        selected(10, Some(7), Some("1/3".parse().unwrap())),
        vec![1, 4]
    );
    assert_eq!(selected(3, None, None), vec![0, 1, 2]);
    assert_eq!(selected(3, Some(10), None), vec![0, 1, 2]);
    let e = "4/4".parse::<Shard>().unwrap_err();
    assert!(e.contains("must be in 0…3"), "{e}");
    assert!("1/0".parse::<Shard>().is_err());
    assert!("x/2".parse::<Shard>().is_err());
    // Every run in exactly one shard.
    let mut all: Vec<u64> = (0..4)
        .flat_map(|i| selected(23, None, Some(Shard { index: i, count: 4 })))
        .collect();
    all.sort_unstable();
    assert_eq!(all, (0..23).collect::<Vec<_>>());
}

#[test]
fn a_stderr_tail_is_the_end_cut_at_a_character_boundary() {
    use crate::record::{tail, STDERR_TAIL_BYTES};
    assert_eq!(tail("short"), "short");
    // "é" is two bytes: a cut in its middle moves forward to the next character.
    let long = format!("x{}", "é".repeat(STDERR_TAIL_BYTES));
    let t = tail(&long);
    assert_eq!(t.len(), STDERR_TAIL_BYTES);
    assert!(t.chars().all(|c| c == 'é'));
    // 2048 × 2 + 1 bytes: the cut falls inside the first "é", the tail starts after it.
    let odd = format!("{}a", "é".repeat(STDERR_TAIL_BYTES / 2));
    assert_eq!(tail(&odd).len(), STDERR_TAIL_BYTES - 1);
}

#[test]
fn the_table_orders_its_columns_and_quotes_structured_values() {
    use crate::record::RunRecord;
    use std::collections::BTreeMap;
    let rec = |index: u64, p: Value, outcome: &str, m: Option<f64>| RunRecord {
        index,
        seed: 10 + index,
        params: [("a".to_string(), json!(0.5)), ("b".to_string(), p)]
            .into_iter()
            .collect(),
        outcome: outcome.into(),
        exit: (outcome == "crashed").then(|| "signal 11 (SIGSEGV)".into()),
        stderr_tail: None,
        metrics: m
            .map(|x| [("z_m".to_string(), Some(x)), ("a_m".to_string(), None)].into())
            .unwrap_or_default(),
        wall_time_s: 1.25,
    };
    let records: BTreeMap<u64, RunRecord> = [
        (1, rec(1, json!([1, "x"]), "crashed", None)),
        (0, rec(0, json!("s"), "completed", Some(2.5))),
    ]
    .into();
    let t = crate::table::Table::new(&["a".into(), "b".into()], &records).unwrap();
    let csv = String::from_utf8(t.csv().unwrap()).unwrap();
    assert_eq!(
        csv,
        "index,seed,a,b,outcome,exit,a_m,z_m,wall_time_s\n\
         0,10,0.5,\"\"\"s\"\"\",completed,,,2.5,1.25\n\
         1,11,0.5,\"[1,\"\"x\"\"]\",crashed,signal 11 (SIGSEGV),,,1.25\n"
    );
    // A parameter named like a metric would make two columns of one name.
    assert!(crate::table::Table::new(&["z_m".into()], &records).is_err());
}
