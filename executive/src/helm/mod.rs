//! Behaviour-tree helm (being written).
