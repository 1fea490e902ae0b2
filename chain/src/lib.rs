//! The GNC tick chain of the paper's Fig. 3 — avoidance → guidance → regulators → allocation →
//! effectors — built from a vehicle file and a mission plan ([`build`]), with fault containment
//! at every plugin boundary ([`slot`]) and the actuator fault detection ([`fdi`]).
//!
//! A tick takes the navigation state, the helm's goal and constraints and the actuators'
//! availability, and returns the actuator commands. It is deterministic and allocation-free:
//! time is an argument, and events leave through a log reserved at start-up.

pub mod build;
pub mod chain;
pub mod fdi;
pub mod slot;

pub use build::{BuildError, ScheduledFault};
pub use chain::{
    AllocationConfig, Chain, ChainInput, ChainOutput, ChainParts, EffectorSlot, PLANES,
};
pub use fdi::{Diagnosis, FaultReport, Fdi, FdiConfig};
pub use slot::{Slot, SlotState};
