//! A simulator's true state on the link: `‹p›/sim/truth`, a `std_msgs/msg/Float64MultiArray`.
//!
//! No real vehicle knows its true state, and ROS 2 has no standard type for a simulator's
//! ground truth, so a simulator publishes it as a standard array of doubles whose one
//! dimension is labelled [`LABEL`] and whose values are, in this order (Seahelm's frames, NED
//! and FRD, as in [`Truth`]): time (s); position N, E, depth (m); Euler φ, θ, ψ (rad); velocity
//! over ground u, v, w (m/s); velocity through the water u_r, v_r, w_r (m/s); p, q, r
//! (rad/s); latitude, longitude (deg); seabed depth, altitude (m); [`MAX_EFFECTORS`] actuator
//! positions (rad/s or rad); [`MAX_EFFECTORS`] effector forces (N); the effector wrench X, Y,
//! Z (N), K, M, N (N·m); kinetic energy (J). Doubles travel exactly, so the executive's
//! telemetry of a flight over the link holds the same truth as one in-process.

use crate::msg::{Float64MultiArray, MultiArrayDimension};
use seahelm_common::readings::SensorReadings;
use seahelm_vehicle_io::Truth;
use std::borrow::Cow;

const MAX_EFFECTORS: usize = SensorReadings::EMPTY.actuator_positions.len();

/// The label of the array's one dimension, which names this layout.
pub const LABEL: &str = "seahelm_truth";

/// Values in one truth message.
pub const LEN: usize = 1 + 3 + 3 + 3 + 3 + 3 + 2 + 2 + 2 * MAX_EFFECTORS + 6 + 1;

/// Why an array is not a truth message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TruthError {
    #[error("the array's layout is not one dimension labelled `{LABEL}` of {LEN} values")]
    Layout,
}

/// `truth` as its message.
pub fn truth_message(truth: &Truth) -> Float64MultiArray {
    let mut data = Vec::with_capacity(LEN);
    data.push(truth.time_s);
    data.extend_from_slice(&truth.position_ned_m);
    data.extend_from_slice(&truth.euler_rad);
    data.extend_from_slice(&truth.velocity_body_mps);
    data.extend_from_slice(&truth.velocity_water_body_mps);
    data.extend_from_slice(&truth.angular_velocity_body_radps);
    data.extend_from_slice(&[truth.lat_deg, truth.lon_deg]);
    data.extend_from_slice(&[truth.seabed_depth_m, truth.altitude_m]);
    data.extend_from_slice(&truth.actuator_positions);
    data.extend_from_slice(&truth.effector_forces_n);
    data.extend_from_slice(&truth.effector_wrench);
    data.push(truth.kinetic_energy_j);
    Float64MultiArray {
        dim: vec![MultiArrayDimension {
            label: Cow::Borrowed(LABEL),
            size: LEN as u32,
            stride: LEN as u32,
        }],
        data_offset: 0,
        data,
    }
}

/// A truth message as the true state. Values are taken as they are: a simulator's truth may
/// hold NaN (an unknown seabed, say).
pub fn truth_from(m: &Float64MultiArray) -> Result<Truth, TruthError> {
    let [d] = m.dim.as_slice() else {
        return Err(TruthError::Layout);
    };
    if d.label != LABEL || d.size as usize != LEN || m.data_offset != 0 || m.data.len() != LEN {
        return Err(TruthError::Layout);
    }
    let v = &m.data;
    let mut at = 0;
    let mut take = |n: usize| {
        at += n;
        &v[at - n..at]
    };
    let three = |s: &[f64]| [s[0], s[1], s[2]];
    let time_s = take(1)[0];
    let position_ned_m = three(take(3));
    let euler_rad = three(take(3));
    let velocity_body_mps = three(take(3));
    let velocity_water_body_mps = three(take(3));
    let angular_velocity_body_radps = three(take(3));
    let [lat_deg, lon_deg] = [take(1)[0], take(1)[0]];
    let [seabed_depth_m, altitude_m] = [take(1)[0], take(1)[0]];
    let mut actuator_positions = [0.0; MAX_EFFECTORS];
    actuator_positions.copy_from_slice(take(MAX_EFFECTORS));
    let mut effector_forces_n = [0.0; MAX_EFFECTORS];
    effector_forces_n.copy_from_slice(take(MAX_EFFECTORS));
    let mut effector_wrench = [0.0; 6];
    effector_wrench.copy_from_slice(take(6));
    let kinetic_energy_j = take(1)[0];
    Ok(Truth {
        time_s,
        position_ned_m,
        euler_rad,
        velocity_body_mps,
        velocity_water_body_mps,
        angular_velocity_body_radps,
        lat_deg,
        lon_deg,
        seabed_depth_m,
        altitude_m,
        actuator_positions,
        effector_forces_n,
        effector_wrench,
        kinetic_energy_j,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg;

    #[test]
    fn truth_travels_exactly_and_a_wrong_layout_is_refused() {
        let mut t = Truth::UNKNOWN;
        t.time_s = 12.3;
        t.position_ned_m = [1.0, -2.0, 30.25];
        t.euler_rad = [0.1, -0.2, 3.0];
        t.lat_deg = 50.123456789012345;
        t.actuator_positions[2] = 42.0;
        t.effector_forces_n[MAX_EFFECTORS - 1] = -7.5;
        t.effector_wrench = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        t.kinetic_energy_j = 1e6;
        let mut bytes = Vec::new();
        msg::encode(&truth_message(&t), &mut bytes);
        assert_eq!(LEN, 59, "docs/LINK.md gives the layout of 59 values");
        let back = truth_from(&msg::decode(&bytes).unwrap()).unwrap();
        // NaN != NaN, so compare bit patterns.
        let bits = |t: &Truth| format!("{t:?}");
        assert_eq!(bits(&back), bits(&t));

        let mut m = truth_message(&t);
        m.data.pop();
        assert_eq!(truth_from(&m), Err(TruthError::Layout));
        let mut m = truth_message(&t);
        m.dim[0].label = "other".into();
        assert_eq!(truth_from(&m), Err(TruthError::Layout));
    }
}
