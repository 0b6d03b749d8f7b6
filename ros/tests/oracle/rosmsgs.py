"""The tests' rosbags typestore: ROS 2 Humble's types plus every `.msg` file under `ros/msg/`.

Shared by the oracle scripts beside it (`import rosmsgs`): `typestore(msgdefs)` registers the
embedded message definitions (the Autoware ones are not in rosbags' stores) and any further
rosbag2 schema texts given (the foxglove_msgs ones, which jam-ros holds as text), and
`build(ts, typename, value)` turns a JSON value (field names as in the `.msg` files) into a
rosbags message, primitive arrays as numpy arrays.
"""

from __future__ import annotations

import pathlib

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

MSG_DIR = pathlib.Path(__file__).resolve().parents[2] / 'msg'

DTYPES = {
    'bool': np.bool_,
    'byte': np.uint8,
    'char': np.uint8,
    'int8': np.int8,
    'uint8': np.uint8,
    'int16': np.int16,
    'uint16': np.uint16,
    'int32': np.int32,
    'uint32': np.uint32,
    'int64': np.int64,
    'uint64': np.uint64,
    'float32': np.float32,
    'float64': np.float64,
}


def typestore(msgdefs=None):
    """ROS 2 Humble's typestore with every `ros/msg/<pkg>/msg/<Name>.msg` registered, and each
    `name -> text` of `msgdefs` (a rosbag2 `ros2msg` schema: a definition and its
    dependencies) parsed by rosbags and registered."""
    ts = get_typestore(Stores.ROS2_HUMBLE)
    types = {}
    for path in sorted(MSG_DIR.glob('*/msg/*.msg')):
        types.update(get_types_from_msg(path.read_text(), f'{path.parts[-3]}/msg/{path.stem}'))
    ts.register(types)
    for name, text in sorted((msgdefs or {}).items()):
        ts.register(get_types_from_msg(text, name))
    return ts


def build(ts, typename, value):
    """The rosbags message `typename` of JSON object `value`."""
    _, fields = ts.fielddefs[typename]
    return ts.types[typename](**{name: _convert(ts, desc, value[name]) for name, desc in fields})


def _convert(ts, desc, value):
    kind, arg = desc
    if kind == Nodetype.BASE:
        return value
    if kind == Nodetype.NAME:
        return build(ts, arg, value)
    (subkind, subarg), _ = arg
    if subkind == Nodetype.BASE and subarg[0] in DTYPES:
        return np.array(value, dtype=DTYPES[subarg[0]])
    return [_convert(ts, (subkind, subarg), v) for v in value]
