//! Standard avoidance strategies (paper Sec. 4.2).
//!
//! | id | role | what |
//! |---|---|---|
//! | `seahelm.avoidance.min_altitude` | reactive | saturates the depth demand by (6) |

pub mod min_altitude;

pub use min_altitude::MinAltitude;

seahelm_plugin_api::export_plugins! {
    avoidance: MinAltitude,
}
