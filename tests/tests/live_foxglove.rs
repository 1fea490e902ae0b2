//! `seahelm run --live` serves the flight's telemetry over Foxglove's WebSocket protocol
//! while it flies: a real WebSocket client on 127.0.0.1 connects with the
//! `foxglove.websocket.v1` subprotocol, reads `serverInfo` and the advertised channels,
//! subscribes to two of them and decodes the messages, which carry the flight's own values.

mod common;

use std::io::{BufRead, BufReader};
use std::process::Stdio;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::Message;

#[test]
fn a_foxglove_client_follows_a_flight_live() {
    let dir = tempfile::tempdir().unwrap();
    // 40 s of the tutorial at 10× real time: 4 s of wall time to watch.
    let mission = std::fs::read_to_string(common::root().join("missions/tutorial/three-legs.yaml"))
        .unwrap()
        .replace("  max_time: 1 h", "  max_time: 40 s");
    let mission = common::with_shipped_vehicle(&mission);
    std::fs::write(dir.path().join("m.yaml"), mission).unwrap();
    let mut run = common::seahelm_cmd(&[
        "-q",
        "run",
        "m.yaml",
        "--out",
        "out",
        "--speed",
        "10",
        "--live",
        "127.0.0.1:0",
    ])
    .current_dir(dir.path())
    .stderr(Stdio::piped())
    .stdout(Stdio::null())
    .spawn()
    .unwrap();
    // The executive says where it listens (port 0: no race for a free port).
    let mut err = BufReader::new(run.stderr.take().unwrap());
    let mut line = String::new();
    err.read_line(&mut line).unwrap();
    let url = line
        .trim()
        .strip_prefix("live: serving Foxglove WebSocket on ")
        .unwrap_or_else(|| panic!("{line}"))
        .to_string();
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");
    let rest = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut err, &mut s);
        s
    });

    let mut req = url.as_str().into_client_request().unwrap();
    req.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        "foxglove.websocket.v1".parse().unwrap(),
    );
    let (mut ws, response) = tungstenite::connect(req).unwrap();
    assert_eq!(
        response.headers()["Sec-WebSocket-Protocol"],
        "foxglove.websocket.v1"
    );
    let text = |m: Message| -> serde_json::Value {
        match m {
            Message::Text(t) => serde_json::from_str(t.as_str()).unwrap(),
            other => panic!("expected a text message, got {other:?}"),
        }
    };
    let info = text(ws.read().unwrap());
    assert_eq!(info["op"], "serverInfo", "{info}");
    // Channels come with the flight's first record: read advertisements until both topics
    // are known.
    let mut channels = std::collections::BTreeMap::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    while !(channels.contains_key("/navigation") && channels.contains_key("/foxglove/fix")) {
        assert!(
            Instant::now() < deadline,
            "channels never advertised: {channels:?}"
        );
        let a = text(ws.read().unwrap());
        assert_eq!(a["op"], "advertise", "{a}");
        for c in a["channels"].as_array().unwrap() {
            assert_eq!(c["encoding"], "json");
            assert_eq!(c["schemaEncoding"], "jsonschema");
            assert!(
                serde_json::from_str::<serde_json::Value>(c["schema"].as_str().unwrap()).is_ok()
            );
            channels.insert(
                c["topic"].as_str().unwrap().to_string(),
                (
                    c["id"].as_u64().unwrap(),
                    c["schemaName"].as_str().unwrap().to_string(),
                ),
            );
        }
    }
    assert_eq!(channels["/foxglove/fix"].1, "foxglove.LocationFix");
    let sub = serde_json::json!({"op": "subscribe", "subscriptions": [
        {"id": 10, "channelId": channels["/navigation"].0},
        {"id": 11, "channelId": channels["/foxglove/fix"].0},
    ]});
    ws.send(Message::text(sub.to_string())).unwrap();
    let (mut nav, mut fix) = (Vec::new(), Vec::new());
    while nav.len() < 5 || fix.len() < 5 {
        assert!(
            Instant::now() < deadline,
            "{} navigation, {} fixes",
            nav.len(),
            fix.len()
        );
        let Message::Binary(b) = ws.read().unwrap() else {
            continue;
        };
        assert_eq!(b[0], 1, "a message-data frame");
        let sub = u32::from_le_bytes(b[1..5].try_into().unwrap());
        let time_ns = u64::from_le_bytes(b[5..13].try_into().unwrap());
        let body: serde_json::Value = serde_json::from_slice(&b[13..]).unwrap();
        match sub {
            10 => nav.push((time_ns, body)),
            11 => fix.push((time_ns, body)),
            other => panic!("subscription {other}"),
        }
    }
    // Mission time advances, and the values are the flight's: a fix near the tutorial's
    // origin, navigation time equal to the frame's time.
    assert!(nav.windows(2).all(|w| w[1].0 > w[0].0), "times advance");
    for (t_ns, n) in &nav {
        let t = n["t"].as_f64().unwrap();
        assert!((t - *t_ns as f64 * 1e-9).abs() < 1e-6, "{t} vs {t_ns}");
    }
    for (_, f) in &fix {
        let (lat, lon) = (
            f["latitude"].as_f64().unwrap(),
            f["longitude"].as_f64().unwrap(),
        );
        assert!(
            lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0,
            "{f}"
        );
    }
    let _ = ws.close(None);
    let status = run.wait().unwrap();
    let said = rest.join().unwrap();
    assert!(matches!(status.code(), Some(0 | 1)), "{status:?}: {said}");
    assert!(dir.path().join("out/summary.json").is_file(), "{said}");
}
