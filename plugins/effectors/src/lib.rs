//! Standard effectors plugins.
