"""The results of `Predictor.predict` and `Session.predict` / `predict_around`: dicts that
display themselves in Jupyter.

Each is a plain `dict` subclass holding exactly the keys and values a plain dict held before,
plus a small object of the extension (`_display`) that keeps what is needed to draw it (the
scenes and their ranked modes, or the session's frame and its pairs' outcomes). Nothing is
drawn until a notebook displays the result or `render` is called. The pictures show the
prediction as it was made: editing the dict's arrays afterwards does not change them.

Copies (`copy.copy`, `copy.deepcopy`) keep the display; `dict(result)` and `result.copy()`
are plain dicts; a pickled result unpickles as a plain dict of the same items (the display is
not pickled, so unpickling needs only numpy).
"""

from __future__ import annotations

import copy
import os
from typing import List, Optional, Sequence, Union

__all__ = ["Prediction", "SessionPrediction"]

PathLike = Union[str, "os.PathLike[str]"]


class _Displayed(dict):
    """A dict with a display of its own (see the module's docstring)."""

    __slots__ = ("_display",)

    def _shown(self):
        display = getattr(self, "_display", None)
        if display is None:
            raise ValueError(
                f"this {type(self).__name__} has nothing to draw: it was not made by jam "
                "(only the results of predict carry their scenes)"
            )
        return display

    def _repr_html_(self) -> Optional[str]:
        display = getattr(self, "_display", None)
        return None if display is None else display.html()

    def _repr_png_(self) -> Optional[bytes]:
        display = getattr(self, "_display", None)
        return None if display is None else display.png()

    def __reduce__(self):
        return (dict, (dict(self),))

    def __copy__(self):
        out = type(self)(self)
        display = getattr(self, "_display", None)
        if display is not None:
            out._display = display
        return out

    def __deepcopy__(self, memo):
        out = type(self)()
        memo[id(self)] = out
        for key, value in self.items():
            out[copy.deepcopy(key, memo)] = copy.deepcopy(value, memo)
        display = getattr(self, "_display", None)
        if display is not None:
            out._display = display  # immutable: shared
        return out


class Prediction(_Displayed):
    """What `jam.Predictor.predict` returns: a dict of the output arrays
    (`marginal_interactions`, `marginal_scores`, `joint_interactions`, `joint_scores`,
    `joint_probs`, each with the batch axis B first) that displays itself in Jupyter.

    `_repr_html_` is the self-contained interactive viewer (in an iframe) of batch row 0 with
    its predicted joint modes, captioned with the row when B > 1; `_repr_png_` is the still of
    row 0. `render` draws any row in any format. Each row is drawn on its scene's own map
    (the lanes and crosswalks the model saw), as `jam.render` draws a scene file.
    """

    __slots__ = ()

    def render(
        self,
        format: str = "png",
        path: Optional[PathLike] = None,
        *,
        row: int = 0,
        width: int = 800,
        height: int = 800,
        pixels_per_metre: float = 5.0,
        fps: float = 10.0,
        modes: Optional[Sequence[int]] = None,
        legend: bool = True,
    ) -> Optional[bytes]:
        """Draws batch row `row` (negative: from the end) with its joint modes: `"png"` or
        `"svg"` (the still at the current step), `"gif"` or `"html"` (the self-contained
        interactive viewer): the 1.1 s of history, then the modes unrolling over the 8 s
        horizon. Returns the file's bytes, or writes them to `path` and returns None. The
        other arguments are `jam.render`'s. Raises `jam.InvalidInputError` for a row outside
        the batch or a bad argument."""
        return self._shown().render(
            format,
            None if path is None else os.fspath(path),
            row=row,
            width=width,
            height=height,
            pixels_per_metre=pixels_per_metre,
            fps=fps,
            modes=None if modes is None else list(modes),
            legend=legend,
        )


class SessionPrediction(_Displayed):
    """What `jam.Session.predict` and `predict_around` return: the dict `{"time", "step",
    "timing", "pairs"}` that displays the frame it was predicted from in Jupyter.

    The picture is that frame on the session's map: the frame's objects, each pair's joint
    modes as seen from that frame (a pair's agents drawn in the target colours), fallbacks
    dashed grey with their reasons in the legend, as `jam replay --html` draws one frame. A
    pair whose agent is not an object of the frame (a `no_current_state` fallback) cannot be
    placed: the HTML display's caption names it. `_repr_html_` is the interactive viewer in
    an iframe, `_repr_png_` the still; `render` draws it in any format.
    """

    __slots__ = ()

    def render(
        self,
        format: str = "png",
        path: Optional[PathLike] = None,
        *,
        width: int = 800,
        height: int = 800,
        pixels_per_metre: float = 5.0,
        fps: float = 10.0,
        modes: Optional[Sequence[int]] = None,
        legend: bool = True,
    ) -> Optional[bytes]:
        """Draws the frame with its pairs' predictions: `"png"` or `"svg"` (the still),
        `"gif"` or `"html"` (the one-frame animation; the HTML viewer lets modes be toggled
        and shows each mode's probability). Returns the file's bytes, or writes them to
        `path` and returns None. The other arguments are `jam.render`'s."""
        return self._shown().render(
            format,
            None if path is None else os.fspath(path),
            width=width,
            height=height,
            pixels_per_metre=pixels_per_metre,
            fps=fps,
            modes=None if modes is None else list(modes),
            legend=legend,
        )

    @property
    def not_drawn(self) -> List[str]:
        """The pairs the picture cannot show (an agent not in the frame), each with why."""
        return self._shown().left_out()
