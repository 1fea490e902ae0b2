//! Numbers as an engineer reads them: a few significant digits, no `-0`, no float noise
//! (`1696.3000000000002` is `1696.3`). The run report and the campaign report both write
//! their numbers with these.

/// `x` with `sig` significant digits, trailing zeros trimmed; whole numbers of 10⁴ and more are
/// written in full (`9633`, not `9.633e3`). Never `-0`; NaN is `—`.
pub fn sig(x: f64, sig: u32) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "—".into()
        } else if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (sig as i32 - 1 - magnitude).clamp(0, 9) as usize;
    trim(&format!("{x:.decimals$}"))
}

/// `x` with a fixed number of decimals (for the ticks of one axis, which share a step), never
/// `-0` and without float noise.
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    no_negative_zero(s)
}

fn no_negative_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn trim(s: &str) -> String {
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    no_negative_zero(s.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_noise_and_negative_zero_never_reach_a_page() {
        assert_eq!(sig(1696.3000000000002, 6), "1696.3");
        assert_eq!(sig(9632.693080535646, 4), "9633");
        assert_eq!(sig(-0.0, 4), "0");
        assert_eq!(sig(f64::NAN, 4), "—");
        assert_eq!(fixed(-0.04, 1), "0.0");
    }
}
