//! Standard allocation plugins.
