//! Control nodes: they tick their children and combine their statuses.

pub mod fallback;
pub mod memory_sequence;
pub mod parallel;
pub mod reactive_fallback;
pub mod reactive_sequence;
pub mod sequence;
