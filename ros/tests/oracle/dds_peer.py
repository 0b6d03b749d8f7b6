"""The live test's DDS peer: Eclipse Cyclone DDS (Python `cyclonedds`), on loopback only.

Plays a tracker and a localization stack at 10 Hz to `jam-ros node` on DDS domain `--domain`:
for each frame of the INTERACTION track file (car 1 is the ego, published as nav_msgs/Odometry
on /localization/kinematic_state; car 2 and synthetic objects of every other classification
are autoware_perception_msgs/TrackedObjects on /perception/object_recognition/tracking/objects)
it publishes the odometry, then the tracked objects, and waits for the node's
PredictedObjects (/perception/object_recognition/objects) with that stamp. Then, with
`--hostile`, four bad inputs (a duplicated UUID, a NaN pose, a zero quaternion, a stamp going
backwards), each waited for too; with `--burst`, five tracked-objects messages back to back,
waiting only for the newest's answer. Writes what it sent and received as JSON (`--out`):
every message as its fields, floats that are not finite as the strings "nan", "inf", "-inf".

Cyclone is configured before the domain is created (CYCLONEDDS_URI, set here): the network
interface 127.0.0.1 only, no multicast, discovery by unicast to 127.0.0.1. Nothing is sent to
any other address.

Usage: dds_peer.py --domain N --tracks CSV --out JSON [--hostile] [--burst]
                   [--match-timeout S] [--reply-timeout S]
"""

import argparse
import csv
import dataclasses
import hashlib
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field

CYCLONE_CONFIG = """<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
"""
# Before cyclonedds reads it (at the first domain participant).
os.environ["CYCLONEDDS_URI"] = CYCLONE_CONFIG

from cyclonedds.core import Policy, Qos, ReadCondition, SampleState, ViewState, InstanceState, WaitSet  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.idl.types import array, float32, float64, int32, sequence, uint8, uint32  # noqa: E402
from cyclonedds.pub import DataWriter, Publisher  # noqa: E402
from cyclonedds.sub import DataReader, Subscriber  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402


def dds(name):
    """ROS 2's DDS type name of `pkg/msg/Name`."""
    pkg, _, ty = name.split("/")
    return f"{pkg}::msg::dds_::{ty}_"


# --- the message types, field for field as ros/msg/*.msg -----------------------------------

@dataclass
class Time(IdlStruct, typename=dds("builtin_interfaces/msg/Time")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Duration(IdlStruct, typename=dds("builtin_interfaces/msg/Duration")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header(IdlStruct, typename=dds("std_msgs/msg/Header")):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class UUID(IdlStruct, typename=dds("unique_identifier_msgs/msg/UUID")):
    uuid: array[uint8, 16] = field(default_factory=lambda: [0] * 16)


@dataclass
class Point(IdlStruct, typename=dds("geometry_msgs/msg/Point")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Point32(IdlStruct, typename=dds("geometry_msgs/msg/Point32")):
    x: float32 = 0.0
    y: float32 = 0.0
    z: float32 = 0.0


@dataclass
class Vector3(IdlStruct, typename=dds("geometry_msgs/msg/Vector3")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Quaternion(IdlStruct, typename=dds("geometry_msgs/msg/Quaternion")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
class Pose(IdlStruct, typename=dds("geometry_msgs/msg/Pose")):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
class PoseWithCovariance(IdlStruct, typename=dds("geometry_msgs/msg/PoseWithCovariance")):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Twist(IdlStruct, typename=dds("geometry_msgs/msg/Twist")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class TwistWithCovariance(IdlStruct, typename=dds("geometry_msgs/msg/TwistWithCovariance")):
    twist: Twist = field(default_factory=Twist)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Accel(IdlStruct, typename=dds("geometry_msgs/msg/Accel")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class AccelWithCovariance(IdlStruct, typename=dds("geometry_msgs/msg/AccelWithCovariance")):
    accel: Accel = field(default_factory=Accel)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Polygon(IdlStruct, typename=dds("geometry_msgs/msg/Polygon")):
    points: sequence[Point32] = field(default_factory=list)


@dataclass
class Odometry(IdlStruct, typename=dds("nav_msgs/msg/Odometry")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
class ObjectClassification(IdlStruct, typename=dds("autoware_perception_msgs/msg/ObjectClassification")):
    label: uint8 = 0
    probability: float32 = 0.0


@dataclass
class Shape(IdlStruct, typename=dds("autoware_perception_msgs/msg/Shape")):
    type: uint8 = 0
    footprint: Polygon = field(default_factory=Polygon)
    dimensions: Vector3 = field(default_factory=Vector3)


@dataclass
class TrackedObjectKinematics(IdlStruct, typename=dds("autoware_perception_msgs/msg/TrackedObjectKinematics")):
    pose_with_covariance: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist_with_covariance: TwistWithCovariance = field(default_factory=TwistWithCovariance)
    acceleration_with_covariance: AccelWithCovariance = field(default_factory=AccelWithCovariance)
    orientation_availability: uint8 = 0
    is_stationary: bool = False


@dataclass
class TrackedObject(IdlStruct, typename=dds("autoware_perception_msgs/msg/TrackedObject")):
    object_id: UUID = field(default_factory=UUID)
    existence_probability: float32 = 0.0
    classification: sequence[ObjectClassification] = field(default_factory=list)
    kinematics: TrackedObjectKinematics = field(default_factory=TrackedObjectKinematics)
    shape: Shape = field(default_factory=Shape)


@dataclass
class TrackedObjects(IdlStruct, typename=dds("autoware_perception_msgs/msg/TrackedObjects")):
    header: Header = field(default_factory=Header)
    objects: sequence[TrackedObject] = field(default_factory=list)


@dataclass
class PredictedPath(IdlStruct, typename=dds("autoware_perception_msgs/msg/PredictedPath")):
    path: sequence[Pose] = field(default_factory=list)
    time_step: Duration = field(default_factory=Duration)
    confidence: float32 = 0.0


@dataclass
class PredictedObjectKinematics(IdlStruct, typename=dds("autoware_perception_msgs/msg/PredictedObjectKinematics")):
    initial_pose_with_covariance: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    initial_twist_with_covariance: TwistWithCovariance = field(default_factory=TwistWithCovariance)
    initial_acceleration_with_covariance: AccelWithCovariance = field(default_factory=AccelWithCovariance)
    predicted_paths: sequence[PredictedPath] = field(default_factory=list)


@dataclass
class PredictedObject(IdlStruct, typename=dds("autoware_perception_msgs/msg/PredictedObject")):
    object_id: UUID = field(default_factory=UUID)
    existence_probability: float32 = 0.0
    classification: sequence[ObjectClassification] = field(default_factory=list)
    kinematics: PredictedObjectKinematics = field(default_factory=PredictedObjectKinematics)
    shape: Shape = field(default_factory=Shape)


@dataclass
class PredictedObjects(IdlStruct, typename=dds("autoware_perception_msgs/msg/PredictedObjects")):
    header: Header = field(default_factory=Header)
    objects: sequence[PredictedObject] = field(default_factory=list)


# --- the scenario -------------------------------------------------------------------------

# Stamps: this many seconds plus the track file's timestamp_ms.
BASE_SEC = 1000

CAR, TRUCK, BUS, TRAILER, MOTORCYCLE, BICYCLE, PEDESTRIAN, ANIMAL = 1, 2, 3, 4, 5, 6, 7, 8
UNKNOWN, HAZARD, OVER_DRIVABLE, UNDER_DRIVABLE = 0, 9, 10, 11
BOUNDING_BOX, CYLINDER, POLYGON = 0, 1, 2

# Synthetic objects beside the track file's car 2, one of every other classification:
# (name, classification [(label, probability)], shape, dimensions, start (x, y) at `since_ms`,
# map-frame velocity (vx, vy), heading (None: along the velocity), visible from/until ms).
# Positions are irregular so that no two objects tie in distance to the ego.
SYNTHETIC = [
    ("truck", [(TRUCK, 1.0)], BOUNDING_BOX, (9.1, 2.6, 3.4), (88.3, 8.7), (-6.0, 0.0), None, 1500, 10000),
    ("bus", [(BUS, 0.9)], BOUNDING_BOX, (11.8, 2.5, 3.1), (3.7, -2.9), (7.5, 0.0), None, 100, 10000),
    ("trailer", [(TRAILER, 0.8)], BOUNDING_BOX, (7.2, 2.4, 3.0), (61.4, -6.2), (0.0, 0.0), 0.02, 100, 10000),
    ("motorcycle", [(MOTORCYCLE, 1.0)], BOUNDING_BOX, (2.1, 0.8, 1.5), (14.9, 5.3), (12.0, 0.3), None, 2300, 9000),
    # Two classifications: the more probable (bicycle) is the class.
    ("bicycle", [(PEDESTRIAN, 0.3), (BICYCLE, 0.7)], BOUNDING_BOX, (1.8, 0.6, 1.6), (40.2, 0.2), (4.1, 0.0), None, 100, 10000),
    # A pedestrian whose heading is not its motion: its twist has a lateral part.
    ("pedestrian", [(PEDESTRIAN, 1.0)], CYLINDER, (0.6, 0.6, 1.7), (52.6, 11.3), (-0.9, -0.8), 2.0, 100, 10000),
    ("animal", [(ANIMAL, 0.6)], BOUNDING_BOX, (1.1, 0.5, 0.8), (71.9, 13.8), (0.4, -1.1), None, 3100, 10000),
    ("unknown", [(UNKNOWN, 0.5)], BOUNDING_BOX, (1.3, 1.2, 1.0), (25.5, -8.4), (0.0, 0.5), None, 100, 10000),
    ("hazard", [(HAZARD, 0.7)], POLYGON, (2.0, 1.0, 0.5), (33.3, 3.9), (0.0, 0.0), 0.5, 600, 10000),
    ("over_drivable", [(OVER_DRIVABLE, 0.9)], BOUNDING_BOX, (0.5, 0.5, 0.1), (66.6, 2.7), (0.0, 0.0), 1.0, 100, 10000),
    ("under_drivable", [(UNDER_DRIVABLE, 0.9)], BOUNDING_BOX, (4.0, 12.0, 0.5), (79.4, 4.1), (0.0, 0.0), 1.5707, 100, 10000),
]


def uuid_of(name):
    return list(hashlib.sha256(name.encode()).digest()[:16])


def quaternion(yaw):
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def stamp_of(ms):
    return Time(sec=BASE_SEC + ms // 1000, nanosec=(ms % 1000) * 1_000_000)


def body_twist(vx, vy, yaw):
    """The map-frame velocity (vx, vy) in the frame of an object heading `yaw` (ROS: twist in
    the child frame)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return Vector3(x=c * vx + s * vy, y=-s * vx + c * vy, z=0.0)


def tracked_object(name, classification, shape_type, dims, x, y, vx, vy, yaw, z=0.0):
    footprint = Polygon()
    if shape_type == POLYGON:
        hl, hw = dims[0] / 2.0, dims[1] / 2.0
        footprint = Polygon(points=[Point32(x=px, y=py, z=0.0) for px, py in
                                    [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]])
    cov = [0.0] * 36
    cov[0] = cov[7] = 0.1
    return TrackedObject(
        object_id=UUID(uuid=uuid_of(name)),
        existence_probability=0.9,
        classification=[ObjectClassification(label=l, probability=p) for l, p in classification],
        kinematics=TrackedObjectKinematics(
            pose_with_covariance=PoseWithCovariance(
                pose=Pose(position=Point(x=x, y=y, z=z), orientation=quaternion(yaw)), covariance=cov),
            twist_with_covariance=TwistWithCovariance(twist=Twist(linear=body_twist(vx, vy, yaw))),
            orientation_availability=2,
            is_stationary=(vx == 0.0 and vy == 0.0),
        ),
        shape=Shape(type=shape_type, footprint=footprint,
                    dimensions=Vector3(x=dims[0], y=dims[1], z=dims[2])),
    )


def read_tracks(path):
    """{ms: {track_id: row}} of an INTERACTION vehicle track file."""
    frames = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            ms = int(row["timestamp_ms"])
            frames.setdefault(ms, {})[int(row["track_id"])] = {
                k: float(row[k]) for k in ("x", "y", "vx", "vy", "psi_rad", "length", "width")}
    return frames


def ego_odometry(ms, car):
    yaw = car["psi_rad"]
    return Odometry(
        header=Header(stamp=stamp_of(ms), frame_id="map"),
        child_frame_id="base_link",
        pose=PoseWithCovariance(pose=Pose(position=Point(x=car["x"], y=car["y"], z=0.0),
                                          orientation=quaternion(yaw))),
        twist=TwistWithCovariance(twist=Twist(linear=body_twist(car["vx"], car["vy"], yaw))),
    )


def scene_objects(ms, cars):
    objects = []
    if 2 in cars:
        c = cars[2]
        objects.append(tracked_object("car2", [(CAR, 1.0)], BOUNDING_BOX, (c["length"], c["width"], 1.6),
                                      c["x"], c["y"], c["vx"], c["vy"], c["psi_rad"]))
    for name, cls, shape, dims, (x0, y0), (vx, vy), yaw, since, until in SYNTHETIC:
        if since <= ms <= until:
            t = (ms - since) / 1000.0
            heading = yaw if yaw is not None else math.atan2(vy, vx)
            objects.append(tracked_object(name, cls, shape, dims, x0 + vx * t, y0 + vy * t, vx, vy, heading))
    return objects


def normal_frames(tracks):
    out = []
    for ms in sorted(tracks):
        cars = tracks[ms]
        if 1 not in cars:
            continue
        tracked = TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"),
                                 objects=scene_objects(ms, cars))
        out.append(("normal", ego_odometry(ms, cars[1]), tracked))
    return out


def extrapolate(tracks, ms):
    """The cars at `ms` past the end of the track file, at constant velocity."""
    last = max(tracks)
    dt = (ms - last) / 1000.0
    return {tid: dict(c, x=c["x"] + c["vx"] * dt, y=c["y"] + c["vy"] * dt) for tid, c in tracks[last].items()}


def hostile_frames(tracks):
    last = max(tracks)
    out = []
    # A duplicated UUID: a second object with car 2's id.
    ms = last + 100
    cars = extrapolate(tracks, ms)
    objs = scene_objects(min(ms, 10000), cars)
    twin = dataclasses.replace(objs[0])
    twin.kinematics = dataclasses.replace(objs[0].kinematics)
    twin.kinematics.pose_with_covariance = PoseWithCovariance(
        pose=Pose(position=Point(x=cars[2]["x"] - 7.0, y=cars[2]["y"], z=0.0), orientation=quaternion(math.pi)))
    objs.append(twin)
    out.append(("duplicate_uuid", ego_odometry(ms, cars[1]),
                TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"), objects=objs)))
    # A NaN pose.
    ms = last + 200
    cars = extrapolate(tracks, ms)
    objs = scene_objects(min(ms, 10000), cars)
    objs[1].kinematics.pose_with_covariance.pose.position.x = float("nan")
    out.append(("nan_pose", ego_odometry(ms, cars[1]),
                TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"), objects=objs)))
    # A zero quaternion.
    ms = last + 300
    cars = extrapolate(tracks, ms)
    objs = scene_objects(min(ms, 10000), cars)
    objs[2].kinematics.pose_with_covariance.pose.orientation = Quaternion(x=0.0, y=0.0, z=0.0, w=0.0)
    out.append(("zero_quaternion", ego_odometry(ms, cars[1]),
                TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"), objects=objs)))
    # The stamp going backwards (5 s before the previous one).
    ms = last - 5000
    cars = tracks[ms]
    out.append(("stamp_backwards", ego_odometry(ms, cars[1]),
                TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"), objects=scene_objects(ms, cars))))
    return out


def burst_frames(tracks):
    last = max(tracks)
    out = []
    for i in range(5):
        ms = last + 400 + 100 * i
        cars = extrapolate(tracks, ms)
        out.append(("burst", ego_odometry(ms, cars[1]),
                    TrackedObjects(header=Header(stamp=stamp_of(ms), frame_id="map"),
                                   objects=scene_objects(10000, cars))))
    return out


# --- JSON ---------------------------------------------------------------------------------

def plain(value):
    """A message as JSON values (non-finite floats as strings)."""
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (bytes, bytearray)):
        # A uint8 array comes back from the wire as bytes.
        return list(value)
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


# --- the run ------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--tracks", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--hostile", action="store_true")
    ap.add_argument("--burst", action="store_true")
    ap.add_argument("--match-timeout", type=float, default=30.0)
    ap.add_argument("--reply-timeout", type=float, default=30.0)
    ap.add_argument("--period", type=float, default=0.1)
    args = ap.parse_args()

    dp = DomainParticipant(args.domain)
    # Autoware's QoS for the stage (reliable, volatile, keep-last 1), XCDR1 as ROS 2 writes.
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
              Policy.History.KeepLast(1), Policy.DataRepresentation(use_cdrv0_representation=True))
    # The output reader keeps more, to see whatever the node sends.
    reader_qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
                     Policy.History.KeepLast(64), Policy.DataRepresentation(use_cdrv0_representation=True))
    pub, sub = Publisher(dp), Subscriber(dp)
    odo_w = DataWriter(pub, Topic(dp, "rt/localization/kinematic_state", Odometry), qos)
    trk_w = DataWriter(pub, Topic(dp, "rt/perception/object_recognition/tracking/objects", TrackedObjects), qos)
    out_r = DataReader(sub, Topic(dp, "rt/perception/object_recognition/objects", PredictedObjects), reader_qos)
    waitset = WaitSet(dp)
    waitset.attach(ReadCondition(out_r, SampleState.Any | ViewState.Any | InstanceState.Any))

    # Discovery: both writers and the reader matched with the node.
    t_end = time.monotonic() + args.match_timeout
    while time.monotonic() < t_end:
        if (odo_w.get_publication_matched_status().current_count > 0
                and trk_w.get_publication_matched_status().current_count > 0
                and out_r.get_subscription_matched_status().current_count > 0):
            break
        time.sleep(0.05)
    else:
        print("dds_peer: the node was not discovered within the match timeout", file=sys.stderr)
        return 2
    # Let the node's readers see the writers too (its side of the match).
    time.sleep(0.5)

    tracks = read_tracks(args.tracks)
    frames = normal_frames(tracks)
    if args.hostile:
        frames += hostile_frames(tracks)
    bursts = burst_frames(tracks) if args.burst else []

    sent, received = [], []
    # Answers per stamp (a stamp going backwards repeats one).
    answered = {}

    def take_outputs(until, want, before=0):
        """Takes outputs until `want` (a (sec, nanosec)) has more than `before` answers or
        `until` passes."""
        while True:
            for m in out_r.take(N=64):
                t = time.perf_counter()
                key = (m.header.stamp.sec, m.header.stamp.nanosec)
                answered[key] = answered.get(key, 0) + 1
                received.append({"t_receive": t, "message": plain(m)})
            if answered.get(want, 0) > before:
                return True
            left = until - time.monotonic()
            if left <= 0:
                return False
            waitset.wait(duration(seconds=min(left, 0.5)))

    start = time.monotonic()
    for i, (kind, odom, tracked) in enumerate(frames):
        # 10 Hz, unless the node is slower: never two inputs in flight.
        delay = start + i * args.period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        key = (tracked.header.stamp.sec, tracked.header.stamp.nanosec)
        before = answered.get(key, 0)
        odo_w.write(odom)
        t_publish = time.perf_counter()
        trk_w.write(tracked)
        sent.append({"kind": kind, "t_publish": t_publish, "odometry": plain(odom), "tracked": plain(tracked)})
        if not take_outputs(time.monotonic() + args.reply_timeout, key, before):
            print(f"dds_peer: no answer for stamp {key} within {args.reply_timeout} s", file=sys.stderr)
            break
    if bursts:
        for kind, odom, tracked in bursts:
            odo_w.write(odom)
            t_publish = time.perf_counter()
            trk_w.write(tracked)
            sent.append({"kind": kind, "t_publish": t_publish, "odometry": plain(odom), "tracked": plain(tracked)})
        last = (bursts[-1][2].header.stamp.sec, bursts[-1][2].header.stamp.nanosec)
        if not take_outputs(time.monotonic() + args.reply_timeout, last):
            print(f"dds_peer: no answer for the burst's newest stamp {last}", file=sys.stderr)
        # Anything else the node still sends for the burst.
        take_outputs(time.monotonic() + 0.5, None)
    odo_w.wait_for_acks(duration(seconds=1))
    with open(args.out, "w") as f:
        json.dump({"domain": args.domain, "sent": sent, "received": received}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
