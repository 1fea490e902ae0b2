//! The GNC tick chain: the standard and third-party plugins wired together, with fault
//! containment at every plugin boundary.

pub mod chain;
pub mod fdi;
pub mod slot;

pub use chain::{
    AllocationConfig, Chain, ChainInput, ChainOutput, ChainParts, EffectorSlot, PLANES,
};
pub use fdi::{Diagnosis, FaultReport, Fdi, FdiConfig};
pub use slot::{Slot, SlotState};
