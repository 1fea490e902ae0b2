//! One side of the link as a ROS 2 node on a Zenoh session: its options, its session, its
//! liveliness tokens and its publishers with `rmw_zenoh`'s attachment.

use crate::LinkError;
use seahelm_link::rmw::{self, Attachment, EntityKind, Gid, LivelinessToken, Qos, TopicInfo};
use seahelm_link::topics::Topic;
use seahelm_link::type_hash;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};
use zenoh::Wait;

/// `tcp/HOST:PORT`, checked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Endpoint(String);

impl Endpoint {
    pub fn parse(s: &str) -> Result<Endpoint, LinkError> {
        seahelm_common::link_names::check_endpoint(s)
            .map_err(|_| LinkError::Endpoint(s.to_string()))?;
        Ok(Endpoint(s.to_string()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Which side opens the TCP listener.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Listen,
    Connect,
}

/// Where and how a side joins the link.
#[derive(Debug, Clone)]
pub struct LinkOptions {
    pub endpoint: Endpoint,
    pub role: Role,
    /// ROS domain (as `ROS_DOMAIN_ID`).
    pub domain: u32,
    /// Prefix of every topic but `/clock`, e.g. `/seahelm`.
    pub prefix: String,
}

impl LinkOptions {
    pub fn new(endpoint: Endpoint, role: Role) -> LinkOptions {
        LinkOptions {
            endpoint,
            role,
            domain: 0,
            prefix: "/seahelm".to_string(),
        }
    }
}

/// A sample as it came off the link: its topic, payload and attachment.
pub(crate) struct Arrival {
    pub topic: Topic,
    pub payload: Vec<u8>,
    pub attachment: Option<Vec<u8>>,
}

/// Samples waiting for the side's own thread; when it is full the link drops and counts.
pub(crate) const QUEUE: usize = 4096;

/// A ROS 2 node on its own Zenoh session.
pub(crate) struct Node {
    pub session: zenoh::Session,
    pub options: LinkOptions,
    name: &'static str,
    session_id: String,
    tokens: Vec<zenoh::liveliness::LivelinessToken>,
    subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    next_entity: u32,
    /// Samples the queue had no room for.
    pub overflow: Arc<AtomicU64>,
}

impl Node {
    /// Opens the session (scouting off, one explicit endpoint) and declares the node.
    pub fn open(options: &LinkOptions, name: &'static str) -> Result<Node, LinkError> {
        let ep = options.endpoint.as_str();
        let start = |reason: String| LinkError::Start {
            endpoint: ep.to_string(),
            reason,
        };
        rmw::check_topic(&Topic::Depth.name(&options.prefix))
            .map_err(|e| LinkError::Names(format!("prefix `{}`: {e}", options.prefix)))?;
        let mut c = zenoh::Config::default();
        let endpoints = format!("[\"{ep}\"]");
        let settings: [(&str, &str); 7] = [
            ("mode", "\"peer\""),
            ("scouting/multicast/enabled", "false"),
            // Gossip stays on for its routing bookkeeping, but only towards the sessions
            // already open: it never opens a connection to an address a peer advertises.
            (
                "scouting/gossip/autoconnect",
                "{router: [], peer: [], client: []}",
            ),
            (
                "listen/endpoints",
                if options.role == Role::Listen {
                    &endpoints
                } else {
                    "[]"
                },
            ),
            (
                "connect/endpoints",
                if options.role == Role::Connect {
                    &endpoints
                } else {
                    "[]"
                },
            ),
            // A listener that cannot bind its port is an error now, not a retry.
            ("listen/exit_on_failure", "true"),
            // A connecting side keeps trying until the vehicle is there; the caller's start-up
            // timeout decides when to give up.
            ("connect/exit_on_failure", "false"),
        ];
        for (k, v) in settings {
            c.insert_json5(k, v)
                .map_err(|e| start(format!("{k}: {e}")))?;
        }
        let session = zenoh::open(c).wait().map_err(|e| start(e.to_string()))?;
        let session_id = session.zid().to_string();
        let mut node = Node {
            session,
            options: options.clone(),
            name,
            session_id,
            tokens: Vec::new(),
            subscribers: Vec::new(),
            next_entity: 1,
            overflow: Arc::new(AtomicU64::new(0)),
        };
        node.token(EntityKind::Node, None)?;
        Ok(node)
    }

    fn token(&mut self, kind: EntityKind, topic: Option<TopicInfo>) -> Result<String, LinkError> {
        let entity_id = if kind == EntityKind::Node {
            0
        } else {
            self.next_entity += 1;
            self.next_entity
        };
        let key = LivelinessToken {
            domain: self.options.domain,
            session_id: self.session_id.clone(),
            node_id: 0,
            entity_id,
            kind,
            enclave: String::new(),
            namespace: "/".to_string(),
            node: self.name.to_string(),
            topic,
        }
        .key()
        .map_err(|e| LinkError::Names(e.to_string()))?;
        let token = self
            .session
            .liveliness()
            .declare_token(key.clone())
            .wait()
            .map_err(|e| LinkError::Names(format!("{key}: {e}")))?;
        self.tokens.push(token);
        Ok(key)
    }

    fn topic_info(&self, topic: Topic) -> Result<(String, TopicInfo), LinkError> {
        let name = topic.name(&self.options.prefix);
        let hash = type_hash::of(topic.type_name()).map_err(|e| LinkError::Names(e.to_string()))?;
        let key = rmw::data_key(self.options.domain, &name, topic.type_name(), &hash)
            .map_err(|e| LinkError::Names(e.to_string()))?;
        Ok((
            key,
            TopicInfo {
                topic: name,
                type_name: topic.type_name().to_string(),
                type_hash: hash,
                qos: Qos::reliable(10),
            },
        ))
    }

    /// A publisher on `topic`. `block` makes a full transmit queue wait (lockstep, where
    /// nothing may be lost) instead of dropping the sample (real time, where nothing may wait).
    /// `express` sends each sample at once; without it a sample waits in Zenoh's batch for
    /// the next express sample (or the batch's own flush), so that the samples of one tick
    /// leave together, in order, in one write.
    pub fn publisher(
        &mut self,
        topic: Topic,
        block: bool,
        express: bool,
    ) -> Result<Publisher, LinkError> {
        let (key, info) = self.topic_info(topic)?;
        let token = self.token(EntityKind::Publisher, Some(info))?;
        let congestion = if block {
            zenoh::qos::CongestionControl::Block
        } else {
            zenoh::qos::CongestionControl::Drop
        };
        let publisher = self
            .session
            .declare_publisher(key.clone())
            .congestion_control(congestion)
            .express(express)
            .wait()
            .map_err(|e| LinkError::Names(format!("{key}: {e}")))?;
        Ok(Publisher {
            publisher,
            gid: Gid::of_token(&token),
            sequence: 0,
        })
    }

    /// Subscribes to `topics`; every sample goes to `queue` in arrival order.
    pub fn subscribe(
        &mut self,
        topics: &[Topic],
        queue: &SyncSender<Arrival>,
    ) -> Result<(), LinkError> {
        for &topic in topics {
            let (key, info) = self.topic_info(topic)?;
            let tx = queue.clone();
            let overflow = Arc::clone(&self.overflow);
            let sub = self
                .session
                .declare_subscriber(key.clone())
                .callback(move |s: zenoh::sample::Sample| {
                    let arrival = Arrival {
                        topic,
                        payload: s.payload().to_bytes().into_owned(),
                        attachment: s.attachment().map(|a| a.to_bytes().into_owned()),
                    };
                    if let Err(TrySendError::Full(_)) = tx.try_send(arrival) {
                        overflow.fetch_add(1, Ordering::Relaxed);
                    }
                })
                .wait()
                .map_err(|e| LinkError::Names(format!("{key}: {e}")))?;
            self.subscribers.push(sub);
            self.token(EntityKind::Subscription, Some(info))?;
        }
        Ok(())
    }
}

pub(crate) fn queue() -> (SyncSender<Arrival>, Receiver<Arrival>) {
    std::sync::mpsc::sync_channel(QUEUE)
}

/// One topic's publisher, numbering its samples and stamping them as `rmw_zenoh` does.
pub(crate) struct Publisher {
    publisher: zenoh::pubsub::Publisher<'static>,
    gid: Gid,
    sequence: i64,
}

impl Publisher {
    /// Publishes one message.
    pub fn put<M: seahelm_link::msg::Message>(&mut self, m: &M) -> Result<(), String> {
        let mut bytes = Vec::new();
        seahelm_link::msg::encode(m, &mut bytes);
        self.put_bytes(bytes)
    }

    /// Publishes one CDR payload; zenoh takes the buffer without copying it.
    pub fn put_bytes(&mut self, payload: Vec<u8>) -> Result<(), String> {
        self.sequence += 1;
        let now = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as i64);
        let attachment = Attachment {
            sequence_number: self.sequence,
            source_timestamp_ns: now,
            gid: self.gid,
        }
        .encode();
        self.publisher
            .put(payload)
            .attachment(attachment.to_vec())
            .wait()
            .map_err(|e| e.to_string())
    }
}
