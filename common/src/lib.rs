//! Plain types every layer of Seahelm shares: what the sensors report ([`readings`]), the
//! mission's geodetic frame ([`geodesy`]), the seeded random source ([`rng`]), the events a
//! flight reports ([`events`]), the rules for a link's names ([`link_names`]), the conventions of the file schemas ([`schema`]) and the
//! nearest-name suggestions of every lookup by name ([`suggest`]).
//!
//! This crate holds data and conventions only: no I/O, no plugins, no knowledge of the
//! simulator or of a link. The paper's formulas live in `seahelm-gnc`.

pub mod events;
pub mod geodesy;
pub mod human;
pub mod link_names;
pub mod markup;
pub mod plugin_slot;
pub mod readings;
pub mod rng;
pub mod schema;
pub mod spans;
pub mod suggest;
pub mod utc;
