"""The reference model (github.com/LinFunster/JAM), imported from a checkout of it.

The project does not carry the reference's code: every function here takes the checkout's
folder. Only `model.JAM` is imported; it needs torch alone (the reference's utilities, which
import TensorFlow, are not touched).
"""
import os
import shutil
import sys

# The reference's four input tensors, in the order of its forward pass's dict.
INPUTS = ("ego_state", "neighbors_state", "map_lanes", "map_crosswalks")
# The outputs compared and exported, as `jam bench --save-inputs` names them (prefix "out.").
OUTPUTS = ("marginal_interactions", "marginal_scores", "joint_interactions", "joint_scores")
# The paper configuration (the reference's `JAM(...)` arguments).
PAPER = dict(modalities=6, class_query_topK=1, neighbors_to_predict=1, future_len=80,
             encoder_layers=6, class_query_N=64)

# Export-only rewrites of `model/JAM.py`: each computes the same values as the line it
# replaces, in ops the ONNX exporter accepts (a bool `min`, `== False` on a tensor and
# `torch.diff` are not exported as such).
EXPORT_REWRITES = (
    ("map_mask = torch.min(map_mask, dim=-1)[0].reshape(B, -1)",
     "map_mask = (torch.amin(map_mask.float(), dim=-1) > 0.5).reshape(B, -1)"),
    ("map_valid = map_mask_raw==False", "map_valid = ~map_mask_raw"),
    ("dxy = torch.diff(xy, dim=-2)", "dxy = xy[..., 1:, :] - xy[..., :-1, :]"),
)


def jam_class(checkout):
    """The reference's `JAM` class from `checkout` (a folder with `model/JAM.py`)."""
    checkout = os.path.abspath(checkout)
    if not os.path.isfile(os.path.join(checkout, "model", "JAM.py")):
        raise SystemExit(f"{checkout}: not a checkout of the reference (no model/JAM.py)")
    # Another checkout's `model` package may already be imported: forget it.
    for name in [n for n in sys.modules if n == "model" or n.startswith("model.")]:
        del sys.modules[name]
    sys.path.insert(0, checkout)
    try:
        from model.JAM import JAM
    finally:
        sys.path.remove(checkout)
    return JAM


def load_model(checkout, weights, config=None):
    """The reference model with `weights` (safetensors; our names are its module paths),
    in eval mode."""
    from safetensors.torch import load_file
    model = jam_class(checkout)(**(config or PAPER))
    model.load_state_dict(load_file(weights))
    return model.eval()


def export_copy(checkout, dst):
    """A copy of `checkout` at `dst` with [`EXPORT_REWRITES`] applied to `model/JAM.py`."""
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(os.path.join(checkout, "model"), os.path.join(dst, "model"))
    path = os.path.join(dst, "model", "JAM.py")
    with open(path) as f:
        source = f.read()
    for old, new in EXPORT_REWRITES:
        if old not in source:
            raise SystemExit(f"{checkout}: model/JAM.py has no line `{old}`: another revision?")
        source = source.replace(old, new)
    with open(path, "w") as f:
        f.write(source)
    return dst
