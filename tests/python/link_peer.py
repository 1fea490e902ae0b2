"""An independent vehicle on Seahelm's link, written with code no one on the project wrote:
Zenoh's own Python package for the transport and `rosbags` for the ROS 2 messages (their CDR
and their REP-2011 type hashes).

It listens on a loopback endpoint (multicast scouting off), plays a vehicle that floats still at
the surface, publishing standard ROS 2 messages it encodes itself, and starts
`seahelm run MISSION --connect ENDPOINT` against itself. It decodes the
`sensor_msgs/msg/JointState` commands Seahelm sends, checks them, then goes silent; Seahelm must
see the vehicle lost and write a summary that counts every sample it received and drops none.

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
        self.type_name = type_name
        self.gid = gid
        self.seq = 0

    def put(self, msg):
        self.seq += 1
        att = (self.seq.to_bytes(8, "little", signed=True)
               + time.time_ns().to_bytes(8, "little", signed=True)
               + bytes([16]) + self.gid)
        self.pub.put(bytes(TS.serialize_cdr(msg, self.type_name)), attachment=att)


def stamp(ns):
    return T["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def header(ns, frame):
    return T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id=frame)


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
    }

    run = subprocess.Popen(
        [seahelm, "-q", "run", mission, "--vehicle", vehicle_file, "--connect", endpoint,
         "--link-timeout", "1", "--out", out_dir],
        stderr=subprocess.PIPE, text=True)

    names = None
    deadline = time.time() + 60
    sent = 0
    # Heading 045°, level: in ENU/FLU a yaw of 45° (REP 103), i.e. a quaternion about z.
    yaw = math.radians(90 - 45)
    q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    zero3 = T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    while len(commands) < COMMANDS_WANTED and time.time() < deadline and run.poll() is None:
        ns = time.time_ns()
        pubs["depth"].put(T["geometry_msgs/msg/PointStamped"](
            header=header(ns, "map"), point=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=-0.2)))
        pubs["imu"].put(T["sensor_msgs/msg/Imu"](
            header=header(ns, "base_link"), orientation=q,
            orientation_covariance=np.zeros(9), angular_velocity=zero3,
            angular_velocity_covariance=np.zeros(9), linear_acceleration=zero3,
            linear_acceleration_covariance=np.array([-1.0] + [0.0] * 8)))
        pubs["gps"].put(T["sensor_msgs/msg/NavSatFix"](
            header=header(ns, "base_link"),
            status=T["sensor_msgs/msg/NavSatStatus"](status=0, service=1),
            latitude=50.1667, longitude=-7.0833, altitude=0.0,
            position_covariance=np.zeros(9), position_covariance_type=0))
        twist = T["geometry_msgs/msg/Twist"](linear=zero3, angular=zero3)
        pubs["twist"].put(T["geometry_msgs/msg/TwistWithCovarianceStamped"](
            header=header(ns, "base_link"),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36))))
        pubs["range"].put(T["sensor_msgs/msg/Range"](
            header=header(ns, "base_link"), radiation_type=0, field_of_view=0.5,
            min_range=0.5, max_range=200.0, range=79.8, variance=0.0))
        if names is None and commands:
            names = list(commands[0].name)
        if names is not None:
            pubs["state"].put(T["sensor_msgs/msg/JointState"](
                header=header(ns, "base_link"), name=names,
                position=np.array([0.0] * len(names)), velocity=np.array([0.0] * len(names)),
                effort=np.array([], dtype=np.float64)))
        sent += 1
        time.sleep(0.1)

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

    with open(vehicle_file) as f:
        expected = re.findall(r"^  - name: (\S+)", f.read(), flags=re.M)
    if names != expected:
        problems.append(f"commands name {names}, the vehicle file {expected}")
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
    if summary.get("outcome") != "failed":
        problems.append(f"outcome {summary.get('outcome')}, expected failed (vehicle lost)")
    if not any(e["kind"] == "vehicle_io" for e in summary["events"]):
        problems.append("no vehicle_io event in the summary")
    if link.get("dropped"):
        problems.append(f"Seahelm dropped samples rosbags encoded: {link['dropped']}")
    if link.get("received", 0) < 5 * COMMANDS_WANTED:
        problems.append(f"Seahelm received only {link.get('received')} samples")
    if problems:
        fail("\n".join(sorted(set(problems))))
    print(f"link_peer: ok: {len(commands)} commands decoded by rosbags "
          f"(effectors {names}); Seahelm took {link['received']} samples, dropped none")
    del sub, live
    session.close()


if __name__ == "__main__":
    main()
