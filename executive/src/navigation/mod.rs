//! Navigation (Sec. 4.1).
pub mod geodesy;
