"""A rosbag2 MCAP bag of an INTERACTION track file, written by rosbags or by the mcap package.

usage: make_bag.py WRITER TRACKS.csv EGO_ID OUT_DIR [--leave-ms T] [--shuffle]
  WRITER: `rosbags` (rosbags.rosbag2.Writer, MCAP storage, a rosbag2 directory) or
  `mcap-none`, `mcap-lz4`, `mcap-zstd` (mcap.writer.Writer, chunks so compressed, one file).
  --leave-ms T: the tracked objects leave after T ms (the messages go on, empty).
  --shuffle: the messages are written in a shuffled order (log times unchanged; mcap only).

Track EGO_ID is the ego, on `/localization/kinematic_state` (nav_msgs/Odometry); every other
track is a tracked object on `/perception/object_recognition/tracking/objects`
(autoware_perception_msgs/TrackedObjects), one message per frame of the file (10 Hz), also
when it holds no object. A ROS message carries its heading as a quaternion and its velocity
in the object's own frame (`base_link`), so the file's map-frame velocity is turned by the
heading. Every message is logged at its stamp; at equal log times the tracked objects are
written before the odometry (the replay must still give the node the odometry first). A
`std_msgs/String` on `/jam_test/note` each second is a topic the replay only copies.

stdout: JSON {"mcap": the .mcap file, "tracked": [{"log_time", "stamp": [sec, nanosec],
"uuids": [32 hex digits, ...]}, ...] in log-time order, "odometry_log_times": [...],
"topics": {topic: message count}}.
"""

import csv
import json
import math
import pathlib
import random
import sys
import uuid

import numpy as np
import rosmsgs

TRACKED = '/perception/object_recognition/tracking/objects'
ODOMETRY = '/localization/kinematic_state'
NOTE = '/jam_test/note'
BASE_SEC = 1_700_000_000
CAR = 1
AVAILABLE = 2


def read_tracks(path):
    """{timestamp_ms: [row, ...]} of the track file, rows as dicts."""
    frames = {}
    with open(path, newline='') as f:
        for row in csv.DictReader(f):
            frames.setdefault(int(row['timestamp_ms']), []).append(row)
    return dict(sorted(frames.items()))


def uuid_of(track_id):
    """A stable UUID per track."""
    return uuid.uuid5(uuid.NAMESPACE_OID, f'jam-ros test track {track_id}').bytes


def messages(ts, tracks, ego_id, leave_ms):
    """(topic, type, log_time, message, uuids) in the order to write them."""
    T = ts.types
    zeros36 = np.zeros(36, dtype=np.float64)

    def header(sec, nsec):
        return T['std_msgs/msg/Header'](
            stamp=T['builtin_interfaces/msg/Time'](sec=sec, nanosec=nsec), frame_id='map')

    def pose(row):
        psi = float(row['psi_rad'])
        return T['geometry_msgs/msg/Pose'](
            position=T['geometry_msgs/msg/Point'](x=float(row['x']), y=float(row['y']), z=0.0),
            orientation=T['geometry_msgs/msg/Quaternion'](
                x=0.0, y=0.0, z=math.sin(psi / 2), w=math.cos(psi / 2)))

    def twist(row):
        # The map-frame velocity in the object's frame: turned by -heading.
        psi = float(row['psi_rad'])
        vx, vy = float(row['vx']), float(row['vy'])
        c, s = math.cos(psi), math.sin(psi)
        v3 = T['geometry_msgs/msg/Vector3']
        return T['geometry_msgs/msg/Twist'](
            linear=v3(x=c * vx + s * vy, y=-s * vx + c * vy, z=0.0), angular=v3(x=0.0, y=0.0, z=0.0))

    for t_ms, rows in tracks.items():
        sec, nsec = BASE_SEC + t_ms // 1000, (t_ms % 1000) * 1_000_000
        log_time = sec * 1_000_000_000 + nsec
        objects, uuids = [], []
        ego = None
        for row in rows:
            if int(row['track_id']) == ego_id:
                ego = row
                continue
            if leave_ms is not None and t_ms > leave_ms:
                continue
            uid = uuid_of(int(row['track_id']))
            uuids.append(uid.hex())
            v3 = T['geometry_msgs/msg/Vector3']
            objects.append(T['autoware_perception_msgs/msg/TrackedObject'](
                object_id=T['unique_identifier_msgs/msg/UUID'](uuid=np.frombuffer(uid, dtype=np.uint8)),
                existence_probability=1.0,
                classification=[T['autoware_perception_msgs/msg/ObjectClassification'](
                    label=CAR, probability=1.0)],
                kinematics=T['autoware_perception_msgs/msg/TrackedObjectKinematics'](
                    pose_with_covariance=T['geometry_msgs/msg/PoseWithCovariance'](
                        pose=pose(row), covariance=zeros36),
                    twist_with_covariance=T['geometry_msgs/msg/TwistWithCovariance'](
                        twist=twist(row), covariance=zeros36),
                    acceleration_with_covariance=T['geometry_msgs/msg/AccelWithCovariance'](
                        accel=T['geometry_msgs/msg/Accel'](
                            linear=v3(x=0.0, y=0.0, z=0.0), angular=v3(x=0.0, y=0.0, z=0.0)),
                        covariance=zeros36),
                    orientation_availability=AVAILABLE,
                    is_stationary=False),
                shape=T['autoware_perception_msgs/msg/Shape'](
                    type=0,
                    footprint=T['geometry_msgs/msg/Polygon'](points=[]),
                    dimensions=v3(x=float(row['length']), y=float(row['width']), z=1.5))))
        yield (TRACKED, 'autoware_perception_msgs/msg/TrackedObjects', log_time,
               T['autoware_perception_msgs/msg/TrackedObjects'](
                   header=header(sec, nsec), objects=objects), uuids, (sec, nsec))
        if ego is not None:
            yield (ODOMETRY, 'nav_msgs/msg/Odometry', log_time, T['nav_msgs/msg/Odometry'](
                header=header(sec, nsec), child_frame_id='base_link',
                pose=T['geometry_msgs/msg/PoseWithCovariance'](pose=pose(ego), covariance=zeros36),
                twist=T['geometry_msgs/msg/TwistWithCovariance'](twist=twist(ego), covariance=zeros36)),
                None, None)
        if t_ms % 1000 == 0:
            yield (NOTE, 'std_msgs/msg/String', log_time,
                   T['std_msgs/msg/String'](data=f'note at {t_ms} ms'), None, None)


def main():
    writer_kind, tracks_path, ego_id, out_dir = sys.argv[1:5]
    extra = sys.argv[5:]
    leave_ms = int(extra[extra.index('--leave-ms') + 1]) if '--leave-ms' in extra else None
    ts = rosmsgs.typestore()
    tracks = read_tracks(tracks_path)
    out_dir = pathlib.Path(out_dir)
    report = {'tracked': [], 'odometry_log_times': [], 'topics': {}}
    stream = list(messages(ts, tracks, int(ego_id), leave_ms))
    types = {topic: typ for topic, typ, *_ in stream}
    written = list(stream)
    if '--shuffle' in extra:
        assert writer_kind != 'rosbags'
        random.Random(7).shuffle(written)

    if writer_kind == 'rosbags':
        from rosbags.rosbag2 import StoragePlugin, Writer
        bag = out_dir / 'bag'
        with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            conns = {topic: writer.add_connection(topic, typ, typestore=ts)
                     for topic, typ in types.items()}
            for topic, typ, log_time, msg, _, _ in written:
                writer.write(conns[topic], log_time, ts.serialize_cdr(msg, typ))
        (mcap_path,) = bag.glob('*.mcap')
    else:
        from mcap.writer import CompressionType, Writer
        compression = {'mcap-none': CompressionType.NONE, 'mcap-lz4': CompressionType.LZ4,
                       'mcap-zstd': CompressionType.ZSTD}[writer_kind]
        mcap_path = out_dir / f'{writer_kind}.mcap'
        with open(mcap_path, 'wb') as f:
            # Small chunks: several per bag, so chunk boundaries are crossed.
            writer = Writer(f, chunk_size=4096, compression=compression)
            writer.start(profile='ros2', library='make_bag.py')
            channels = {}
            for topic, typ in types.items():
                msgdef, _ = ts.generate_msgdef(typ, ros_version=2)
                schema = writer.register_schema(typ, 'ros2msg', msgdef.encode())
                channels[topic] = writer.register_channel(topic, 'cdr', schema)
            for topic, typ, log_time, msg, _, _ in written:
                writer.add_message(channels[topic], log_time, bytes(ts.serialize_cdr(msg, typ)),
                                   log_time)
            writer.finish()

    for topic, typ, log_time, msg, uuids, stamp in stream:
        report['topics'][topic] = report['topics'].get(topic, 0) + 1
        if topic == TRACKED:
            report['tracked'].append({'log_time': log_time, 'stamp': list(stamp), 'uuids': uuids})
        if topic == ODOMETRY:
            report['odometry_log_times'].append(log_time)
    report['mcap'] = str(mcap_path)
    print(json.dumps(report))


if __name__ == '__main__':
    main()
