"""What an MCAP file holds, as two independent readers see it.

usage: read_bag.py FILE.mcap [--mcap-only]

stdout: JSON
- "mcap": by the `mcap` package's reader: "profile"; "channels", by id, each with its topic,
  message encoding, metadata, schema (name, encoding, data as hex) and messages in file order
  ([log_time, publish_time, sequence, sha256 of the data]);
- "rosbags" (unless --mcap-only: rosbags opens only `ros2` files): by rosbags' MCAP storage
  reader, in log-time order, every `cdr` message
  deserialized with types built from the file's own `ros2msg` schemas: per topic the count,
  and for `autoware_perception_msgs/msg/PredictedObjects` each message's log time, stamp,
  frame, and per object its UUID (hex) and paths (poses, time step, confidence); for
  `foxglove_msgs/msg/SceneUpdate` ("scene") each message's log time, its entities' ids,
  frame ids, timestamps, lifetimes, metadata, counts of each primitive, the lines' types,
  points and colours, and its deletions' types and ids.
"""

import hashlib
import json
import pathlib
import sys

from mcap.reader import make_reader
from rosbags.rosbag2.storage_mcap import McapReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

PREDICTED = 'autoware_perception_msgs/msg/PredictedObjects'
SCENE = 'foxglove_msgs/msg/SceneUpdate'
PRIMITIVES = ['arrows', 'cubes', 'spheres', 'cylinders', 'lines', 'triangles', 'texts', 'models']


def by_mcap(path):
    out = {'channels': {}}
    with open(path, 'rb') as f:
        reader = make_reader(f)
        out['profile'] = reader.get_header().profile
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            c = out['channels'].setdefault(str(channel.id), {
                'topic': channel.topic,
                'message_encoding': channel.message_encoding,
                'metadata': dict(channel.metadata),
                'schema': None if schema is None else {
                    'name': schema.name, 'encoding': schema.encoding, 'data': schema.data.hex()},
                'messages': [],
            })
            c['messages'].append([message.log_time, message.publish_time, message.sequence,
                                  hashlib.sha256(message.data).hexdigest()])
    return out


def by_rosbags(path):
    reader = McapReader(pathlib.Path(path))
    reader.open()
    try:
        ts = get_typestore(Stores.EMPTY)
        types = {}
        for conn in reader.connections:
            if conn.msgdef.data and conn.ext.serialization_format == 'cdr':
                types.update(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        ts.register(types)
        cdr = [c for c in reader.connections if c.ext.serialization_format == 'cdr']
        out = {'counts': {}, 'predicted': [], 'scene': []}
        for conn, log_time, data in reader.messages(cdr):
            msg = ts.deserialize_cdr(data, conn.msgtype)
            out['counts'][conn.topic] = out['counts'].get(conn.topic, 0) + 1
            if conn.msgtype == SCENE:
                out['scene'].append(scene_update(conn.topic, log_time, msg))
            if conn.msgtype != PREDICTED:
                continue
            out['predicted'].append({
                'topic': conn.topic,
                'log_time': log_time,
                'stamp': [msg.header.stamp.sec, msg.header.stamp.nanosec],
                'frame_id': msg.header.frame_id,
                'objects': [{
                    'uuid': bytes(o.object_id.uuid).hex(),
                    'paths': [{
                        'poses': len(p.path),
                        'time_step': [p.time_step.sec, p.time_step.nanosec],
                        'confidence': float(p.confidence),
                    } for p in o.kinematics.predicted_paths],
                } for o in msg.objects],
            })
        return out
    finally:
        reader.close()


def scene_update(topic, log_time, msg):
    def time(t):
        return [t.sec, t.nanosec]

    return {
        'topic': topic,
        'log_time': log_time,
        'entities': [{
            'id': e.id,
            'frame_id': e.frame_id,
            'timestamp': time(e.timestamp),
            'lifetime': time(e.lifetime),
            'frame_locked': bool(e.frame_locked),
            'metadata': {kv.key: kv.value for kv in e.metadata},
            'counts': {k: len(getattr(e, k)) for k in PRIMITIVES},
            'line_types': [int(line.type) for line in e.lines],
            'line_points': [len(line.points) for line in e.lines],
            'line_colors': [[float(line.color.r), float(line.color.g), float(line.color.b),
                             float(line.color.a)] for line in e.lines],
        } for e in msg.entities],
        'deletions': [[int(d.type), d.id, time(d.timestamp)] for d in msg.deletions],
    }


def main():
    path = sys.argv[1]
    out = {'mcap': by_mcap(path)}
    if '--mcap-only' not in sys.argv[2:]:
        out['rosbags'] = by_rosbags(path)
    print(json.dumps(out))


if __name__ == '__main__':
    main()
