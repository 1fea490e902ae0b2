//! `rmw_zenoh`'s wire conventions (its `docs/design.md`), so that a ROS 2 system running
//! `rmw_zenoh_cpp` sees Seahelm's publishers and subscriptions and they see its:
//!
//! - a topic's data travel on the key expression `<domain>/<topic>/<dds type>/<type hash>`,
//!   the topic without its leading `/`, the type in its DDS spelling
//!   (`sensor_msgs::msg::dds_::Imu_`), the hash `RIHS01_…` ([`crate::type_hash`]);
//! - each sample carries a 33-byte attachment: the publisher's sequence number (i64, LE), the
//!   source timestamp (ns since the UNIX epoch, i64, LE), the GID's length (one byte, 16) and
//!   the publisher's 16-byte GID ([`Attachment`]);
//! - each node, publisher and subscription holds a liveliness token
//!   `@ros2_lv/<domain>/<session id>/<node id>/<entity id>/<kind>/<enclave>/<namespace>/<node>`
//!   (+ `/<topic>/<dds type>/<type hash>/<qos>` for a publisher or a subscription), names
//!   mangled with `/` → `%` ([`LivelinessToken`]); ROS's graph tools list what these say.

use sha2::{Digest, Sha256};

pub use seahelm_common::link_names::{check_node, check_topic, is_token, NameError};

/// `sensor_msgs/msg/Imu` → `sensor_msgs::msg::dds_::Imu_`, the spelling `rmw_zenoh` puts in
/// its keys.
pub fn dds_type_name(type_name: &str) -> Result<String, NameError> {
    let err = || NameError::Type(type_name.to_string());
    let mut parts = type_name.split('/');
    let (Some(package), Some("msg"), Some(name), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(err());
    };
    if !is_token(package) || !is_token(name) {
        return Err(err());
    }
    Ok(format!("{package}::msg::dds_::{name}_"))
}

/// The key expression a topic's samples travel on.
pub fn data_key(
    domain: u32,
    topic: &str,
    type_name: &str,
    type_hash: &str,
) -> Result<String, NameError> {
    check_topic(topic)?;
    Ok(format!(
        "{domain}/{}/{}/{type_hash}",
        &topic[1..],
        dds_type_name(type_name)?
    ))
}

/// `/` → `%`, as `rmw_zenoh` writes names inside a liveliness token (an empty name is `%`).
pub fn mangle(name: &str) -> String {
    if name.is_empty() {
        "%".to_string()
    } else {
        name.replace('/', "%")
    }
}

/// The sequence number, source timestamp and publisher GID of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Attachment {
    /// Counts the publisher's samples from 1.
    pub sequence_number: i64,
    /// When the sample was published, ns since the UNIX epoch (the sender's clock).
    pub source_timestamp_ns: i64,
    pub gid: Gid,
}

/// Bytes of an encoded [`Attachment`].
pub const ATTACHMENT_LEN: usize = 8 + 8 + 1 + GID_LEN;

/// Why an attachment could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AttachmentError {
    #[error("the attachment is {0} bytes; rmw_zenoh's is {ATTACHMENT_LEN}")]
    Length(usize),
    #[error("the attachment's GID length is {0}; rmw_zenoh's GIDs are {GID_LEN} bytes")]
    GidLength(u8),
}

impl Attachment {
    pub fn encode(&self) -> [u8; ATTACHMENT_LEN] {
        let mut out = [0u8; ATTACHMENT_LEN];
        out[..8].copy_from_slice(&self.sequence_number.to_le_bytes());
        out[8..16].copy_from_slice(&self.source_timestamp_ns.to_le_bytes());
        out[16] = GID_LEN as u8;
        out[17..].copy_from_slice(&self.gid.0);
        out
    }

    pub fn decode(bytes: &[u8]) -> Result<Attachment, AttachmentError> {
        if bytes.len() != ATTACHMENT_LEN {
            return Err(AttachmentError::Length(bytes.len()));
        }
        if usize::from(bytes[16]) != GID_LEN {
            return Err(AttachmentError::GidLength(bytes[16]));
        }
        let mut i64_at = [0u8; 8];
        i64_at.copy_from_slice(&bytes[..8]);
        let sequence_number = i64::from_le_bytes(i64_at);
        i64_at.copy_from_slice(&bytes[8..16]);
        let source_timestamp_ns = i64::from_le_bytes(i64_at);
        let mut gid = [0u8; GID_LEN];
        gid.copy_from_slice(&bytes[17..]);
        Ok(Attachment {
            sequence_number,
            source_timestamp_ns,
            gid: Gid(gid),
        })
    }
}

/// Bytes of a GID.
pub const GID_LEN: usize = 16;

/// A publisher's global id: 16 bytes, unique in the ROS graph. Seahelm derives it from the
/// publisher's liveliness token (the first 16 bytes of its SHA-256), which is unique because
/// the token holds the session id and the entity id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Gid(pub [u8; GID_LEN]);

impl Gid {
    pub fn of_token(token_key: &str) -> Gid {
        let d = Sha256::digest(token_key.as_bytes());
        let mut g = [0u8; GID_LEN];
        g.copy_from_slice(&d[..GID_LEN]);
        Gid(g)
    }
}

/// ROS 2 QoS reliability (`rmw_qos_reliability_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reliability {
    Reliable = 1,
    BestEffort = 2,
}

/// ROS 2 QoS durability (`rmw_qos_durability_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    TransientLocal = 1,
    Volatile = 2,
}

/// ROS 2 QoS history (`rmw_qos_history_policy_e`) with its depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum History {
    KeepLast(u32),
    KeepAll,
}

/// The QoS of a publisher or subscription, as far as the link uses it (deadline, lifespan and
/// liveliness are ROS's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    pub reliability: Reliability,
    pub durability: Durability,
    pub history: History,
}

impl Qos {
    /// ROS's default profile with a depth: reliable, volatile, keep last `depth`.
    pub const fn reliable(depth: u32) -> Qos {
        Qos {
            reliability: Reliability::Reliable,
            durability: Durability::Volatile,
            history: History::KeepLast(depth),
        }
    }

    /// `rmw_zenoh`'s compact form in a liveliness token:
    /// `<reliability>:<durability>:<history>,<depth>:<deadline s>,<ns>:<lifespan s>,<ns>:<liveliness>,<lease s>,<ns>`,
    /// each policy left empty when it is ROS's default (reliable, volatile, keep last), so
    /// ROS's default profile of depth 10 is `::,10:,:,:,,`.
    pub fn to_key(&self) -> String {
        let r = match self.reliability {
            Reliability::Reliable => String::new(),
            other => (other as u8).to_string(),
        };
        let d = match self.durability {
            Durability::Volatile => String::new(),
            other => (other as u8).to_string(),
        };
        let (h, depth) = match self.history {
            History::KeepLast(n) => (String::new(), n.to_string()),
            History::KeepAll => ("2".to_string(), String::new()),
        };
        format!("{r}:{d}:{h},{depth}:,:,:,,")
    }
}

/// What a liveliness token stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntityKind {
    Node,
    Publisher,
    Subscription,
}

impl EntityKind {
    fn code(self) -> &'static str {
        match self {
            EntityKind::Node => "NN",
            EntityKind::Publisher => "MP",
            EntityKind::Subscription => "MS",
        }
    }
}

/// The topic part of a publisher's or subscription's token.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    pub topic: String,
    pub type_name: String,
    pub type_hash: String,
    pub qos: Qos,
}

/// One liveliness token: who holds it and, for a publisher or subscription, on what topic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LivelinessToken {
    pub domain: u32,
    /// The Zenoh session id, lower-case hex.
    pub session_id: String,
    pub node_id: u32,
    /// The node's own id for a node's token.
    pub entity_id: u32,
    pub kind: EntityKind,
    /// `/`-separated; empty for none (mangled to `%`).
    pub enclave: String,
    /// `/` for the root namespace (mangled to `%`).
    pub namespace: String,
    pub node: String,
    pub topic: Option<TopicInfo>,
}

impl LivelinessToken {
    /// The token's key expression. A publisher or subscription without its topic, or a node
    /// with one, is an error of the caller's; names are checked.
    pub fn key(&self) -> Result<String, NameError> {
        check_node(&self.node)?;
        let namespace = if self.namespace == "/" {
            ""
        } else {
            self.namespace.as_str()
        };
        let mut key = format!(
            "@ros2_lv/{}/{}/{}/{}/{}/{}/{}/{}",
            self.domain,
            self.session_id,
            self.node_id,
            self.entity_id,
            self.kind.code(),
            mangle(&self.enclave),
            mangle(namespace),
            self.node
        );
        if let Some(t) = &self.topic {
            check_topic(&t.topic)?;
            key.push_str(&format!(
                "/{}/{}/{}/{}",
                mangle(&t.topic),
                dds_type_name(&t.type_name)?,
                t.type_hash,
                t.qos.to_key()
            ));
        }
        Ok(key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STRING_HASH: &str =
        "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18";

    #[test]
    fn data_keys_are_the_design_docs_examples() {
        // rmw_zenoh's docs/design.md: `chatter`, and `chatter` in the namespace `/robot1`.
        assert_eq!(
            data_key(0, "/chatter", "std_msgs/msg/String", STRING_HASH).unwrap(),
            format!("0/chatter/std_msgs::msg::dds_::String_/{STRING_HASH}")
        );
        assert_eq!(
            data_key(0, "/robot1/chatter", "std_msgs/msg/String", STRING_HASH).unwrap(),
            format!("0/robot1/chatter/std_msgs::msg::dds_::String_/{STRING_HASH}")
        );
        let imu = crate::type_hash::of("sensor_msgs/msg/Imu").unwrap();
        assert_eq!(
            data_key(7, "/seahelm/imu", "sensor_msgs/msg/Imu", &imu).unwrap(),
            format!("7/seahelm/imu/sensor_msgs::msg::dds_::Imu_/{imu}")
        );
    }

    #[test]
    fn liveliness_tokens_are_the_design_docs_examples() {
        // docs/design.md: the `listener` node, its subscription and the `talker`'s publisher.
        let node = LivelinessToken {
            domain: 2,
            session_id: "aac3178e146ba6f1fc6e6a4085e77f21".into(),
            node_id: 0,
            entity_id: 0,
            kind: EntityKind::Node,
            enclave: String::new(),
            namespace: "/".into(),
            node: "listener".into(),
            topic: None,
        };
        assert_eq!(
            node.key().unwrap(),
            "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/0/NN/%/%/listener"
        );
        let sub = LivelinessToken {
            entity_id: 10,
            kind: EntityKind::Subscription,
            topic: Some(TopicInfo {
                topic: "/chatter".into(),
                type_name: "std_msgs/msg/String".into(),
                type_hash: STRING_HASH.into(),
                qos: Qos::reliable(10),
            }),
            ..node.clone()
        };
        assert_eq!(
            sub.key().unwrap(),
            format!(
                "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/10/MS/%/%/listener/%chatter/\
                 std_msgs::msg::dds_::String_/{STRING_HASH}/::,10:,:,:,,"
            )
        );
        let publisher = LivelinessToken {
            session_id: "8b20917502ee955ac4476e0266340d5c".into(),
            entity_id: 10,
            kind: EntityKind::Publisher,
            node: "talker".into(),
            topic: Some(TopicInfo {
                topic: "/chatter".into(),
                type_name: "std_msgs/msg/String".into(),
                type_hash: STRING_HASH.into(),
                qos: Qos::reliable(7),
            }),
            ..node
        };
        assert_eq!(
            publisher.key().unwrap(),
            format!(
                "@ros2_lv/2/8b20917502ee955ac4476e0266340d5c/0/10/MP/%/%/talker/%chatter/\
                 std_msgs::msg::dds_::String_/{STRING_HASH}/::,7:,:,:,,"
            )
        );
    }

    #[test]
    fn a_namespace_is_mangled_into_the_token() {
        let t = LivelinessToken {
            domain: 0,
            session_id: "ab".into(),
            node_id: 1,
            entity_id: 3,
            kind: EntityKind::Publisher,
            enclave: String::new(),
            namespace: "/auv1".into(),
            node: "seahelm".into(),
            topic: Some(TopicInfo {
                topic: "/auv1/effectors/command".into(),
                type_name: "sensor_msgs/msg/JointState".into(),
                type_hash: "RIHS01_x".into(),
                qos: Qos {
                    reliability: Reliability::BestEffort,
                    durability: Durability::TransientLocal,
                    history: History::KeepLast(1),
                },
            }),
        };
        assert_eq!(
            t.key().unwrap(),
            "@ros2_lv/0/ab/1/3/MP/%/%auv1/seahelm/%auv1%effectors%command/\
             sensor_msgs::msg::dds_::JointState_/RIHS01_x/2:1:,1:,:,:,,"
        );
    }

    #[test]
    fn the_attachment_is_33_bytes_little_endian() {
        let a = Attachment {
            sequence_number: 1,
            source_timestamp_ns: 1_700_000_000_123_456_789,
            gid: Gid([0xab; 16]),
        };
        let b = a.encode();
        assert_eq!(b.len(), 33);
        assert_eq!(&b[..8], &[1, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(&b[8..16], &1_700_000_000_123_456_789i64.to_le_bytes());
        assert_eq!(b[16], 16);
        assert_eq!(&b[17..], &[0xab; 16]);
        assert_eq!(Attachment::decode(&b).unwrap(), a);
        assert_eq!(
            Attachment::decode(&b[..32]),
            Err(AttachmentError::Length(32))
        );
        let mut bad = b;
        bad[16] = 8;
        assert_eq!(Attachment::decode(&bad), Err(AttachmentError::GidLength(8)));
    }

    #[test]
    fn bad_names_are_refused_by_name() {
        for t in ["chatter", "/", "/a//b", "/1a", "/a b", "/a/", "/a__b"] {
            assert_eq!(check_topic(t), Err(NameError::Topic(t.into())), "{t}");
        }
        check_topic("/seahelm/dvl/twist").unwrap();
        assert!(dds_type_name("sensor_msgs/Imu").is_err());
        assert!(dds_type_name("sensor_msgs/srv/Imu").is_err());
        assert!(check_node("9lives").is_err());
    }

    #[test]
    fn gids_differ_between_tokens() {
        assert_ne!(Gid::of_token("a"), Gid::of_token("b"));
        assert_eq!(Gid::of_token("a"), Gid::of_token("a"));
    }
}
