//! The Seahelm executive: mission model, behaviour-tree helm, navigation, the GNC tick chain,
//! plugin loading, the simulator and telemetry. `main.rs` is the command line only.

pub mod cli;
pub mod conformance;
pub mod events;
pub mod gnc;
pub mod helm;
pub mod mission;
pub mod navigation;
pub mod plugins;
pub mod report;
pub mod run;
pub mod sim;
pub mod telemetry;
pub use seahelm_vehicle as vehicle;
