"""Type stubs of the extension module `jam._jam` (the Rust half of `jam`)."""

import os
import pathlib
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from jam._errors import JamError
from jam._results import Prediction, SessionPrediction

__version__: str

PathLike = Union[str, os.PathLike]

class Predictor:
    """A loaded JAM model.

    `Predictor(weights_path)` reads a `.safetensors` file with the reference's key names (f32,
    f16 or bf16) or a reference training checkpoint (`.pth`, `.pt`, `.ckpt`, `.bin`); the
    configuration is inferred from the weight shapes and checked. It computes in float32 on
    the CPU, reproducing the reference model.

    `predict` releases the GIL while the network runs, so threads sharing one predictor run
    concurrently.

    `precision` chooses the dense layers' arithmetic: `"f32"` (default, exact), or the opt-in,
    faster and less exact `"int8"` (AVX-512 VNNI) and `"bf16"` (AVX-512 BF16); on a CPU
    without the instructions the layers stay f32 (`layer_precisions()` says which took it).
    """

    def __init__(self, weights_path: PathLike, precision: str = "f32") -> None: ...
    @property
    def precision(self) -> str:
        """The precision asked for at load: "f32", "int8" or "bf16"."""
    def layer_precisions(self) -> List[Dict[str, Any]]:
        """Every dense layer with the precision it runs in: dicts with `layer`, `shape`,
        `precision` and `kept_f32` (why it stayed f32, or None)."""
    @property
    def config(self) -> Dict[str, int]:
        """The inferred configuration: encoder_layers, marginal_modes, joint_modes,
        future_len, predicted_agents."""
    @property
    def weights_path(self) -> pathlib.Path:
        """The weight file it was loaded from."""
    def predict(
        self, inputs: Union[Dict[str, np.ndarray], PathLike, List[PathLike]]
    ) -> Prediction:
        """Predicts a batch.

        `inputs` is a dict with the reference's four input arrays (other keys are ignored),
        each with a leading batch axis B, in the frame of target agent 0 at the current step:
        `ego_state` [B, 11, 9], `neighbors_state` [B, 33, 11, 9], `map_lanes`
        [B, 2, 6, 100, 17], `map_crosswalks` [B, 2, 4, 50, 3] (the reference loader's
        layout; any dtype numpy casts to float32). Or the path of a reference `.npz` pair
        file (as `data_process.py` or `jam.womd.pairs` write it), or a list of them (one batch
        row each): the loader's slicing (`[:, :, :200:2]`, `[:, :, :100:2]`) is applied.

        Every scene is validated (shapes, finite values, categorical values in range, both
        target agents present); a bad one raises `jam.InvalidInputError` naming the batch row
        and the value.

        Returns a `jam.Prediction`, a dict of float32 arrays under the reference's names:
        `marginal_interactions` [B, 2, 64, 80, 4], `marginal_scores` [B, 2, 64],
        `joint_interactions` [B, 2, 6, 80, 4], `joint_scores` [B, 2, 6], and `joint_probs`
        [B, 6] = softmax(joint_scores.sum(1)), the scene-level mode probabilities of the
        reference's submission code. Channels of the interactions: mean x, mean y (scene
        frame), then the two raw scale channels (std = exp(clip(raw, 0, 5))). In Jupyter it
        displays batch row 0 with its joint modes (the interactive viewer; `_repr_png_`: the
        still); `render(format, path=None, *, row=0, ...)` draws any row.
        """
    def __repr__(self) -> str: ...

class Session:
    """The 10 Hz loop: tracker frames in, predictions within a deadline out.

    `Session(predictor, map, *, origin=None, deadline_ms=None, max_batch=8,
    min_history_steps=2)`: `map` is a `jam.womd.Scenario` (its map part: lanes, road lines
    and edges, crosswalks, stop signs), a `jam.sumo.Network` (its converted map) or the path
    of a map file, in the format its name says: `.json` holding a `ScenarioInput` (what `jam
    map` writes) or an `HdMap`; a WOMD `.tfrecord` (its first scenario's map); a Lanelet2
    `.osm`, whose nodes without `local_x`/`local_y` tags are projected from `origin=(lat,
    lon)` (degrees; Lanelet2's `UtmProjector(Origin(lat, lon))`; the INTERACTION maps take
    (0, 0)); or a SUMO `.net.xml`. An origin for anything but a `.osm` file is an error. What
    the file's reader warned about is `map_warnings`. The map is checked and indexed once,
    here; any number of sessions may share one predictor.

    The first frame starts a 10 Hz grid; each later frame must lie within 20 ms of a later
    grid step (steps without a frame are unobserved). Agents keep their last 11 steps and are
    dropped after 1.1 s unobserved. Pairs whose agent is not observed now or was observed at
    fewer than `min_history_steps` steps, whose scene cannot be built, or that would not
    finish within `deadline_ms`, are constant-velocity fallbacks with the reason.

    `predict`, `predict_around` and `warm_up` release the GIL. One thread should drive a
    session (calls from several threads are serialised).
    """

    def __init__(
        self,
        predictor: Predictor,
        map: Union[PathLike, "Scenario", "Network"],
        *,
        origin: Optional[Tuple[float, float]] = None,
        deadline_ms: Optional[float] = None,
        max_batch: int = 8,
        min_history_steps: int = 2,
    ) -> None: ...
    def observe(
        self,
        time: float,
        objects: Sequence[Dict[str, Any]],
        signals: Optional[Sequence[Dict[str, Any]]] = None,
    ) -> Dict[str, int]:
        """Takes one tracker frame at `time` (s, any epoch, increasing).

        `objects`: a list of dicts, one per tracked object in the map's global frame, with
        the keys `id` (int, stable across frames, once per frame), `object_type` (WOMD: 0
        unset, 1 vehicle, 2 pedestrian, 3 cyclist, 4 other), `x`, `y` (m, float64), `z`
        (optional, default 0), `heading` (rad), `vx`, `vy` (m/s), `length`, `width`,
        `height` (m); the last six are read as float32. Other keys are refused.
        `signals`: None, or a list of dicts with `lane` (lane id), `state` (WOMD 0..8) and
        `stop_point` ((x, y) or (x, y, z)).

        Returns `{"step", "missed_steps", "agents", "dropped"}`. A refused frame (time not
        finite, not after the previous one, off the grid or on the previous step; an id
        twice; a non-finite number; a type or state out of range; a bad key; a value of the
        wrong Python type, named with the key: "objects[0]['x']: expected a number (float or
        int), got str") raises `jam.InvalidInputError` and leaves the session unchanged. The
        frames of `jam.read_tracks`, `jam.womd.Scenario.frames()` and
        `jam.sumo.Tracks.frames()` are taken as they are: `session.observe(**frame)`.
        """
    def predict(self, pairs: Sequence[Tuple[int, int]]) -> SessionPrediction:
        """Predicts `pairs` ((track id of agent 0, of agent 1), priority order) from the
        latest frame; pairs run in batches of `max_batch`.

        Returns a `jam.SessionPrediction`, the dict `{"time", "step", "timing": {"scenes_ms",
        "network_ms", "total_ms"}, "pairs": [...]}` that displays in Jupyter the frame
        predicted from, on the session's map, with each pair's modes (fallbacks dashed grey,
        with their reasons); `render(format, path=None, ...)` draws it. One dict per pair in
        the order asked for:

        - `track_ids` (a, b); `predicted` (bool); `fallback`: None, or "deadline" (no time
          left), "short_history" (an agent observed at too few steps), "no_current_state" (an
          agent not observed now), "scene" (the pair's scene could not be built),
          "inference" (the network failed on the pair's batch; the pairs of the frame's
          earlier batches keep their predictions); `reason`: None or its text;
        - `probabilities` float32 [K] (most probable first), `mode_index` int64 [K] (each
          mode's index in the network output), `trajectories` float64 [K, 2, T, 6] (per mode
          and agent, T points 0.1 s apart from 0.1 s after now: x, y, heading, speed,
          sigma_x, sigma_y in the global frame);
        - predicted pairs also: `joint_probs` float32 [K] in network order (as
          `Predictor.predict`), `raw` (`marginal_interactions` [2, M, T, 4],
          `marginal_scores` [2, M], `joint_interactions` [2, K, T, 4], `joint_scores`
          [2, K], scene frame, float32: the arrays `Predictor.predict` returns for this
          pair), `pose` (x, y, heading of the scene frame);
        - fallbacks: one mode of probability 1, the constant-velocity extrapolation of each
          agent's last observation (sigmas 0); `joint_probs`, `raw`, `pose` are None.

        Errors (`jam.InvalidInputError`): no frame yet, an id not held, a pair of an agent
        with itself, more than 256 pairs.
        """
    def predict_around(
        self, ego: int, k: int = 4, max_distance: float = 60.0, horizon: float = 8.0
    ) -> SessionPrediction:
        """Predicts the ego (agent 0 of each pair) with its `k` most relevant partners: the
        agents observed now within `max_distance` m, ranked by their closest approach to the
        ego over `horizon` s at constant velocities (ties: nearer now, then lower id). As
        `predict`; also raises for an ego not observed now."""
    def pairs_around(
        self, ego: int, k: int = 4, max_distance: float = 60.0, horizon: float = 8.0
    ) -> List[Tuple[int, int]]:
        """The pairs `predict_around` would predict, most relevant first."""
    def warm_up(self) -> float:
        """Runs one synthetic pair to measure the cost per pair before the first frame's
        deadline; returns the milliseconds it took."""
    @property
    def deadline_ms(self) -> Optional[float]:
        """The time budget of each predict call (ms), or None; settable (>= 0 or None)."""
    @deadline_ms.setter
    def deadline_ms(self, value: Optional[float]) -> None: ...
    @property
    def now(self) -> Optional[Tuple[float, int]]:
        """(time, grid step) of the latest frame, None before the first."""
    @property
    def map_warnings(self) -> List[str]:
        """What the reader of the map file warned about (a Lanelet2 relation or a SUMO lane
        left out, ...), one line per warning naming the item; empty for a map given as a
        `Scenario` or `Network`."""
    def __repr__(self) -> str: ...

def read_tracks(paths: Union[PathLike, Sequence[PathLike]]) -> List[Dict[str, Any]]:
    """Reads INTERACTION-dataset track files (`vehicle_tracks_*.csv`,
    `pedestrian_tracks_*.csv`; one path or a list) into frames as `Session.observe` takes
    them: one dict `{"time", "objects", "signals"}` per timestamp, every file merged, in time
    order (`session.observe(**frame)`). Time is `timestamp_ms / 1000` s; track ids as they
    are, a pedestrian file's `P<n>` -> -n; `car`, `truck`, `bus` -> vehicle (1), `bicycle` ->
    cyclist (3), `pedestrian` and `pedestrian/bicycle` -> pedestrian (2), others -> other (4);
    the heading from the velocity where the file has none; default boxes where it has none;
    heights 1.5 m (vehicles) or 1.75 m; z = 0; `signals` empty. The INTERACTION maps go with
    `Session(..., origin=(0, 0))`. Raises `jam.FileError`, `jam.FormatError` (a missing
    column, a row that does not parse), `jam.LimitError` (a file over the size or row
    limits)."""

class PredictionDisplay:
    """What a `jam.Prediction` draws itself from (its `_display`): each batch row's scene and
    ranked joint modes. Made by `Predictor.predict` only."""

    def render(
        self,
        format: str = "png",
        path: Optional[str] = None,
        *,
        row: int = 0,
        width: int = 800,
        height: int = 800,
        pixels_per_metre: float = 5.0,
        fps: float = 10.0,
        modes: Optional[List[int]] = None,
        legend: bool = True,
    ) -> Optional[bytes]: ...
    def html(self) -> str:
        """The viewer of row 0 in an iframe (captioned with the row when B > 1)."""
    def png(self) -> bytes:
        """The still of row 0 with its modes, 800 x 800 px."""
    def __len__(self) -> int: ...

class SessionDisplay:
    """What a `jam.SessionPrediction` draws itself from (its `_display`): the frame predicted
    from, the session's map and each pair's outcome. Made by `Session.predict` only."""

    def render(
        self,
        format: str = "png",
        path: Optional[str] = None,
        *,
        width: int = 800,
        height: int = 800,
        pixels_per_metre: float = 5.0,
        fps: float = 10.0,
        modes: Optional[List[int]] = None,
        legend: bool = True,
    ) -> Optional[bytes]: ...
    def html(self) -> str:
        """The viewer of the frame in an iframe (captioned with the pairs not drawn)."""
    def png(self) -> bytes:
        """The frame as a still, 800 x 800 px."""
    def left_out(self) -> List[str]:
        """The pairs that cannot be drawn (an agent not in the frame), with why."""

class Track:
    """One track of a `Scenario`."""

    @property
    def index(self) -> int:
        """Its position in `Scenario.tracks` (what `tracks_to_predict` and pair names use)."""
    @property
    def id(self) -> int:
        """`Track.id` (what `objects_of_interest` and `object_index` hold)."""
    @property
    def object_type(self) -> int:
        """WOMD `ObjectType`: 0 unset, 1 vehicle, 2 pedestrian, 3 cyclist, 4 other."""
    @property
    def states(self) -> np.ndarray:
        """float64 [T, 9]: center x, y, z, heading, velocity x, y, length, width, height."""
    @property
    def valid(self) -> np.ndarray:
        """bool [T]."""

class Scenario:
    """One decoded `waymo.open_dataset.Scenario`."""

    @property
    def scenario_id(self) -> str: ...
    @property
    def current_time_index(self) -> int: ...
    @property
    def tracks(self) -> List[Track]: ...
    @property
    def tracks_to_predict(self) -> List[int]:
        """Track indices (positions in `tracks`), in the proto's order."""
    @property
    def objects_of_interest(self) -> List[int]:
        """Track ids."""
    def ground_truth(self) -> Dict[str, np.ndarray]:
        """Every track as the ground-truth inputs of `jam.metrics.motion_metrics` for this
        scenario (add a batch axis): `ground_truth_trajectory` float32 [A, T, 7] (x, y,
        length, width, heading, velocity x, y), `ground_truth_is_valid` bool [A, T],
        `object_type` int64 [A], `object_id` int64 [A]. Agent a is `tracks[a]`."""
    def frames(self) -> List[Dict[str, Any]]:
        """The scenario as the frames a tracker would have reported, `jam.Session.observe`'s
        arguments: per step a dict with `time` (0.1 * step s), `objects` (the tracks valid
        at that step, in track order, as `observe`'s object dicts) and `signals` (the step's
        traffic-signal states as `observe`'s signal dicts)."""
    def __len__(self) -> int: ...

class Network:
    """A converted SUMO network (`jam.sumo.read_network`): a map `jam.Session` takes."""

    @property
    def warnings(self) -> List[str]:
        """What did not convert cleanly (dangling references, unknown vehicle classes, ...)."""
    @property
    def skipped(self) -> Dict[str, int]:
        """Elements left out on purpose (sidewalks, walking areas, ...), counted by reason."""
    @property
    def lane_names(self) -> List[str]:
        """The SUMO lane id of each map lane: map lane id k + 1 is `lane_names[k]`."""
    @property
    def crosswalk_names(self) -> List[str]:
        """The SUMO lane id (a pedestrian crossing's) of each crosswalk, in map order."""
    @property
    def traffic_lights(self) -> List[str]:
        """The ids of the traffic lights (`tlLogic` ids), in file order."""
    @property
    def net_offset(self) -> Tuple[float, float]:
        """The `netOffset` of `<location>` (what netconvert added to the source's
        coordinates; the map keeps the network's own)."""
    def counts(self) -> Dict[str, int]:
        """How many `lanes`, `road_lines`, `road_edges`, `crosswalks`, `stop_signs` the map
        holds."""
    def lane_id(self, name: str) -> Optional[int]:
        """The map lane id of SUMO lane `name`, or None when it is not a map lane."""
    def lane_name(self, id: int) -> Optional[str]:
        """The SUMO lane id of map lane `id`, or None."""
    def __len__(self) -> int:
        """The number of map lanes."""

class Tracks:
    """A SUMO FCD file read into frames (`jam.sumo.read_fcd`)."""

    def frames(self) -> List[Dict[str, Any]]:
        """One dict per `<timestep>`, in time order, as `jam.Session.observe` takes them:
        `time` (s), `objects` (the timestep's rows in file order, as `observe`'s object
        dicts: box centre, heading in rad counter-clockwise from +x, velocity along it) and
        `signals` (as `observe`'s signal dicts; empty when read without a network)."""
    @property
    def times(self) -> List[float]:
        """The time of each frame (s)."""
    @property
    def objects(self) -> List[Tuple[str, str]]:
        """Track id k + 1 is `objects[k]`: ("vehicle" or "person", SUMO id), in order of
        first appearance."""
    def id_of(self, sumo_id: str, person: bool = False) -> Optional[int]:
        """The track id of SUMO vehicle `sumo_id` (person with `person=True`), or None."""
    @property
    def warnings(self) -> List[str]:
        """The vehicle types' warnings, then the FCD's (undefined types, timesteps not 0.1 s
        apart, ...)."""
    @property
    def skipped(self) -> Dict[str, int]:
        """Rows left out on purpose (containers, persons riding a vehicle), by reason."""
    def __len__(self) -> int:
        """The number of frames."""

def read_network(path: PathLike) -> Network: ...
def read_fcd(
    path: PathLike,
    network: Optional[Network] = None,
    types: Sequence[PathLike] = ...,
    tls: Optional[PathLike] = None,
) -> Tracks: ...

class ScenarioIterator(Iterator[Scenario]):
    def __iter__(self) -> "ScenarioIterator": ...
    def __next__(self) -> Scenario: ...

class PairIterator(Iterator[Tuple[str, Optional[Dict[str, np.ndarray]], Optional[JamError]]]):
    def __iter__(self) -> "PairIterator": ...
    def __next__(self) -> Tuple[str, Optional[Dict[str, np.ndarray]], Optional[JamError]]: ...

def render(
    source: Union["Scenario", PathLike],
    format: str = "png",
    path: Optional[PathLike] = None,
    *,
    predictor: Optional[Predictor] = None,
    pair: int = 0,
    test_mode: bool = True,
    width: int = 800,
    height: int = 800,
    pixels_per_metre: float = 5.0,
    fps: float = 10.0,
    modes: Optional[Sequence[int]] = None,
    legend: bool = True,
) -> Optional[bytes]:
    """Draws a `jam.womd.Scenario`'s pair (on its whole map) or a scene `.json` / reference
    `.npz` file (on its own map), with `predictor`'s joint modes when given: `"png"`, `"svg"`
    (the still), `"gif"` or `"html"` (the self-contained interactive viewer). Returns the
    file's bytes, or writes them to `path` and returns None."""

def scenarios(path: PathLike) -> ScenarioIterator: ...
def pair_stream(
    source: Union[PathLike, Scenario], test_mode: bool = False, out_dir: Optional[PathLike] = None
) -> PairIterator: ...

class Accumulator:
    def __init__(self, config_json: str) -> None: ...
    def add(
        self,
        prediction_trajectory: object,
        prediction_score: object,
        ground_truth_trajectory: object,
        ground_truth_is_valid: object,
        prediction_ground_truth_indices: object,
        prediction_ground_truth_indices_mask: object,
        object_type: object,
        object_id: Optional[object] = None,
        scenario_id: Optional[List[str]] = None,
    ) -> int: ...
    def merge(self, other: "Accumulator") -> None: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(state: str) -> "Accumulator": ...
    def config_json(self) -> str: ...
    @property
    def scenarios(self) -> int: ...
    def result(self) -> Dict[str, object]: ...

def breakdown_names(config_json: str) -> List[str]: ...
def challenge_config_json() -> str: ...
def checked_config_json(config_json: str) -> str: ...

def submit(
    scenarios: List[PathLike],
    out: PathLike,
    *,
    weights: Union[PathLike, Predictor, None] = None,
    account_name: Optional[str] = None,
    method_name: Optional[str] = None,
    authors: Sequence[str] = (),
    affiliation: Optional[str] = None,
    description: Optional[str] = None,
    method_link: Optional[str] = None,
    uses_lidar_data: bool = False,
    uses_camera_data: bool = False,
    uses_public_model_pretraining: bool = False,
    public_model_names: Sequence[str] = (),
    allow_missing: bool = False,
    jobs: int = 1,
) -> Dict[str, Any]:
    """Writes a Waymo interaction-challenge submission archive, as `jam submit` does.

    Every scenario record of the WOMD TFRecord files `scenarios` is predicted (its test-style
    pair, K joint modes with the scene-level probabilities, 16 points per agent in the global
    frame) and written to `out` as a gzipped tar of serialized `MotionChallengeSubmission`
    protos (`INTERACTION_PREDICTION`), split into members below the server's size limit. The
    archive is the same bytes for every `jobs` (worker threads) and as the CLI's for the same
    arguments. `weights` is a weight file, a loaded `jam.Predictor`, or None for the shipped
    untrained test weights (the CLI's default). `account_name` (the e-mail registered at
    waymo.com/open) and `method_name` are required; `num_model_parameters` is counted from
    the weights. The GIL is released while it works.

    Raises `jam.InvalidInputError` when the metadata is incomplete, when a scenario cannot be
    submitted (the message lists each with its reason; `allow_missing=True` writes the others)
    or none can, and `jam.FileError` when a file cannot be opened; `out` is then not written.
    The archive is read back and checked before returning a dict: `out`, `records`, `entries`,
    `members` (dicts with `name`, `bytes`, `entries`), `not_submitted` (dicts with `file`,
    `record`, `scenario_id`, `stage`, `reason`, `message`), `num_model_parameters`, and
    `check` (what `submit_check` returns).
    """

def submit_check(path: PathLike, scenarios: Sequence[PathLike] = ()) -> Dict[str, Any]:
    """Re-reads a submission archive and applies the server's rules, as `jam submit --check`.

    With `scenarios` (WOMD TFRecord files), each entry's ids are also checked against its
    scenario's `tracks_to_predict`, and the scenarios without an entry are listed. Returns a
    dict: `valid` (whether the server would take it: complete metadata, the same in every
    member, every entry valid, no duplicate or unknown scenario), `members`, `entries`,
    `modes` ({modes: entries}), `invalid` ([(scenario, problem)]), `duplicates`,
    `ids_checked`, `unknown`, `not_in_archive`, `nested`, `ignored`, `metadata` (the proto's
    fields, or None), `metadata_problems`, `metadata_mismatch`, and `summary` (the CLI's
    text). Raises `jam.FileError` / `jam.FormatError` only when a file cannot be read.
    """
