"""SUMO simulations as jam input: a SUMO network (`.net.xml`) as the map of a `jam.Session`,
SUMO's floating-car data (`--fcd-output`) as the frames its `observe` takes, with the
traffic-light states of SUMO's TLS state output or of the network's own programs.

```python
network = jam.sumo.read_network("jam.net.xml")
tracks = jam.sumo.read_fcd("fcd.xml", network, types=["types.add.xml"], tls="tls.xml")
session = jam.Session(predictor, network)
for frame in tracks.frames():
    session.observe(frame["time"], frame["objects"], frame["signals"])
```

The conversion is the Rust crate's (`jam::sources::sumo`): the network's own coordinates; every
lane of a normal or internal edge that a road vehicle may use is a map lane (sidewalks,
walking areas and rail are not), pedestrian crossings are crosswalks; an FCD row's position
(SUMO's front bumper) becomes the box centre half a length behind it along the heading, and
SUMO's angle (degrees clockwise from north) the heading (radians counter-clockwise from +x);
classes and boxes come from the vehicle types. Errors are `jam.FileError` (a file that cannot
be read), `jam.FormatError` (not the expected SUMO file, malformed XML, a bad value; the
message names the item) and `jam.LimitError`.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

from jam import _jam
from jam._jam import Network, Tracks

__all__ = ["Network", "Tracks", "read_network", "read_fcd"]

PathLike = Union[str, "os.PathLike[str]"]


def read_network(path: PathLike) -> Network:
    """Reads the SUMO network `path` (`.net.xml`) into a `Network`: its map (what
    `jam.Session(predictor, network)` takes), the SUMO id of each map lane (`lane_names`) and
    crosswalk, and the reader's `warnings` (dangling references, unknown classes) and
    `skipped` counts."""
    return _jam.read_network(os.fspath(path))


def read_fcd(
    path: PathLike,
    network: Optional[Network] = None,
    *,
    types: Union[PathLike, Sequence[PathLike]] = (),
    tls: Optional[PathLike] = None,
) -> Tracks:
    """Reads the SUMO FCD file `path` into `Tracks`, one frame per `<timestep>`
    (`tracks.frames()`: `jam.Session.observe`'s arguments).

    `types`: the route or additional files (one path or several) whose `<vType>`s the rows'
    `type` attributes name; SUMO's built-in types are known without them, and an undefined
    type is a passenger car with a warning. With `network`, every frame gets the signals of its
    traffic lights: the states SUMO recorded in the TLS state file `tls` (`--tls-output` or
    `SaveTLSStates`), or without one those of the network's own static programs. `tls`
    without `network` raises `jam.InvalidInputError`.
    """
    if isinstance(types, (str, os.PathLike)):
        types = [types]
    type_files = [os.fspath(t) for t in types]
    tls_file = None if tls is None else os.fspath(tls)
    return _jam.read_fcd(os.fspath(path), network, type_files, tls_file)
