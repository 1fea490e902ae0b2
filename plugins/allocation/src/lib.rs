//! Standard control-allocation algorithms (paper Sec. 4.5).
//!
//! | id | what |
//! |---|---|
//! | `seahelm.allocation.pseudo_inverse` | weighted pseudo-inverse (20) on the reduced system (22), then clamp (21) |

pub mod pseudo_inverse;

pub use pseudo_inverse::PseudoInverse;

seahelm_plugin_api::export_plugins! {
    allocation: PseudoInverse,
}
