//! The vehicle's side of the link: what a simulator in its own process, or a vehicle team's
//! bridge, uses to publish its sensors and take the executive's commands.

use crate::node::{queue, Arrival, LinkOptions, Node, Publisher};
use crate::LinkError;
use seahelm_link::inbox::{clock_message, outbox};
use seahelm_link::msg::{self, JointState};
use seahelm_link::readings::{effector_values, Effector, Epoch, MAX_EFFECTORS};
use seahelm_link::rmw::{Attachment, Gid};
use seahelm_link::topics::Topic;
use seahelm_vehicle_io::{SensorReadings, Truth};
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// One tick's commands from the executive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The tick's mission time, s.
    pub t_s: f64,
    /// One per effector, in the vehicle file's order (rad/s or rad).
    pub values: [f64; MAX_EFFECTORS],
}

/// The ROS node name of a vehicle served by Seahelm's simulator.
pub const NODE: &str = "seahelm_vehicle";

/// The vehicle's end of the link.
pub struct VehicleEndpoint {
    node: Node,
    rx: Receiver<Arrival>,
    publishers: HashMap<Topic, Publisher>,
    effectors: Vec<Effector>,
    epoch: Epoch,
    executive_present: Arc<AtomicBool>,
    executive_seen: Arc<AtomicBool>,
    _executive_watch: zenoh::pubsub::Subscriber<()>,
    commander: Option<(Gid, i64)>,
    /// Command samples refused (malformed, wrong effectors, a second commander).
    pub refused: u64,
}

impl VehicleEndpoint {
    /// Joins the link as the vehicle with `effectors`, whose mission time 0 is `epoch`. In
    /// `lockstep` nothing it publishes may be dropped, so a full transmit queue waits.
    pub fn open(
        options: &LinkOptions,
        effectors: Vec<Effector>,
        epoch: Epoch,
        lockstep: bool,
    ) -> Result<VehicleEndpoint, LinkError> {
        let mut node = Node::open(options, NODE)?;
        let mut publishers = HashMap::new();
        // In lockstep a tick's readings wait in the batch for its `/clock`, which ends the
        // tick and sends them all in one write; in real time each reading leaves at once.
        for t in Topic::FROM_VEHICLE {
            let express = !lockstep || t == Topic::Clock;
            publishers.insert(t, node.publisher(t, lockstep, express)?);
        }
        let (tx, rx) = queue();
        node.subscribe(&[Topic::EffectorCommand], &tx)?;
        let present = Arc::new(AtomicBool::new(false));
        let seen = Arc::new(AtomicBool::new(false));
        let (p, s) = (Arc::clone(&present), Arc::clone(&seen));
        // The executive is there when its node and every one of its subscriptions are: a
        // subscription's token follows its declaration on the same session, so once the
        // tokens are seen, nothing published here is lost for want of a subscriber.
        let key = format!(
            "@ros2_lv/{}/*/*/*/*/*/*/{}/**",
            node.options.domain,
            crate::executive::NODE
        );
        let tokens: Mutex<HashSet<String>> = Mutex::new(HashSet::new());
        let wanted = Topic::FROM_VEHICLE.len();
        let watch = node
            .session
            .liveliness()
            .declare_subscriber(key.clone())
            .history(true)
            .callback(move |sample: zenoh::sample::Sample| {
                let k = sample.key_expr().as_str().to_string();
                let Ok(mut t) = tokens.lock() else {
                    return;
                };
                if sample.kind() == zenoh::sample::SampleKind::Put {
                    t.insert(k);
                } else {
                    t.remove(&k);
                }
                let kind = |code: &str| {
                    t.iter()
                        .filter(|k| k.split('/').nth(5) == Some(code))
                        .count()
                };
                let alive = kind("NN") > 0 && kind("MS") >= wanted;
                if alive {
                    s.store(true, Ordering::SeqCst);
                }
                // Gone as soon as its node token is.
                p.store(
                    alive || (kind("NN") > 0 && p.load(Ordering::SeqCst)),
                    Ordering::SeqCst,
                );
            })
            .wait()
            .map_err(|e| LinkError::Names(format!("{key}: {e}")))?;
        Ok(VehicleEndpoint {
            node,
            rx,
            publishers,
            effectors,
            epoch,
            executive_present: present,
            executive_seen: seen,
            _executive_watch: watch,
            commander: None,
            refused: 0,
        })
    }

    /// Waits up to `timeout` for the executive to join the link.
    pub fn wait_for_executive(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if self.executive_present() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        self.executive_present()
    }

    /// The executive's node is on the link now.
    pub fn executive_present(&self) -> bool {
        self.executive_present.load(Ordering::SeqCst)
    }

    /// The executive joined and has since left.
    pub fn executive_left(&self) -> bool {
        self.executive_seen.load(Ordering::SeqCst) && !self.executive_present()
    }

    /// Publishes one tick's readings (and the truth, for a simulator), in [`outbox`]'s order.
    pub fn publish(&mut self, r: &SensorReadings, truth: Option<&Truth>) -> Result<(), String> {
        for (topic, bytes) in outbox(r, truth, &self.effectors, &self.epoch) {
            if let Some(p) = self.publishers.get_mut(&topic) {
                p.put_bytes(bytes)?;
            }
        }
        Ok(())
    }

    /// Publishes `/clock` at mission time `t_s`.
    pub fn publish_clock(&mut self, t_s: f64) -> Result<(), String> {
        let m = clock_message(t_s, &self.epoch).map_err(|e| e.to_string())?;
        match self.publishers.get_mut(&Topic::Clock) {
            Some(p) => p.put(&m),
            None => Ok(()),
        }
    }

    fn command_of(&mut self, a: &Arrival) -> Option<Command> {
        let ok = (|| {
            let att = Attachment::decode(a.attachment.as_deref()?).ok()?;
            if let Some((gid, seq)) = self.commander {
                if gid != att.gid || att.sequence_number <= seq {
                    return None;
                }
            }
            let m: JointState = msg::decode(&a.payload).ok()?;
            let values = effector_values(&m, &self.effectors).ok()?;
            self.commander = Some((att.gid, att.sequence_number));
            Some(Command {
                t_s: self.epoch.mission_time(m.header.stamp),
                values,
            })
        })();
        if ok.is_none() {
            self.refused += 1;
            if self.refused == 1 {
                tracing::warn!("link: refused a command sample (malformed, wrong effectors or a second commander); refusals are counted and not logged again");
            }
        }
        ok
    }

    /// Waits up to `timeout` for the next valid command.
    pub fn next_command(&mut self, timeout: Duration) -> Option<Command> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let a = self.rx.recv_timeout(left).ok()?;
            if let Some(c) = self.command_of(&a) {
                return Some(c);
            }
        }
    }

    /// The newest valid command that arrived since the last call, if any.
    pub fn latest_command(&mut self) -> Option<Command> {
        let mut newest = None;
        while let Ok(a) = self.rx.try_recv() {
            if let Some(c) = self.command_of(&a) {
                newest = Some(c);
            }
        }
        newest
    }

    pub fn endpoint(&self) -> &str {
        self.node.options.endpoint.as_str()
    }
}
