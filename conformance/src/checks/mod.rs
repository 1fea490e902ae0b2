//! The checks that run in the conformance child: [`common`] for every kind, one file per
//! kind for the kind's own contract.

pub mod allocation;
pub mod avoidance;
pub mod common;
pub mod effector;
pub mod guidance;
pub mod regulator;
