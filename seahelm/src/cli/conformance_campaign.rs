//! `seahelm conformance PLUGIN.so --campaign --out DIR [--battery DIR|FILE]... [--plugin ID]
//! [--in-place-of ID] [--runs K] [--jobs J] [--json]`: closed-loop conformance. The plugin
//! flies in place of the standard one over a battery of campaigns (by default the
//! repository's `campaigns/conformance/`), each run paired by seed with the same run flown
//! with the standard plugin, and the report gives where it is better or worse: outcomes
//! pair by pair, and the metrics' paired differences with their 95 % confidence intervals
//! (docs/CONFORMANCE.md, "Closed loop").
//!
//! Each battery campaign becomes `DIR/NAME.campaign.yaml`: the battery file with the
//! mission and vehicle paths made absolute, its runs doubled, and one more `matrix` axis,
//! `plugin`, its `pair` axis, whose two entries are the slot as the mission or vehicle file
//! has it (a guidance mode the mission selects, a vehicle slot, a list of strategies or
//! effectors) and the slot with the candidate's id (and no `params`: the candidate's
//! defaults). Its runs go to `DIR/NAME/` as `seahelm campaign` writes them, so a killed
//! conformance campaign resumes, and any run replays with `seahelm campaign replay`.
//!
//! Exit status 0 when no pair ends worse with the candidate than with the standard plugin;
//! 1 when one does (or the campaign stopped before every run had its record); 2 for bad
//! input (the plugin file, the battery, no slot for the plugin in any battery mission).

use super::campaign::FlyArgs;
use super::{Cli, Status};
use crate::campaign::compare::{self, Comparison};
use crate::campaign::record;
use crate::campaign::Campaign;
use crate::host::{PluginDescription, Registry, SearchPath};
use crate::mission::Mission;
use seahelm_plugin_api::PluginRole;
use serde::Serialize;
use serde_json::{json, Map, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The battery `--battery` defaults to, relative to the working directory.
pub const DEFAULT_BATTERY: &str = "campaigns/conformance";

/// The name of the pair axis added to each battery campaign (its column in the tables).
pub const AXIS: &str = "plugin";

/// The options of `conformance --campaign`.
#[derive(Debug, Clone, clap::Args)]
pub struct CampaignArgs {
    /// Fly the plugin in place of the standard one over a battery of campaigns, paired by
    /// seed with the standard plugin, and report the paired differences.
    #[arg(long)]
    pub campaign: bool,
    /// Battery campaign files, or folders of them (default: campaigns/conformance).
    #[arg(long, value_name = "DIR|FILE", requires = "campaign")]
    pub battery: Vec<PathBuf>,
    /// The standard plugin it replaces, where the slot is ambiguous (effectors, avoidance).
    #[arg(long, value_name = "ID", requires = "campaign")]
    pub in_place_of: Option<String>,
    /// Pairs per battery campaign (default: each campaign's own `runs`).
    #[arg(long, value_name = "K", requires = "campaign")]
    pub runs: Option<u64>,
    /// Folder for the generated campaigns, their runs and comparison.json.
    #[arg(long, value_name = "DIR", requires = "campaign")]
    pub out: Option<PathBuf>,
    /// Runs flown at once (default: one per core).
    #[arg(long, value_name = "J", requires = "campaign")]
    pub jobs: Option<usize>,
}

/// Where the candidate goes in one battery campaign's files.
#[derive(Debug, Clone, PartialEq)]
struct Placement {
    /// `vehicle` or `mission`.
    target: &'static str,
    /// The dotted path the pair axis patches.
    path: String,
    /// The value there as the file has it, and with the candidate.
    baseline: Value,
    candidate: Value,
    /// The standard plugin ids replaced.
    replaced: Vec<String>,
}

/// One battery campaign's result.
#[derive(Debug, Serialize)]
struct Scenario {
    name: String,
    battery_file: String,
    campaign_file: String,
    folder: String,
    /// Why the candidate has no place in this campaign's files, when it has none.
    skipped: Option<String>,
    target: Option<&'static str>,
    path: Option<String>,
    in_place_of: Vec<String>,
    comparison: Option<Comparison>,
}

fn bad(message: impl std::fmt::Display) -> Status {
    eprintln!("error: {message}");
    Status::BadInput
}

pub fn run(
    cli: &Cli,
    file: &Path,
    plugin: Option<&str>,
    json: bool,
    args: &CampaignArgs,
) -> Status {
    let Some(out) = &args.out else {
        return bad("--campaign needs --out DIR: the folder for its runs and comparison");
    };
    if args.runs == Some(0) {
        return bad("--runs must be at least 1");
    }
    if !file.is_file() {
        return bad(format!("{}: no such plugin file", file.display()));
    }
    let battery = match battery_files(&args.battery) {
        Ok(b) => b,
        Err(e) => return bad(e),
    };
    if let Err(e) = std::fs::create_dir_all(out) {
        return bad(format!("cannot create {}: {e}", out.display()));
    }
    let (plugin_path, registry, candidate) = match candidate(cli, file, plugin, out) {
        Ok(c) => c,
        Err(e) => return bad(e),
    };
    let mut scenarios = Vec::new();
    for b in &battery {
        match scenario(cli, b, &candidate, &registry, args, out, &plugin_path) {
            Ok(s) => scenarios.push(s),
            Err(status) => return status,
        }
    }
    if scenarios.iter().all(|s| s.skipped.is_some()) {
        for s in &scenarios {
            eprintln!("{}: {}", s.battery_file, s.skipped.as_deref().unwrap_or(""));
        }
        return bad(format!(
            "{} ({}/{}) has a place in none of the battery's {} campaigns",
            candidate.id,
            candidate.kind.as_str(),
            candidate.role.as_str(),
            scenarios.len()
        ));
    }
    let worse: usize = scenarios
        .iter()
        .filter_map(|s| s.comparison.as_ref())
        .map(|c| c.candidate_worse.len())
        .sum();
    let pairs: u64 = scenarios
        .iter()
        .filter_map(|s| s.comparison.as_ref())
        .map(|c| c.pairs)
        .sum();
    let report = json!({
        "plugin": candidate.id,
        "kind": candidate.kind.as_str(),
        "role": candidate.role.as_str(),
        "file": file.display().to_string(),
        "plugin_path": plugin_path.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "pairs": pairs,
        "candidate_worse_pairs": worse,
        "passed": worse == 0,
        "scenarios": scenarios,
    });
    let text = match serde_json::to_string_pretty(&report) {
        Ok(t) => t,
        Err(e) => return bad(format!("cannot format the comparison as JSON: {e}")),
    };
    let path = out.join("comparison.json");
    if let Err(e) = std::fs::write(&path, &text) {
        return bad(format!("cannot write {}: {e}", path.display()));
    }
    if json {
        super::print_stdout(&text);
    } else {
        super::print_stdout(&to_text(&candidate, &scenarios, &plugin_path, pairs, worse));
    }
    if worse > 0 {
        Status::Failed
    } else {
        Status::Success
    }
}

/// `p` made absolute with its links resolved, else as given.
fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// The battery's campaign files: each file given, each folder's `*.yaml` in name order.
fn battery_files(given: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let given = if given.is_empty() {
        let d = PathBuf::from(DEFAULT_BATTERY);
        if !d.is_dir() {
            return Err(format!(
                "no battery folder `{DEFAULT_BATTERY}` here: run from the folder that holds \
                 Seahelm's `campaigns/`, or name the campaigns with --battery DIR|FILE"
            ));
        }
        vec![d]
    } else {
        given.to_vec()
    };
    let mut files = Vec::new();
    for g in given {
        if g.is_dir() {
            let mut here: Vec<PathBuf> = std::fs::read_dir(&g)
                .map_err(|e| format!("{}: {e}", g.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
                .collect();
            here.sort();
            if here.is_empty() {
                return Err(format!("{}: no campaign files (*.yaml) in it", g.display()));
            }
            files.extend(here);
        } else if g.is_file() {
            files.push(g);
        } else {
            return Err(format!("--battery {}: no such file or folder", g.display()));
        }
    }
    Ok(files)
}

/// The search path the runs use (the candidate's file reachable on it), the registry of it,
/// and the candidate's description.
fn candidate(
    cli: &Cli,
    file: &Path,
    plugin: Option<&str>,
    out: &Path,
) -> Result<(Vec<PathBuf>, Registry, PluginDescription), String> {
    let load = |path: &[PathBuf]| {
        Registry::load(&SearchPath::standard(path)).map_err(|e| match e.file() {
            Some(f) => format!("{}: {e}", f.display()),
            None => e.to_string(),
        })
    };
    let mine = canonical(file);
    let mut path = cli.plugin_path.clone();
    let mut registry = load(&path)?;
    let on_path = registry
        .catalogue()
        .iter()
        .any(|d| canonical(&d.file) == mine);
    let mut theirs = mine.clone();
    if !on_path {
        // A copy in DIR/plugins: that folder holds the candidate alone, so no other file
        // beside it is loaded.
        let dir = out.join("plugins");
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let name = file.file_name().ok_or("the plugin file has no name")?;
        let copy = dir.join(name);
        std::fs::copy(file, &copy)
            .map_err(|e| format!("cannot copy {} to {}: {e}", file.display(), copy.display()))?;
        path.push(canonical(&dir));
        registry = load(&path)?;
        theirs = canonical(&copy);
    }
    let in_file: Vec<&PluginDescription> = registry
        .catalogue()
        .into_iter()
        .filter(|d| canonical(&d.file) == theirs)
        .collect();
    let ids = || {
        in_file
            .iter()
            .map(|d| d.id.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let chosen = match (plugin, in_file.len()) {
        (_, 0) => return Err(format!("{}: exports no plugin", file.display())),
        (Some(id), _) => in_file.iter().find(|d| d.id == id).ok_or_else(|| {
            format!(
                "{}: no plugin `{id}` in it; it has: {}",
                file.display(),
                ids()
            )
        })?,
        (None, 1) => &in_file[0],
        (None, _) => {
            return Err(format!(
                "{} exports {} plugins ({}): name the one to fly with --plugin ID",
                file.display(),
                in_file.len(),
                ids()
            ))
        }
    };
    let chosen = (*chosen).clone();
    Ok((path, registry, chosen))
}

/// A place a plugin of some role is named: a mission's mode of a plane (a short name or an
/// id), a mapping naming its plugin under `plugin`, or a list of mappings naming theirs
/// under the key.
enum Slot {
    Mode(&'static str),
    One(&'static str),
    List(&'static str, &'static str),
}

/// Where a plugin of `role` can go, in the order tried: a guidance mode where the mission
/// selects it (`defaults.modes`; the vehicle's slot only gives a mode its parameters), then
/// the vehicle file's slot, then the mission's avoidance strategies.
fn slots(role: PluginRole) -> Vec<(&'static str, Slot)> {
    use PluginRole as R;
    let (m, v) = ("mission", "vehicle");
    match role {
        R::GuidanceFrontal => vec![
            (m, Slot::Mode("defaults.modes.frontal")),
            (v, Slot::One("guidance.frontal")),
        ],
        R::GuidanceVertical => vec![
            (m, Slot::Mode("defaults.modes.vertical")),
            (v, Slot::One("guidance.vertical")),
        ],
        R::GuidanceHorizontal => vec![
            (m, Slot::Mode("defaults.modes.horizontal")),
            (v, Slot::One("guidance.horizontal")),
        ],
        R::RegulatorVelocity => vec![(v, Slot::One("regulators.velocity"))],
        R::RegulatorOrientation => vec![(v, Slot::One("regulators.orientation"))],
        R::Allocation => vec![(v, Slot::One("allocation"))],
        R::AvoidanceReactive | R::AvoidanceDeliberative => vec![
            (v, Slot::List("avoidance", "plugin")),
            (m, Slot::List("avoidance.strategies", "plugin")),
        ],
        R::Effector => vec![(v, Slot::List("effectors", "model"))],
    }
}

/// A mission's guidance mode name as a plugin id: short names get `seahelm.guidance.`.
fn mode_id(name: &str) -> String {
    if name.contains('.') {
        name.to_string()
    } else {
        format!("seahelm.guidance.{name}")
    }
}

fn at<'a>(doc: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(doc, |v, k| v.get(k))
}

/// The entry with `key` set to `id` and no `params` (the candidate flies its defaults).
fn with_candidate(entry: &Value, key: &str, id: &str) -> Value {
    let mut m: Map<String, Value> = entry.as_object().cloned().unwrap_or_default();
    m.insert(key.into(), Value::String(id.into()));
    m.remove("params");
    Value::Object(m)
}

/// Where the candidate goes: the vehicle's slot of its role, else the mission's; `Ok(None)`
/// when neither file has one (with `in_place_of`, one holding that id).
fn place(
    candidate: &PluginDescription,
    in_place_of: Option<&str>,
    registry: &Registry,
    vehicle: &Value,
    mission: &Value,
) -> Result<Option<Placement>, String> {
    for (target, slot) in slots(candidate.role) {
        let doc = if target == "vehicle" {
            vehicle
        } else {
            mission
        };
        match slot {
            Slot::Mode(path) => {
                let Some(name) = at(doc, path).and_then(Value::as_str) else {
                    continue;
                };
                let id = mode_id(name);
                if in_place_of.is_some_and(|want| want != id) {
                    continue;
                }
                return Ok(Some(Placement {
                    target,
                    path: path.to_string(),
                    baseline: Value::String(name.to_string()),
                    candidate: Value::String(candidate.id.clone()),
                    replaced: vec![id],
                }));
            }
            Slot::One(path) => {
                let Some(entry) = at(doc, path) else { continue };
                let Some(id) = entry.get("plugin").and_then(Value::as_str) else {
                    continue;
                };
                if in_place_of.is_some_and(|want| want != id) {
                    continue;
                }
                return Ok(Some(Placement {
                    target,
                    path: path.to_string(),
                    baseline: entry.clone(),
                    candidate: with_candidate(entry, "plugin", &candidate.id),
                    replaced: vec![id.to_string()],
                }));
            }
            Slot::List(path, key) => {
                let Some(list) = at(doc, path).and_then(Value::as_array) else {
                    continue;
                };
                let fits = |e: &Value| {
                    let id = e.get(key).and_then(Value::as_str)?;
                    let d = registry.get(id)?;
                    let ok = d.role == candidate.role && in_place_of.is_none_or(|w| w == id);
                    ok.then(|| id.to_string())
                };
                let mut replaced: Vec<String> = list.iter().filter_map(fits).collect();
                replaced.sort();
                replaced.dedup();
                match replaced.len() {
                    0 => continue,
                    1 => {}
                    _ => {
                        return Err(format!(
                            "the {target} file's `{path}` has {} plugins of role {} ({}): \
                                 name the one to replace with --in-place-of ID",
                            replaced.len(),
                            candidate.role.as_str(),
                            replaced.join(", ")
                        ))
                    }
                }
                let with: Vec<Value> = list
                    .iter()
                    .map(|e| match fits(e) {
                        Some(_) => with_candidate(e, key, &candidate.id),
                        None => e.clone(),
                    })
                    .collect();
                return Ok(Some(Placement {
                    target,
                    path: path.to_string(),
                    baseline: Value::Array(list.clone()),
                    candidate: Value::Array(with),
                    replaced,
                }));
            }
        }
    }
    Ok(None)
}

/// One battery campaign: checked, the candidate placed, flown paired, compared.
fn scenario(
    cli: &Cli,
    battery_file: &Path,
    candidate: &PluginDescription,
    registry: &Registry,
    args: &CampaignArgs,
    out: &Path,
    plugin_path: &[PathBuf],
) -> Result<Scenario, Status> {
    let located = |e: crate::mission::MissionError| {
        eprint!("{}", e.render_styled(super::colour_on_stderr()));
        Status::BadInput
    };
    let c = Campaign::load(battery_file).map_err(located)?;
    let name = battery_file
        .file_stem()
        .map_or_else(|| "campaign".into(), |s| s.to_string_lossy().into_owned());
    let vehicle_path = match &c.vehicle {
        Some(v) => v.clone(),
        None => Mission::load(&c.mission)
            .and_then(|m| m.vehicle_path(&[]))
            .map_err(located)?,
    };
    let mission_doc = crate::campaign::campaign::yaml_value(&c.mission, crate::input::MISSION)
        .map_err(located)?;
    let vehicle_doc = crate::campaign::campaign::yaml_value(&vehicle_path, crate::input::VEHICLE)
        .map_err(located)?;
    let generated = out.join(format!("{name}.campaign.yaml"));
    let folder = out.join(&name);
    let mut s = Scenario {
        name: name.clone(),
        battery_file: battery_file.display().to_string(),
        campaign_file: generated.display().to_string(),
        folder: folder.display().to_string(),
        skipped: None,
        target: None,
        path: None,
        in_place_of: vec![],
        comparison: None,
    };
    let placement = place(
        candidate,
        args.in_place_of.as_deref(),
        registry,
        &vehicle_doc,
        &mission_doc,
    )
    .map_err(|e| bad(format!("{}: {e}", battery_file.display())))?;
    let Some(p) = placement else {
        s.skipped = Some(format!(
            "no slot for a {}/{} plugin{} in {} or {}",
            candidate.kind.as_str(),
            candidate.role.as_str(),
            args.in_place_of
                .as_deref()
                .map_or(String::new(), |id| format!(" holding {id}")),
            vehicle_path.display(),
            c.mission.display()
        ));
        return Ok(s);
    };
    if c.variations.iter().any(|v| v.name == AXIS) {
        return Err(bad(format!(
            "{}: a variation is named `{AXIS}`, the name of the axis conformance adds",
            battery_file.display()
        )));
    }
    // The battery file, with the candidate's axis added.
    let mut spec: Value =
        crate::campaign::campaign::yaml_value(battery_file, crate::input::MISSION)
            .map_err(located)?;
    let pairs = args.runs.unwrap_or(c.runs);
    let Some(obj) = spec.as_object_mut() else {
        return Err(bad(format!(
            "{}: a campaign file is a mapping of keys",
            battery_file.display()
        )));
    };
    obj.insert(
        "mission".into(),
        json!(canonical(&c.mission).display().to_string()),
    );
    if let Some(v) = &c.vehicle {
        obj.insert("vehicle".into(), json!(canonical(v).display().to_string()));
    }
    // Run i flies cell i mod cells: 2·pairs runs over the doubled cells give each of the
    // battery file's first `pairs` runs both entries.
    obj.insert("runs".into(), json!(2 * pairs));
    let mut matrix = obj
        .get("matrix")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    matrix.push(json!(AXIS));
    obj.insert("matrix".into(), Value::Array(matrix));
    obj.insert("pair".into(), json!(AXIS));
    let mut vary = obj
        .get("vary")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    vary.push(json!({
        "name": AXIS,
        "target": p.target,
        "path": p.path,
        "values": [p.baseline, p.candidate],
    }));
    obj.insert("vary".into(), Value::Array(vary));
    let text = format!(
        "# Generated by `seahelm conformance --campaign` from {}: {} in place of {} at the {} \
         file's `{}`, paired by seed.\n{}\n",
        battery_file.display(),
        candidate.id,
        p.replaced.join(", "),
        p.target,
        p.path,
        serde_json::to_string_pretty(&spec).map_err(|e| bad(e.to_string()))?
    );
    if let Err(e) = std::fs::write(&generated, text) {
        return Err(bad(format!("cannot write {}: {e}", generated.display())));
    }
    let gc = Campaign::load(&generated).map_err(located)?;
    if !cli.quiet {
        eprintln!(
            "{name}: {} in place of {} ({} pairs)",
            candidate.id,
            p.replaced.join(", "),
            pairs
        );
    }
    let fly = FlyArgs {
        campaign: Some(generated.clone()),
        out: Some(folder.clone()),
        limit: None,
        shard: None,
        jobs: args.jobs,
    };
    match super::campaign::fly(cli, &fly, &generated, &folder, plugin_path) {
        Status::Success => {}
        other => return Err(other),
    }
    let records = record::read_all(&folder).map_err(bad)?;
    s.target = Some(p.target);
    s.path = Some(p.path);
    s.in_place_of = p.replaced;
    s.comparison = compare::compare(&gc, &records);
    Ok(s)
}

/// The report for a terminal.
fn to_text(
    candidate: &PluginDescription,
    scenarios: &[Scenario],
    plugin_path: &[PathBuf],
    pairs: u64,
    worse: usize,
) -> String {
    use crate::campaign::report::num;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "closed-loop conformance: {} ({}/{}), paired by seed with the standard plugin",
        candidate.id,
        candidate.kind.as_str(),
        candidate.role.as_str()
    );
    let flags: String = plugin_path
        .iter()
        .map(|p| format!("--plugin-path {} ", p.display()))
        .collect();
    for s in scenarios {
        let _ = writeln!(t);
        let Some(c) = &s.comparison else {
            let _ = writeln!(
                t,
                "{}: skipped, {}",
                s.name,
                s.skipped.as_deref().unwrap_or("")
            );
            continue;
        };
        let _ = writeln!(
            t,
            "{}: in place of {} at the {} file's `{}`, {} pairs",
            s.name,
            s.in_place_of.join(", "),
            s.target.unwrap_or(""),
            s.path.as_deref().unwrap_or(""),
            c.pairs
        );
        let _ = writeln!(
            t,
            "  completed: standard {}/{}, candidate {}/{}; candidate worse in {} pairs, better \
             in {}",
            c.baseline_completed,
            c.pairs,
            c.candidate_completed,
            c.pairs,
            c.candidate_worse.len(),
            c.candidate_better.len()
        );
        if !c.metrics.is_empty() {
            let _ = writeln!(
                t,
                "  {:<24} {:>5} {:>10} {:>10} {:>10}  {:<22} verdict",
                "metric", "pairs", "standard", "candidate", "difference", "95 % interval"
            );
        }
        for m in &c.metrics {
            let interval = m.interval.map_or("—".into(), |(lo, hi)| {
                format!("[{}, {}]", num(lo), num(hi))
            });
            let _ = writeln!(
                t,
                "  {:<24} {:>5} {:>10} {:>10} {:>10}  {:<22} {} ({} is better)",
                m.metric,
                m.pairs,
                num(m.baseline_mean),
                num(m.candidate_mean),
                num(m.mean_difference),
                interval,
                m.verdict.as_str(),
                match m.better {
                    compare::Better::Lower => "lower",
                    compare::Better::Higher => "higher",
                }
            );
        }
        for p in &c.candidate_worse {
            let _ = writeln!(
                t,
                "  worse: run {} {} with the standard plugin, run {} {} with the candidate; \
                 replay: seahelm {flags}campaign replay {} {} --out replay/{}",
                p.baseline,
                p.baseline_outcome,
                p.candidate,
                p.candidate_outcome,
                s.campaign_file,
                p.candidate,
                p.candidate
            );
        }
    }
    let _ = writeln!(t);
    if worse == 0 {
        let _ = writeln!(
            t,
            "passed: over {pairs} pairs, no run ended worse with the candidate than with the \
             standard plugin"
        );
    } else {
        let _ = writeln!(
            t,
            "FAILED: {worse} of {pairs} pairs ended worse with the candidate than with the \
             standard plugin"
        );
    }
    t
}
