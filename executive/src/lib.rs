//! The Seahelm executive: mission model, behaviour-tree helm, navigation, the GNC tick chain,
//! plugin loading, the simulator and telemetry. `main.rs` is the command line only.

pub mod cli;
pub mod conformance;
pub use seahelm_common::events;
pub mod gnc;
pub use seahelm_helm as helm;
pub use seahelm_mission as mission;
pub use seahelm_navigation as navigation;
pub use seahelm_host as plugins;
pub mod report;
pub mod run;
pub mod sim;
pub mod telemetry;
pub use seahelm_vehicle as vehicle;

/// The navigation flown against the simulator (the navigation crate never imports it).
#[cfg(test)]
mod navigation_tests;
