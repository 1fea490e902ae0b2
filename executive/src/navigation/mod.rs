//! Navigation
