#!/usr/bin/env python3
"""Writes the small npz and .pth fixtures of tests/cli/formats.rs, independently of our readers.

npz files are written by numpy itself (`np.savez_compressed`); hand-made archives and the
checkpoints by Python's own `zipfile` and `pickle`. The checkpoints use the layout of
`torch.save` (an `<name>/data.pkl` pickle, protocol 2, whose storages are persistent ids
`('storage', torch.FloatStorage, key, 'cpu', numel)`, and one `<name>/data/<key>` entry per
storage) without needing torch: stand-in modules named `torch` and `torch._utils` make
`pickle` write the same GLOBAL opcodes torch's pickler writes.

Run from the crate root with a Python that has numpy:  python3 tests/formats_support/make_fixtures.py
"""

import collections
import io
import json
import os
import pickle
import struct
import sys
import types
import zipfile

import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)))


# ---------------------------------------------------------------- npz


def scene_arrays():
    """The reference pair-file arrays of examples/intersection.json (padding as zeros).

    Lanes and crosswalks are stored with twice the points, as the reference preprocessing
    does: the kept points (0, 2, 4, ...) are the scene's, the dropped ones hold 7777, the
    points past the kept range 9999, so a reader that slices wrongly sees them."""
    with open("examples/intersection.json") as f:
        j = json.load(f)
    ego_state = np.array(j["ego_state"], dtype=np.float32)
    nb = np.zeros((33, 11, 9), dtype=np.float32)
    for i, rows in enumerate(j["neighbors_state"]):
        nb[i] = rows
    lanes = np.zeros((2, 6, 100, 17), dtype=np.float32)
    for a, items in enumerate(j["map_lanes"]):
        for i, rows in enumerate(items):
            lanes[a, i] = rows
    cws = np.zeros((2, 4, 50, 3), dtype=np.float32)
    for a, items in enumerate(j["map_crosswalks"]):
        for i, rows in enumerate(items):
            cws[a, i] = rows
    ego = np.stack([ego_state, nb[0]])
    neighbors = nb[1:]
    map_lanes = np.full((2, 6, 300, 17), 9999.0, dtype=np.float32)
    map_lanes[:, :, 1:200:2] = 7777.0
    map_lanes[:, :, 0:200:2] = lanes
    map_crosswalks = np.full((2, 4, 100, 3), 7777.0, dtype=np.float32)
    map_crosswalks[:, :, 0:100:2] = cws
    pose = j["pose"]
    return dict(
        ego=ego,
        neighbors=neighbors,
        map_lanes=map_lanes,
        map_crosswalks=map_crosswalks,
        object_type=np.array(j["object_types"], dtype=np.int64),
        object_index=np.array(j["track_ids"], dtype=np.int64),
        current_state=np.array([pose["x"], pose["y"], 0.0, pose["heading"]], dtype=np.float64),
    )


def write_npz():
    arrays = scene_arrays()
    np.savez_compressed(os.path.join(OUT, "pair_compressed.npz"), **arrays)
    np.savez_compressed(os.path.join(OUT, "ego_int32.npz"), ego=arrays["ego"].astype(np.int32))
    np.savez(os.path.join(OUT, "ego_stored.npz"), ego=arrays["ego"])
    wrong = dict(arrays)
    wrong["map_lanes"] = arrays["map_lanes"].astype(np.float64)
    np.savez_compressed(os.path.join(OUT, "lanes_float64.npz"), **wrong)

    # An array whose header claims 10^12 elements over 8 bytes of data.
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000, 1000000), }"
    header += " " * (117 - len(header)) + "\n"
    npy = b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + b"\0" * 8
    with zipfile.ZipFile(os.path.join(OUT, "claims_1e12.npz"), "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("ego.npy", npy)

    # A deflated entry whose directory claims 200 MB (under NPZ_MAX_ARRAY_BYTES) for 1 kB of
    # zeros deflated to a few bytes: the sizes in the local and central headers are patched.
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("ego.npy", b"\0" * 1000)
    data = bytearray(buf.getvalue())
    for sig, size_at in ((b"PK\x03\x04", 22), (b"PK\x01\x02", 24)):
        at = data.index(sig)
        data[at + size_at : at + size_at + 4] = struct.pack("<I", 200_000_000)
    with open(os.path.join(OUT, "bomb.npz"), "wb") as f:
        f.write(bytes(data))


def write_error_cases():
    """The bad pair files of tests/data/error_cases.json: a NaN in agent 0's current state, and
    an agent type outside its table (7; types are 0..3)."""
    arrays = scene_arrays()
    nan = dict(arrays)
    nan["ego"] = arrays["ego"].copy()
    nan["ego"][0, 10, 0] = np.nan
    np.savez_compressed(os.path.join(OUT, "ego_nan.npz"), **nan)
    bad_type = dict(arrays)
    bad_type["ego"] = arrays["ego"].copy()
    bad_type["ego"][0, 10, 8] = 7.0
    np.savez_compressed(os.path.join(OUT, "ego_type_7.npz"), **bad_type)


# ---------------------------------------------------------------- .pth


def fake_module(name):
    m = types.ModuleType(name)
    sys.modules[name] = m
    return m


torch = fake_module("torch")
torch_utils = fake_module("torch._utils")
torch_tensor = fake_module("torch._tensor")


def fake_function(module, name):
    def f(*args):
        raise RuntimeError("never called")

    f.__module__ = module.__name__
    f.__name__ = f.__qualname__ = name
    setattr(module, name, f)
    return f


rebuild_tensor_v2 = fake_function(torch_utils, "_rebuild_tensor_v2")
rebuild_from_type_v2 = fake_function(torch_tensor, "_rebuild_from_type_v2")
for storage_name in ("FloatStorage", "LongStorage", "HalfStorage"):
    cls = type(storage_name, (), {})
    cls.__module__ = "torch"
    setattr(torch, storage_name, cls)
TensorType = type("Tensor", (), {})
TensorType.__module__ = "torch"
torch.Tensor = TensorType


class Storage:
    def __init__(self, kind, key, data, numel=None, fields=5):
        self.kind, self.key, self.data = kind, key, data
        self.numel = numel if numel is not None else len(data) // STORAGE_SIZE[kind]
        self.fields = fields


STORAGE_SIZE = {"FloatStorage": 4, "LongStorage": 8, "HalfStorage": 2}


class Tensor:
    def __init__(self, storage, offset, size, stride, via_type_v2=False):
        self.args = (storage, offset, tuple(size), tuple(stride), False, collections.OrderedDict())
        self.via_type_v2 = via_type_v2

    def __reduce_ex__(self, proto):
        if self.via_type_v2:
            return (rebuild_from_type_v2, (rebuild_tensor_v2, torch.Tensor, self.args, {}))
        return (rebuild_tensor_v2, self.args)


class Injected:
    """What a hostile checkpoint would add: a call of os.system."""

    def __reduce__(self):
        return (os.system, ("touch jam_pickle_ran",))


class Unknown:
    """An object of a class no reader knows (pickled as `__main__.Unknown`)."""


class Pickler(pickle.Pickler):
    def persistent_id(self, obj):
        if isinstance(obj, Storage):
            pid = ("storage", getattr(torch, obj.kind), obj.key, "cpu", obj.numel)
            return pid[: obj.fields]
        return None


def write_pth(name, obj, storages, deflate=False, raw_pickle=None):
    buf = io.BytesIO()
    if raw_pickle is None:
        Pickler(buf, protocol=2).dump(obj)
        raw_pickle = buf.getvalue()
    method = zipfile.ZIP_DEFLATED if deflate else zipfile.ZIP_STORED
    stem = name.rsplit(".", 1)[0]
    with zipfile.ZipFile(os.path.join(OUT, name), "w", method) as z:
        z.writestr(f"{stem}/data.pkl", raw_pickle)
        z.writestr(f"{stem}/byteorder", b"little")
        for s in storages:
            z.writestr(f"{stem}/data/{s.key}", s.data)
        z.writestr(f"{stem}/version", b"3\n")


def f32(values):
    return struct.pack(f"<{len(values)}f", *values)


def write_checkpoints():
    # Storage 0: six floats 0..5; storage 1: two int64; storage 2: four halves 1, 2, 3, 4.
    s0 = Storage("FloatStorage", "0", f32([0, 1, 2, 3, 4, 5]))
    s1 = Storage("LongStorage", "1", struct.pack("<2q", 7, -3))
    s2 = Storage("HalfStorage", "2", struct.pack("<4e", 1, 2, 3, 4))
    state = collections.OrderedDict()
    state["module.a"] = Tensor(s0, 0, (2, 3), (3, 1))
    # The transpose of a: [[0, 3], [1, 4], [2, 5]].
    state["module.a_t"] = Tensor(s0, 0, (3, 2), (1, 3))
    # Elements 2..=4 of storage 0.
    state["module.slice"] = Tensor(s0, 2, (3,), (1,))
    state["module.count"] = Tensor(s1, 0, (2,), (1,))
    state["module.half"] = Tensor(s2, 0, (2, 2), (2, 1))
    state._metadata = {"": {"version": 1}}  # as nn.Module.state_dict() sets (pickled by BUILD)
    write_pth("tiny.pth", {"model_states": state, "current_ep": 3}, [s0, s1, s2])

    def with_state(extra):
        st = collections.OrderedDict()
        st["module.a"] = Tensor(s0, 0, (2, 3), (3, 1))
        st.update(extra)
        return {"model_states": st, "current_ep": 3}

    write_pth("os_system.pth", with_state({"evil": Injected()}), [s0])
    write_pth("unknown_global.pth", with_state({"extra": Unknown()}), [s0])
    write_pth(
        "rebuild_from_type_v2.pth",
        with_state({"module.b": Tensor(s0, 0, (6,), (1,), via_type_v2=True)}),
        [s0],
    )
    short = Storage("FloatStorage", "0", f32([0] * 6), fields=3)
    write_pth("short_storage_tuple.pth", {"w": Tensor(short, 0, (6,), (1,))}, [short])
    missing = Storage("FloatStorage", "5", f32([0] * 6))
    write_pth("missing_storage.pth", with_state({"module.b": Tensor(missing, 0, (6,), (1,))}), [s0])
    write_pth(
        "claims_1e12_elements.pth",
        with_state({"module.b": Tensor(s0, 0, (10**6, 10**6), (0, 0))}),
        [s0],
    )
    huge = Storage("FloatStorage", "3", f32([0] * 6), numel=10**12)
    write_pth("storage_claims_1e12.pth", {"w": Tensor(huge, 0, (6,), (1,))}, [huge])
    # 10^6 MARKs (deflated to a few kB).
    write_pth("deep.pth", None, [], deflate=True, raw_pickle=b"\x80\x02" + b"(" * 10**6)
    # An empty tuple memoised, then 106 times a pair of the memo entry stored over it:
    # 2^106 values if the memo is copied, 640 bytes of pickle.
    doubler = b"\x80\x02)q\x00" + b"h\x00h\x00\x86q\x00" * 106 + b"."
    write_pth("memo_doubler.pth", None, [], raw_pickle=doubler)


# ---------------------------------------------------------------- safetensors


def write_safetensors():
    """A small safetensors file, written by hand from the format's definition (an 8-byte
    little-endian header length, a JSON header, the data): f32 [2, 2] = 1, 2, 3, 4; f16 [3] =
    0.5, 1.5, 2.5; i64 [2] = 7, -3; u8 [2] = 1, 2."""
    tensors = [
        ("w32", "F32", [2, 2], struct.pack("<4f", 1, 2, 3, 4)),
        ("w16", "F16", [3], struct.pack("<3e", 0.5, 1.5, 2.5)),
        ("count", "I64", [2], struct.pack("<2q", 7, -3)),
        ("mask", "U8", [2], bytes([1, 2])),
    ]
    header, data = {"__metadata__": {"format": "pt"}}, b""
    for name, dtype, shape, raw in tensors:
        header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [len(data), len(data) + len(raw)]}
        data += raw
    text = json.dumps(header).encode()
    with open(os.path.join(OUT, "small.safetensors"), "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text + data)


if __name__ == "__main__":
    write_npz()
    write_error_cases()
    write_checkpoints()
    write_safetensors()
