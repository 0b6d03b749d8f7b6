"""Waymo Open Motion Dataset input without TensorFlow.

`scenarios(path)` streams the `waymo.open_dataset.Scenario` protos of a TFRecord file (one
record at a time, CRC-checked); `pairs(path)` runs the JAM reference preprocessing
(`data_process.py`) and yields, per agent pair, its name and the arrays of the reference's
`.npz` file: the same keys, shapes and dtypes (float32 arrays, int64 `object_type` and
`object_index`, float64 `current_state` and `region_6`), in memory, and optionally written to a
folder as the same `.npz` files.
"""

from __future__ import annotations

import os
import warnings
from typing import Dict, Iterator, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from jam import _jam
from jam._jam import Scenario, Track

__all__ = ["Scenario", "Track", "PairSkippedWarning", "scenarios", "pairs", "model_inputs"]

PathLike = Union[str, "os.PathLike[str]"]


class PairSkippedWarning(UserWarning):
    """A pair or scenario could not be built and was skipped (`pairs(..., on_error="warn")`)."""


def scenarios(path: PathLike) -> Iterator[Scenario]:
    """Streams the scenarios of a TFRecord file of `waymo.open_dataset.Scenario` protos.

    Records are read one at a time and their framing CRCs checked. A framing or checksum error
    raises `jam.FormatError` and ends the stream; a record that is not a Scenario raises
    `jam.InvalidInputError` (iterating again goes on with the next record). A file that cannot
    be opened raises `jam.FileError` here, before iteration.
    """
    return _jam.scenarios(os.fspath(path))


def pairs(
    source: Union[PathLike, Scenario],
    test_mode: bool = False,
    out_dir: Optional[PathLike] = None,
    on_error: str = "raise",
) -> Iterator[Tuple[str, Dict[str, np.ndarray]]]:
    """The reference preprocessing's pairs of a TFRecord file (or of one decoded `Scenario`).

    Yields `(name, arrays)` per agent pair, in the reference's order: `name` is the reference
    file stem `<scenario>_<a>_<b>_<interest|r>` and `arrays` holds what the reference's `.npz`
    holds: `ego` (2, 11, 9), `neighbors` (32, 11, 9), `map_lanes` (2, 6, 300, 17),
    `map_crosswalks` (2, 4, 100, 3) as float32; `object_type` (2,) and `object_index` (2,) as
    int64; `region_6` (6, 2) zeros and `current_state` (4,) as float64; and, unless
    `test_mode`, `gt_future_states` (2, 80, 5) float32.

    `test_mode=True` gives the test-style pair (`tracks_to_predict` / `objects_of_interest`,
    no ground truth), like the reference's `process_data(test=True)`. With `out_dir`, each pair
    is also written there as `<name>.npz` (the folder is created).

    Where the reference would crash for a scenario or pair, `on_error` decides: `"raise"`
    (default) raises the `jam.JamError` naming it; `"warn"` issues a `PairSkippedWarning` and
    goes on; `"skip"` goes on silently.
    """
    if on_error not in ("raise", "warn", "skip"):
        raise ValueError(f'on_error must be "raise", "warn" or "skip", not {on_error!r}')
    if not isinstance(source, Scenario):
        source = os.fspath(source)
    directory = None if out_dir is None else os.fspath(out_dir)
    stream = _jam.pair_stream(source, test_mode, directory)
    return _pairs(stream, on_error)


def _pairs(stream, on_error: str) -> Iterator[Tuple[str, Dict[str, np.ndarray]]]:
    for name, arrays, error in stream:
        if error is None:
            yield name, arrays
        elif on_error == "raise":
            raise error
        elif on_error == "warn":
            message = f"{name}: {error}" if name else str(error)
            warnings.warn(message, PairSkippedWarning, stacklevel=2)


def model_inputs(
    pairs: Union[Mapping[str, np.ndarray], Sequence[Mapping[str, np.ndarray]]],
) -> Dict[str, np.ndarray]:
    """The model's input batch from pair arrays (one pair or a list), as the reference's
    loader (`DrivingData`) builds it: `ego_state` = `ego[0]`, `neighbors_state` = `ego[1]`
    followed by `neighbors`, `map_lanes[:, :, :200:2]`, `map_crosswalks[:, :, :100:2]`, each
    with a leading batch axis. The result is what `Predictor.predict` takes."""
    rows = [pairs] if isinstance(pairs, Mapping) else list(pairs)
    return {
        "ego_state": np.stack([p["ego"][0] for p in rows]),
        "neighbors_state": np.stack([np.concatenate([p["ego"][1:], p["neighbors"]]) for p in rows]),
        "map_lanes": np.stack([p["map_lanes"][:, :, :200:2] for p in rows]),
        "map_crosswalks": np.stack([p["map_crosswalks"][:, :, :100:2] for p in rows]),
    }
