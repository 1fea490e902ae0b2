//! The one seeded random source of the workspace: xoshiro256++ seeded through SplitMix64,
//! with Gaussian samples by Box–Muller. Allocation-free. The simulator's sensor noise, the
//! conformance suite's generated inputs and the allocation experiments all draw from it.
//! Written here (not a crate) so that every stream stays bit-identical across dependency
//! upgrades: a seed printed in a report reproduces every number drawn under it.

/// xoshiro256++ (Blackman & Vigna 2019). Not cryptographic; period 2²⁵⁶ − 1.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    /// Second Box–Muller value, kept for the next call.
    spare: Option<f64>,
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator for `seed`, on independent `stream` (one stream per sensor, so adding a
    /// sensor does not change another's noise).
    pub fn new(seed: u64, stream: u64) -> Rng {
        let mut x = seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03);
        let s = [
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
        ];
        Rng { s, spare: None }
    }

    /// A generator for one named purpose (a conformance check, an experiment): the stream is
    /// the FNV-1a hash of `purpose`, so a purpose's draws do not depend on which other
    /// purposes ran before it under the same seed.
    pub fn for_purpose(seed: u64, purpose: &str) -> Rng {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in purpose.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        Rng::new(seed, h)
    }

    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    #[inline]
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform index in 0..n (0 when n is 0). The modulo bias is below n / 2⁶⁴.
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// Standard normal N(0, 1).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// N(0, σ²); exactly 0 when σ = 0 (and the stream still advances).
    #[inline]
    pub fn gauss(&mut self, sigma: f64) -> f64 {
        sigma * self.normal()
    }

    /// True with probability p.
    pub fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.uniform() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_same_numbers_and_streams_differ() {
        let (mut a, mut b, mut c) = (Rng::new(7, 1), Rng::new(7, 1), Rng::new(7, 2));
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn xoshiro256pp_matches_the_reference_sequence() {
        // State set directly to 1, 2, 3, 4. The first output by hand:
        // rotl(1 + 4, 23) + 1 = 5·2²³ + 1 = 41943041; the second from an independent
        // (Python) transcription of Blackman & Vigna's xoshiro256plusplus.c.
        let mut r = Rng {
            s: [1, 2, 3, 4],
            spare: None,
        };
        assert_eq!(r.next_u64(), 41_943_041);
        assert_eq!(r.next_u64(), 58_720_359);
    }

    #[test]
    fn splitmix64_seeding_matches_the_reference_sequence() {
        // SplitMix64 from state 0 (Vigna's splitmix64.c): the seeding's first two words.
        let mut x = 0u64;
        assert_eq!(splitmix64(&mut x), 0xe220_a839_7b1d_cdaf);
        assert_eq!(splitmix64(&mut x), 0x6e78_9e6a_a1b9_65f4);
    }

    #[test]
    fn purposes_are_independent_streams_and_ranges_stay_inside() {
        let mut a = Rng::for_purpose(42, "finite_outputs");
        let mut b = Rng::for_purpose(42, "finite_outputs");
        let mut c = Rng::for_purpose(42, "deterministic");
        let (x, y, z) = (a.range(-3.0, 5.0), b.range(-3.0, 5.0), c.range(-3.0, 5.0));
        assert_eq!(x, y);
        assert_ne!(x, z);
        for _ in 0..1000 {
            assert!((-3.0..5.0).contains(&a.range(-3.0, 5.0)));
            assert!(a.index(7) < 7);
        }
        assert_eq!(a.index(0), 0);
    }

    #[test]
    fn normal_has_unit_variance_and_zero_mean() {
        let mut r = Rng::new(42, 0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // standard error of the mean 1/√n ≈ 0.0022; of the variance √(2/n) ≈ 0.0032
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }
}
