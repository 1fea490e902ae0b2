//! Standard avoidance strategies (paper Sec. 4.2).
//!
//! | id | role | what |
//! |---|---|---|
//! | `seahelm.avoidance.min_altitude` | reactive | saturates the depth demand by (6) |
//! | `seahelm.avoidance.no_go_zones` | reactive | Failure when the track ahead enters an inflated no-go zone |
//! | `seahelm.avoidance.visibility_graph` | deliberative | shortest path around the no-go zones |

pub mod min_altitude;
pub mod no_go_zones;
pub mod visibility_graph;
pub mod zones;

pub use min_altitude::MinAltitude;
pub use no_go_zones::NoGoZones;
pub use visibility_graph::VisibilityGraph;

seahelm_plugin_api::export_plugins! {
    avoidance: MinAltitude,
    avoidance: NoGoZones,
    avoidance: VisibilityGraph,
}
