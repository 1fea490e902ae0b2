#!/usr/bin/env python3
"""Reads a Seahelm telemetry.mcap with the official Python reader (`pip install mcap`) and
fails unless it is what Foxglove and PlotJuggler need:

- the file reads back through mcap.reader (summary, channels, schemas, every message);
- every channel has a schema, encoded `jsonschema`, whose data is a JSON Schema object;
- every channel's messages are `json`-encoded and each one decodes to a JSON object;
- the 8 Seahelm topics and the 7 Foxglove ones are all present, and each per-tick topic has
  messages;
- every Foxglove channel has its well-known schema name (`foxglove.LocationFix`, ...), and a
  message on it carries the fields that Foxglove's schema requires.

Usage: mcap_check.py RUN_DIR/telemetry.mcap   (exit 0 pass, 1 a check failed, 2 bad usage)
"""

import json
import sys

EXPECTED_TOPICS = [
    "/navigation",
    "/truth",
    "/goal",
    "/guidance",
    "/wrench",
    "/actuators",
    "/helm",
    "/events",
]
# The Foxglove channels: topic -> (schema name, fields each message must have).
FOXGLOVE = {
    "/foxglove/fix": ("foxglove.LocationFix", ["timestamp", "latitude", "longitude"]),
    "/foxglove/truth_fix": ("foxglove.LocationFix", ["timestamp", "latitude", "longitude"]),
    "/foxglove/tf": ("foxglove.FrameTransform",
                     ["timestamp", "parent_frame_id", "child_frame_id", "translation",
                      "rotation"]),
    "/foxglove/pose": ("foxglove.PoseInFrame", ["timestamp", "frame_id", "pose"]),
    "/foxglove/plan": ("foxglove.GeoJSON", ["geojson"]),
    "/foxglove/scene": ("foxglove.SceneUpdate", ["deletions", "entities"]),
    "/foxglove/log": ("foxglove.Log", ["timestamp", "level", "message", "name"]),
}
SEAHELM_TOPICS = list(EXPECTED_TOPICS)
EXPECTED_TOPICS = EXPECTED_TOPICS + list(FOXGLOVE)
# /events (and its Foxglove twin /foxglove/log) is written when something happens (a run has
# at least its behaviour switches); every other Seahelm topic, the estimated fix, the
# transform and the pose once per telemetry record, so they all have the same count. The
# true fix is written for each record whose truth is known (every record in simulation, none
# on a real vehicle); the plan and the scene once, at the start.
PER_TICK = [t for t in SEAHELM_TOPICS if t != "/events"] + [
    "/foxglove/fix", "/foxglove/tf", "/foxglove/pose"]


def fail(message):
    print(f"mcap_check: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[1]
    try:
        from mcap.reader import make_reader
    except ImportError as e:
        print(f"mcap_check: the official reader is not installed (pip install mcap): {e}",
              file=sys.stderr)
        return 2
    try:
        f = open(path, "rb")
    except OSError as e:
        print(f"mcap_check: cannot open {path}: {e}", file=sys.stderr)
        return 2
    with f:
        try:
            return check(path, make_reader(f))
        except SystemExit:
            raise
        except Exception as e:  # the reader's own errors: a truncated or foreign file
            fail(f"{path} cannot be read as MCAP: {type(e).__name__}: {e}")


def check(path, reader):
    summary = reader.get_summary()
    if summary is None:
        fail(f"{path} has no summary section (the run did not finish writing it)")
    channels = summary.channels
    schemas = summary.schemas
    topics = {}
    for cid, ch in channels.items():
        if ch.schema_id == 0 or ch.schema_id not in schemas:
            fail(f"channel {cid} `{ch.topic}` has no schema")
        schema = schemas[ch.schema_id]
        if schema.encoding != "jsonschema":
            fail(f"`{ch.topic}`: schema encoding is `{schema.encoding}`, not jsonschema")
        try:
            js = json.loads(schema.data)
        except ValueError as e:
            fail(f"`{ch.topic}`: schema `{schema.name}` is not JSON: {e}")
        if not isinstance(js, dict) or "properties" not in js:
            fail(f"`{ch.topic}`: schema `{schema.name}` is not a JSON Schema object")
        if ch.topic in FOXGLOVE and schema.name != FOXGLOVE[ch.topic][0]:
            fail(f"`{ch.topic}`: schema `{schema.name}`, not `{FOXGLOVE[ch.topic][0]}`")
        if ch.message_encoding != "json":
            fail(f"`{ch.topic}`: message encoding `{ch.message_encoding}`, not json")
        if ch.topic in topics:
            fail(f"topic `{ch.topic}` appears on two channels")
        topics[ch.topic] = cid
    missing = [t for t in EXPECTED_TOPICS if t not in topics]
    if missing:
        fail(f"missing topics {missing}; found {sorted(topics)}")
    extra = sorted(set(topics) - set(EXPECTED_TOPICS))
    if extra:
        fail(f"unexpected topics {extra}; expected exactly {EXPECTED_TOPICS}")

    counts = {t: 0 for t in topics}
    for schema, channel, message in reader.iter_messages():
        try:
            value = json.loads(message.data)
        except ValueError as e:
            fail(f"`{channel.topic}` message at log time {message.log_time} ns is not "
                 f"JSON: {e}")
        if not isinstance(value, dict):
            fail(f"`{channel.topic}` message at {message.log_time} ns is not an object")
        if channel.topic in FOXGLOVE:
            missing = [k for k in FOXGLOVE[channel.topic][1] if k not in value]
            if missing:
                fail(f"`{channel.topic}` message at {message.log_time} ns lacks {missing}")
        counts[channel.topic] += 1
    stats = summary.statistics
    for t in EXPECTED_TOPICS:
        want = PER_TICK if t != "/events" else []
        if t in want and counts[t] == 0:
            fail(f"`{t}` has no messages")
        if stats is not None:
            listed = stats.channel_message_counts.get(topics[t], 0)
            if listed != counts[t]:
                fail(f"`{t}`: the statistics record says {listed} messages, "
                     f"{counts[t]} were read")
    if counts["/events"] == 0:
        fail("`/events` has no messages (a run has at least its behaviour switches)")
    if counts["/foxglove/log"] != counts["/events"]:
        fail(f"`/foxglove/log` has {counts['/foxglove/log']} messages, `/events` "
             f"{counts['/events']}: each event is logged on both")
    ticks = counts["/navigation"]
    for t in PER_TICK:
        if counts[t] != ticks:
            fail(f"`{t}` has {counts[t]} messages, `/navigation` {ticks}: a tick is "
                 f"missing from a per-tick topic")
    if counts["/foxglove/truth_fix"] > ticks:
        fail(f"`/foxglove/truth_fix` has {counts['/foxglove/truth_fix']} messages, more "
             f"than the {ticks} records")
    for t in ["/foxglove/plan", "/foxglove/scene"]:
        if counts[t] > 1:
            fail(f"`{t}` has {counts[t]} messages; it is written once, at the start")
    if counts["/foxglove/scene"] != 1:
        fail("`/foxglove/scene` has no message")
    listing = ", ".join(f"{t} {counts[t]}" for t in EXPECTED_TOPICS)
    print(f"mcap_check: ok: {listing} messages; every channel has a jsonschema schema")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
