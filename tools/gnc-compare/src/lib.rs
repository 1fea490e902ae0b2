//! `gnc-compare`: regenerates the comparison tables of docs/GNC.md — the paper's default
//! plugins against the ones beyond it, on the same scenarios.
//!
//! The rows are data (docs/gnc-compare.yaml, [`config`]): scenarios (a mission file, an
//! optional vehicle file, optional mission patches) and variants (patches on the vehicle
//! and mission files, [`patch`], the campaigns' own patches). Each scenario × variant is flown in-process through the
//! real `.so` plugins ([`fly`]) and summarised by the figures of
//! `seahelm::run::metrics::comparison`; the allocation-under-saturation trial ([`saturation`])
//! is the one the WLS plugin's reference test checks. [`doc`] splices the tables between
//! markers in docs/GNC.md.

pub mod config;
pub mod doc;
pub mod fly;
pub mod saturation;

pub use seahelm::campaign::patch;

use config::Loaded;

/// Checks, without flying, that the generated sections of `doc_text` list exactly the rows
/// the configuration asks for, in order: scenario × variant in the flight table, geometry ×
/// solver in the allocation table.
pub fn drift(cfg: &Loaded, doc_text: &str) -> Result<(), String> {
    let want: Vec<(String, String)> = cfg
        .rows()
        .iter()
        .map(|(s, v)| (s.name.clone(), v.name.clone()))
        .collect();
    let have = doc::first_table_keys(doc::section(doc_text, doc::FLIGHTS)?);
    if have != want {
        return Err(format!(
            "the flight table lists {have:?} but the configuration asks for {want:?}"
        ));
    }
    let want: Vec<(String, String)> = match &cfg.config.allocation_saturation {
        Some(s) => s
            .solvers
            .iter()
            .flat_map(|v| s.geometries.iter().map(|g| (g.clone(), v.plugin.clone())))
            .collect(),
        None => Vec::new(),
    };
    let have = doc::first_table_keys(doc::section(doc_text, doc::ALLOCATION)?);
    if have != want {
        return Err(format!(
            "the allocation table lists {have:?} but the configuration asks for {want:?}"
        ));
    }
    Ok(())
}
