//! The Seahelm executive: mission model, behaviour-tree helm, navigation, the GNC tick chain,
//! plugin loading, the simulator and telemetry. `main.rs` is the command line only.

pub mod cli;
pub mod navigation;
pub mod sim;
pub mod vehicle;
