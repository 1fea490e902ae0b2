//! ROS 2 type descriptions and their `RIHS01_…` hashes (REP-2011), which `rmw_zenoh` puts in
//! every key expression and liveliness token: a subscriber only meets a publisher whose type
//! has the same hash.
//!
//! The hash is the SHA-256 of one line of JSON: the type's description (its name and, per
//! field, the name, the type id of `type_description_interfaces/msg/FieldType`, the array
//! capacity, the string capacity and the nested type's name), followed by the descriptions of
//! every type it references, sorted by name; written with `", "` and `": "` as separators and no
//! default values. The tests check the result against the hashes ROS 2 Jazzy generates for the
//! same types, so a Seahelm type declared here gets the hash ROS would give it.

use sha2::{Digest, Sha256};

/// `type_description_interfaces/msg/FieldType` ids used here.
pub mod field_type {
    pub const NESTED_TYPE: u8 = 1;
    pub const INT8: u8 = 2;
    pub const UINT8: u8 = 3;
    pub const UINT16: u8 = 5;
    pub const INT32: u8 = 6;
    pub const UINT32: u8 = 7;
    pub const FLOAT: u8 = 10;
    pub const DOUBLE: u8 = 11;
    pub const BOOLEAN: u8 = 15;
    pub const BYTE: u8 = 16;
    pub const STRING: u8 = 17;
    /// Added to an element type's id for a fixed-size array.
    pub const ARRAY: u8 = 48;
    /// Added to an element type's id for an unbounded sequence.
    pub const UNBOUNDED_SEQUENCE: u8 = 144;
}

/// One field of a type description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    pub name: &'static str,
    pub type_id: u8,
    /// The length of a fixed-size array; 0 otherwise.
    pub capacity: u64,
    /// `package/msg/Name` of a nested type (or array of them); empty otherwise.
    pub nested_type_name: &'static str,
}

const fn basic(name: &'static str, type_id: u8) -> Field {
    Field {
        name,
        type_id,
        capacity: 0,
        nested_type_name: "",
    }
}

const fn array(name: &'static str, type_id: u8, capacity: u64) -> Field {
    Field {
        name,
        type_id: type_id + field_type::ARRAY,
        capacity,
        nested_type_name: "",
    }
}

const fn sequence(name: &'static str, type_id: u8) -> Field {
    Field {
        name,
        type_id: type_id + field_type::UNBOUNDED_SEQUENCE,
        capacity: 0,
        nested_type_name: "",
    }
}

const fn nested(name: &'static str, type_name: &'static str) -> Field {
    Field {
        name,
        type_id: field_type::NESTED_TYPE,
        capacity: 0,
        nested_type_name: type_name,
    }
}

const fn nested_sequence(name: &'static str, type_name: &'static str) -> Field {
    Field {
        name,
        type_id: field_type::NESTED_TYPE + field_type::UNBOUNDED_SEQUENCE,
        capacity: 0,
        nested_type_name: type_name,
    }
}

/// One type: its name and its fields, in declaration order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TypeDescription {
    pub type_name: &'static str,
    pub fields: &'static [Field],
}

use field_type::{BOOLEAN, BYTE, DOUBLE, FLOAT, INT32, INT8, STRING, UINT16, UINT32, UINT8};

const TIME: &str = "builtin_interfaces/msg/Time";
const HEADER: &str = "std_msgs/msg/Header";
const VECTOR3: &str = "geometry_msgs/msg/Vector3";
const POINT: &str = "geometry_msgs/msg/Point";
const QUATERNION: &str = "geometry_msgs/msg/Quaternion";
const POSE: &str = "geometry_msgs/msg/Pose";
const POSE_COV: &str = "geometry_msgs/msg/PoseWithCovariance";
const TWIST: &str = "geometry_msgs/msg/Twist";
const TWIST_COV: &str = "geometry_msgs/msg/TwistWithCovariance";
const NAV_SAT_STATUS: &str = "sensor_msgs/msg/NavSatStatus";
const MULTI_ARRAY_DIMENSION: &str = "std_msgs/msg/MultiArrayDimension";
const MULTI_ARRAY_LAYOUT: &str = "std_msgs/msg/MultiArrayLayout";
const KEY_VALUE: &str = "diagnostic_msgs/msg/KeyValue";
const DIAGNOSTIC_STATUS: &str = "diagnostic_msgs/msg/DiagnosticStatus";

/// Every type the link uses, and every type they reference.
pub const TYPES: &[TypeDescription] = &[
    TypeDescription {
        type_name: TIME,
        fields: &[basic("sec", INT32), basic("nanosec", UINT32)],
    },
    TypeDescription {
        type_name: HEADER,
        fields: &[nested("stamp", TIME), basic("frame_id", STRING)],
    },
    TypeDescription {
        type_name: VECTOR3,
        fields: &[basic("x", DOUBLE), basic("y", DOUBLE), basic("z", DOUBLE)],
    },
    TypeDescription {
        type_name: POINT,
        fields: &[basic("x", DOUBLE), basic("y", DOUBLE), basic("z", DOUBLE)],
    },
    TypeDescription {
        type_name: QUATERNION,
        fields: &[
            basic("x", DOUBLE),
            basic("y", DOUBLE),
            basic("z", DOUBLE),
            basic("w", DOUBLE),
        ],
    },
    TypeDescription {
        type_name: POSE,
        fields: &[nested("position", POINT), nested("orientation", QUATERNION)],
    },
    TypeDescription {
        type_name: POSE_COV,
        fields: &[nested("pose", POSE), array("covariance", DOUBLE, 36)],
    },
    TypeDescription {
        type_name: TWIST,
        fields: &[nested("linear", VECTOR3), nested("angular", VECTOR3)],
    },
    TypeDescription {
        type_name: TWIST_COV,
        fields: &[nested("twist", TWIST), array("covariance", DOUBLE, 36)],
    },
    TypeDescription {
        type_name: "geometry_msgs/msg/TwistWithCovarianceStamped",
        fields: &[nested("header", HEADER), nested("twist", TWIST_COV)],
    },
    TypeDescription {
        type_name: "geometry_msgs/msg/PointStamped",
        fields: &[nested("header", HEADER), nested("point", POINT)],
    },
    TypeDescription {
        type_name: "nav_msgs/msg/Odometry",
        fields: &[
            nested("header", HEADER),
            basic("child_frame_id", STRING),
            nested("pose", POSE_COV),
            nested("twist", TWIST_COV),
        ],
    },
    TypeDescription {
        type_name: "sensor_msgs/msg/Imu",
        fields: &[
            nested("header", HEADER),
            nested("orientation", QUATERNION),
            array("orientation_covariance", DOUBLE, 9),
            nested("angular_velocity", VECTOR3),
            array("angular_velocity_covariance", DOUBLE, 9),
            nested("linear_acceleration", VECTOR3),
            array("linear_acceleration_covariance", DOUBLE, 9),
        ],
    },
    TypeDescription {
        type_name: NAV_SAT_STATUS,
        fields: &[basic("status", INT8), basic("service", UINT16)],
    },
    TypeDescription {
        type_name: "sensor_msgs/msg/NavSatFix",
        fields: &[
            nested("header", HEADER),
            nested("status", NAV_SAT_STATUS),
            basic("latitude", DOUBLE),
            basic("longitude", DOUBLE),
            basic("altitude", DOUBLE),
            array("position_covariance", DOUBLE, 9),
            basic("position_covariance_type", UINT8),
        ],
    },
    TypeDescription {
        type_name: "sensor_msgs/msg/FluidPressure",
        fields: &[
            nested("header", HEADER),
            basic("fluid_pressure", DOUBLE),
            basic("variance", DOUBLE),
        ],
    },
    TypeDescription {
        type_name: "sensor_msgs/msg/Range",
        fields: &[
            nested("header", HEADER),
            basic("radiation_type", UINT8),
            basic("field_of_view", FLOAT),
            basic("min_range", FLOAT),
            basic("max_range", FLOAT),
            basic("range", FLOAT),
            basic("variance", FLOAT),
        ],
    },
    TypeDescription {
        type_name: "sensor_msgs/msg/JointState",
        fields: &[
            nested("header", HEADER),
            sequence("name", STRING),
            sequence("position", DOUBLE),
            sequence("velocity", DOUBLE),
            sequence("effort", DOUBLE),
        ],
    },
    TypeDescription {
        type_name: KEY_VALUE,
        fields: &[basic("key", STRING), basic("value", STRING)],
    },
    TypeDescription {
        type_name: DIAGNOSTIC_STATUS,
        fields: &[
            basic("level", BYTE),
            basic("name", STRING),
            basic("message", STRING),
            basic("hardware_id", STRING),
            nested_sequence("values", KEY_VALUE),
        ],
    },
    TypeDescription {
        type_name: "diagnostic_msgs/msg/DiagnosticArray",
        fields: &[
            nested("header", HEADER),
            nested_sequence("status", DIAGNOSTIC_STATUS),
        ],
    },
    TypeDescription {
        type_name: "rosgraph_msgs/msg/Clock",
        fields: &[nested("clock", TIME)],
    },
    TypeDescription {
        type_name: "std_msgs/msg/Bool",
        fields: &[basic("data", BOOLEAN)],
    },
    TypeDescription {
        type_name: MULTI_ARRAY_DIMENSION,
        fields: &[
            basic("label", STRING),
            basic("size", UINT32),
            basic("stride", UINT32),
        ],
    },
    TypeDescription {
        type_name: MULTI_ARRAY_LAYOUT,
        fields: &[
            nested_sequence("dim", MULTI_ARRAY_DIMENSION),
            basic("data_offset", UINT32),
        ],
    },
    TypeDescription {
        type_name: "std_msgs/msg/Float64MultiArray",
        fields: &[
            nested("layout", MULTI_ARRAY_LAYOUT),
            sequence("data", DOUBLE),
        ],
    },
];

/// Why a hash could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TypeHashError {
    #[error("no description of the ROS 2 type `{0}`")]
    Unknown(String),
}

fn find<'a>(
    types: &'a [TypeDescription],
    name: &str,
) -> Result<&'a TypeDescription, TypeHashError> {
    types
        .iter()
        .find(|t| t.type_name == name)
        .ok_or_else(|| TypeHashError::Unknown(name.to_string()))
}

fn write_json(t: &TypeDescription, out: &mut String) {
    out.push_str("{\"type_name\": \"");
    out.push_str(t.type_name);
    out.push_str("\", \"fields\": [");
    for (i, f) in t.fields.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str(&format!(
            "{{\"name\": \"{}\", \"type\": {{\"type_id\": {}, \"capacity\": {}, \
             \"string_capacity\": 0, \"nested_type_name\": \"{}\"}}}}",
            f.name, f.type_id, f.capacity, f.nested_type_name
        ));
    }
    out.push_str("]}");
}

/// The JSON REP-2011 hashes for `type_name`, described in `types`.
pub fn hashable_json(types: &[TypeDescription], type_name: &str) -> Result<String, TypeHashError> {
    let top = find(types, type_name)?;
    let mut referenced: Vec<&str> = Vec::new();
    let mut queue: Vec<&str> = top
        .fields
        .iter()
        .map(|f| f.nested_type_name)
        .filter(|n| !n.is_empty())
        .collect();
    while let Some(n) = queue.pop() {
        if !referenced.contains(&n) {
            referenced.push(n);
            queue.extend(
                find(types, n)?
                    .fields
                    .iter()
                    .map(|f| f.nested_type_name)
                    .filter(|n| !n.is_empty()),
            );
        }
    }
    referenced.sort_unstable();
    let mut out = String::from("{\"type_description\": ");
    write_json(top, &mut out);
    out.push_str(", \"referenced_type_descriptions\": [");
    for (i, n) in referenced.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_json(find(types, n)?, &mut out);
    }
    out.push_str("]}");
    Ok(out)
}

/// `RIHS01_` and the SHA-256 of [`hashable_json`], in lower-case hex.
pub fn rihs01(types: &[TypeDescription], type_name: &str) -> Result<String, TypeHashError> {
    let digest = Sha256::digest(hashable_json(types, type_name)?.as_bytes());
    let mut s = String::from("RIHS01_");
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    Ok(s)
}

/// The hash of one of the link's types ([`TYPES`]).
pub fn of(type_name: &str) -> Result<String, TypeHashError> {
    rihs01(TYPES, type_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hashes ROS 2 Jazzy's `rosidl_generator_type_description` writes for these types
    /// (in the generated `*__description.c`, `*__struct.h` and `*.json` files). Jazzy's
    /// `Range` ends with a `variance` field that older releases lack: its hash pins that too.
    const JAZZY: &[(&str, &str)] = &[
        (
            "builtin_interfaces/msg/Time",
            "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
        ),
        (
            "geometry_msgs/msg/Point",
            "RIHS01_6963084842a9b04494d6b2941d11444708d892da2f4b09843b9c43f42a7f6881",
        ),
        (
            "geometry_msgs/msg/PointStamped",
            "RIHS01_4c0296af86e01e562e9e0405d138a01537247580076c58ea38d7923ac1045897",
        ),
        (
            "geometry_msgs/msg/TwistWithCovarianceStamped",
            "RIHS01_77b67434531e6529b7a0091357b186b6ebdb17fd9ffd3e0c7ce9d3fb11a44563",
        ),
        (
            "sensor_msgs/msg/Imu",
            "RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b",
        ),
        (
            "nav_msgs/msg/Odometry",
            "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0",
        ),
        (
            "sensor_msgs/msg/NavSatFix",
            "RIHS01_62223ab3fe210a15976021da7afddc9e200dc9ec75231c1b6a557fc598a65404",
        ),
        (
            "sensor_msgs/msg/FluidPressure",
            "RIHS01_22dfb2b145a0bd5a31a1ac3882a1b32148b51d9b2f3bab250290d66f3595bc32",
        ),
        (
            "sensor_msgs/msg/Range",
            "RIHS01_b42b62562e93cbfe9d42b82fe5994dfa3d63d7d5c90a317981703f7388adff3a",
        ),
        (
            "sensor_msgs/msg/JointState",
            "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e",
        ),
        // diagnostic_msgs: as `rosbags` (0.11.9) computes them for its Jazzy type store,
        // which gives the Jazzy hashes above for the other types.
        (
            "diagnostic_msgs/msg/KeyValue",
            "RIHS01_d68081eaa540288c5440753baecef0c4e16e81a5f78ad68902ded5100413bb42",
        ),
        (
            "diagnostic_msgs/msg/DiagnosticStatus",
            "RIHS01_b0e3e692ea2d54a8af2f4ef1930e81556a2db55216b771f8a7d2724ed47bf0e4",
        ),
        (
            "diagnostic_msgs/msg/DiagnosticArray",
            "RIHS01_5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e",
        ),
        (
            "rosgraph_msgs/msg/Clock",
            "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564",
        ),
        (
            "std_msgs/msg/Bool",
            "RIHS01_feb91e995ff9ebd09c0cb3d2aed18b11077585839fb5db80193b62d74528f6c9",
        ),
        (
            "std_msgs/msg/Float64MultiArray",
            "RIHS01_1025ddc6b9552d191f89ef1a8d2f60f3d373e28b283d8891ddcc974e8c55397f",
        ),
    ];

    #[test]
    fn the_computed_hashes_are_ros_2_jazzys() {
        let mut wrong = Vec::new();
        for &(name, expected) in JAZZY {
            let got = of(name).unwrap();
            if got != expected {
                wrong.push(format!("{name}: computed {got}, Jazzy has {expected}"));
            }
        }
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    #[test]
    fn the_json_is_rosidls_one_line_form() {
        assert_eq!(
            hashable_json(TYPES, "rosgraph_msgs/msg/Clock").unwrap(),
            "{\"type_description\": {\"type_name\": \"rosgraph_msgs/msg/Clock\", \"fields\": \
             [{\"name\": \"clock\", \"type\": {\"type_id\": 1, \"capacity\": 0, \
             \"string_capacity\": 0, \"nested_type_name\": \"builtin_interfaces/msg/Time\"}}]}, \
             \"referenced_type_descriptions\": [{\"type_name\": \"builtin_interfaces/msg/Time\", \
             \"fields\": [{\"name\": \"sec\", \"type\": {\"type_id\": 6, \"capacity\": 0, \
             \"string_capacity\": 0, \"nested_type_name\": \"\"}}, {\"name\": \"nanosec\", \
             \"type\": {\"type_id\": 7, \"capacity\": 0, \"string_capacity\": 0, \
             \"nested_type_name\": \"\"}}]}]}"
        );
    }

    #[test]
    fn every_message_type_of_the_link_has_a_description() {
        use crate::msg::{self, Message};
        for name in [
            msg::Imu::TYPE_NAME,
            msg::NavSatFix::TYPE_NAME,
            msg::FluidPressure::TYPE_NAME,
            msg::PointStamped::TYPE_NAME,
            msg::TwistWithCovarianceStamped::TYPE_NAME,
            msg::Range::TYPE_NAME,
            msg::Odometry::TYPE_NAME,
            msg::JointState::TYPE_NAME,
            msg::Clock::TYPE_NAME,
            msg::Bool::TYPE_NAME,
            msg::Float64MultiArray::TYPE_NAME,
        ] {
            assert!(of(name).unwrap().starts_with("RIHS01_"), "{name}");
        }
        assert_eq!(
            of("std_msgs/msg/String"),
            Err(TypeHashError::Unknown("std_msgs/msg/String".into()))
        );
    }
}
