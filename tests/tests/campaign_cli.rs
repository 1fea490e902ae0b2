//! `seahelm campaign` with the real binary and the real plugins: a campaign killed and
//! resumed gives the table of an uninterrupted one, shards merged give the unsharded table,
//! the Parquet table holds the records' values, a replay reproduces its record, a crashing
//! and a hanging run are recorded and the campaign goes on, and bad input is located.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

/// A campaign of the tutorial mission (three legs): six runs, each with its own current and
/// flight seed.
fn campaign_text(mission: &Path) -> String {
    format!(
        "\
mission: {}
runs: 6
seed: 7
vary:
  - name: current_speed
    path: simulation.current.constant.speed
    unit: m/s
    uniform: [0.0, 0.5]
  - name: current_towards
    path: simulation.current.constant.towards
    unit: deg
    values: [0, 90, 180]
  - seed: per_run
",
        mission.display()
    )
}

/// The tutorial mission (it has a constant current to vary), naming its vehicle by path.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml")).unwrap();
    let mission = dir.path().join("three-legs.yaml");
    let text = common::with_shipped_vehicle(&text);
    std::fs::write(&mission, text).unwrap();
    let file = dir.path().join("campaign.yaml");
    std::fs::write(&file, campaign_text(&mission)).unwrap();
    (dir, file)
}

fn campaign(args: &[&str]) -> Output {
    let mut all = vec!["campaign"];
    all.extend_from_slice(args);
    common::seahelm(&all)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// results.csv without its last column (wall time, which depends on the machine).
fn table_without_wall_time(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with(",wall_time_s"), "{}", lines[0]);
    lines
        .iter()
        .map(|l| l.rsplit_once(',').unwrap().0)
        .collect::<Vec<_>>()
        .join("\n")
}

fn records(dir: &Path) -> BTreeMap<u64, serde_json::Value> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir.join("runs")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        if name.starts_with('.') {
            continue;
        }
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        out.insert(v["index"].as_u64().unwrap(), v);
    }
    out
}

/// The uninterrupted campaign, flown once for every test that compares with it.
fn reference() -> &'static (tempfile::TempDir, PathBuf, PathBuf) {
    static R: OnceLock<(tempfile::TempDir, PathBuf, PathBuf)> = OnceLock::new();
    R.get_or_init(|| {
        let (dir, file) = scratch();
        let out = dir.path().join("whole");
        let o = campaign(&[s(&file), "--out", s(&out), "--jobs", "2"]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        (dir, file, out)
    })
}

#[test]
fn the_uninterrupted_campaign_records_every_run_and_tables_them() {
    let (_, _, out) = reference();
    let r = records(out);
    assert_eq!(
        r.keys().copied().collect::<Vec<_>>(),
        vec![0, 1, 2, 3, 4, 5]
    );
    for (i, rec) in &r {
        assert_eq!(rec["outcome"], "completed", "run {i}: {rec}");
        // The directions cycle with the index; the speeds are drawn inside [0, 0.5).
        assert_eq!(
            rec["params"]["current_towards"],
            [0, 90, 180][*i as usize % 3]
        );
        let v = rec["params"]["current_speed"].as_f64().unwrap();
        assert!((0.0..0.5).contains(&v), "{v}");
        assert!(rec["metrics"]["cross_track_true_rms_m"].as_f64().unwrap() >= 0.0);
        assert!(rec["metrics"]["sim_time_s"].as_f64().unwrap() > 60.0);
    }
    // Different currents give different flights.
    assert_ne!(
        r[&0]["metrics"]["distance_m"],
        r[&1]["metrics"]["distance_m"]
    );
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(c["runs"], 6);
    assert_eq!(
        c["parameters"],
        serde_json::json!(["current_speed", "current_towards"])
    );
}

/// The report: every run completed (6 of 6, Wilson interval 61.0–100 %), the key metrics'
/// distributions, and the worst run (the largest true cross-track RMS of the records) first
/// among the worst, with the command that replays it.
#[test]
fn the_report_gives_rates_with_intervals_distributions_and_the_worst_runs_replay_commands() {
    let (_, file, out) = reference();
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.contains("6 of 6 runs recorded"), "{page}");
    assert!(
        page.contains("<td>completed</td><td>6</td><td>100.0 %</td><td>61.0 – 100.0 %</td>"),
        "{page}"
    );
    assert!(
        page.contains("<td>cross_track_true_rms_m</td><td>6</td>"),
        "{page}"
    );
    assert!(page.contains("<svg"), "histograms");
    let worst = records(out)
        .into_iter()
        .max_by(|a, b| {
            let x =
                |r: &serde_json::Value| r["metrics"]["cross_track_true_rms_m"].as_f64().unwrap();
            x(&a.1).total_cmp(&x(&b.1))
        })
        .unwrap()
        .0;
    let command = format!(
        "seahelm campaign replay {} {worst} --out replay/{worst}",
        file.display()
    );
    let worst_section = page.split_once("<h2>Worst runs</h2>").unwrap().1;
    let first_row = worst_section.split("<tr>").nth(2).unwrap();
    assert!(
        first_row.contains(&command),
        "{first_row}\nwanted {command}"
    );
}

#[test]
fn the_parquet_table_holds_the_values_of_the_records() {
    use arrow_array::{Array, Float64Array, StringArray, UInt64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let (_, _, out) = reference();
    let r = records(out);
    let f = std::fs::File::open(out.join("results.parquet")).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(f)
        .unwrap()
        .build()
        .unwrap();
    let batches: Vec<_> = reader.map(Result::unwrap).collect();
    assert_eq!(batches.len(), 1);
    let b = &batches[0];
    assert_eq!(b.num_rows(), 6);
    let col = |name: &str| b.column(b.schema().index_of(name).unwrap()).clone();
    let index = col("index");
    let index = index.as_any().downcast_ref::<UInt64Array>().unwrap();
    let seed = col("seed");
    let seed = seed.as_any().downcast_ref::<UInt64Array>().unwrap();
    let speed = col("current_speed");
    let speed = speed.as_any().downcast_ref::<Float64Array>().unwrap();
    let outcome = col("outcome");
    let outcome = outcome.as_any().downcast_ref::<StringArray>().unwrap();
    let xt = col("cross_track_true_rms_m");
    let xt = xt.as_any().downcast_ref::<Float64Array>().unwrap();
    for row in 0..6 {
        let rec = &r[&(row as u64)];
        assert_eq!(index.value(row), row as u64);
        assert_eq!(seed.value(row), rec["seed"].as_u64().unwrap());
        assert_eq!(
            speed.value(row),
            rec["params"]["current_speed"].as_f64().unwrap()
        );
        assert_eq!(outcome.value(row), rec["outcome"].as_str().unwrap());
        assert!(!xt.is_null(row));
        assert_eq!(
            xt.value(row),
            rec["metrics"]["cross_track_true_rms_m"].as_f64().unwrap()
        );
    }
    // Every metric of a record is a column of the same value.
    for (name, v) in r[&3]["metrics"].as_object().unwrap() {
        let c = col(name);
        let c = c.as_any().downcast_ref::<Float64Array>().unwrap();
        match v.as_f64() {
            Some(x) => assert_eq!(c.value(3), x, "{name}"),
            None => assert!(c.is_null(3), "{name}"),
        }
    }
}

#[test]
fn a_killed_campaign_resumes_to_the_table_of_an_uninterrupted_one() {
    let (_, file, whole) = reference();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("resumed");
    let mut child =
        common::seahelm_cmd(&["campaign", s(file), "--out", s(&out), "--jobs", "1", "-q"])
            .spawn()
            .unwrap();
    // Kill it outright (no chance to tidy up) once two runs are recorded.
    loop {
        let n = std::fs::read_dir(out.join("runs"))
            .map(|d| {
                d.filter(|e| {
                    !e.as_ref()
                        .unwrap()
                        .file_name()
                        .to_string_lossy()
                        .starts_with('.')
                })
                .count()
            })
            .unwrap_or(0);
        if n >= 2 {
            break;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the campaign ended before it was killed: {status}");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = records(&out);
    assert!(
        (2..6).contains(&before.len()),
        "killed part-way: {} records",
        before.len()
    );
    let o = campaign(&[s(file), "--out", s(&out), "--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains(&format!(
            "6 runs selected, {} with a record already, {} to fly",
            before.len(),
            6 - before.len()
        )),
        "{}",
        common::stderr(&o)
    );
    // The records of the first attempt were kept, not flown again.
    let after = records(&out);
    for (i, r) in &before {
        assert_eq!(&after[i], r);
    }
    assert_eq!(
        table_without_wall_time(&out),
        table_without_wall_time(whole)
    );
}

#[test]
fn two_shards_merged_give_the_unsharded_table_and_a_missing_shard_is_listed() {
    let (_, file, whole) = reference();
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("shard0");
    let b = dir.path().join("shard1");
    for (shard, out) in [("0/2", &a), ("1/2", &b)] {
        let o = campaign(&[s(file), "--out", s(out), "--shard", shard, "--jobs", "2"]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
    assert_eq!(
        records(&a).keys().copied().collect::<Vec<_>>(),
        vec![0, 2, 4]
    );
    assert_eq!(
        records(&b).keys().copied().collect::<Vec<_>>(),
        vec![1, 3, 5]
    );
    let merged = dir.path().join("merged");
    let o = campaign(&["merge", s(&a), s(&b), "--out", s(&merged)]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert_eq!(
        table_without_wall_time(&merged),
        table_without_wall_time(whole)
    );

    // One shard alone: the runs of the other are missing, listed, exit 1.
    let o = campaign(&["merge", s(&a), "--out", s(&dir.path().join("half"))]);
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("3 of 6 runs are in none of the folders: 1, 3, 5"),
        "{}",
        common::stderr(&o)
    );

    // The same run with different results in two folders is an error.
    let p = b.join("runs/000003.json");
    let mut r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    r["metrics"]["distance_m"] = serde_json::json!(1.0);
    let forged = dir.path().join("forged");
    std::fs::create_dir_all(forged.join("runs")).unwrap();
    std::fs::copy(b.join("campaign.json"), forged.join("campaign.json")).unwrap();
    std::fs::write(forged.join("runs/000003.json"), r.to_string()).unwrap();
    let o = campaign(&[
        "merge",
        s(&b),
        s(&forged),
        "--out",
        s(&dir.path().join("x")),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("run 3 is in"),
        "{}",
        common::stderr(&o)
    );
}

#[test]
fn a_replay_reproduces_its_record_with_full_telemetry() {
    let (_, file, whole) = reference();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run4");
    let o = campaign(&["replay", s(file), "4", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(out.join("telemetry.mcap").is_file());
    assert!(out.join("telemetry.csv").is_file());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rec = &records(whole)[&4];
    assert_eq!(summary["seed"], rec["seed"]);
    assert_eq!(summary["outcome"], rec["outcome"]);
    assert_eq!(summary["sim_time_s"], rec["metrics"]["sim_time_s"]);
    let metrics = summary["metrics"].as_object().unwrap();
    assert!(metrics.len() > 10);
    for (k, v) in metrics {
        assert_eq!(&rec["metrics"][k], v, "{k}");
    }
}

#[test]
fn another_campaign_into_the_same_folder_is_refused() {
    let (dir, file, whole) = reference();
    let other = dir.path().join("other.yaml");
    let text = std::fs::read_to_string(file)
        .unwrap()
        .replace("seed: 7", "seed: 8");
    std::fs::write(&other, text).unwrap();
    let o = campaign(&[s(&other), "--out", s(whole), "--limit", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("holds the runs of another campaign"),
        "{}",
        common::stderr(&o)
    );
}

#[test]
fn a_crashing_run_is_recorded_with_its_signal_and_the_campaign_goes_on() {
    let so = common::fixture("broken-segfault-late");
    let plugins = common::folder_with(&[&so]);
    let (dir, _) = scratch();
    let mission = dir.path().join("three-legs.yaml");
    // Run 0 flies the standard track following; run 1 the fixture that segfaults at its
    // 100th step, in the executive's own process: the run's process dies of SIGSEGV.
    let text = format!(
        "\
mission: {}
runs: 2
seed: 1
vary:
  - name: slot
    target: vehicle
    path: guidance.horizontal
    values:
      - {{plugin: seahelm.guidance.track_following}}
      - {{plugin: fixture.guidance.segfault_late, isolation: in_process}}
  - name: mode
    path: defaults.modes.horizontal
    values: [track_following, fixture.guidance.segfault_late]
",
        mission.display()
    );
    let file = dir.path().join("crash.yaml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let pp = common::plugin_path(plugins.path());
    let o = common::seahelm(&[
        &pp[0],
        &pp[1],
        "campaign",
        s(&file),
        "--out",
        s(&out),
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let r = records(&out);
    assert_eq!(r[&0]["outcome"], "completed", "{}", r[&0]);
    assert_eq!(r[&1]["outcome"], "crashed", "{}", r[&1]);
    assert_eq!(r[&1]["exit"], "signal 11 (SIGSEGV)");
    assert!(r[&1]["stderr_tail"].is_string());
    assert_eq!(r[&1]["metrics"], serde_json::json!({}));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(
        csv.lines()
            .nth(2)
            .unwrap()
            .contains(",crashed,signal 11 (SIGSEGV),"),
        "{csv}"
    );
}

#[test]
fn a_run_past_its_timeout_is_killed_and_recorded_as_timed_out() {
    let (dir, file) = scratch();
    let text = std::fs::read_to_string(&file)
        .unwrap()
        .replace("runs: 6\n", "runs: 2\ntimeout_s: 0.05\n");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let o = campaign(&[s(&file), "--out", s(&out), "--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let r = records(&out);
    for i in 0..2 {
        assert_eq!(r[&i]["outcome"], "timed_out", "{}", r[&i]);
        assert_eq!(r[&i]["exit"], "killed after 0.05 s");
    }
}

#[test]
fn bad_campaign_files_and_options_are_located_errors() {
    let (dir, file) = scratch();
    let text = std::fs::read_to_string(&file).unwrap();
    let bad = dir.path().join("bad.yaml");
    let out = dir.path().join("out");
    let cases = [
        (
            text.replace("    uniform: [0.0, 0.5]", "    unifrom: [0.0, 0.5]"),
            "bad.yaml:8:5: error: unknown field `unifrom`",
        ),
        (
            text.replace("constant.speed", "constant.sped"),
            "bad.yaml:6:11: error: run 0: `current_speed` cannot patch the mission: no key `sped` under `simulation.current.constant`",
        ),
        (
            text.replace("[0.0, 0.5]", "[0.5, 0.0]"),
            "bad.yaml:8:14: error: uniform: lo 0.5 is above hi 0; expected [lo, hi] with lo ≤ hi",
        ),
    ];
    for (t, want) in cases {
        std::fs::write(&bad, t).unwrap();
        let o = campaign(&[s(&bad), "--out", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
        assert!(
            common::stderr(&o).contains(want),
            "{}\nwanted: {want}",
            common::stderr(&o)
        );
    }
    assert!(!out.exists(), "nothing is written for a bad campaign");
    let o = campaign(&[s(&file), "--out", s(&out), "--shard", "4/4"]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stderr(&o).contains("shard 4/4: the index must be in 0…3"),
        "{}",
        common::stderr(&o)
    );
}

#[test]
fn the_campaign_schema_is_current_and_the_shipped_campaigns_follow_it() {
    let o = common::seahelm(&["schema", "campaign"]);
    assert_eq!(o.status.code(), Some(0));
    let file =
        std::fs::read_to_string(common::root().join("schemas/campaign.schema.json")).unwrap();
    assert_eq!(
        common::stdout(&o),
        file,
        "schemas/campaign.schema.json is stale: run `seahelm schema campaign > schemas/campaign.schema.json`"
    );
    let schema: serde_json::Value = serde_json::from_str(&file).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let mut shipped = 0;
    // campaigns/*.yaml and the conformance battery, campaigns/conformance/*.yaml.
    let mut files = Vec::new();
    for (dir, up) in [("campaigns", "../"), ("campaigns/conformance", "../../")] {
        for e in std::fs::read_dir(common::root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "yaml") {
                files.push((p, up));
            }
        }
    }
    assert!(files.len() >= 10, "{files:?}");
    for (p, up) in files {
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.starts_with(&format!(
                "# yaml-language-server: $schema={up}schemas/campaign.schema.json\n"
            )),
            "{}",
            p.display()
        );
        // The binary's own check: loads, every run's patches apply (nothing is flown).
        let doc: serde_json::Value = seahelm::campaign::Campaign::load(&p)
            .map(|c| serde_json::to_value(c.runs).unwrap())
            .unwrap_or_else(|e| panic!("{}", e.render()));
        assert!(doc.as_u64().unwrap() > 0);
        let value: serde_json::Value = serde_saphyr_value(&text);
        let errors: Vec<String> = validator
            .iter_errors(&value)
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", p.display());
        shipped += 1;
    }
    assert!(shipped >= 1);
    let c =
        seahelm::campaign::Campaign::load(&common::root().join("campaigns/as5m062-currents.yaml"))
            .unwrap();
    assert_eq!(c.runs, 200);
    assert!(c.per_run_seed);
    assert_eq!(
        c.parameters(),
        vec!["current_speed", "current_towards", "fault", "fault_time"]
    );
}

/// A YAML file as a JSON value, read as the executive reads it.
fn serde_saphyr_value(text: &str) -> serde_json::Value {
    serde_saphyr::from_str(text).unwrap()
}

#[test]
fn sigint_stops_a_campaign_without_recording_its_unfinished_runs() {
    let (_, file, whole) = reference();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("stopped");
    let child = common::seahelm_cmd(&["campaign", s(file), "--out", s(&out), "--jobs", "2"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Once the first run is recorded, others are flying: stop the campaign as Ctrl-C would.
    while records_or_none(&out) == 0 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // SAFETY: a signal to the child this test started, by its id.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    let o = child.wait_with_output().unwrap();
    let before = records(&out);
    if before.len() < 6 {
        assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
        assert!(
            common::stderr(&o).contains("have no record"),
            "{}",
            common::stderr(&o)
        );
    }
    for r in before.values() {
        assert_eq!(r["outcome"], "completed", "{r}");
    }
    let o = campaign(&[s(file), "--out", s(&out), "--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert_eq!(
        table_without_wall_time(&out),
        table_without_wall_time(whole)
    );
}

/// How many run records `out` holds (0 before its `runs/` folder exists).
fn records_or_none(out: &Path) -> usize {
    std::fs::read_dir(out.join("runs"))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
                .count()
        })
        .unwrap_or(0)
}

/// The child a campaign starts, as docs/PERFORMANCE.md times it: a bare summary file name is
/// written in the working folder.
#[test]
fn a_run_s_child_writes_its_summary_to_a_bare_file_name_in_the_working_folder() {
    let (dir, file) = scratch();
    let o = common::seahelm_cmd(&[
        "__campaign-run",
        s(&file),
        "--index",
        "0",
        "--summary",
        "s.json",
    ])
    .current_dir(dir.path())
    .output()
    .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"], "completed");
}
