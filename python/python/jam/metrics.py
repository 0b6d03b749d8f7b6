"""Waymo's interaction-prediction metrics without TensorFlow.

`motion_metrics(...)` is a drop-in for `waymo_open_dataset`'s
`py_metrics_ops.motion_metrics`: the same array inputs in the same order and layout, the same
per-breakdown outputs (min_ade, min_fde, miss_rate, overlap_rate, mean_average_precision, in
the order of `config_util.get_breakdown_names_from_motion_config`), plus soft mAP, the
breakdown names and the paper's averages. It follows the evaluation server's C++ (see the
Rust crate's `jam::metrics` for the readings we chose).

Because mAP pools samples over the whole dataset, averaging per-batch metrics is wrong: add
batches to an `Accumulator` instead, which merges exactly across processes (it pickles) and
gives the same numbers as one call over everything.

Inputs (B batch rows, one scenario each; M joint predictions per scenario; K modes; N agents
per joint prediction; A ground-truth agents; TP prediction points; TG ground-truth states):

- `prediction_trajectory` [B, M, K, N, TP, 2]: predicted x, y at the prediction rate
  (TP = 16 for the challenge: track steps 15, 20, ..., 90).
- `prediction_score` [B, M, K]: the modes' confidences (not normalised).
- `ground_truth_trajectory` [B, A, TG, 7]: x, y, length, width, heading, velocity_x,
  velocity_y (TG = 91 for the challenge, current state at index 10).
- `ground_truth_is_valid` [B, A, TG]: bool.
- `prediction_ground_truth_indices` [B, M, N]: the agent (index into A) each predicted
  trajectory belongs to.
- `prediction_ground_truth_indices_mask` [B, M, N]: bool; a joint prediction must have
  exactly 2 unmasked agents (the interaction challenge), or none (padding, skipped).
- `object_type` [B, A]: WOMD types (1 vehicle, 2 pedestrian, 3 cyclist, 4 other, 0 unset).
- `object_id` [B, A] (optional, default: the agent index); `scenario_id` [B] (optional,
  used in messages).

Arrays may be numpy arrays of any dtype numpy can cast, or anything `numpy.asarray` reads
(lists, CPU torch tensors, eager TensorFlow tensors). Invalid input raises
`jam.InvalidInputError` with the reason; nothing is scored then.
"""

from __future__ import annotations

import dataclasses
import json
import re
import struct
from typing import Any, Dict, Iterator, List, Optional, Union

import numpy as np

from jam import _jam

__all__ = [
    "MeasurementStepConfig",
    "MotionMetricsConfig",
    "MotionMetricsResult",
    "Accumulator",
    "motion_metrics",
    "breakdown_names",
]

_CHALLENGE = json.loads(_jam.challenge_config_json())


@dataclasses.dataclass
class MeasurementStepConfig:
    """One measurement step and its miss thresholds (Waymo's `MeasurementStepConfig`)."""

    #: The prediction step (0-based) the metrics are measured at, as if it were the last one:
    #: 5, 9, 15 are 3, 5, 8 s at 2 Hz.
    measurement_step: int
    #: Lateral miss threshold (m) before speed scaling.
    lateral_miss_threshold: float
    #: Longitudinal miss threshold (m) before speed scaling.
    longitudinal_miss_threshold: float


def _challenge_steps() -> List[MeasurementStepConfig]:
    return [MeasurementStepConfig(**s) for s in _CHALLENGE["step_configurations"]]


@dataclasses.dataclass
class MotionMetricsConfig:
    """Waymo's `MotionMetricsConfig`, with its field names. `MotionMetricsConfig()` is the
    interaction challenge's configuration (`track_steps_per_second` 10,
    `prediction_steps_per_second` 2, 10 history and 80 future samples, speed scale 0.5 below
    1.4 m/s to 1.0 above 11 m/s, steps 5/9/15 with thresholds 1.0/2.0, 1.8/3.6, 3.0/6.0 m, at
    most 6 predictions).

    `from_proto`, `from_text` and `from_dict` read Waymo's proto object, its text format (as
    `text_format.Parse` takes it) and a dict. Single-precision fields are rounded to float32
    as in Waymo's proto.
    """

    track_steps_per_second: int = _CHALLENGE["track_steps_per_second"]
    prediction_steps_per_second: int = _CHALLENGE["prediction_steps_per_second"]
    track_history_samples: int = _CHALLENGE["track_history_samples"]
    track_future_samples: int = _CHALLENGE["track_future_samples"]
    speed_lower_bound: float = _CHALLENGE["speed_lower_bound"]
    speed_upper_bound: float = _CHALLENGE["speed_upper_bound"]
    speed_scale_lower: float = _CHALLENGE["speed_scale_lower"]
    speed_scale_upper: float = _CHALLENGE["speed_scale_upper"]
    step_configurations: List[MeasurementStepConfig] = dataclasses.field(
        default_factory=_challenge_steps
    )
    max_predictions: int = _CHALLENGE["max_predictions"]

    @classmethod
    def challenge(cls) -> "MotionMetricsConfig":
        """The interaction challenge's configuration (Waymo's `GetChallengeConfig`)."""
        return cls()

    @classmethod
    def from_dict(cls, values: Dict[str, Any]) -> "MotionMetricsConfig":
        """A configuration from a dict with Waymo's field names; missing fields take the
        challenge values, unknown ones raise `jam.InvalidInputError`."""
        return cls.from_json(json.dumps(values))

    @classmethod
    def from_json(cls, text: str) -> "MotionMetricsConfig":
        """A configuration from JSON with Waymo's field names (missing fields: challenge)."""
        # The crate parses, checks and fills in the defaults (raising on unknown fields).
        values = json.loads(_jam.checked_config_json(text))
        steps = [MeasurementStepConfig(**s) for s in values.pop("step_configurations")]
        return cls(step_configurations=steps, **values)

    @classmethod
    def from_proto(cls, message: Any) -> "MotionMetricsConfig":
        """A configuration from Waymo's `motion_metrics_pb2.MotionMetricsConfig` (or its
        `SerializeToString()` bytes), with the proto's defaults for unset fields (which are
        the challenge values, except that `step_configurations` is then empty)."""
        data = message if isinstance(message, (bytes, bytearray)) else message.SerializeToString()
        return cls.from_dict(_parse_proto(bytes(data)))

    @classmethod
    def from_text(cls, text: str) -> "MotionMetricsConfig":
        """A configuration from the protobuf text format Waymo's examples use, e.g.
        `"track_steps_per_second: 10 ... step_configurations { measurement_step: 5 ... }"`
        (unset fields take the proto's defaults, as `from_proto`)."""
        return cls.from_dict(_parse_text(text))

    def to_dict(self) -> Dict[str, Any]:
        """The configuration as a dict with Waymo's field names."""
        return dataclasses.asdict(self)

    def to_json(self) -> str:
        """The configuration as JSON with Waymo's field names."""
        return json.dumps(self.to_dict())


ConfigLike = Union[MotionMetricsConfig, Dict[str, Any], str, bytes, Any, None]


def _config_json(config: ConfigLike) -> str:
    """The configuration as the crate's JSON: None → challenge; a MotionMetricsConfig; a dict;
    text format (str); serialised proto (bytes); a Waymo proto object."""
    if config is None:
        return MotionMetricsConfig().to_json()
    if isinstance(config, MotionMetricsConfig):
        return config.to_json()
    if isinstance(config, dict):
        return json.dumps(config)
    if isinstance(config, str):
        return json.dumps(_parse_text(config))
    if isinstance(config, (bytes, bytearray)) or hasattr(config, "SerializeToString"):
        return MotionMetricsConfig.from_proto(config).to_json()
    raise TypeError(
        "config must be a jam.metrics.MotionMetricsConfig, a dict, protobuf text, serialised "
        f"proto bytes, a Waymo MotionMetricsConfig proto or None, not {type(config).__name__}"
    )


# Waymo's MotionMetricsConfig proto (protos/motion_metrics.proto): field numbers and kinds.
_PROTO_FIELDS = {
    1: ("track_steps_per_second", "int"),
    2: ("prediction_steps_per_second", "int"),
    3: ("track_history_samples", "int"),
    4: ("track_future_samples", "int"),
    5: ("speed_lower_bound", "float"),
    6: ("speed_upper_bound", "float"),
    7: ("speed_scale_lower", "float"),
    8: ("speed_scale_upper", "float"),
    9: ("step_configurations", "message"),
    10: ("max_predictions", "int"),
}
_PROTO_STEP_FIELDS = {
    1: ("measurement_step", "int"),
    2: ("lateral_miss_threshold", "float"),
    3: ("longitudinal_miss_threshold", "float"),
}
_STEP_DEFAULTS = {
    "measurement_step": 0,
    "lateral_miss_threshold": 0.0,
    "longitudinal_miss_threshold": 0.0,
}


def _proto_defaults() -> Dict[str, Any]:
    # The proto's [default = ...] values are the challenge's; a repeated field is empty.
    values = dict(_CHALLENGE)
    values["step_configurations"] = []
    return values


def _wire_fields(data: bytes) -> Iterator[tuple]:
    """(field number, wire type, value) of a serialised message."""

    def varint(i: int) -> tuple:
        value, shift = 0, 0
        while True:
            if i >= len(data) or shift > 63:
                raise _config_error("truncated or overlong varint in the serialised config")
            byte = data[i]
            value |= (byte & 0x7F) << shift
            i, shift = i + 1, shift + 7
            if byte < 0x80:
                return value, i

    i = 0
    while i < len(data):
        key, i = varint(i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = varint(i)
            value = value - (1 << 64) if value >= 1 << 63 else value
        elif wire == 1:
            value, i = data[i : i + 8], i + 8
        elif wire == 2:
            length, i = varint(i)
            value, i = data[i : i + length], i + length
        elif wire == 5:
            value, i = data[i : i + 4], i + 4
        else:
            raise _config_error(f"unsupported wire type {wire} in the serialised config")
        if i > len(data):
            raise _config_error("truncated serialised config")
        yield number, wire, value


def _decode(data: bytes, fields: Dict[int, tuple]) -> Dict[str, Any]:
    values: Dict[str, Any] = {}
    for number, wire, value in _wire_fields(data):
        if number not in fields:
            continue
        name, kind = fields[number]
        if kind == "int" and wire == 0:
            values[name] = value
        elif kind == "float" and wire == 5:
            values[name] = struct.unpack("<f", value)[0]
        elif kind == "message" and wire == 2:
            step = dict(_STEP_DEFAULTS)
            step.update(_decode(value, _PROTO_STEP_FIELDS))
            values.setdefault(name, []).append(step)
        else:
            raise _config_error(f"field {name} has wire type {wire} in the serialised config")
    return values


def _parse_proto(data: bytes) -> Dict[str, Any]:
    values = _proto_defaults()
    values.update(_decode(data, _PROTO_FIELDS))
    return values


_TOKEN = re.compile(r"\s*(?:(#[^\n]*)|([A-Za-z_][A-Za-z0-9_]*)|([-+]?[0-9.][0-9.eE+-]*)|(\S))")


def _parse_text(text: str) -> Dict[str, Any]:
    """The protobuf text format of a MotionMetricsConfig (fields, `step_configurations { }`
    blocks, comments)."""
    tokens = []
    for comment, name, number, other in _TOKEN.findall(text):
        if comment:
            continue
        if name:
            tokens.append(("name", name))
        elif number:
            tokens.append(("number", number))
        elif other and other not in ",;":
            tokens.append(("punct", other))
    scalars = {name for name, kind in _PROTO_FIELDS.values() if kind != "message"}
    step_fields = {name for name, _ in _PROTO_STEP_FIELDS.values()}

    def block(i: int, allowed: set, nested: bool) -> tuple:
        values: Dict[str, Any] = {}
        while i < len(tokens):
            kind, tok = tokens[i]
            if kind == "punct" and tok == "}" and nested:
                return values, i + 1
            if kind != "name":
                raise _config_error(f"unexpected {tok!r} in the config text")
            i += 1
            if tok == "step_configurations" and not nested:
                if i < len(tokens) and tokens[i] == ("punct", ":"):
                    i += 1
                if i >= len(tokens) or tokens[i] != ("punct", "{"):
                    raise _config_error("step_configurations needs a { ... } block")
                step, i = block(i + 1, step_fields, True)
                full = dict(_STEP_DEFAULTS)
                full.update(step)
                values.setdefault("step_configurations", []).append(full)
                continue
            if tok not in allowed:
                raise _config_error(f"unknown field {tok!r} in the config text")
            if i + 1 >= len(tokens) or tokens[i] != ("punct", ":") or tokens[i + 1][0] != "number":
                raise _config_error(f"field {tok} needs `: <number>` in the config text")
            literal = tokens[i + 1][1]
            try:
                values[tok] = int(literal) if re.fullmatch(r"[-+]?[0-9]+", literal) else float(literal)
            except ValueError:
                raise _config_error(f"field {tok}: {literal!r} is not a number") from None
            i += 2
        if nested:
            raise _config_error("unclosed { in the config text")
        return values, i

    values = _proto_defaults()
    parsed, _ = block(0, scalars, False)
    values.update(parsed)
    return values


def _config_error(message: str) -> Exception:
    from jam._errors import InvalidInputError

    return InvalidInputError(f"metrics config: {message}")


def breakdown_names(config: ConfigLike = None) -> List[str]:
    """Waymo's breakdown names for `config` (the challenge's when None), in the order of the
    metric arrays: `TYPE_VEHICLE_<step>` for every measurement step, then
    `TYPE_PEDESTRIAN_...`, then `TYPE_CYCLIST_...` (as
    `config_util.get_breakdown_names_from_motion_config`)."""
    return list(_jam.breakdown_names(_config_json(config)))


_METRICS = (
    "min_ade",
    "min_fde",
    "miss_rate",
    "overlap_rate",
    "mean_average_precision",
)
# The keys of the reference's `MotionMetrics.result()` (utils/inter_pred_utils.py).
_REFERENCE_KEYS = ("minADE", "minFDE", "miss_rate", "overlap_rate", "mAP")


class MotionMetricsResult:
    """The metrics per breakdown (float32 arrays in the order of `breakdown_names`; -1 where
    no scenario was scored, as Waymo's op writes), plus soft mAP and the averages.

    It unpacks and indexes like the op's 5-tuple:
    `min_ade, min_fde, miss_rate, overlap_rate, mean_average_precision = result`.
    """

    min_ade: np.ndarray
    min_fde: np.ndarray
    miss_rate: np.ndarray
    overlap_rate: np.ndarray
    mean_average_precision: np.ndarray
    #: mAP with later matches of a trajectory left out instead of counted as false positives.
    soft_mean_average_precision: np.ndarray
    #: The breakdown names, e.g. `TYPE_VEHICLE_5`.
    breakdown_names: List[str]
    #: The paper's "All (Avg)": the means over the vehicle, pedestrian and cyclist breakdowns
    #: that have scenarios (keys as the arrays'); None when there are none.
    avg: Optional[Dict[str, float]]
    #: The means over the vehicle breakdowns; None when there are none.
    vehicle_avg: Optional[Dict[str, float]]
    #: Joint predictions scored.
    scenarios: int

    def __init__(self, values: Dict[str, Any]):
        for key, value in values.items():
            setattr(self, key, value)

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter(tuple(getattr(self, m) for m in _METRICS))

    def __getitem__(self, index: int) -> np.ndarray:
        return tuple(getattr(self, m) for m in _METRICS)[index]

    def __len__(self) -> int:
        return len(_METRICS)

    def to_dict(self) -> Dict[str, float]:
        """`{"<metric>_<breakdown>": value}` with the metric names of the reference's
        `MotionMetrics.result()` (minADE, minFDE, miss_rate, overlap_rate, mAP), plus
        `soft_mAP`."""
        out: Dict[str, float] = {}
        columns = list(zip(_REFERENCE_KEYS, _METRICS)) + [
            ("soft_mAP", "soft_mean_average_precision")
        ]
        for key, metric in columns:
            for name, value in zip(self.breakdown_names, getattr(self, metric)):
                out[f"{key}_{name}"] = float(value)
        return out

    def __repr__(self) -> str:
        rows = [f"MotionMetricsResult({self.scenarios} scenarios)"]
        for i, name in enumerate(self.breakdown_names):
            values = " ".join(
                f"{m}={getattr(self, m)[i]:.4f}"
                for m in _METRICS + ("soft_mean_average_precision",)
            )
            rows.append(f"  {name}: {values}")
        return "\n".join(rows)


def _scenario_ids(scenario_id: Any) -> Optional[List[str]]:
    if scenario_id is None:
        return None
    values = np.asarray(scenario_id).reshape(-1).tolist()
    return [v.decode() if isinstance(v, bytes) else str(v) for v in values]


class Accumulator:
    """Pools the statistics of scored batches, per object type and measurement step, so that
    `result()` over many `add` calls (and `merge`d accumulators from other processes) equals
    one `motion_metrics` call over all the data — exactly: sums are exact and AP samples are
    pooled, whatever the batching or order.

    It pickles (its state is the crate's exact JSON form), so shards can be scored in worker
    processes and merged in the parent.
    """

    def __init__(self, config: ConfigLike = None):
        self._native = _jam.Accumulator(_config_json(config))

    def add(
        self,
        prediction_trajectory: Any,
        prediction_score: Any,
        ground_truth_trajectory: Any,
        ground_truth_is_valid: Any,
        prediction_ground_truth_indices: Any,
        prediction_ground_truth_indices_mask: Any,
        object_type: Any,
        object_id: Any = None,
        scenario_id: Any = None,
    ) -> int:
        """Scores one batch (the op's arrays, see the module documentation) and pools it.
        Returns the number of joint predictions scored. If anything in the batch is invalid,
        `jam.InvalidInputError` is raised and nothing of the batch is added."""
        return self._native.add(
            prediction_trajectory,
            prediction_score,
            ground_truth_trajectory,
            ground_truth_is_valid,
            prediction_ground_truth_indices,
            prediction_ground_truth_indices_mask,
            object_type,
            object_id,
            _scenario_ids(scenario_id),
        )

    def merge(self, other: "Accumulator") -> None:
        """Pools `other`'s statistics into these (`other` is unchanged). The configurations
        must be equal."""
        self._native.merge(other._native)

    def result(self) -> MotionMetricsResult:
        """The metrics of everything added and merged so far."""
        return MotionMetricsResult(self._native.result())

    @property
    def scenarios(self) -> int:
        """Joint predictions scored so far."""
        return self._native.scenarios

    @property
    def config(self) -> MotionMetricsConfig:
        """The configuration."""
        return MotionMetricsConfig.from_json(self._native.config_json())

    def __getstate__(self) -> Dict[str, str]:
        return {"state": self._native.to_json()}

    def __setstate__(self, state: Dict[str, str]) -> None:
        self._native = _jam.Accumulator.from_json(state["state"])

    def __repr__(self) -> str:
        return f"jam.metrics.Accumulator({self.scenarios} scenarios)"


def motion_metrics(
    prediction_trajectory: Any,
    prediction_score: Any,
    ground_truth_trajectory: Any,
    ground_truth_is_valid: Any,
    prediction_ground_truth_indices: Any,
    prediction_ground_truth_indices_mask: Any,
    object_type: Any,
    config: ConfigLike = None,
    object_id: Any = None,
    scenario_id: Any = None,
) -> MotionMetricsResult:
    """Waymo's metrics op without TensorFlow: the arguments of
    `py_metrics_ops.motion_metrics`, in its order (see the module documentation for the
    layouts). `config` is a `MotionMetricsConfig`, Waymo's proto object or its
    `SerializeToString()` bytes, protobuf text, a dict, or None for the challenge's.

    Returns a `MotionMetricsResult`, which unpacks like the op's five outputs.
    """
    accumulator = Accumulator(config)
    accumulator.add(
        prediction_trajectory,
        prediction_score,
        ground_truth_trajectory,
        ground_truth_is_valid,
        prediction_ground_truth_indices,
        prediction_ground_truth_indices_mask,
        object_type,
        object_id,
        scenario_id,
    )
    return accumulator.result()
