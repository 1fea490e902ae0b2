//! Every plugin id from every file on the search path, and construction by id.
//!
//! Loading is all-or-nothing and happens at start-up: any problem is a
//! [`PluginLoadError`] naming the file, never a half-filled registry.
//!
//! A file of the install's own folders (the standard catalogue) is loaded into this
//! process. A third-party file (an explicit folder or file) is verified and kept as its
//! sealed copy; its catalogue is read in a sandboxed child ([`isolate::catalogue`]), so that
//! none of its code runs in the executive unless a slot asks for one of its plugins
//! in-process. Then, and only then, the sealed copy is loaded here. A plugin host process
//! maps the same sealed copy, inherited, whichever kind of file it serves. Construction validates
//! parameters against the plugin's own schema first, then lets the plugin validate them, and
//! returns an instance wrapped for fault containment on the tick path ([`super::fault`]).

use super::error::PluginLoadError;
use super::fault::*;
use super::host::host_services;
use super::library::{self, Code, Isolation, Layout, LoadedModule, PanicStrategy, Verified};
use super::params::{ParamDescription, ParamValidator};
use super::search::{Candidate, SearchPath};
use super::trust;
use crate::isolate;
use abi_stable::sabi_trait::TD_Opaque;
use seahelm_common::suggest;
use seahelm_plugin_api::traits::{
    AllocatorFfi_TO, AvoidanceFfi_TO, EffectorFfi_TO, GuidanceFfi_TO, RegulatorFfi_TO,
};
use seahelm_plugin_api::{
    ErrorKind, HostServices, LinkBox, LinkSetup, PluginError, PluginKind, PluginRole,
};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// One plugin, as it describes itself, plus where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct PluginDescription {
    pub id: String,
    pub kind: PluginKind,
    pub role: PluginRole,
    /// The plugin's own version.
    pub version: String,
    pub description: String,
    /// The `.so` file that exports it.
    pub file: PathBuf,
    /// The plugin API version that file was built against.
    pub api_version: (u32, u32, u32),
    /// Parameters, from its JSON Schema.
    pub params: Vec<ParamDescription>,
    /// The JSON Schema (draft-07) of its parameter object.
    pub schema: Value,
}

/// One link plugin (the sixth kind, API 1.2), as it describes itself, plus where it came
/// from.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkDescription {
    pub id: String,
    /// The plugin's own version.
    pub version: String,
    pub description: String,
    /// The `.so` file that exports it.
    pub file: PathBuf,
    /// The plugin API version that file was built against.
    pub api_version: (u32, u32, u32),
    /// Parameters, from its JSON Schema.
    pub params: Vec<ParamDescription>,
    /// The JSON Schema (draft-07) of its parameter object.
    pub schema: Value,
}

#[derive(Debug)]
struct LinkEntry {
    source: Source,
    /// Part of the standard catalogue (see [`Entry::standard`]).
    standard: bool,
    description: LinkDescription,
    validator: ParamValidator,
}

/// One plugin's or link's self-description, as a file's catalogue gives it.
struct Described<'a> {
    id: &'a str,
    version: &'a str,
    description: &'a str,
    params_schema: &'a str,
}

/// Where an entry comes from: its file, the API version the file was built against, where
/// its code is, and whether it is of the standard catalogue.
#[derive(Clone, Copy)]
struct Origin<'a> {
    path: &'a Path,
    api_version: (u32, u32, u32),
    source: Source,
    standard: bool,
}

/// Where an entry's code is.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// Loaded into this process: index in `modules`.
    Loaded(usize),
    /// A third-party file kept sealed: index in `sealed`.
    Sealed(usize),
}

/// A third-party file whose catalogue was read in a sandboxed child: its verified bytes,
/// and the module once a slot runs one of its plugins in this process.
#[derive(Debug)]
struct SealedFile {
    verified: Verified,
    panic: PanicStrategy,
    loaded: OnceLock<LoadedModule>,
}

#[derive(Debug)]
struct Entry {
    source: Source,
    /// Found in one of the install's own folders (the executable's folder or
    /// `../lib/seahelm/plugins`): part of the standard catalogue, in-process by default.
    standard: bool,
    description: PluginDescription,
    validator: ParamValidator,
}

/// The loaded plugin files and the plugins they export, by id.
#[derive(Debug)]
pub struct Registry {
    modules: Vec<LoadedModule>,
    sealed: Vec<SealedFile>,
    entries: BTreeMap<String, Entry>,
    links: BTreeMap<String, LinkEntry>,
    host: HostServices,
    /// Where every plugin runs unless its slot says otherwise, overriding the catalogue's
    /// rule ([`Registry::place_every_plugin`]).
    placement: Option<Isolation>,
    /// Why each file of a default folder that could not be loaded was skipped.
    skipped: Vec<String>,
}

/// What the loader is told before it opens any file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// SHA-256 pins by plugin id (the vehicle file's `plugin_pins`). Pinned files are found
    /// by hash and loaded first; a pin that no file matches is refused before any file
    /// whose hash matches no pin is loaded.
    pub pins: BTreeMap<String, String>,
}

impl LoadOptions {
    /// Loading with these pins.
    pub fn pinned(pins: &BTreeMap<String, String>) -> LoadOptions {
        LoadOptions { pins: pins.clone() }
    }
}

/// `e` for candidate `c`: a foreign file in a default folder is skipped (debug log, and
/// noted in `skipped` for the error that names an id nobody exports), any other problem is
/// returned.
fn skip_or_fail(
    skipped: &mut Vec<String>,
    c: &Candidate,
    e: PluginLoadError,
) -> Result<(), PluginLoadError> {
    match e {
        PluginLoadError::NotAPlugin { .. } | PluginLoadError::Unloadable { .. }
            if !c.origin.is_explicit() =>
        {
            tracing::debug!(file = %c.path.display(), origin = c.origin.as_str(), "skipped: {e}");
            skipped.push(e.to_string());
            Ok(())
        }
        other => Err(other),
    }
}

impl Default for Registry {
    fn default() -> Registry {
        Registry::empty()
    }
}

impl Registry {
    /// A registry with no plugins.
    pub fn empty() -> Registry {
        Registry {
            modules: Vec::new(),
            sealed: Vec::new(),
            entries: BTreeMap::new(),
            links: BTreeMap::new(),
            host: host_services(),
            placement: None,
            skipped: Vec::new(),
        }
    }

    /// Loads every plugin file on `search`, without pins ([`Registry::load_with`]).
    pub fn load(search: &SearchPath) -> Result<Registry, PluginLoadError> {
        Registry::load_with(search, &LoadOptions::default())
    }

    /// Loads every plugin file on `search`. In an explicit folder (`--plugin-path`,
    /// `SEAHELM_PLUGIN_PATH`) every `.so` must be a Seahelm plugin; in a default folder a
    /// foreign library is skipped with a debug log line. Every other problem is an error.
    /// A default folder's file is loaded into this process; an explicit folder's file is
    /// kept sealed and described by a sandboxed child (see the module documentation).
    ///
    /// Every file is verified ([`library::verify`]) before any is loaded. With pins, the
    /// files whose SHA-256 matches a pin are loaded first; each pinned id must then be
    /// exported by a file with its pin, or the load stops before any other file runs
    /// ([`PluginLoadError::PinMismatch`] naming the file that mentions the id, else
    /// [`PluginLoadError::PinNotFound`]).
    pub fn load_with(search: &SearchPath, opts: &LoadOptions) -> Result<Registry, PluginLoadError> {
        let mut pins: BTreeMap<&str, String> = BTreeMap::new();
        for (id, pin) in &opts.pins {
            pins.insert(id, trust::parse_pin(id, pin)?);
        }
        let ids: Vec<&str> = pins.keys().copied().collect();
        let mut verified: Vec<(Candidate, Verified)> = Vec::new();
        let mut reg = Registry::empty();
        for c in search.candidates()? {
            match library::verify_mentioning(&c.path, &ids) {
                Ok(v) => verified.push((c, v)),
                Err(e) => skip_or_fail(&mut reg.skipped, &c, e)?,
            }
        }
        let hashes: BTreeSet<&str> = pins.values().map(String::as_str).collect();
        let (first, rest): (Vec<_>, Vec<_>) = verified
            .into_iter()
            .partition(|(_, v)| hashes.contains(v.sha256()));
        let mut program = None;
        for (c, v) in first {
            reg.add_candidate(&c, v, &mut program)?;
        }
        for (id, pin) in &pins {
            match reg.entries.get(*id) {
                Some(e) => {
                    let code = reg.code(e);
                    trust::check_pin(id, code.file, code.sha256, pin)?;
                }
                None => {
                    return Err(
                        match rest
                            .iter()
                            .find(|(_, v)| v.mentioned().iter().any(|m| m == id))
                        {
                            Some((_, v)) => PluginLoadError::PinMismatch {
                                id: id.to_string(),
                                file: v.path().to_path_buf(),
                                expected: pin.clone(),
                                actual: v.sha256().to_string(),
                            },
                            None => PluginLoadError::PinNotFound {
                                id: id.to_string(),
                                expected: pin.clone(),
                            },
                        },
                    )
                }
            }
        }
        for (c, v) in rest {
            reg.add_candidate(&c, v, &mut program)?;
        }
        Ok(reg)
    }

    /// Registers the plugins of a third-party file as the sandboxed child described them,
    /// keeping the verified copy sealed.
    fn add_sealed(
        &mut self,
        v: Verified,
        d: &isolate::catalogue::Described,
    ) -> Result<(), PluginLoadError> {
        let path = v.path().to_path_buf();
        let path = path.as_path();
        let origin = Origin {
            path,
            api_version: d.api_version,
            source: Source::Sealed(self.sealed.len()),
            standard: false,
        };
        let mut plugins = Vec::with_capacity(d.plugins.len());
        for p in &d.plugins {
            let role =
                PluginRole::from_name(&p.role).ok_or_else(|| PluginLoadError::BadCatalogue {
                    file: path.to_path_buf(),
                    reason: format!("`{}`: unknown role `{}`", p.id, p.role),
                })?;
            let described = Described {
                id: &p.id,
                version: &p.version,
                description: &p.description,
                params_schema: &p.params_schema,
            };
            plugins.push((described, role));
        }
        let links = d.links.iter().map(|l| Described {
            id: &l.id,
            version: &l.version,
            description: &l.description,
            params_schema: &l.params_schema,
        });
        let (fresh, fresh_links) = self.file_entries(origin, plugins, links)?;
        tracing::debug!(
            file = %path.display(),
            api = ?d.api_version,
            sha256 = v.sha256(),
            build = d.build_info.as_deref().unwrap_or("(API 1.0: no build info)"),
            plugins = fresh.len(),
            "described plugin file (kept sealed until a slot runs it in-process)"
        );
        self.sealed.push(SealedFile {
            verified: v,
            panic: PanicStrategy::of_build_info(d.build_info.as_deref()),
            loaded: OnceLock::new(),
        });
        self.register(fresh, fresh_links);
        Ok(())
    }

    /// Adds a verified file: loaded here if it is in a default folder (the standard
    /// catalogue, in-process by default), else kept sealed and described by a sandboxed
    /// child started from `program` (found on first use): a third-party file, isolated by
    /// default.
    fn add_candidate(
        &mut self,
        c: &Candidate,
        v: Verified,
        program: &mut Option<PathBuf>,
    ) -> Result<(), PluginLoadError> {
        if !c.origin.is_explicit() {
            // Loaded as for a host process: a `panic = "abort"` build is refused where a
            // slot would run it in-process, not here.
            return match LoadedModule::load_verified(v, Layout::ByVersion, Isolation::Process) {
                Ok(module) => self.add_module(module, true),
                Err(e) => skip_or_fail(&mut self.skipped, c, e),
            };
        }
        if program.is_none() {
            *program =
                Some(
                    isolate::host_program().map_err(|reason| PluginLoadError::BadCatalogue {
                        file: v.path().to_path_buf(),
                        reason,
                    })?,
                );
        }
        let exe = program.as_deref().expect("set just above");
        let described = isolate::catalogue::describe(exe, &v).map_err(|message| {
            PluginLoadError::Described {
                file: v.path().to_path_buf(),
                message,
            }
        })?;
        self.add_sealed(v, &described)
    }

    /// Verifies and loads one plugin file (in-process) and registers its plugins, as
    /// third-party plugins: isolated by default.
    pub fn add_file(&mut self, path: &Path) -> Result<(), PluginLoadError> {
        self.add_module(LoadedModule::load(path)?, false)
    }

    fn add_module(&mut self, module: LoadedModule, standard: bool) -> Result<(), PluginLoadError> {
        let path = module.path().to_path_buf();
        let path = path.as_path();
        let infos = module
            .catalogue()
            .map_err(|e| PluginLoadError::BadCatalogue {
                file: path.to_path_buf(),
                reason: format!("its catalogue call failed: {e}"),
            })?;
        let origin = Origin {
            path,
            api_version: module.api_version(),
            source: Source::Loaded(self.modules.len()),
            standard,
        };
        let links = module.links().map_err(|e| PluginLoadError::BadCatalogue {
            file: path.to_path_buf(),
            reason: format!("its link catalogue call failed: {e}"),
        })?;
        let plugins = infos.iter().map(|info| {
            let described = Described {
                id: info.id.as_str(),
                version: info.version.as_str(),
                description: info.description.as_str(),
                params_schema: info.params_schema.as_str(),
            };
            (described, info.role)
        });
        let links = links.iter().map(|info| Described {
            id: info.id.as_str(),
            version: info.version.as_str(),
            description: info.description.as_str(),
            params_schema: info.params_schema.as_str(),
        });
        let (fresh, fresh_links) = self.file_entries(origin, plugins, links)?;
        tracing::debug!(
            file = %path.display(),
            api = ?module.api_version(),
            sha256 = module.sha256(),
            build = module.build_info().as_deref().unwrap_or("(API 1.0: no build info)"),
            plugins = fresh.len(),
            "loaded plugin file"
        );
        self.modules.push(module);
        self.register(fresh, fresh_links);
        Ok(())
    }

    /// The entries of one file's plugins and then its links, each checked
    /// ([`Registry::entry_for`], [`Registry::link_entry_for`]) and none registered yet: a
    /// file is registered whole ([`Registry::register`]) or not at all.
    fn file_entries<'d>(
        &self,
        origin: Origin<'_>,
        plugins: impl IntoIterator<Item = (Described<'d>, PluginRole)>,
        links: impl IntoIterator<Item = Described<'d>>,
    ) -> Result<(Vec<Entry>, Vec<LinkEntry>), PluginLoadError> {
        let mut fresh: Vec<Entry> = Vec::new();
        for (d, role) in plugins {
            let entry = self.entry_for(origin, d, role, &fresh)?;
            fresh.push(entry);
        }
        let mut fresh_links: Vec<LinkEntry> = Vec::new();
        for d in links {
            let link = self.link_entry_for(origin, d, &fresh, &fresh_links)?;
            fresh_links.push(link);
        }
        Ok((fresh, fresh_links))
    }

    /// Registers a file's checked entries and links.
    fn register(&mut self, entries: Vec<Entry>, links: Vec<LinkEntry>) {
        for e in entries {
            self.entries.insert(e.description.id.clone(), e);
        }
        for l in links {
            self.links.insert(l.description.id.clone(), l);
        }
    }

    /// The entry of one link of the file at `path`: the checks of
    /// [`Registry::entry_for`], the id unique across plugins and links alike.
    fn link_entry_for(
        &self,
        origin: Origin<'_>,
        d: Described<'_>,
        fresh: &[Entry],
        fresh_links: &[LinkEntry],
    ) -> Result<LinkEntry, PluginLoadError> {
        let Origin {
            path,
            api_version,
            source,
            standard,
        } = origin;
        let (id, schema, validator) =
            self.checked_description(path, d.id, d.params_schema, fresh)?;
        if let Some(first) = fresh_links.iter().find(|l| l.description.id == id) {
            return Err(PluginLoadError::DuplicateId {
                id,
                first: first.description.file.clone(),
                second: path.to_path_buf(),
            });
        }
        Ok(LinkEntry {
            source,
            standard,
            description: LinkDescription {
                id,
                version: d.version.to_string(),
                description: d.description.to_string(),
                file: path.to_path_buf(),
                api_version,
                params: validator.params().to_vec(),
                schema,
            },
            validator,
        })
    }

    /// A plugin's id and parameter schema checked: the id not empty and not registered yet
    /// (nor among `fresh`, the file's entries so far), the schema a valid JSON Schema.
    fn checked_description(
        &self,
        path: &Path,
        id: &str,
        params_schema: &str,
        fresh: &[Entry],
    ) -> Result<(String, Value, ParamValidator), PluginLoadError> {
        let bad = |reason: String| PluginLoadError::BadCatalogue {
            file: path.to_path_buf(),
            reason,
        };
        if id.is_empty() {
            return Err(bad("a plugin has an empty id".to_string()));
        }
        let schema: Value = serde_json::from_str(params_schema)
            .map_err(|e| bad(format!("`{id}`: parameter schema is not JSON: {e}")))?;
        let validator = ParamValidator::new(&schema)
            .map_err(|e| bad(format!("`{id}`: parameter schema is invalid: {e}")))?;
        if let Some(first) = self
            .entries
            .get(id)
            .map(|e| e.description.file.clone())
            .or_else(|| self.links.get(id).map(|l| l.description.file.clone()))
            .or_else(|| {
                fresh
                    .iter()
                    .find(|e| e.description.id == id)
                    .map(|e| e.description.file.clone())
            })
        {
            return Err(PluginLoadError::DuplicateId {
                id: id.to_string(),
                first,
                second: path.to_path_buf(),
            });
        }
        Ok((id.to_string(), schema, validator))
    }

    /// The entry of one plugin of the file at `path`, refusing an empty id, a parameter
    /// schema that is not a valid JSON Schema, and an id already registered (or among
    /// `fresh`, the file's entries so far).
    fn entry_for(
        &self,
        origin: Origin<'_>,
        d: Described<'_>,
        role: PluginRole,
        fresh: &[Entry],
    ) -> Result<Entry, PluginLoadError> {
        let Origin {
            path,
            api_version,
            source,
            standard,
        } = origin;
        let (id, schema, validator) =
            self.checked_description(path, d.id, d.params_schema, fresh)?;
        Ok(Entry {
            source,
            standard,
            description: PluginDescription {
                id,
                kind: role.kind(),
                role,
                version: d.version.to_string(),
                description: d.description.to_string(),
                file: path.to_path_buf(),
                api_version,
                params: validator.params().to_vec(),
                schema,
            },
            validator,
        })
    }

    /// Every plugin, sorted by kind then id.
    pub fn catalogue(&self) -> Vec<&PluginDescription> {
        let mut all: Vec<&PluginDescription> =
            self.entries.values().map(|e| &e.description).collect();
        all.sort_by(|a, b| (a.kind as u8, &a.id).cmp(&(b.kind as u8, &b.id)));
        all
    }

    /// One plugin's description.
    pub fn get(&self, id: &str) -> Option<&PluginDescription> {
        self.entries.get(id).map(|e| &e.description)
    }

    /// Where plugin `id` runs unless its slot says otherwise: in-process for the standard
    /// catalogue (files in the install's own folders), in a host process for every other
    /// file. An unknown id is reported by the constructor, so it gets `Process` here.
    pub fn default_placement(&self, id: &str) -> Isolation {
        if let Some(p) = self.placement {
            return p;
        }
        match self.entries.get(id) {
            Some(e) if e.standard => Isolation::InProcess,
            _ => Isolation::Process,
        }
    }

    /// Makes `placement` the default of every plugin, the standard catalogue's included (a
    /// slot's own `isolation` still wins): to fly or measure a vehicle with every plugin
    /// isolated, or every one in-process.
    pub fn place_every_plugin(&mut self, placement: Isolation) {
        self.placement = Some(placement);
    }

    /// The files loaded into this process, in load order: the standard catalogue's, and
    /// each third-party file a slot has run in-process.
    pub fn modules(&self) -> Vec<&LoadedModule> {
        self.modules
            .iter()
            .chain(self.sealed.iter().filter_map(|f| f.loaded.get()))
            .collect()
    }

    /// Whether the file that exports `id` is loaded into this process (a third-party file
    /// is not, until a slot runs one of its plugins in-process).
    pub fn is_loaded(&self, id: &str) -> bool {
        self.entries.get(id).is_some_and(|e| match e.source {
            Source::Loaded(_) => true,
            Source::Sealed(i) => self.sealed[i].loaded.get().is_some(),
        })
    }

    /// The verified bytes of the file that exports `id`, as a plugin host maps them.
    pub fn code_of(&self, id: &str) -> Result<Code<'_>, PluginLoadError> {
        Ok(self.code(self.entry(id, None)?))
    }

    /// The panic strategy the file that exports `id` records in its build information.
    pub fn panic_strategy(&self, id: &str) -> Result<PanicStrategy, PluginLoadError> {
        Ok(match self.entry(id, None)?.source {
            Source::Loaded(i) => self.modules[i].panic_strategy(),
            Source::Sealed(i) => self.sealed[i].panic,
        })
    }

    fn code(&self, entry: &Entry) -> Code<'_> {
        match entry.source {
            Source::Loaded(i) => self.modules[i].code(),
            Source::Sealed(i) => self.sealed[i].verified.code(),
        }
    }

    /// Checks that the file exporting `id` had SHA-256 `expected_hex` (as a vehicle file
    /// pins it). The hash is of the very bytes that were loaded, computed before they were.
    /// [`Registry::load_with`] checks pins before loading; this is the check for a registry
    /// loaded without them.
    pub fn verify_pin(&self, id: &str, expected_hex: &str) -> Result<(), PluginLoadError> {
        let code = self.code(self.entry(id, None)?);
        trust::check_pin(id, code.file, code.sha256, expected_hex)
    }

    /// Validates `params` for plugin `id` against its schema; the error names the
    /// parameter, its unit and its range.
    pub fn validate_params(&self, id: &str, params: &Value) -> Result<(), PluginLoadError> {
        let entry = self.entry(id, None)?;
        entry
            .validator
            .check(params)
            .map_err(|r| PluginLoadError::InvalidParameter {
                id: id.to_string(),
                file: entry.description.file.clone(),
                message: r.message,
                parameter: r.parameter,
            })
    }

    /// The module of `entry` in this process, loading a sealed third-party file now (its
    /// first code to run here). A `panic = "abort"` build is refused: a panic would end the
    /// executive.
    fn in_process(&self, entry: &Entry) -> Result<&LoadedModule, PluginLoadError> {
        self.in_process_source(entry.source)
    }

    fn in_process_source(&self, source: Source) -> Result<&LoadedModule, PluginLoadError> {
        let module = match source {
            Source::Loaded(i) => &self.modules[i],
            Source::Sealed(i) => {
                let f = &self.sealed[i];
                match f.loaded.get() {
                    Some(m) => m,
                    None => {
                        let m = LoadedModule::load_verified(
                            f.verified.try_clone()?,
                            Layout::ByVersion,
                            Isolation::InProcess,
                        )?;
                        tracing::debug!(file = %m.path().display(), "loaded a third-party plugin file in-process");
                        f.loaded.get_or_init(|| m)
                    }
                }
            }
        };
        if module.panic_strategy() == PanicStrategy::Abort {
            return Err(PluginLoadError::PanicAbort {
                file: module.path().to_path_buf(),
                build: module.build_info().unwrap_or_default(),
            });
        }
        Ok(module)
    }

    fn entry(&self, id: &str, kind: Option<PluginKind>) -> Result<&Entry, PluginLoadError> {
        let Some(entry) = self.entries.get(id) else {
            let same_kind: Vec<&str> = self
                .entries
                .values()
                .filter(|e| kind.is_none_or(|k| e.description.kind == k))
                .map(|e| e.description.id.as_str())
                .collect();
            let pool: Vec<&str> = if same_kind.is_empty() {
                self.entries.keys().map(String::as_str).collect()
            } else {
                same_kind
            };
            return Err(PluginLoadError::UnknownId {
                id: id.to_string(),
                kind,
                nearest: suggest::nearest(id, pool, 3),
                skipped: self.skipped.clone(),
            });
        };
        if let Some(asked) = kind {
            if entry.description.kind != asked {
                return Err(PluginLoadError::WrongKind {
                    id: id.to_string(),
                    file: entry.description.file.clone(),
                    actual: entry.description.kind,
                    asked,
                });
            }
        }
        Ok(entry)
    }

    /// Looks `id` up as a plugin of `kind`, validates `params` and calls `make` with the
    /// entry, the parameters as JSON text and the host services; a plugin's refusal is told
    /// as an invalid parameter or a construction error.
    fn construct<B>(
        &self,
        id: &str,
        kind: PluginKind,
        params: &Value,
        make: impl FnOnce(&Entry, &str, HostServices) -> Result<Result<B, PluginError>, PluginLoadError>,
    ) -> Result<B, PluginLoadError> {
        let entry = self.entry(id, Some(kind))?;
        self.validate_params(id, params)?;
        let text = if params.is_null() {
            "{}".to_string()
        } else {
            params.to_string()
        };
        let file = entry.description.file.clone();
        make(entry, &text, self.host)?.map_err(|error| refusal(id, &file, error))
    }

    /// Every link plugin, sorted by id.
    pub fn links(&self) -> Vec<&LinkDescription> {
        self.links.values().map(|l| &l.description).collect()
    }

    /// One link plugin's description.
    pub fn link(&self, id: &str) -> Option<&LinkDescription> {
        self.links.get(id).map(|l| &l.description)
    }

    fn link_entry(&self, id: &str) -> Result<&LinkEntry, PluginLoadError> {
        self.links
            .get(id)
            .ok_or_else(|| PluginLoadError::UnknownLink {
                id: id.to_string(),
                nearest: suggest::nearest(id, self.links.keys().map(String::as_str), 3),
                skipped: self.skipped.clone(),
            })
    }

    /// Validates `params` for link `id` against its schema; the error names the parameter.
    pub fn validate_link_params(&self, id: &str, params: &Value) -> Result<(), PluginLoadError> {
        let entry = self.link_entry(id)?;
        entry
            .validator
            .check(params)
            .map_err(|r| PluginLoadError::InvalidParameter {
                id: id.to_string(),
                file: entry.description.file.clone(),
                message: r.message,
                parameter: r.parameter,
            })
    }

    /// Whether link `id` may run in this process as the vehicle file places it: a standard
    /// link always; a third-party one only where `isolation` is `in_process`, the operator's
    /// explicit consent (a link owns the vehicle's I/O, so it runs nowhere else).
    pub fn check_link_placement(
        &self,
        id: &str,
        isolation: Option<Isolation>,
    ) -> Result<(), PluginLoadError> {
        let entry = self.link_entry(id)?;
        if entry.standard || isolation == Some(Isolation::InProcess) {
            Ok(())
        } else {
            Err(PluginLoadError::LinkNotInProcess {
                id: id.to_string(),
                file: entry.description.file.clone(),
            })
        }
    }

    /// Opens link `id` with `params` (a JSON object; `null` for defaults) and `setup`, in this
    /// process: the checks of [`Registry::check_link_placement`] and of the link's schema
    /// first, then the link's own `open`, which reaches the vehicle.
    pub fn new_link(
        &self,
        id: &str,
        params: &Value,
        setup: &LinkSetup,
        isolation: Option<Isolation>,
    ) -> Result<LinkBox, PluginLoadError> {
        self.check_link_placement(id, isolation)?;
        self.validate_link_params(id, params)?;
        let entry = self.link_entry(id)?;
        let text = if params.is_null() {
            "{}".to_string()
        } else {
            params.to_string()
        };
        let module = self.in_process_source(entry.source)?;
        module
            .new_link(id, &text, setup, self.host)
            .map_err(|error| refusal(id, &entry.description.file, error))
    }

    /// Constructs guidance mode `id` with `params` (a JSON object; `null` for defaults).
    pub fn new_guidance(
        &self,
        id: &str,
        params: &Value,
    ) -> Result<CheckedGuidance, PluginLoadError> {
        self.construct(id, PluginKind::Guidance, params, |e, p, h| {
            Ok(self.in_process(e)?.new_guidance(id, p, h))
        })
        .map(|b| CheckedGuidance::new(id, b))
    }

    /// Constructs regulator `id`.
    pub fn new_regulator(
        &self,
        id: &str,
        params: &Value,
    ) -> Result<CheckedRegulator, PluginLoadError> {
        self.construct(id, PluginKind::Regulator, params, |e, p, h| {
            Ok(self.in_process(e)?.new_regulator(id, p, h))
        })
        .map(|b| CheckedRegulator::new(id, b))
    }

    /// Constructs avoidance strategy `id`.
    pub fn new_avoidance(
        &self,
        id: &str,
        params: &Value,
    ) -> Result<CheckedAvoidance, PluginLoadError> {
        self.construct(id, PluginKind::Avoidance, params, |e, p, h| {
            Ok(self.in_process(e)?.new_avoidance(id, p, h))
        })
        .map(|b| CheckedAvoidance::new(id, b))
    }

    /// Constructs allocation algorithm `id`.
    pub fn new_allocator(
        &self,
        id: &str,
        params: &Value,
    ) -> Result<CheckedAllocator, PluginLoadError> {
        self.construct(id, PluginKind::Allocation, params, |e, p, h| {
            Ok(self.in_process(e)?.new_allocator(id, p, h))
        })
        .map(|b| CheckedAllocator::new(id, b))
    }

    /// Constructs effector model `id`.
    pub fn new_effector(
        &self,
        id: &str,
        params: &Value,
    ) -> Result<CheckedEffector, PluginLoadError> {
        self.construct(id, PluginKind::Effector, params, |e, p, h| {
            Ok(self.in_process(e)?.new_effector(id, p, h))
        })
        .map(|b| CheckedEffector::new(id, b))
    }
}

/// A plugin's refusal at construction, told as an invalid parameter or a construction error.
fn refusal(id: &str, file: &Path, error: PluginError) -> PluginLoadError {
    if error.kind == ErrorKind::InvalidParameter {
        // The export layer prefixes "<id>: "; the variant names the id already.
        let m = error.message.as_str();
        let message = m
            .strip_prefix(id)
            .and_then(|r| r.strip_prefix(": "))
            .unwrap_or(m)
            .to_string();
        PluginLoadError::InvalidParameter {
            id: id.to_string(),
            file: file.to_path_buf(),
            message,
            parameter: None,
        }
    } else {
        PluginLoadError::Construction {
            id: id.to_string(),
            file: file.to_path_buf(),
            error,
        }
    }
}

macro_rules! placed {
    ($(#[$doc:meta])* $name:ident, $kind:expr, $checked:ident, $to:ident, $inproc:ident) => {
        impl Registry {
            $(#[$doc])*
            pub fn $name(
                &self,
                id: &str,
                params: &Value,
                placement: Isolation,
            ) -> Result<$checked, PluginLoadError> {
                match placement {
                    Isolation::InProcess => self.$inproc(id, params),
                    Isolation::Process => self
                        .construct(id, $kind, params, |e, text, _| {
                            Ok(spawn_host(self.code(e), $kind, id, text))
                        })
                        .map(|host| {
                            let status = host.status();
                            $checked::isolated(id, $to::from_value(host, TD_Opaque), status)
                        }),
                }
            }
        }
    };
}

/// Starts the host process of one isolated plugin instance.
fn spawn_host(
    code: Code<'_>,
    kind: PluginKind,
    id: &str,
    params: &str,
) -> Result<isolate::Isolated, PluginError> {
    let program = isolate::host_program().map_err(|m| PluginError::new(ErrorKind::Internal, m))?;
    isolate::proxy::spawn(&isolate::proxy::Spawn {
        program: &program,
        code,
        kind,
        id,
        params,
        deadline: isolate::call_deadline(isolate::CALL_TIME_BUDGET),
        layers: isolate::sandbox::Layers::All,
    })
}

placed!(
    /// Constructs guidance mode `id` where `placement` says.
    new_guidance_placed, PluginKind::Guidance, CheckedGuidance, GuidanceFfi_TO, new_guidance
);
placed!(
    /// Constructs regulator `id` where `placement` says.
    new_regulator_placed, PluginKind::Regulator, CheckedRegulator, RegulatorFfi_TO, new_regulator
);
placed!(
    /// Constructs avoidance strategy `id` where `placement` says.
    new_avoidance_placed, PluginKind::Avoidance, CheckedAvoidance, AvoidanceFfi_TO, new_avoidance
);
placed!(
    /// Constructs allocation algorithm `id` where `placement` says.
    new_allocator_placed, PluginKind::Allocation, CheckedAllocator, AllocatorFfi_TO, new_allocator
);
placed!(
    /// Constructs effector model `id` where `placement` says.
    new_effector_placed, PluginKind::Effector, CheckedEffector, EffectorFfi_TO, new_effector
);
