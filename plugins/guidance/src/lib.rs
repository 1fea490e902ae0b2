//! Standard guidance plugins.
