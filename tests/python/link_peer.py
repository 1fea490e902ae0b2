"""An independent vehicle on Seahelm's link, written with code no one on the project wrote:
Zenoh's own Python package for the transport and `rosbags` for the ROS 2 messages (their CDR
and their REP-2011 type hashes).

It listens on a loopback endpoint (multicast scouting off), plays a vehicle that floats still at
the surface, publishing standard ROS 2 messages it encodes itself, and starts
`seahelm run MISSION --connect ENDPOINT` against itself. It decodes the
`sensor_msgs/msg/JointState` commands Seahelm sends and checks them; then it sends garbage on
every topic (truncated, of another type, without attachment, repeated, from a second publisher,
stamped an hour ahead, NaN, not a rotation) and goes silent. Seahelm must fly on through the
garbage, see the vehicle lost (its default link check first), and write a summary whose drop
counts are exactly the garbage sent, kind by kind: none of the valid messages rosbags encoded.
Throughout, it decodes the helm's reports Seahelm publishes (`diagnostic_msgs/msg/
DiagnosticArray` on `helm/state` and `helm/events`) and checks them against the summary.

Usage: link_peer.py SEAHELM_BINARY MISSION VEHICLE_FILE OUT_DIR
Exit 0 when every check passed; 1 with the reason otherwise.
"""

import json
import re
import math
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import zenoh
from rosbags.typesys import Stores, get_typestore

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
DOMAIN = 0
PREFIX = "seahelm"
COMMANDS_WANTED = 30


def fail(why):
    print(f"link_peer: FAIL: {why}", file=sys.stderr)
    sys.exit(1)


def key(topic, type_name):
    package, _, name = type_name.split("/")
    dds = f"{package}::msg::dds_::{name}_"
    return f"{DOMAIN}/{topic}/{dds}/{TS.hash_rihs01(type_name)}"


class Publisher:
    """One topic's publisher with rmw_zenoh's 33-byte attachment."""

    def __init__(self, session, topic, type_name, gid):
        self.pub = session.declare_publisher(key(topic, type_name))
        self.topic = topic
        self.type_name = type_name
        self.gid = gid
        self.seq = 0

    def put(self, msg):
        self.put_raw(bytes(TS.serialize_cdr(msg, self.type_name)))

    def put_raw(self, payload, seq=None):
        if seq is None:
            self.seq += 1
            seq = self.seq
        att = (seq.to_bytes(8, "little", signed=True)
               + time.time_ns().to_bytes(8, "little", signed=True)
               + bytes([16]) + self.gid)
        self.pub.put(payload, attachment=att)


def stamp(ns):
    return T["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def header(ns, frame):
    return T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id=frame)


ZERO3 = T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
# Heading 045°, level: in ENU/FLU a yaw of 45° (REP 103), a quaternion about z.
YAW = math.radians(90 - 45)
Q45 = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(YAW / 2), w=math.cos(YAW / 2))


def sample_of(name, ns, names):
    """A valid message of the vehicle floating still at the surface, stamped `ns`."""
    if name == "depth":
        return T["geometry_msgs/msg/PointStamped"](
            header=header(ns, "map"), point=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=-0.2))
    if name == "imu":
        return T["sensor_msgs/msg/Imu"](
            header=header(ns, "base_link"), orientation=Q45,
            orientation_covariance=np.zeros(9), angular_velocity=ZERO3,
            angular_velocity_covariance=np.zeros(9), linear_acceleration=ZERO3,
            linear_acceleration_covariance=np.array([-1.0] + [0.0] * 8))
    if name == "gps":
        return T["sensor_msgs/msg/NavSatFix"](
            header=header(ns, "base_link"),
            status=T["sensor_msgs/msg/NavSatStatus"](status=0, service=1),
            latitude=50.1667, longitude=-7.0833, altitude=0.0,
            position_covariance=np.zeros(9), position_covariance_type=0)
    if name == "twist":
        twist = T["geometry_msgs/msg/Twist"](linear=ZERO3, angular=ZERO3)
        return T["geometry_msgs/msg/TwistWithCovarianceStamped"](
            header=header(ns, "base_link"),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)))
    if name == "range":
        return T["sensor_msgs/msg/Range"](
            header=header(ns, "base_link"), radiation_type=0, field_of_view=0.5,
            min_range=0.5, max_range=200.0, range=79.8, variance=0.0)
    if name == "ins":
        pose = T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=-0.2), orientation=Q45)
        twist = T["geometry_msgs/msg/Twist"](linear=ZERO3, angular=ZERO3)
        return T["nav_msgs/msg/Odometry"](
            header=header(ns, "map"), child_frame_id="base_link",
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)))
    if name == "ins_fix":
        return sample_of("gps", ns, names)
    n = len(names or [])
    return T["sensor_msgs/msg/JointState"](
        header=header(ns, "base_link"), name=list(names or []),
        position=np.zeros(n), velocity=np.zeros(n), effort=np.array([], dtype=np.float64))


def main():
    seahelm, mission, vehicle_file, out_dir = sys.argv[1:5]
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    endpoint = f"tcp/127.0.0.1:{port}"

    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("listen/endpoints", json.dumps([endpoint]))
    conf.insert_json5("connect/endpoints", "[]")
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/autoconnect", "{router: [], peer: [], client: []}")
    session = zenoh.open(conf)

    commands = []
    problems = []

    def on_command(sample):
        try:
            m = TS.deserialize_cdr(bytes(sample.payload.to_bytes()), "sensor_msgs/msg/JointState")
        except Exception as e:  # noqa: BLE001 - any decode failure is the finding
            problems.append(f"rosbags cannot decode a command: {e}")
            return
        att = sample.attachment
        if att is None or len(att.to_bytes()) != 33:
            problems.append("a command without rmw_zenoh's 33-byte attachment")
        commands.append(m)

    sub = session.declare_subscriber(key(f"{PREFIX}/effectors/command",
                                         "sensor_msgs/msg/JointState"), on_command)

    helm_states = []
    helm_events = []

    def on_diagnostics(into, what):
        def take(sample):
            try:
                m = TS.deserialize_cdr(bytes(sample.payload.to_bytes()),
                                       "diagnostic_msgs/msg/DiagnosticArray")
            except Exception as e:  # noqa: BLE001 - any decode failure is the finding
                problems.append(f"rosbags cannot decode {what}: {e}")
                return
            into.append(m)
        return take

    helm_subs = [
        session.declare_subscriber(key(f"{PREFIX}/helm/state", "diagnostic_msgs/msg/DiagnosticArray"),
                                   on_diagnostics(helm_states, "helm/state")),
        session.declare_subscriber(key(f"{PREFIX}/helm/events", "diagnostic_msgs/msg/DiagnosticArray"),
                                   on_diagnostics(helm_events, "helm/events")),
    ]
    seen = threading.Event()
    live = session.liveliness().declare_subscriber(
        f"@ros2_lv/{DOMAIN}/*/*/*/NN/*/*/seahelm", lambda s: seen.set(), history=True)

    gid = lambda n: bytes([n] * 16)  # noqa: E731
    pubs = {
        "depth": Publisher(session, f"{PREFIX}/depth", "geometry_msgs/msg/PointStamped", gid(1)),
        "imu": Publisher(session, f"{PREFIX}/imu", "sensor_msgs/msg/Imu", gid(2)),
        "state": Publisher(session, f"{PREFIX}/effectors/state", "sensor_msgs/msg/JointState", gid(3)),
        "gps": Publisher(session, f"{PREFIX}/gps/fix", "sensor_msgs/msg/NavSatFix", gid(4)),
        "twist": Publisher(session, f"{PREFIX}/dvl/twist",
                           "geometry_msgs/msg/TwistWithCovarianceStamped", gid(5)),
        "range": Publisher(session, f"{PREFIX}/dvl/altitude", "sensor_msgs/msg/Range", gid(6)),
        "ins": Publisher(session, f"{PREFIX}/ins/odometry", "nav_msgs/msg/Odometry", gid(7)),
        "ins_fix": Publisher(session, f"{PREFIX}/ins/fix", "sensor_msgs/msg/NavSatFix", gid(8)),
    }

    run = subprocess.Popen(
        [seahelm, "-q", "run", mission, "--vehicle", vehicle_file, "--connect", endpoint,
         "--link-timeout", "2", "--out", out_dir],
        stderr=subprocess.PIPE, text=True)

    with open(vehicle_file) as f:
        expected = re.findall(r"^  - name: (\S+)", f.read(), flags=re.M)
    # The vehicle reports its actuators by the names of its vehicle file, from the start: the
    # executive's pre-dive check waits for them.
    names = expected
    deadline = time.time() + 60
    sent = 0
    while len(commands) < COMMANDS_WANTED and time.time() < deadline and run.poll() is None:
        ns = time.time_ns()
        for name, p in pubs.items():
            if name == "ins_fix":
                continue
            p.put(sample_of(name, ns, names))
            if name == "ins":
                pubs["ins_fix"].put(sample_of("ins_fix", ns, names))
        sent += 1
        time.sleep(0.1)

    # Then a hostile phase: garbage on every input topic, each kind a known number of times.
    # Seahelm must count each, drop it, and fly on.
    hostile = {"malformed": 0, "invalid": 0, "stamp_in_future": 0, "second_publisher": 0,
               "bad_attachment": 0, "out_of_order": 0}
    if run.poll() is None:
        ns = time.time_ns()
        for name, p in pubs.items():
            good = bytes(TS.serialize_cdr(sample_of(name, ns, names), p.type_name))
            p.put_raw(good[: len(good) // 2])          # truncated
            p.put_raw(b"\x00\x01\x00\x00" + bytes(range(7)))  # not this type
            hostile["malformed"] += 2
            p.pub.put(good)                           # no attachment
            hostile["bad_attachment"] += 1
            p.put_raw(good, seq=1)                    # a sequence number seen before
            hostile["out_of_order"] += 1
            intruder = Publisher(session, p.topic, p.type_name, gid(99))
            intruder.put(sample_of(name, ns, names))  # a second publisher
            hostile["second_publisher"] += 1
            if name not in ("state", "twist", "ins", "ins_fix"):
                # Stamped an hour ahead: refused by its stamp.
                p.put(sample_of(name, ns + 3600 * 10**9, names))
                hostile["stamp_in_future"] += 1
        # A NaN depth and a quaternion that is not a rotation.
        pubs["depth"].put(T["geometry_msgs/msg/PointStamped"](
            header=header(ns, "map"), point=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=math.nan)))
        bad_q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=3.0)
        pubs["imu"].put(T["sensor_msgs/msg/Imu"](
            header=header(ns, "base_link"), orientation=bad_q,
            orientation_covariance=np.zeros(9), angular_velocity=ZERO3,
            angular_velocity_covariance=np.zeros(9), linear_acceleration=ZERO3,
            linear_acceleration_covariance=np.zeros(9)))
        hostile["invalid"] += 2

    if run.poll() is not None and len(commands) < COMMANDS_WANTED:
        fail(f"seahelm ended early with exit {run.returncode}:\n{run.stderr.read()}")
    if not seen.is_set():
        fail("Seahelm's node never announced itself with an rmw_zenoh liveliness token")
    if len(commands) < COMMANDS_WANTED:
        run.kill()
        fail(f"{len(commands)} commands in 60 s; seahelm said:\n{run.stderr.read()}")
    # Then the vehicle goes silent: Seahelm must see it lost and end with a summary.
    try:
        _, err = run.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        run.kill()
        fail("seahelm did not end after the vehicle went silent")
    if run.returncode != 1:
        fail(f"seahelm exit {run.returncode} after losing the vehicle, expected 1:\n{err}")
    with open(f"{out_dir}/summary.json") as f:
        summary = json.load(f)

    if commands and list(commands[0].name) != expected:
        problems.append(f"commands name {list(commands[0].name)}, the vehicle file {expected}")
    for m in commands:
        if list(m.name) != names:
            problems.append(f"effector names changed: {list(m.name)}")
        if len(m.position) != len(m.name) or len(m.velocity) != len(m.name) or len(m.effort):
            problems.append(f"arrays do not match the names: {m}")
        # Each effector's command is in one array and NaN in the other (docs/LINK.md).
        for p, v in zip(m.position, m.velocity):
            if math.isnan(p) == math.isnan(v):
                problems.append(f"exactly one of position/velocity must be a number: {p}, {v}")
        if m.header.frame_id != "base_link":
            problems.append(f"frame_id {m.header.frame_id!r}")
    if names is not None and len(names) != len(set(names)):
        problems.append(f"repeated effector names {names}")
    link = summary.get("link", {})
    # The mission declares no link check: the default one (1 s of silence, emergency) trips
    # first, then the 2 s link timeout ends the flight.
    if summary.get("outcome") != "emergency":
        problems.append(f"outcome {summary.get('outcome')}, expected emergency (vehicle lost)")
    kinds = [(e["kind"], e["detail"]) for e in summary["events"]]
    tripped = [i for i, (k, d) in enumerate(kinds)
               if k == "health_tripped" and d.startswith("link (default)")]
    lost = [i for i, (k, _) in enumerate(kinds) if k == "vehicle_io"]
    if not tripped:
        problems.append(f"the default link check did not trip: {kinds}")
    if not lost:
        problems.append("no vehicle_io event in the summary")
    if tripped and lost and tripped[0] > lost[0]:
        problems.append(f"the flight ended before the link check acted: {kinds}")
    # Exactly the garbage was dropped, kind by kind: nothing rosbags encoded validly.
    dropped = link.get("dropped", {})
    want = {k: v for k, v in hostile.items() if v}
    if dropped != want:
        problems.append(f"Seahelm dropped {dropped}; the hostile phase sent {want}")
    if link.get("received", 0) < 5 * COMMANDS_WANTED:
        problems.append(f"Seahelm received only {link.get('received')} samples")
    # The helm's reports: its state named seahelm/helm, the running behaviour in its values,
    # the emergency flagged at ERROR once on; every event of the summary on helm/events, in
    # order, named seahelm/events/KIND with its detail.
    states = [st for m in helm_states for st in m.status]
    if not states:
        problems.append("no helm/state report")
    for st in states:
        values = {kv.key: kv.value for kv in st.values}
        if st.name != "seahelm/helm" or set(values) != {"behaviour", "emergency", "mission_time_s"}:
            problems.append(f"a helm state {st.name!r} with values {sorted(values)}")
        elif (st.level == 2) != (values["emergency"] == "true"):
            problems.append(f"helm state level {st.level} with emergency {values['emergency']}")
    if not any(kv.key == "behaviour" and kv.value.startswith("tree/")
               for st in states for kv in st.values):
        problems.append("no helm state names a running behaviour")
    if not any(kv.key == "emergency" and kv.value == "true" for st in states for kv in st.values):
        problems.append("the emergency never shows in helm/state")
    published = [(st.name.removeprefix("seahelm/events/"), st.message)
                 for m in helm_events for st in m.status]
    if published != kinds[: len(published)] or len(published) < len(kinds) - 2:
        problems.append(f"helm/events {published} against the summary's {kinds}")
    if problems:
        fail("\n".join(sorted(set(problems))))
    print(f"link_peer: ok: {len(commands)} commands decoded by rosbags "
          f"(effectors {names}); Seahelm took {link['received']} samples and dropped exactly "
          f"the garbage: {dropped}; {len(states)} helm states and {len(published)} of "
          f"{len(kinds)} events decoded")
    del sub, live, helm_subs
    session.close()


if __name__ == "__main__":
    main()
