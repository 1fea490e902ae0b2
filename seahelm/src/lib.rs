//! The `seahelm` command line (`main.rs` parses it; [`cli`] runs each subcommand) and the one
//! composition that `seahelm run` flies: the flight loop on the built-in simulator ([`run`]).
//! This crate is the only owner of process exit codes ([`cli::Status`]).
//!
//! The layers below are re-exported under their own names, so that a test or a tool can reach
//! the whole system through one dependency; docs/ARCHITECTURE.md maps them.

pub mod cli;
pub mod link;
pub mod run;

pub use seahelm_campaign as campaign;
pub use seahelm_chain as chain;
pub use seahelm_common::events;
pub use seahelm_common::utc;
pub use seahelm_conformance as conformance;
pub use seahelm_helm as helm;
pub use seahelm_host as host;
pub use seahelm_input as input;
pub use seahelm_mission as mission;
pub use seahelm_navigation as navigation;
pub use seahelm_report as report;
pub use seahelm_sim as sim;
pub use seahelm_telemetry as telemetry;
pub use seahelm_vehicle as vehicle;
