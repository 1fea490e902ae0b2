//! Campaigns: one mission flown thousands of times across currents, fault times and seeds
//! (docs/CAMPAIGNS.md).
//!
//! - [`spec`]: the campaign file as written, [`campaign`]: read and checked, every error
//!   located (`file:line:column`);
//! - [`variant`]: run i's parameters and flight seed, a pure function of (file, i);
//! - [`patch`]: a variant's values written into the mission and vehicle files at dotted paths;
//! - [`runner`]: the pool of child processes, one per run, and their ends;
//! - [`record`]: each run's record, written atomically, and the folder's `campaign.json`;
//! - [`table`]: `results.csv` and `results.parquet`; [`report`]: `report.html`;
//! - [`compare`]: the paired comparison of a `pair` axis's two entries.
//!
//! What a child does — fly a variant through the code `seahelm run` uses — is the binary's
//! (`seahelm campaign`): a crash or a hang of one run is a result, not the end of the campaign.

pub mod campaign;
pub mod compare;
pub mod patch;
pub mod record;
pub mod report;
pub mod runner;
pub mod spec;
pub mod table;
pub mod variant;

pub use campaign::{Campaign, Documents, Variation};
pub use variant::Variant;

/// The JSON Schema (draft-07) of campaign files (`seahelm schema campaign`).
pub fn schema() -> serde_json::Value {
    use seahelm_common::schema::NoNullDefaults;
    let generator = schemars::generate::SchemaSettings::draft07()
        .with_transform(NoNullDefaults)
        .into_generator();
    generator
        .into_root_schema_for::<spec::CampaignFile>()
        .to_value()
}

#[cfg(test)]
mod tests;
