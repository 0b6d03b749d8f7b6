"""jam: JAM joint motion prediction (IROS 2025), Waymo Open Motion Dataset preprocessing and
Waymo's interaction-prediction metrics, in Rust, without TensorFlow.

- `jam.Predictor`: reference weights in, the reference model's output arrays out (a
  `jam.Prediction`: a dict of the arrays that displays itself in Jupyter).
- `jam.Session`: the 10 Hz loop: tracker frames in, the pairs around an ego predicted within
  a deadline out (constant-velocity fallbacks with reasons), on an HD map indexed once (a
  `jam.SessionPrediction`: a dict that displays the frame with its predictions).
- `jam.womd`: Scenario TFRecords (streamed, CRC-checked) and the reference preprocessing's
  per-pair arrays, identical to its `.npz` files.
- `jam.sumo`: SUMO simulations: a network (`.net.xml`) as a session's map, floating-car data
  as its frames, with the traffic lights' states.
- `jam.metrics`: a drop-in for Waymo's `py_metrics_ops.motion_metrics`, plus soft mAP and an
  exactly mergeable, picklable accumulator.
- `jam.submit` / `jam.submit_check`: the Waymo interaction-challenge submission archive of
  `jam submit`, and its check against the server's rules.
- `jam.render`: a scenario's pair or a scene file as PNG, SVG, an animated GIF or the
  self-contained interactive HTML viewer. `jam.womd.Scenario`, `jam.Prediction` and
  `jam.SessionPrediction` display themselves in Jupyter (the viewer in an iframe, or the PNG
  still); the results' own `render(format, path=None, ...)` draws them in every format.

- `jam.read_tracks`: INTERACTION-dataset track files as a session's frames (with a Lanelet2
  `.osm` map: `jam.Session(predictor, "map.osm", origin=(0, 0))`).

Errors are `jam.JamError` subclasses carrying the Rust crate's message and its structured
fields as attributes (`kind`, `what`, `index`, `value`, `limit`, `limit_name`, `input`,
`path`; see `jam._errors`).
"""

from jam import metrics, sumo, womd
from jam._errors import (
    FileError,
    FormatError,
    InternalError,
    InvalidInputError,
    JamError,
    LimitError,
    PredictionError,
    WeightsError,
)
from jam._jam import Predictor, Session, __version__, read_tracks, render, submit, submit_check
from jam._results import Prediction, SessionPrediction

__all__ = [
    "Predictor",
    "Session",
    "Prediction",
    "SessionPrediction",
    "read_tracks",
    "render",
    "submit",
    "submit_check",
    "metrics",
    "sumo",
    "womd",
    "JamError",
    "InvalidInputError",
    "FormatError",
    "WeightsError",
    "FileError",
    "PredictionError",
    "LimitError",
    "InternalError",
    "__version__",
]
