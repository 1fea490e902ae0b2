//! The Seahelm executive: mission model, behaviour-tree helm, navigation, the GNC tick chain,
//! plugin loading, the simulator and telemetry. `main.rs` is the command line only.

pub mod cli;
pub use seahelm_chain as gnc;
pub use seahelm_common::events;
pub use seahelm_conformance as conformance;
pub use seahelm_helm as helm;
pub use seahelm_host as plugins;
pub use seahelm_mission as mission;
pub use seahelm_navigation as navigation;
pub use seahelm_report as report;
pub mod run;
pub use seahelm_sim as sim;
pub use seahelm_telemetry as telemetry;
pub use seahelm_vehicle as vehicle;
