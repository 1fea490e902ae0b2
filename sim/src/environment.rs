//! The simulated world: ocean current and seabed, plus the mission origin.
//!
//! The `simulation:` section of a mission or scenario file deserialises into
//! [`EnvironmentSpec`] (and a list of [`super::Fault`]s); [`Environment`] is its loaded form.

use schemars::JsonSchema;
use seahelm_common::geodesy::GeoPoint;
use seahelm_common::geodesy::MAX_ORIGIN_LAT_DEG;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Irrotational ocean current, velocity of the water over ground in {n}.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Current {
    /// The same everywhere.
    Constant { north_m_s: f64, east_m_s: f64 },
    /// Horizontal current varying with depth only, linear between points (sorted by depth),
    /// constant beyond the first and last.
    Profile(Vec<CurrentPoint>),
}

impl Default for Current {
    fn default() -> Self {
        Current::Constant {
            north_m_s: 0.0,
            east_m_s: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurrentPoint {
    pub depth_m: f64,
    pub north_m_s: f64,
    pub east_m_s: f64,
}

impl Current {
    /// [north, east] m/s at `depth` and its derivative with depth (1/s), for ν̇_c.
    pub fn at(&self, depth: f64) -> ([f64; 2], [f64; 2]) {
        match self {
            Current::Constant {
                north_m_s,
                east_m_s,
            } => ([*north_m_s, *east_m_s], [0.0, 0.0]),
            Current::Profile(p) => {
                let Some(first) = p.first() else {
                    return ([0.0; 2], [0.0; 2]);
                };
                if depth <= first.depth_m || p.len() == 1 {
                    return ([first.north_m_s, first.east_m_s], [0.0; 2]);
                }
                for w in p.windows(2) {
                    let (a, b) = (&w[0], &w[1]);
                    if depth <= b.depth_m {
                        let h = b.depth_m - a.depth_m;
                        let s = (depth - a.depth_m) / h;
                        let dn = (b.north_m_s - a.north_m_s) / h;
                        let de = (b.east_m_s - a.east_m_s) / h;
                        return (
                            [
                                a.north_m_s + s * (b.north_m_s - a.north_m_s),
                                a.east_m_s + s * (b.east_m_s - a.east_m_s),
                            ],
                            [dn, de],
                        );
                    }
                }
                let last = &p[p.len() - 1];
                ([last.north_m_s, last.east_m_s], [0.0; 2])
            }
        }
    }

    fn validate(&self) -> Result<(), String> {
        match self {
            Current::Constant {
                north_m_s,
                east_m_s,
            } => {
                if !(north_m_s.is_finite() && east_m_s.is_finite()) {
                    return Err("current: components must be finite m/s".into());
                }
            }
            Current::Profile(p) => {
                if p.is_empty() {
                    return Err("current.profile: give at least one point".into());
                }
                for (i, w) in p.windows(2).enumerate() {
                    if w[1].depth_m.partial_cmp(&w[0].depth_m) != Some(std::cmp::Ordering::Greater)
                    {
                        return Err(format!(
                            "current.profile[{}]: depths must increase strictly",
                            i + 1
                        ));
                    }
                }
                if p.iter().any(|c| {
                    !(c.depth_m.is_finite() && c.north_m_s.is_finite() && c.east_m_s.is_finite())
                }) {
                    return Err("current.profile: values must be finite".into());
                }
            }
        }
        Ok(())
    }
}

/// The seabed as written in a scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SeabedSpec {
    /// Flat at `depth_m`.
    Flat { depth_m: f64 },
    /// A plane: depth = depth_m + slope_north·north + slope_east·east (slopes in m/m,
    /// positive deepening towards north/east).
    Sloping {
        depth_m: f64,
        slope_north: f64,
        slope_east: f64,
    },
    /// A gridded bathymetry CSV (see [`Bathymetry::parse_csv`]), path relative to the file
    /// that names it.
    Grid { file: String },
}

impl Default for SeabedSpec {
    fn default() -> Self {
        SeabedSpec::Flat { depth_m: 10_000.0 }
    }
}

/// A rectangular bathymetry grid, bilinear between nodes, clamped at the edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Bathymetry {
    north_m: Vec<f64>,
    east_m: Vec<f64>,
    /// depth[i * east.len() + j] at (north[i], east[j]), m positive down.
    depth_m: Vec<f64>,
}

impl Bathymetry {
    /// CSV layout: the first row is a label cell then the east coordinates (m, increasing);
    /// each following row is a north coordinate (m, increasing) then the depths (m) at each
    /// east coordinate. Example:
    /// ```text
    /// north\east,0,100,200
    /// 0,50,55,60
    /// 100,52,57,62
    /// ```
    pub fn parse_csv(text: &str, origin: &str) -> Result<Bathymetry, String> {
        let mut rows = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let mut north = Vec::new();
        let mut east = Vec::new();
        let mut depth = Vec::new();
        for (r, rec) in rows.records().enumerate() {
            let rec = rec.map_err(|e| format!("{origin}: {e}"))?;
            let line = rec.position().map(|p| p.line()).unwrap_or(r as u64 + 1);
            let num = |c: usize, s: &str| {
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "{origin}:{line}: column {}: `{s}` is not a number (m)",
                            c + 1
                        )
                    })
            };
            if r == 0 {
                for (c, s) in rec.iter().enumerate().skip(1) {
                    east.push(num(c, s)?);
                }
                if east.len() < 2 {
                    return Err(format!(
                        "{origin}:{line}: need at least two east coordinates"
                    ));
                }
                continue;
            }
            if rec.len() != east.len() + 1 {
                return Err(format!(
                    "{origin}:{line}: expected {} cells (north + {} depths), got {}",
                    east.len() + 1,
                    east.len(),
                    rec.len()
                ));
            }
            for (c, s) in rec.iter().enumerate() {
                let x = num(c, s)?;
                if c == 0 {
                    north.push(x);
                } else {
                    depth.push(x);
                }
            }
        }
        if north.len() < 2 {
            return Err(format!("{origin}: need at least two north rows"));
        }
        for (name, v) in [("east", &east), ("north", &north)] {
            if v.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(format!(
                    "{origin}: {name} coordinates must increase strictly"
                ));
            }
        }
        Ok(Bathymetry {
            north_m: north,
            east_m: east,
            depth_m: depth,
        })
    }

    /// Bilinear depth at (north, east), m; clamped to the grid's edge outside it.
    pub fn depth_at(&self, north: f64, east: f64) -> f64 {
        let (i, s) = cell(&self.north_m, north);
        let (j, t) = cell(&self.east_m, east);
        let w = self.east_m.len();
        let d = |a: usize, b: usize| self.depth_m[a * w + b];
        (1.0 - s) * ((1.0 - t) * d(i, j) + t * d(i, j + 1))
            + s * ((1.0 - t) * d(i + 1, j) + t * d(i + 1, j + 1))
    }
}

/// Index of the cell holding x and the fraction across it, clamped to [0, 1].
fn cell(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    let i = axis.partition_point(|&a| a <= x).clamp(1, n - 1) - 1;
    let s = ((x - axis[i]) / (axis[i + 1] - axis[i])).clamp(0.0, 1.0);
    (i, if s.is_nan() { 0.0 } else { s })
}

/// The loaded seabed.
#[derive(Debug, Clone, PartialEq)]
pub enum Seabed {
    Flat(f64),
    Sloping {
        depth_m: f64,
        slope_north: f64,
        slope_east: f64,
    },
    Grid(Bathymetry),
}

impl Seabed {
    /// Seabed depth below the sea surface at (north, east), m.
    pub fn depth_at(&self, north: f64, east: f64) -> f64 {
        match self {
            Seabed::Flat(d) => *d,
            Seabed::Sloping {
                depth_m,
                slope_north,
                slope_east,
            } => depth_m + slope_north * north + slope_east * east,
            Seabed::Grid(g) => g.depth_at(north, east),
        }
    }
}

/// The `simulation:` section's world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Mission origin: the tangent point of {n}.
    pub origin: GeoPoint,
    #[serde(default)]
    pub current: Current,
    #[serde(default)]
    pub seabed: SeabedSpec,
}

/// The part of an [`EnvironmentSpec`] an [`EnvError`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvPart {
    Origin,
    Current,
    Seabed,
}

/// Why an environment could not be built, and which part of the spec is at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct EnvError {
    pub part: EnvPart,
    pub message: String,
}

impl EnvError {
    fn new(part: EnvPart, message: impl Into<String>) -> EnvError {
        EnvError {
            part,
            message: message.into(),
        }
    }
}

/// The world a [`super::Simulator`] runs in.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub origin: GeoPoint,
    pub current: Current,
    pub seabed: Seabed,
}

impl Environment {
    /// Deep water (10 km), no current, origin at 50° N 0° E.
    pub fn still_water() -> Environment {
        Environment {
            origin: GeoPoint {
                lat_deg: 50.0,
                lon_deg: 0.0,
            },
            current: Current::default(),
            seabed: Seabed::Flat(10_000.0),
        }
    }

    /// Loads a spec; `base_dir` resolves a bathymetry file name. The error says which part
    /// of the spec is at fault, so that the mission can point at it.
    pub fn from_spec(spec: &EnvironmentSpec, base_dir: &Path) -> Result<Environment, EnvError> {
        spec.current
            .validate()
            .map_err(|m| EnvError::new(EnvPart::Current, m))?;
        let o = spec.origin;
        if !(o.lat_deg.abs() <= MAX_ORIGIN_LAT_DEG && o.lon_deg.abs() <= 180.0) {
            return Err(EnvError::new(
                EnvPart::Origin,
                format!(
                    "origin: latitude must be within ±{MAX_ORIGIN_LAT_DEG}° and longitude ±180°, \
                     got ({}, {})",
                    o.lat_deg, o.lon_deg
                ),
            ));
        }
        let seabed_err = |m: String| EnvError::new(EnvPart::Seabed, m);
        let seabed = match &spec.seabed {
            SeabedSpec::Flat { depth_m } if depth_m.is_finite() => Seabed::Flat(*depth_m),
            SeabedSpec::Sloping {
                depth_m,
                slope_north,
                slope_east,
            } if depth_m.is_finite() && slope_north.is_finite() && slope_east.is_finite() => {
                Seabed::Sloping {
                    depth_m: *depth_m,
                    slope_north: *slope_north,
                    slope_east: *slope_east,
                }
            }
            SeabedSpec::Grid { file } => {
                let path = base_dir.join(file);
                let text =
                    seahelm_input::read_text(&path, seahelm_input::SEABED_GRID).map_err(|e| {
                        seabed_err(format!("seabed.grid.file: {}: {e}", path.display()))
                    })?;
                Seabed::Grid(
                    Bathymetry::parse_csv(&text, &path.display().to_string())
                        .map_err(seabed_err)?,
                )
            }
            _ => {
                return Err(seabed_err(
                    "seabed: depths and slopes must be finite".into(),
                ))
            }
        };
        Ok(Environment {
            origin: o,
            current: spec.current.clone(),
            seabed,
        })
    }
}
