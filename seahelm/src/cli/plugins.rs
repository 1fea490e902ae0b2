//! `seahelm plugins [--json]`: the catalogue of every plugin on the search path, from the
//! plugins' own self-description (nothing here is a copy of what a plugin says about itself).

use super::{Cli, Status};
use crate::host::{
    host_api_version, LinkDescription, ParamDescription, PluginDescription, Registry, SearchPath,
};
use serde_json::{json, Value};
use std::path::Path;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print a JSON list of objects (id, kind, role, version, file, description, parameters).
    #[arg(long)]
    pub json: bool,
}

pub fn run(cli: &Cli, args: &Args) -> Status {
    // Third-party files are described in a sandboxed child: listing runs none of their code
    // in this process.
    let registry = match Registry::load(&SearchPath::standard(&cli.plugin_path)) {
        Ok(r) => r,
        Err(e) => {
            // `FILE: error: …`, the plugin file (or folder) first, as every error begins.
            match e.file() {
                Some(file) => eprintln!("{}: error: {e}", file.display()),
                None => eprintln!("error: {e}"),
            }
            return Status::from(&e);
        }
    };
    let catalogue = listed(&registry);
    if args.json {
        let list: Vec<Value> = catalogue.iter().map(|d| to_json(d)).collect();
        match serde_json::to_string_pretty(&list) {
            Ok(text) => super::print_stdout(&text),
            Err(e) => {
                eprintln!("error: cannot format the catalogue as JSON: {e}");
                return Status::BadInput;
            }
        }
    } else {
        super::print_stdout(&to_text(&catalogue));
    }
    Status::Success
}

fn api(v: (u32, u32, u32)) -> String {
    format!("{}.{}.{}", v.0, v.1, v.2)
}

/// Every plugin and link of `registry`: the tick-chain plugins by kind then id, then the links.
pub fn listed(registry: &Registry) -> Vec<Listed<'_>> {
    registry
        .catalogue()
        .into_iter()
        .map(Listed::plugin)
        .chain(registry.links().into_iter().map(Listed::link))
        .collect()
}

/// One entry of the list: a tick-chain plugin, or a link (kind and role `link`).
pub struct Listed<'a> {
    pub id: &'a str,
    pub kind: &'static str,
    pub role: &'static str,
    pub version: &'a str,
    pub file: &'a Path,
    pub description: &'a str,
    pub api_version: (u32, u32, u32),
    pub params: &'a [ParamDescription],
}

impl<'a> Listed<'a> {
    pub fn plugin(d: &'a PluginDescription) -> Listed<'a> {
        Listed {
            id: &d.id,
            kind: d.kind.as_str(),
            role: d.role.as_str(),
            version: &d.version,
            file: &d.file,
            description: &d.description,
            api_version: d.api_version,
            params: &d.params,
        }
    }

    pub fn link(d: &'a LinkDescription) -> Listed<'a> {
        Listed {
            id: &d.id,
            kind: "link",
            role: "link",
            version: &d.version,
            file: &d.file,
            description: &d.description,
            api_version: d.api_version,
            params: &d.params,
        }
    }
}

/// One catalogue entry as JSON: `id`, `kind`, `role`, `version`, `file`, `description`,
/// `api_version` and `parameters` (name, unit, type, default, minimum, maximum, choices,
/// description).
pub fn to_json(d: &Listed<'_>) -> Value {
    let params: Vec<Value> = d
        .params
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "unit": p.unit,
                "type": p.ty,
                "default": p.default,
                "minimum": p.minimum,
                "maximum": p.maximum,
                "choices": p.choices,
                "description": p.description,
            })
        })
        .collect();
    json!({
        "id": d.id,
        "kind": d.kind,
        "role": d.role,
        "version": d.version,
        "file": d.file.display().to_string(),
        "description": d.description,
        "api_version": api(d.api_version),
        "parameters": params,
    })
}

/// The catalogue for a terminal: one block per plugin, its parameters indented below.
pub fn to_text(catalogue: &[Listed<'_>]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    if catalogue.is_empty() {
        let _ = writeln!(
            s,
            "no plugins found (plugin API {}); add folders with --plugin-path or {}",
            host_api_version(),
            crate::host::PLUGIN_PATH_ENV
        );
        return s;
    }
    for d in catalogue {
        let _ = writeln!(
            s,
            "{}  {}/{}  v{}  (API {})",
            d.id,
            d.kind,
            d.role,
            d.version,
            api(d.api_version)
        );
        let _ = writeln!(s, "    {}", d.description);
        let _ = writeln!(s, "    file: {}", d.file.display());
        for p in d.params {
            let default = p
                .default
                .as_ref()
                .map_or(String::new(), |v| format!(", default {v}"));
            let _ = writeln!(
                s,
                "    - {}: {}{}{}",
                p.name,
                p.expected(),
                default,
                p.description
                    .as_deref()
                    .map_or(String::new(), |t| format!(" — {t}"))
            );
        }
    }
    s
}
