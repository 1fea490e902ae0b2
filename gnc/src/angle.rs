//! Angle wrapping.

use std::f64::consts::PI;

/// Wraps an angle, rad, into (−π, π]. Used for the heading error of (14): a demand of 179°
/// with the vehicle at −179° is an error of −2°, not 358°.
///
/// Non-finite input comes back non-finite (the caller treats that as a fault).
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    // rem_euclid gives [0, 2π); shift so that the result lies in (−π, π].
    let r = (a + PI).rem_euclid(2.0 * PI) - PI;
    if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn heading_error_across_the_branch_cut() {
        // 179° − (−179°) = 358° ≡ −2°.
        let e = wrap_pi(179f64.to_radians() - (-179f64).to_radians());
        assert_relative_eq!(e, -2f64.to_radians(), epsilon = 1e-12);
        // −π maps to +π: the interval is open at −π.
        assert_eq!(wrap_pi(-PI), PI);
        assert_eq!(wrap_pi(PI), PI);
        assert_relative_eq!(wrap_pi(3.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-12);
        assert!(wrap_pi(f64::NAN).is_nan());
    }

    proptest! {
        #[test]
        fn wrapped_is_in_range_and_congruent(a in -100.0f64..100.0) {
            let w = wrap_pi(a);
            prop_assert!(w > -PI && w <= PI);
            let k = ((a - w) / (2.0 * PI)).round();
            prop_assert!((a - w - k * 2.0 * PI).abs() < 1e-9);
        }
    }
}
