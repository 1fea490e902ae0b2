//! GNC math shared by the standard plugins and the simulator.
pub mod effector;
