//! Standard control plugins.
