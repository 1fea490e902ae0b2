//! The ROS 2 messages the link carries, field for field as ROS 2 (Jazzy) declares them, each
//! with its CDR encoding written out by hand. Frames and units are ROS's (ENU / FLU, SI);
//! [`crate::frames`] converts them to Seahelm's.
//!
//! Decoding is bounded: a frame id or an effector name is at most [`MAX_NAME`] bytes, a
//! `JointState` names at most [`MAX_JOINTS`] effectors (a `DiagnosticArray` carries at most
//! [`MAX_STATUSES`] statuses, its texts at most [`MAX_TEXT`] bytes), and anything else is a
//! [`CdrError`].

use crate::cdr::{CdrError, Reader, Writer};
use std::borrow::Cow;

/// Longest frame id, child frame id or effector name accepted, bytes.
pub const MAX_NAME: usize = 128;
/// Most effectors one `JointState` may name.
pub const MAX_JOINTS: usize = 64;

/// A ROS 2 message: its type name (`package/msg/Name`), and its fields in CDR.
pub trait Message: Sized {
    /// As ROS 2 writes it, e.g. `sensor_msgs/msg/Imu`.
    const TYPE_NAME: &'static str;
    /// Writes the fields (the header is the caller's, see [`encode`]).
    fn write(&self, w: &mut Writer<'_>);
    /// Reads the fields.
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError>;
}

/// Encodes `m` into `out` (cleared first): the encapsulation header, then the fields.
pub fn encode<M: Message>(m: &M, out: &mut Vec<u8>) {
    let mut w = Writer::new(out);
    m.write(&mut w);
}

/// Decodes one whole payload: header, fields, at most [`crate::cdr::MAX_TRAILING`] bytes of
/// padding.
pub fn decode<M: Message>(payload: &[u8]) -> Result<M, CdrError> {
    let mut r = Reader::new(payload)?;
    let m = M::read(&mut r)?;
    r.finish()?;
    Ok(m)
}

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds (`nanosec` < 10⁹).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after the clock's zero; `None` outside the `i32` seconds ROS
    /// can represent.
    pub fn from_nanos(ns: i64) -> Option<Time> {
        let sec = ns.div_euclid(1_000_000_000);
        let nanosec = ns.rem_euclid(1_000_000_000) as u32;
        Some(Time {
            sec: i32::try_from(sec).ok()?,
            nanosec,
        })
    }

    /// Nanoseconds after the clock's zero.
    pub fn to_nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    fn write(&self, w: &mut Writer<'_>) {
        w.i32(self.sec);
        w.u32(self.nanosec);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Time {
            sec: r.i32("stamp.sec")?,
            nanosec: r.u32("stamp.nanosec")?,
        })
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    pub stamp: Time,
    /// Borrowed for the link's own constant frame ids, so that building a message allocates
    /// nothing; owned when decoded.
    pub frame_id: Cow<'static, str>,
}

impl Header {
    fn write(&self, w: &mut Writer<'_>) {
        self.stamp.write(w);
        w.string(&self.frame_id);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Header {
            stamp: Time::read(r)?,
            frame_id: Cow::Owned(r.string("header.frame_id", MAX_NAME)?),
        })
    }
}

/// `geometry_msgs/msg/Vector3` and `geometry_msgs/msg/Point` (the same three doubles).
pub type Vector3 = [f64; 3];

/// `geometry_msgs/msg/Quaternion`, in ROS's field order [x, y, z, w].
pub type Quaternion = [f64; 4];

fn write_v3(w: &mut Writer<'_>, v: &Vector3) {
    w.f64_array(v);
}

fn read_v3(r: &mut Reader<'_>, what: &'static str) -> Result<Vector3, CdrError> {
    r.f64_array::<3>(what)
}

/// `sensor_msgs/msg/Imu`: orientation of the body (FLU) in the world (ENU), body rates and
/// specific force in FLU. A covariance whose first element is −1 says the quantity is not
/// reported (REP 145).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Imu {
    pub header: Header,
    pub orientation: Quaternion,
    pub orientation_covariance: [f64; 9],
    pub angular_velocity: Vector3,
    pub angular_velocity_covariance: [f64; 9],
    pub linear_acceleration: Vector3,
    pub linear_acceleration_covariance: [f64; 9],
}

impl Message for Imu {
    const TYPE_NAME: &'static str = "sensor_msgs/msg/Imu";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.f64_array(&self.orientation);
        w.f64_array(&self.orientation_covariance);
        write_v3(w, &self.angular_velocity);
        w.f64_array(&self.angular_velocity_covariance);
        write_v3(w, &self.linear_acceleration);
        w.f64_array(&self.linear_acceleration_covariance);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Imu {
            header: Header::read(r)?,
            orientation: r.f64_array("orientation")?,
            orientation_covariance: r.f64_array("orientation_covariance")?,
            angular_velocity: read_v3(r, "angular_velocity")?,
            angular_velocity_covariance: r.f64_array("angular_velocity_covariance")?,
            linear_acceleration: read_v3(r, "linear_acceleration")?,
            linear_acceleration_covariance: r.f64_array("linear_acceleration_covariance")?,
        })
    }
}

/// `sensor_msgs/msg/NavSatStatus`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavSatStatus {
    /// −1 no fix, 0 fix, 1 SBAS fix, 2 GBAS fix.
    pub status: i8,
    /// Bit mask: 1 GPS, 2 GLONASS, 4 COMPASS, 8 GALILEO.
    pub service: u16,
}

impl NavSatStatus {
    pub const STATUS_NO_FIX: i8 = -1;
    pub const STATUS_FIX: i8 = 0;
    pub const SERVICE_GPS: u16 = 1;
}

/// `sensor_msgs/msg/NavSatFix`: WGS-84 latitude and longitude, degrees; altitude above the
/// ellipsoid, m, positive up.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavSatFix {
    pub header: Header,
    pub status: NavSatStatus,
    pub latitude: f64,
    pub longitude: f64,
    pub altitude: f64,
    /// ENU, m², row-major.
    pub position_covariance: [f64; 9],
    /// 0 unknown, 1 approximated, 2 diagonal known, 3 known.
    pub position_covariance_type: u8,
}

impl Message for NavSatFix {
    const TYPE_NAME: &'static str = "sensor_msgs/msg/NavSatFix";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.i8(self.status.status);
        w.u16(self.status.service);
        w.f64(self.latitude);
        w.f64(self.longitude);
        w.f64(self.altitude);
        w.f64_array(&self.position_covariance);
        w.u8(self.position_covariance_type);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(NavSatFix {
            header: Header::read(r)?,
            status: NavSatStatus {
                status: r.i8("status.status")?,
                service: r.u16("status.service")?,
            },
            latitude: r.f64("latitude")?,
            longitude: r.f64("longitude")?,
            altitude: r.f64("altitude")?,
            position_covariance: r.f64_array("position_covariance")?,
            position_covariance_type: r.u8("position_covariance_type")?,
        })
    }
}

/// `sensor_msgs/msg/FluidPressure`: absolute pressure, Pa.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FluidPressure {
    pub header: Header,
    pub fluid_pressure: f64,
    /// Pa²; 0 unknown.
    pub variance: f64,
}

impl Message for FluidPressure {
    const TYPE_NAME: &'static str = "sensor_msgs/msg/FluidPressure";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.f64(self.fluid_pressure);
        w.f64(self.variance);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(FluidPressure {
            header: Header::read(r)?,
            fluid_pressure: r.f64("fluid_pressure")?,
            variance: r.f64("variance")?,
        })
    }
}

/// `geometry_msgs/msg/PointStamped`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointStamped {
    pub header: Header,
    pub point: Vector3,
}

impl Message for PointStamped {
    const TYPE_NAME: &'static str = "geometry_msgs/msg/PointStamped";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        write_v3(w, &self.point);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(PointStamped {
            header: Header::read(r)?,
            point: read_v3(r, "point")?,
        })
    }
}

/// `geometry_msgs/msg/TwistWithCovariance`: linear (m/s) and angular (rad/s) velocity, and
/// their 6×6 covariance, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistWithCovariance {
    pub linear: Vector3,
    pub angular: Vector3,
    pub covariance: [f64; 36],
}

impl Default for TwistWithCovariance {
    fn default() -> Self {
        TwistWithCovariance {
            linear: [0.0; 3],
            angular: [0.0; 3],
            covariance: [0.0; 36],
        }
    }
}

impl TwistWithCovariance {
    fn write(&self, w: &mut Writer<'_>) {
        write_v3(w, &self.linear);
        write_v3(w, &self.angular);
        w.f64_array(&self.covariance);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(TwistWithCovariance {
            linear: read_v3(r, "twist.linear")?,
            angular: read_v3(r, "twist.angular")?,
            covariance: r.f64_array("twist.covariance")?,
        })
    }
}

/// `geometry_msgs/msg/TwistWithCovarianceStamped`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TwistWithCovarianceStamped {
    pub header: Header,
    pub twist: TwistWithCovariance,
}

impl Message for TwistWithCovarianceStamped {
    const TYPE_NAME: &'static str = "geometry_msgs/msg/TwistWithCovarianceStamped";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        self.twist.write(w);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(TwistWithCovarianceStamped {
            header: Header::read(r)?,
            twist: TwistWithCovariance::read(r)?,
        })
    }
}

/// `sensor_msgs/msg/Range`: one range reading, m. REP 117: +∞ is "no return within
/// `max_range`", −∞ "closer than `min_range`", NaN an erroneous reading.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Range {
    pub header: Header,
    /// 0 ultrasound, 1 infrared.
    pub radiation_type: u8,
    /// Full cone angle, rad.
    pub field_of_view: f32,
    pub min_range: f32,
    pub max_range: f32,
    pub range: f32,
    /// m²; 0 unknown.
    pub variance: f32,
}

impl Range {
    pub const ULTRASOUND: u8 = 0;
}

impl Message for Range {
    const TYPE_NAME: &'static str = "sensor_msgs/msg/Range";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.u8(self.radiation_type);
        w.f32(self.field_of_view);
        w.f32(self.min_range);
        w.f32(self.max_range);
        w.f32(self.range);
        w.f32(self.variance);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Range {
            header: Header::read(r)?,
            radiation_type: r.u8("radiation_type")?,
            field_of_view: r.f32("field_of_view")?,
            min_range: r.f32("min_range")?,
            max_range: r.f32("max_range")?,
            range: r.f32("range")?,
            variance: r.f32("variance")?,
        })
    }
}

/// `nav_msgs/msg/Odometry`: the pose of `child_frame_id` in `header.frame_id` and its twist in
/// `child_frame_id`, each with a 6×6 covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: Cow<'static, str>,
    pub position: Vector3,
    pub orientation: Quaternion,
    pub pose_covariance: [f64; 36],
    pub twist: TwistWithCovariance,
}

impl Default for Odometry {
    fn default() -> Self {
        Odometry {
            header: Header::default(),
            child_frame_id: Cow::Borrowed(""),
            position: [0.0; 3],
            orientation: [0.0, 0.0, 0.0, 1.0],
            pose_covariance: [0.0; 36],
            twist: TwistWithCovariance::default(),
        }
    }
}

impl Message for Odometry {
    const TYPE_NAME: &'static str = "nav_msgs/msg/Odometry";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.string(&self.child_frame_id);
        write_v3(w, &self.position);
        w.f64_array(&self.orientation);
        w.f64_array(&self.pose_covariance);
        self.twist.write(w);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Odometry {
            header: Header::read(r)?,
            child_frame_id: Cow::Owned(r.string("child_frame_id", MAX_NAME)?),
            position: read_v3(r, "pose.position")?,
            orientation: r.f64_array("pose.orientation")?,
            pose_covariance: r.f64_array("pose.covariance")?,
            twist: TwistWithCovariance::read(r)?,
        })
    }
}

/// `sensor_msgs/msg/JointState`: per named joint (here: per effector) a position (rad), a
/// velocity (rad/s) and an effort; each array is either empty (not given) or as long as `name`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointState {
    pub header: Header,
    pub name: Vec<String>,
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub effort: Vec<f64>,
}

fn write_f64_seq(w: &mut Writer<'_>, v: &[f64]) {
    w.count(v.len());
    w.f64_array(v);
}

fn read_f64_seq(r: &mut Reader<'_>, what: &'static str) -> Result<Vec<f64>, CdrError> {
    let n = r.count(what, MAX_JOINTS, 8)?;
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(r.f64(what)?);
    }
    Ok(v)
}

impl Message for JointState {
    const TYPE_NAME: &'static str = "sensor_msgs/msg/JointState";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.count(self.name.len());
        for n in &self.name {
            w.string(n);
        }
        write_f64_seq(w, &self.position);
        write_f64_seq(w, &self.velocity);
        write_f64_seq(w, &self.effort);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        let header = Header::read(r)?;
        // A string is at least its 4-byte length and its NUL.
        let n = r.count("name", MAX_JOINTS, 5)?;
        let mut name = Vec::with_capacity(n);
        for _ in 0..n {
            name.push(r.string("name", MAX_NAME)?);
        }
        Ok(JointState {
            header,
            name,
            position: read_f64_seq(r, "position")?,
            velocity: read_f64_seq(r, "velocity")?,
            effort: read_f64_seq(r, "effort")?,
        })
    }
}

/// `rosgraph_msgs/msg/Clock`: the simulated time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Clock {
    pub clock: Time,
}

impl Message for Clock {
    const TYPE_NAME: &'static str = "rosgraph_msgs/msg/Clock";
    fn write(&self, w: &mut Writer<'_>) {
        self.clock.write(w);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Clock {
            clock: Time::read(r)?,
        })
    }
}

/// `diagnostic_msgs/msg/KeyValue`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct KeyValue {
    pub key: String,
    pub value: String,
}

/// `diagnostic_msgs/msg/DiagnosticStatus`: one component's health. `level` is one of
/// [`DiagnosticStatus::OK`], `WARN`, `ERROR`, `STALE` (a ROS `byte`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DiagnosticStatus {
    pub level: u8,
    pub name: String,
    pub message: String,
    pub hardware_id: String,
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    pub const OK: u8 = 0;
    pub const WARN: u8 = 1;
    pub const ERROR: u8 = 2;
    pub const STALE: u8 = 3;
}

/// Most statuses one `DiagnosticArray` may carry, and most key/values in one status.
pub const MAX_STATUSES: usize = MAX_JOINTS;
/// Longest status message, hardware id, key or value accepted, bytes.
pub const MAX_TEXT: usize = 1024;

/// `diagnostic_msgs/msg/DiagnosticArray`: the health of several components at one time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiagnosticArray {
    pub header: Header,
    pub status: Vec<DiagnosticStatus>,
}

impl Message for DiagnosticArray {
    const TYPE_NAME: &'static str = "diagnostic_msgs/msg/DiagnosticArray";
    fn write(&self, w: &mut Writer<'_>) {
        self.header.write(w);
        w.count(self.status.len());
        for s in &self.status {
            w.u8(s.level);
            w.string(&s.name);
            w.string(&s.message);
            w.string(&s.hardware_id);
            w.count(s.values.len());
            for kv in &s.values {
                w.string(&kv.key);
                w.string(&kv.value);
            }
        }
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        let header = Header::read(r)?;
        // A status is at least its level, three empty strings (5 bytes each) and a count.
        let n = r.count("status", MAX_STATUSES, 20)?;
        let mut status = Vec::with_capacity(n);
        for _ in 0..n {
            let level = r.u8("status.level")?;
            let name = r.string("status.name", MAX_NAME)?;
            let message = r.string("status.message", MAX_TEXT)?;
            let hardware_id = r.string("status.hardware_id", MAX_TEXT)?;
            let k = r.count("status.values", MAX_STATUSES, 10)?;
            let mut values = Vec::with_capacity(k);
            for _ in 0..k {
                values.push(KeyValue {
                    key: r.string("status.values.key", MAX_TEXT)?,
                    value: r.string("status.values.value", MAX_TEXT)?,
                });
            }
            status.push(DiagnosticStatus {
                level,
                name,
                message,
                hardware_id,
                values,
            });
        }
        Ok(DiagnosticArray { header, status })
    }
}

/// `std_msgs/msg/Bool`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Bool {
    pub data: bool,
}

impl Message for Bool {
    const TYPE_NAME: &'static str = "std_msgs/msg/Bool";
    fn write(&self, w: &mut Writer<'_>) {
        w.bool(self.data);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Bool {
            data: r.bool("data")?,
        })
    }
}

/// Most values one `Float64MultiArray` may carry, and most dimensions in its layout.
pub const MAX_ARRAY: usize = 1024;
pub const MAX_DIMENSIONS: usize = 8;

/// `std_msgs/msg/MultiArrayDimension`: one dimension of a multi-array's layout.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct MultiArrayDimension {
    pub label: Cow<'static, str>,
    pub size: u32,
    pub stride: u32,
}

/// `std_msgs/msg/Float64MultiArray`: doubles with a layout (`dim`, `data_offset`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Float64MultiArray {
    pub dim: Vec<MultiArrayDimension>,
    pub data_offset: u32,
    pub data: Vec<f64>,
}

impl Message for Float64MultiArray {
    const TYPE_NAME: &'static str = "std_msgs/msg/Float64MultiArray";
    fn write(&self, w: &mut Writer<'_>) {
        w.count(self.dim.len());
        for d in &self.dim {
            w.string(&d.label);
            w.u32(d.size);
            w.u32(d.stride);
        }
        w.u32(self.data_offset);
        w.count(self.data.len());
        w.f64_array(&self.data);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        // A dimension is at least its label's length and NUL (5 bytes) and two u32s.
        let n = r.count("layout.dim", MAX_DIMENSIONS, 13)?;
        let mut dim = Vec::with_capacity(n);
        for _ in 0..n {
            dim.push(MultiArrayDimension {
                label: Cow::Owned(r.string("layout.dim.label", MAX_NAME)?),
                size: r.u32("layout.dim.size")?,
                stride: r.u32("layout.dim.stride")?,
            });
        }
        let data_offset = r.u32("layout.data_offset")?;
        let n = r.count("data", MAX_ARRAY, 8)?;
        let mut data = Vec::with_capacity(n);
        for _ in 0..n {
            data.push(r.f64("data")?);
        }
        Ok(Float64MultiArray {
            dim,
            data_offset,
            data,
        })
    }
}

#[cfg(test)]
#[path = "msg_tests.rs"]
mod tests;
