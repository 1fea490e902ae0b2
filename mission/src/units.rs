//! Quantities with units, as operators write them in mission files.
//!
//! Every numeric field of a mission is a [`Q<K>`]: a number, a string with a unit
//! (`"300 s"`, `"5 min"`, `"15 deg"`, `"50 m"`), or a subtree parameter reference `"$name"`
//! resolved when the subtree is expanded. Values are stored in SI units: seconds, metres,
//! radians, metres per second. A bare number means the SI unit of its kind, except for angles
//! and durations, which must carry a unit (a bare `15` is ambiguous between degrees and
//! radians, and between seconds and minutes, and operators have been bitten by both).

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, Deserializer};
use serde::Deserialize;
use serde_saphyr::{Location, Spanned};
use std::borrow::Cow;
use std::fmt;
use std::marker::PhantomData;

/// The number at the start of a quantity, as Rust's `f64` parser reads what [`split_unit`]
/// hands it: digits with at most one decimal point, an optional exponent (`1.1.1` is not one).
macro_rules! number_re {
    () => {
        r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?"
    };
}

/// A subtree parameter reference, as [`Q::from_scalar`] accepts it: `$` then ASCII letters,
/// digits and `_`.
macro_rules! param_re {
    () => {
        r"^\$[A-Za-z0-9_]+$"
    };
}

/// The JSON Schema pattern of a quantity written with `units` (a regex alternation).
macro_rules! quantity_re {
    ($units:literal) => {
        concat!(r"^\s*", number_re!(), r"\s*", $units, r"\s*$|", param_re!())
    };
}

/// A kind of quantity: how its strings parse and what it is called in messages.
pub trait Kind: 'static {
    /// Name of the kind in messages, e.g. "duration".
    const NAME: &'static str;
    /// Examples shown when a value does not parse.
    const EXAMPLES: &'static str;
    /// Regular expression for the JSON Schema (string form).
    const PATTERN: &'static str;
    /// Whether a bare number is accepted (in SI units).
    const BARE_NUMBER: bool;
    /// The units a value may be written in, SI first (`x-units` in the JSON Schema; empty
    /// for plain numbers).
    const UNITS: &'static [&'static str];
    /// Parses the string form into SI units.
    fn parse(s: &str) -> Result<f64, String>;
}

fn split_unit(s: &str) -> Result<(f64, &str), String> {
    let s = s.trim();
    let end = s
        .char_indices()
        .find(|&(i, c)| {
            // A sign leads the number or its exponent (`2.5e-2`). The byte before `i` is
            // compared with ASCII only, so a multi-byte character never matches.
            let after_exponent = i > 0 && matches!(s.as_bytes()[i - 1], b'e' | b'E');
            !(c.is_ascii_digit()
                || c == '.'
                || ((c == '-' || c == '+') && (i == 0 || after_exponent))
                || ((c == 'e' || c == 'E') && i > 0))
        })
        .map(|(i, _)| i)
        .unwrap_or(s.len());
    let (num, unit) = s.split_at(end);
    let value: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` does not start with a number"))?;
    if !value.is_finite() {
        return Err(format!("`{s}` is not a finite number"));
    }
    Ok((value, unit.trim()))
}

/// Durations: `s`, `min`, `h` (also `sec`, `second(s)`, `minute(s)`, `hour(s)`).
pub struct Seconds;
impl Kind for Seconds {
    const NAME: &'static str = "duration";
    const EXAMPLES: &'static str = "\"300 s\", \"5 min\", \"3 h\"";
    const PATTERN: &'static str = quantity_re!("(s|sec|secs|seconds?|min|mins|minutes?|h|hours?)");
    const BARE_NUMBER: bool = false;
    const UNITS: &'static [&'static str] = &["s", "min", "h"];
    fn parse(s: &str) -> Result<f64, String> {
        let (v, unit) = split_unit(s)?;
        let scale = match unit {
            "s" | "sec" | "secs" | "second" | "seconds" => 1.0,
            "min" | "mins" | "minute" | "minutes" => 60.0,
            "h" | "hour" | "hours" => 3600.0,
            "" => return Err(format!("duration `{s}` needs a unit (s, min or h)")),
            other => return Err(format!("unknown duration unit `{other}` (use s, min or h)")),
        };
        Ok(v * scale)
    }
}

/// Angles: `deg` (also `°`) or `rad`. Stored in radians.
pub struct Radians;
impl Kind for Radians {
    const NAME: &'static str = "angle";
    const EXAMPLES: &'static str = "\"15 deg\", \"-30 deg\", \"0.2 rad\"";
    const PATTERN: &'static str = quantity_re!("(deg|degrees?|°|rad|radians?)");
    const BARE_NUMBER: bool = false;
    const UNITS: &'static [&'static str] = &["rad", "deg"];
    fn parse(s: &str) -> Result<f64, String> {
        let (v, unit) = split_unit(s)?;
        match unit {
            "deg" | "degree" | "degrees" | "°" => Ok(v.to_radians()),
            "rad" | "radian" | "radians" => Ok(v),
            "" => Err(format!("angle `{s}` needs a unit (deg or rad)")),
            other => Err(format!("unknown angle unit `{other}` (use deg or rad)")),
        }
    }
}

/// Distances: plain metres, or `m`, `km`.
pub struct Metres;
impl Kind for Metres {
    const NAME: &'static str = "distance";
    const EXAMPLES: &'static str = "50, \"50 m\", \"1.6 km\"";
    const PATTERN: &'static str = quantity_re!("(m|km)?");
    const BARE_NUMBER: bool = true;
    const UNITS: &'static [&'static str] = &["m", "km"];
    fn parse(s: &str) -> Result<f64, String> {
        let (v, unit) = split_unit(s)?;
        match unit {
            "" | "m" => Ok(v),
            "km" => Ok(v * 1000.0),
            other => Err(format!("unknown distance unit `{other}` (use m or km)")),
        }
    }
}

/// Speeds: plain m/s, or `m/s`, `kn`.
pub struct MetresPerSecond;
impl Kind for MetresPerSecond {
    const NAME: &'static str = "speed";
    const EXAMPLES: &'static str = "1.1, \"1.1 m/s\", \"2 kn\"";
    const PATTERN: &'static str = quantity_re!("(m/s|kn|knots?)?");
    const BARE_NUMBER: bool = true;
    const UNITS: &'static [&'static str] = &["m/s", "kn"];
    fn parse(s: &str) -> Result<f64, String> {
        let (v, unit) = split_unit(s)?;
        match unit {
            "" | "m/s" => Ok(v),
            "kn" | "knot" | "knots" => Ok(v * 1852.0 / 3600.0),
            other => Err(format!("unknown speed unit `{other}` (use m/s or kn)")),
        }
    }
}

/// Plain numbers without a unit (counts, degrees of latitude, fractions).
pub struct Number;
impl Kind for Number {
    const NAME: &'static str = "number";
    const EXAMPLES: &'static str = "3, 0.5";
    const PATTERN: &'static str = quantity_re!("");
    const BARE_NUMBER: bool = true;
    const UNITS: &'static [&'static str] = &[];
    fn parse(s: &str) -> Result<f64, String> {
        let (v, unit) = split_unit(s)?;
        if unit.is_empty() {
            Ok(v)
        } else {
            Err(format!("`{s}` must be a plain number"))
        }
    }
}

/// The literal or parameter held by a [`Q`].
#[derive(Debug, Clone, PartialEq)]
pub enum QValue {
    /// A value in SI units.
    Value(f64),
    /// `$name`: a parameter of the enclosing subtree.
    Param(String),
}

/// A quantity of kind `K` with the place it was written (line and column; 0:0 when built in
/// code).
pub struct Q<K> {
    pub value: QValue,
    pub at: Location,
    _kind: PhantomData<K>,
}

impl<K> Clone for Q<K> {
    fn clone(&self) -> Self {
        Q {
            value: self.value.clone(),
            at: self.at,
            _kind: PhantomData,
        }
    }
}

impl<K> fmt::Debug for Q<K> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:?}@{}:{}",
            self.value,
            self.at.line(),
            self.at.column()
        )
    }
}

impl<K> PartialEq for Q<K> {
    fn eq(&self, other: &Self) -> bool {
        self.value == other.value
    }
}

impl<K: Kind> Q<K> {
    /// A literal value in SI units, with no source location.
    pub fn si(v: f64) -> Self {
        Q {
            value: QValue::Value(v),
            at: Location::UNKNOWN,
            _kind: PhantomData,
        }
    }

    /// The SI value, or `None` for an unresolved parameter.
    pub fn get(&self) -> Option<f64> {
        match self.value {
            QValue::Value(v) => Some(v),
            QValue::Param(_) => None,
        }
    }

    /// Parses the raw scalar form (number or string).
    pub fn from_scalar(raw: &Scalar, at: Location) -> Result<Self, String> {
        let value = match raw {
            Scalar::Number(n) => {
                if !n.is_finite() {
                    return Err(format!("{} must be a finite number", K::NAME));
                }
                if !K::BARE_NUMBER {
                    return Err(needs_unit::<K>(Some(*n)));
                }
                QValue::Value(*n)
            }
            Scalar::Text(s) => {
                if let Some(name) = s.strip_prefix('$') {
                    if name.is_empty()
                        || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                    {
                        return Err(format!("`{s}` is not a valid parameter reference"));
                    }
                    QValue::Param(name.to_string())
                } else {
                    QValue::Value(K::parse(s).map_err(|e| invalid::<K>(Some(&e)))?)
                }
            }
        };
        Ok(Q {
            value,
            at,
            _kind: PhantomData,
        })
    }
}

/// "angle `-15` needs a unit, for example …": the message for a bare number where the kind
/// needs a unit. Without the value it is the schema's `errorMessage`, in the same words.
pub fn needs_unit<K: Kind>(value: Option<f64>) -> String {
    match value {
        Some(n) => format!(
            "{} `{n}` needs a unit, for example {}",
            K::NAME,
            K::EXAMPLES
        ),
        None => format!("{} needs a unit, for example {}", K::NAME, K::EXAMPLES),
    }
}

/// "invalid distance: …; expected e.g. …": the message for a string that does not parse.
/// Without the reason it is the schema's `patternErrorMessage`, in the same words.
pub fn invalid<K: Kind>(why: Option<&str>) -> String {
    match why {
        Some(e) => format!("invalid {}: {e}; expected e.g. {}", K::NAME, K::EXAMPLES),
        None if K::UNITS.is_empty() => format!(
            "invalid {}: expected a plain number, e.g. {}, or a subtree parameter \"$name\"",
            K::NAME,
            K::EXAMPLES
        ),
        None => format!(
            "invalid {}: expected a number and a unit ({}), e.g. {}, or a subtree parameter \"$name\"",
            K::NAME,
            K::UNITS.join(", "),
            K::EXAMPLES
        ),
    }
}

/// A raw scalar: a YAML number or string.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    Number(f64),
    Text(String),
}

impl JsonSchema for Scalar {
    fn schema_name() -> Cow<'static, str> {
        "Scalar".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": ["number", "string"] })
    }
}

struct ScalarVisitor;
impl<'de> de::Visitor<'de> for ScalarVisitor {
    type Value = Scalar;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number or a string with a unit")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
        Ok(Scalar::Number(v as f64))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
        Ok(Scalar::Text(v.to_string()))
    }
}

/// Deserializes a scalar through `deserialize_any` (no untagged buffering, so spans survive).
#[derive(Debug, Clone)]
pub(crate) struct RawScalar(pub Scalar);
impl<'de> Deserialize<'de> for RawScalar {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ScalarVisitor).map(RawScalar)
    }
}

impl<'de, K: Kind> Deserialize<'de> for Q<K> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let spanned = Spanned::<RawScalar>::deserialize(d)?;
        Q::from_scalar(&spanned.value.0, spanned.referenced).map_err(de::Error::custom)
    }
}

impl<K: Kind> JsonSchema for Q<K> {
    fn schema_name() -> Cow<'static, str> {
        match K::NAME {
            "duration" => "Duration".into(),
            "angle" => "Angle".into(),
            "distance" => "Distance".into(),
            "speed" => "Speed".into(),
            _ => "Number".into(),
        }
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        let article = if K::NAME.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "An"
        } else {
            "A"
        };
        let description = format!(
            "{article} {}, e.g. {}; or a subtree parameter \"$name\"",
            K::NAME,
            K::EXAMPLES
        );
        // `errorMessage` and `patternErrorMessage` (yaml-language-server's keywords) carry the
        // loader's own messages, so the editor says what `seahelm check` says.
        let invalid = invalid::<K>(None);
        if K::BARE_NUMBER {
            json_schema!({
                "description": description,
                "anyOf": [
                    { "type": "number", "errorMessage": invalid },
                    {
                        "type": "string",
                        "pattern": K::PATTERN,
                        "patternErrorMessage": invalid,
                        "errorMessage": invalid
                    }
                ],
                "x-units": K::UNITS
            })
        } else {
            json_schema!({
                "description": description,
                "type": "string",
                "pattern": K::PATTERN,
                "errorMessage": needs_unit::<K>(None),
                "patternErrorMessage": invalid,
                "x-units": K::UNITS
            })
        }
    }
}

pub type Duration = Q<Seconds>;
pub type Angle = Q<Radians>;
pub type Distance = Q<Metres>;
pub type Speed = Q<MetresPerSecond>;
pub type Num = Q<Number>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_convert_to_seconds() {
        assert_eq!(Seconds::parse("300 s"), Ok(300.0));
        assert_eq!(Seconds::parse("5 min"), Ok(300.0));
        assert_eq!(Seconds::parse("3 h"), Ok(10800.0));
        assert_eq!(Seconds::parse("1.5min"), Ok(90.0));
        // A signed exponent, written with or without a space before the unit.
        assert_eq!(Seconds::parse("2.5e-2 s"), Ok(0.025));
        assert_eq!(Seconds::parse("1e+2min"), Ok(6000.0));
        assert!(Seconds::parse("1-2 s").is_err());
        assert!(Seconds::parse("300").is_err());
        assert!(Seconds::parse("3 fortnights").is_err());
        assert!(Seconds::parse("s").is_err());
    }

    #[test]
    fn angles_convert_to_radians() {
        let r = Radians::parse("15 deg").unwrap();
        assert!((r - 15.0 * std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert_eq!(Radians::parse("-0.5 rad"), Ok(-0.5));
        assert!(Radians::parse("15").is_err());
    }

    #[test]
    fn distances_and_speeds() {
        assert_eq!(Metres::parse("1.6 km"), Ok(1600.0));
        assert_eq!(Metres::parse("50"), Ok(50.0));
        assert_eq!(Metres::parse("50 m"), Ok(50.0));
        assert!(Metres::parse("50 ft").is_err());
        let kn = MetresPerSecond::parse("2 kn").unwrap();
        assert!((kn - 1.028_888_9).abs() < 1e-6);
    }

    /// The schema's pattern of each kind, run by an independent engine, accepts exactly the
    /// strings the parser accepts: every number form crossed with every unit any kind knows
    /// and some it does not, with and without a space, and parameter references.
    #[test]
    fn schema_patterns_accept_exactly_what_the_parser_accepts() {
        fn agree<K: Kind>() -> usize {
            let schema = serde_json::json!({ "type": "string", "pattern": K::PATTERN });
            let v = jsonschema::draft7::new(&schema).expect("the pattern compiles");
            let numbers = [
                "1", "15", "-15", "+2", "1.5", "1.", ".5", "0.05", "1e3", "2.5E-2", "-1.5e+2",
                "1.1.1", "1..2", ".", "", "e3", "1e", "--1", "+-1", "1e3.5", "١",
            ];
            let units = [
                "", "m", "km", "mm", "ft", "s", "sec", "seconds", "min", "minutes", "h", "hours",
                "deg", "degrees", "°", "rad", "m/s", "kn", "knots", "mph", "x",
            ];
            let mut n = 0;
            for num in numbers {
                for unit in units {
                    for text in [
                        format!("{num}{unit}"),
                        format!("{num} {unit}"),
                        format!(" {num} {unit} "),
                    ] {
                        let parses =
                            Q::<K>::from_scalar(&Scalar::Text(text.clone()), Location::UNKNOWN)
                                .is_ok();
                        let matches = v.is_valid(&serde_json::json!(text));
                        assert_eq!(
                            matches,
                            parses,
                            "{} `{text}`: pattern {matches}, parser {parses}",
                            K::NAME
                        );
                        n += usize::from(parses);
                    }
                }
            }
            for text in ["$depth", "$leg_2", "$2", "$", "$a-b", "$ depth", "depth$"] {
                let parses =
                    Q::<K>::from_scalar(&Scalar::Text(text.into()), Location::UNKNOWN).is_ok();
                assert_eq!(
                    v.is_valid(&serde_json::json!(text)),
                    parses,
                    "{} `{text}`",
                    K::NAME
                );
            }
            n
        }
        // Each kind accepts some of the forms (the test is not vacuous).
        assert!(agree::<Seconds>() > 50);
        assert!(agree::<Radians>() > 50);
        assert!(agree::<Metres>() > 50);
        assert!(agree::<MetresPerSecond>() > 50);
        assert!(agree::<Number>() > 10);
    }

    #[test]
    fn bare_numbers_need_units_for_angles_and_durations() {
        assert!(Duration::from_scalar(&Scalar::Number(5.0), Location::UNKNOWN).is_err());
        assert!(Angle::from_scalar(&Scalar::Number(5.0), Location::UNKNOWN).is_err());
        assert_eq!(
            Distance::from_scalar(&Scalar::Number(5.0), Location::UNKNOWN)
                .unwrap()
                .get(),
            Some(5.0)
        );
        let p = Distance::from_scalar(&Scalar::Text("$depth".into()), Location::UNKNOWN).unwrap();
        assert_eq!(p.value, QValue::Param("depth".into()));
    }
}
