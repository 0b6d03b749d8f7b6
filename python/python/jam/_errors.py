"""The exceptions of `jam`. Every error the Rust crate reports arrives as one of these, with the
crate's message; all derive from `JamError`, and the input and file errors also from the
built-in class a caller would catch (`ValueError`, `OSError`).

The class is the error's kind (`jam::ErrorKind` in Rust), the same table as the C status:
input → `InvalidInputError`, format → `FormatError`, weights → `WeightsError`, limit →
`LimitError` (an `InvalidInputError`), io → `FileError`, inference → `PredictionError`,
internal → `InternalError`.

Besides the message, every exception carries the error's structured fields as attributes
(`None` where the error has no such field):

- `kind`: the kind's name, `"input"`, `"format"`, `"weights"`, `"limit"`, `"io"`,
  `"inference"` or `"internal"`;
- `what`: what the value is (an array's name, a limit's measure: "file size");
- `index`: where in the array (a tuple of indices; non-finite and category errors);
- `value`: the value found (a float for non-finite and category errors, an int for limits);
- `limit`: the bound (categories: the table's size; limits: the limit);
- `limit_name`: the limit's constant in `jam::limits` (`"INTERACTION_MAX_FILE_BYTES"`);
- `input`: the input a limit concerns (a file, a scenario, a track);
- `path`: the file a format or file error concerns."""

__all__ = [
    "JamError",
    "InvalidInputError",
    "FormatError",
    "WeightsError",
    "FileError",
    "PredictionError",
    "LimitError",
    "InternalError",
]


class JamError(Exception):
    """Base class of every error raised by `jam`; the attributes are described above."""

    kind = None
    what = None
    index = None
    value = None
    limit = None
    limit_name = None
    input = None
    path = None


class InvalidInputError(JamError, ValueError):
    """An input is invalid: a wrong shape, a non-finite value in the model's input arrays, a
    category outside its table, a missing target agent, an inconsistent metrics case."""


class LimitError(InvalidInputError):
    """An input claims or needs more than one of the documented limits (`jam::limits`) allows."""


class FormatError(JamError, ValueError):
    """A file (weights, `.npz`, TFRecord, JSON) or a serialised state could not be parsed."""


class WeightsError(JamError, ValueError):
    """The weights are not a consistent JAM model (a weight missing or of the wrong shape)."""


class FileError(JamError, OSError):
    """A file could not be read or written."""


class PredictionError(JamError, RuntimeError):
    """The network failed on valid input: it produced a non-finite value (never returned as
    data), or the tensor library failed."""


class InternalError(JamError, RuntimeError):
    """A bug in jam: a broken internal invariant (please report it)."""
