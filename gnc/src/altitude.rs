//! Minimum-altitude saturation of the depth demand, paper (6).

/// The outcome of saturating a depth demand by (6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AltitudeSaturation {
    /// Depth demand to fly, m, positive down; never deeper than the input demand and never
    /// above the surface (≥ 0).
    pub depth_m: f64,
    /// True when the demand was made shallower than asked.
    pub modified: bool,
    /// True when even the surface is closer than `h_des` to the seabed: the goal cannot be
    /// met safely (the caller signals Failure).
    pub unsafe_goal: bool,
}

/// Saturates the depth demand d_des by the safe depth of (6):
///
/// ```text
/// d_safe = (d̂ + ĥ) − h_des        (sea-bottom depth minus the minimum altitude)
/// d      = min(d_des, d_safe)      (the shallower of the two: (6) is a saturation)
/// ```
///
/// Depths in m positive down, altitudes in m positive up from the seabed. When d_safe < 0 the
/// seabed is shallower than h_des: no depth keeps the vehicle safe, so the demand is clamped
/// to the surface (0 m) and `unsafe_goal` is set.
pub fn saturate_depth(d_des: f64, d_hat: f64, h_hat: f64, h_des: f64) -> AltitudeSaturation {
    let d_safe = d_hat + h_hat - h_des;
    let unsafe_goal = d_safe < 0.0;
    let limit = d_safe.max(0.0);
    if d_des > limit {
        AltitudeSaturation {
            depth_m: limit,
            modified: true,
            unsafe_goal,
        }
    } else {
        AltitudeSaturation {
            depth_m: d_des,
            modified: false,
            unsafe_goal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn terrain_following_on_worked_numbers() {
        // Autosub5 AS5M062: 50 m altitude asked. At d̂ = 120 m with ĥ = 40 m the seabed is at
        // 160 m; d_safe = 160 − 50 = 110 m, shallower than d_des = 150 m → 110 m.
        let s = saturate_depth(150.0, 120.0, 40.0, 50.0);
        assert_eq!(s.depth_m, 110.0);
        assert!(s.modified && !s.unsafe_goal);
        // Plenty of water (seabed at 300 m, d_safe 250 m): d_des = 150 m stands.
        let s = saturate_depth(150.0, 120.0, 180.0, 50.0);
        assert_eq!(s.depth_m, 150.0);
        assert!(!s.modified && !s.unsafe_goal);
    }

    #[test]
    fn safe_depth_above_the_surface_clamps_to_zero_and_flags() {
        // d̂ = 10 m, ĥ = 15 m: seabed 25 m; h_des = 30 m → d_safe = −5 m: surface, unsafe.
        let s = saturate_depth(20.0, 10.0, 15.0, 30.0);
        assert_eq!(s.depth_m, 0.0);
        assert!(s.modified && s.unsafe_goal);
    }

    proptest! {
        #[test]
        fn never_deeper_than_asked_nor_above_the_surface(
            d_des in 0.0f64..3000.0, d_hat in 0.0f64..3000.0,
            h_hat in 0.0f64..500.0, h_des in 0.0f64..200.0,
        ) {
            let s = saturate_depth(d_des, d_hat, h_hat, h_des);
            prop_assert!(s.depth_m <= d_des);
            prop_assert!(s.depth_m >= 0.0);
            if !s.unsafe_goal {
                // The altitude kept at the demanded depth is at least h_des.
                prop_assert!(d_hat + h_hat - s.depth_m >= h_des - 1e-9);
            }
        }
    }
}
