//! Decorators: one child, whose status they transform.

pub mod force_failure;
pub mod force_success;
pub mod invert;
pub mod repeat;
pub mod retry;
pub mod timeout;
