//! Live telemetry: the flight's channels served over the Foxglove WebSocket protocol
//! (`foxglove.websocket.v1`) while it flies, so that Foxglove's "Open connection" shows the
//! same panels as the MCAP file does afterwards.
//!
//! The telemetry writer thread hands every message it writes to the MCAP file to
//! [`Live::publish`] as well, with the same channel ids, schemas and JSON payloads; nothing
//! here runs on the tick path. Each client has its own thread and a bounded queue: a client
//! too slow to keep up loses messages (counted, [`Live::dropped`]) and never slows the writer.
//!
//! The protocol, as much of it as a viewer needs: on connecting, the server sends
//! `serverInfo` and an `advertise` of every channel known so far (the channels are known
//! from the first record on, and advertised to every client then); a client's `subscribe`
//! (`{"op":"subscribe","subscriptions":[{"id":S,"channelId":C}]}`) and `unsubscribe`
//! (`{"op":"unsubscribe","subscriptionIds":[S]}`) choose what it receives; each message
//! goes out as a binary frame: opcode `0x01`, the subscription id (u32, little-endian), the
//! message's time (u64 ns of mission time, little-endian), then the JSON payload.

use serde_json::json;
use std::collections::BTreeMap;
use std::io::ErrorKind;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;
use tungstenite::handshake::server::{Request, Response};
use tungstenite::http::HeaderValue;
use tungstenite::{Message, WebSocket};

/// The WebSocket subprotocol of Foxglove's live connection.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Messages queued for one client before it loses them.
const CLIENT_QUEUE: usize = 4096;

/// How long a client's thread waits for the client's own messages between two sends.
const POLL: Duration = Duration::from_millis(5);

/// One channel as it is advertised: the MCAP channel's id, topic and schema.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    pub id: u16,
    pub topic: String,
    pub schema_name: String,
    /// The JSON Schema, as text.
    pub schema: String,
}

enum Out {
    Text(Arc<str>),
    Data {
        channel: u16,
        time_ns: u64,
        payload: Arc<[u8]>,
    },
}

#[derive(Default)]
struct State {
    channels: Vec<Channel>,
    clients: Vec<SyncSender<Out>>,
}

/// A live telemetry server, bound and accepting clients.
#[derive(Clone)]
pub struct Live {
    state: Arc<Mutex<State>>,
    addr: SocketAddr,
    dropped: Arc<AtomicU64>,
}

impl std::fmt::Debug for Live {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Live").field("addr", &self.addr).finish()
    }
}

impl Live {
    /// Binds `addr` (`127.0.0.1:8765`; port 0 picks a free one, see [`Live::addr`]) and
    /// starts accepting clients on a thread of its own.
    pub fn bind(addr: &str) -> std::io::Result<Live> {
        let listener = TcpListener::bind(addr)?;
        let live = Live {
            state: Arc::new(Mutex::new(State::default())),
            addr: listener.local_addr()?,
            dropped: Arc::new(AtomicU64::new(0)),
        };
        let accepting = live.clone();
        std::thread::Builder::new()
            .name("live-accept".into())
            .spawn(move || {
                for stream in listener.incoming().map_while(Result::ok) {
                    accepting.welcome(stream);
                }
            })?;
        Ok(live)
    }

    /// The address clients connect to.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Messages a slow client lost, over all clients.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Adds `channels` and advertises them to every client.
    pub fn advertise(&self, channels: &[Channel]) {
        let text: Arc<str> = Arc::from(advertise_text(channels).as_str());
        let mut s = self.state();
        s.channels.extend_from_slice(channels);
        s.clients.retain(|c| {
            !matches!(
                c.try_send(Out::Text(Arc::clone(&text))),
                Err(TrySendError::Disconnected(_))
            )
        });
    }

    /// Sends one message of `channel` at `time_ns` (mission time) to every client that
    /// subscribed to it.
    pub fn publish(&self, channel: u16, time_ns: u64, payload: &[u8]) {
        let mut s = self.state();
        if s.clients.is_empty() {
            return;
        }
        let payload: Arc<[u8]> = Arc::from(payload);
        let dropped = &self.dropped;
        s.clients.retain(|c| {
            let out = Out::Data {
                channel,
                time_ns,
                payload: Arc::clone(&payload),
            };
            match c.try_send(out) {
                Ok(()) => true,
                Err(TrySendError::Full(_)) => {
                    dropped.fetch_add(1, Ordering::Relaxed);
                    true
                }
                Err(TrySendError::Disconnected(_)) => false,
            }
        });
    }

    /// Takes a new connection: the handshake, `serverInfo` and the channels known so far
    /// on the client's own thread.
    fn welcome(&self, stream: TcpStream) {
        let (tx, rx) = sync_channel(CLIENT_QUEUE);
        let known = {
            let mut s = self.state();
            s.clients.push(tx);
            s.channels.clone()
        };
        let _ = std::thread::Builder::new()
            .name("live-client".into())
            .spawn(move || {
                if let Err(e) = serve(stream, &known, &rx) {
                    tracing::debug!("live client left: {e}");
                }
            });
    }
}

fn advertise_text(channels: &[Channel]) -> String {
    let list: Vec<_> = channels
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "topic": c.topic,
                "encoding": "json",
                "schemaName": c.schema_name,
                "schema": c.schema,
                "schemaEncoding": "jsonschema",
            })
        })
        .collect();
    json!({ "op": "advertise", "channels": list }).to_string()
}

/// One client, until it leaves or the server's side of its queue closes.
fn serve(stream: TcpStream, known: &[Channel], rx: &Receiver<Out>) -> Result<(), String> {
    let answer = |req: &Request, mut res: Response| {
        let offered = req
            .headers()
            .get_all("Sec-WebSocket-Protocol")
            .iter()
            .filter_map(|v| v.to_str().ok())
            .flat_map(|v| v.split(','))
            .any(|p| p.trim() == SUBPROTOCOL);
        if offered {
            res.headers_mut().insert(
                "Sec-WebSocket-Protocol",
                HeaderValue::from_static(SUBPROTOCOL),
            );
        }
        Ok(res)
    };
    let mut ws = tungstenite::accept_hdr(stream, answer).map_err(|e| e.to_string())?;
    ws.get_mut()
        .set_read_timeout(Some(POLL))
        .map_err(|e| e.to_string())?;
    let info = json!({
        "op": "serverInfo",
        "name": concat!("seahelm ", env!("CARGO_PKG_VERSION")),
        "capabilities": [],
        "supportedEncodings": [],
        "metadata": {},
    });
    send(&mut ws, Message::text(info.to_string()))?;
    send(&mut ws, Message::text(advertise_text(known)))?;
    // Subscription id by channel id.
    let mut subs: BTreeMap<u16, Vec<u32>> = BTreeMap::new();
    loop {
        match ws.read() {
            Ok(Message::Text(t)) => subscriptions(t.as_str(), &mut subs),
            Ok(Message::Close(_)) => return Ok(()),
            Ok(_) => {}
            Err(tungstenite::Error::Io(e))
                if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(e) => return Err(e.to_string()),
        }
        loop {
            match rx.try_recv() {
                Ok(Out::Text(t)) => send(&mut ws, Message::text(t.to_string()))?,
                Ok(Out::Data {
                    channel,
                    time_ns,
                    payload,
                }) => {
                    for &sub in subs.get(&channel).into_iter().flatten() {
                        send(&mut ws, Message::binary(frame(sub, time_ns, &payload)))?;
                    }
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    let _ = ws.close(None);
                    let _ = ws.flush();
                    return Ok(());
                }
            }
        }
        ws.flush().or_else(would_block).map_err(|e| e.to_string())?;
    }
}

fn would_block(e: tungstenite::Error) -> Result<(), tungstenite::Error> {
    match e {
        tungstenite::Error::Io(ref io)
            if matches!(io.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) =>
        {
            Ok(())
        }
        e => Err(e),
    }
}

fn send(ws: &mut WebSocket<TcpStream>, m: Message) -> Result<(), String> {
    ws.write(m).or_else(would_block).map_err(|e| e.to_string())
}

/// A binary message-data frame: opcode 1, subscription id, time, payload.
pub fn frame(subscription: u32, time_ns: u64, payload: &[u8]) -> Vec<u8> {
    let mut f = Vec::with_capacity(13 + payload.len());
    f.push(1);
    f.extend_from_slice(&subscription.to_le_bytes());
    f.extend_from_slice(&time_ns.to_le_bytes());
    f.extend_from_slice(payload);
    f
}

/// Applies a client's `subscribe` or `unsubscribe`; anything else is ignored.
fn subscriptions(text: &str, subs: &mut BTreeMap<u16, Vec<u32>>) {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(text) else {
        return;
    };
    match v["op"].as_str() {
        Some("subscribe") => {
            for s in v["subscriptions"].as_array().into_iter().flatten() {
                let (Some(id), Some(ch)) = (s["id"].as_u64(), s["channelId"].as_u64()) else {
                    continue;
                };
                if let (Ok(id), Ok(ch)) = (u32::try_from(id), u16::try_from(ch)) {
                    subs.entry(ch).or_default().push(id);
                }
            }
        }
        Some("unsubscribe") => {
            let gone: Vec<u64> = v["subscriptionIds"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(serde_json::Value::as_u64)
                .collect();
            for ids in subs.values_mut() {
                ids.retain(|id| !gone.contains(&u64::from(*id)));
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_is_the_opcode_the_subscription_the_time_and_the_payload() {
        let f = frame(7, 1_500_000_000, b"{}");
        assert_eq!(f[0], 1);
        assert_eq!(u32::from_le_bytes(f[1..5].try_into().unwrap()), 7);
        assert_eq!(
            u64::from_le_bytes(f[5..13].try_into().unwrap()),
            1_500_000_000
        );
        assert_eq!(&f[13..], b"{}");
    }

    #[test]
    fn subscribe_and_unsubscribe_choose_the_subscriptions_of_a_channel() {
        let mut subs = BTreeMap::new();
        subscriptions(
            r#"{"op":"subscribe","subscriptions":[{"id":1,"channelId":4},{"id":2,"channelId":4},{"id":3,"channelId":9}]}"#,
            &mut subs,
        );
        assert_eq!(subs[&4], [1, 2]);
        assert_eq!(subs[&9], [3]);
        subscriptions(r#"{"op":"unsubscribe","subscriptionIds":[1,3]}"#, &mut subs);
        assert_eq!(subs[&4], [2]);
        assert!(subs[&9].is_empty());
        subscriptions("not json", &mut subs);
        assert_eq!(subs[&4], [2]);
    }
}
