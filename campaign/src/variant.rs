//! Run i's variant: its flight seed and the value of each parameter, a pure function of the
//! campaign and i — never of the order runs are flown in, the shard or the thread.
//!
//! Every random draw comes from the workspace's one seeded source
//! ([`seahelm_common::rng::Rng`]) on a stream of its own: the campaign seed, and as the stream
//! the FNV-1a hash of (run index, variation name) ([`stream`]). No state is carried from one
//! run to the next, so run 4711 is drawn the same whether runs 0…4710 were drawn before it.
//! With a `pair` axis, the index of the streams is the pair's ([`Campaign::draw_index`]):
//! the runs of a pair fly the same draws and the same flight seed.

use crate::campaign::{Campaign, Source};
use seahelm_common::rng::Rng;
use serde_json::Value;

/// What run `index` flies.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub index: u64,
    /// The flight seed (the simulator's noise): derived per run with `seed: per_run`, else
    /// the campaign seed.
    pub seed: u64,
    /// Each parameter's value as the table records it, in the campaign's order.
    pub params: Vec<(String, Value)>,
    /// Each parameter's value as written into the file (with its unit when it has one).
    pub written: Vec<Value>,
}

/// The stream of run `index`'s draws for `name`: FNV-1a (64 bit) over the index's eight
/// little-endian bytes, a 0xFF byte (no UTF-8 text has one) and the name's bytes.
pub fn stream(index: u64, name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let bytes = index
        .to_le_bytes()
        .into_iter()
        .chain([0xff])
        .chain(name.bytes());
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The generator of run `index`'s draws for `name` under the campaign seed.
pub fn rng(campaign_seed: u64, index: u64, name: &str) -> Rng {
    Rng::new(campaign_seed, stream(index, name))
}

/// The stream name of the flight seed (`seed` is a table column, never a parameter's name).
pub const FLIGHT_SEED: &str = "seed";

/// A number as a JSON value (the draws are finite: their sources are checked).
fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

pub(crate) fn of(c: &Campaign, index: u64) -> Variant {
    // With a `pair` axis, the runs of a pair draw from the same streams.
    let draw = c.draw_index(index);
    let seed = if c.per_run_seed {
        rng(c.seed, draw, FLIGHT_SEED).next_u64()
    } else {
        c.seed
    };
    let digits = c.cell(index);
    let mut params = Vec::with_capacity(c.variations.len());
    let mut written = Vec::with_capacity(c.variations.len());
    for v in &c.variations {
        let mut r = rng(c.seed, draw, &v.name);
        let value = match &v.source {
            Source::Values(list) => {
                let k = match v.axis {
                    Some(a) => digits[a],
                    None => (index % list.len() as u64) as usize,
                };
                list[k].clone()
            }
            Source::Choice(list) => list[r.index(list.len())].clone(),
            Source::Uniform { lo, hi } => number(r.range(*lo, *hi)),
            Source::Normal { mean, sd, min, max } => {
                let mut x = mean + sd * r.normal();
                if let Some(m) = min {
                    x = x.max(*m);
                }
                if let Some(m) = max {
                    x = x.min(*m);
                }
                number(x)
            }
        };
        let w = match (&v.unit, &value) {
            (Some(u), Value::Number(n)) => Value::String(format!("{} {u}", show(n))),
            _ => value.clone(),
        };
        params.push((v.name.clone(), value));
        written.push(w);
    }
    Variant {
        index,
        seed,
        params,
        written,
    }
}

/// A number as the mission reads it back exactly: Rust's shortest round-trip form.
fn show(n: &serde_json::Number) -> String {
    match (n.as_i64(), n.as_u64(), n.as_f64()) {
        (Some(i), _, _) => i.to_string(),
        (_, Some(u), _) => u.to_string(),
        (_, _, Some(f)) => format!("{f}"),
        _ => n.to_string(),
    }
}
