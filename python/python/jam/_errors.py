"""The exceptions of `jam`. Every error the Rust crate reports arrives as one of these, with the
crate's message; all derive from `JamError`, and the input and file errors also from the
built-in class a caller would catch (`ValueError`, `OSError`)."""

__all__ = [
    "JamError",
    "InvalidInputError",
    "FormatError",
    "WeightsError",
    "FileError",
    "PredictionError",
]


class JamError(Exception):
    """Base class of every error raised by `jam`."""


class InvalidInputError(JamError, ValueError):
    """An input is invalid: a wrong shape, a non-finite value, a category outside its table, a
    missing target agent, an inconsistent metrics case, a size over a documented limit."""


class FormatError(JamError, ValueError):
    """A file (weights, `.npz`, TFRecord, JSON) or a serialised state could not be parsed."""


class WeightsError(JamError, ValueError):
    """The weights are not a consistent JAM model (a weight missing or of the wrong shape)."""


class FileError(JamError, OSError):
    """A file could not be read or written."""


class PredictionError(JamError, RuntimeError):
    """The network produced a non-finite value (never returned as data)."""
