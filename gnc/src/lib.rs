//! GNC math shared by the standard plugins and the simulator: pure functions and small state
//! machines on fixed-size nalgebra types, no heap on the tick path. One file per idea; each
//! doc comment states frame, units, sign convention and the paper's equation number
//! (Fenucci et al. 2024).
//!
//! Frames: {n} local North-East-Down; {b} body, SNAME (x forward, y starboard, z down).
pub mod altitude;
pub mod angle;
pub mod attitude;
pub mod dof;
pub mod effector;
pub mod los;
pub mod pid;
pub mod pinv;
pub mod tcm;
pub mod track;
pub mod zones;

pub use nalgebra;
pub use seahelm_plugin_api::MAX_EFFECTORS;
