//! Standard avoidance plugins.
