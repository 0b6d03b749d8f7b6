#!/usr/bin/env python3
"""The reference engines of the side-by-side harness, run with the work folder's venv (torch,
onnxruntime). Each command prints one JSON line.

    engines.py time torch --reference DIR --weights W --inputs F --threads T --runs N
    engines.py time ort --onnx MODEL --inputs F --threads T --runs N
    engines.py export --reference DIR --weights W --inputs F --onnx OUT [--int8 OUT8] --work DIR
    engines.py check --reference DIR --weights W --inputs F

F is a file `jam bench --save-inputs` wrote: the batch jam times and jam's outputs on it.
"""
import argparse
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reference  # noqa: E402

# Forward passes run before timing starts (as `jam bench`).
WARMUP = 3
# The largest difference allowed between the reference's outputs and jam's (--check).
TOLERANCE = 1e-4


def load_inputs(path):
    """The input tensors (torch) and jam's outputs (name -> numpy) of a --save-inputs file."""
    from safetensors.numpy import load_file
    import torch
    tensors = load_file(path)
    missing = [k for k in reference.INPUTS if k not in tensors]
    if missing:
        raise SystemExit(f"{path}: no tensor {missing[0]} (write it with jam bench --save-inputs)")
    inputs = {k: torch.from_numpy(tensors[k]).contiguous() for k in reference.INPUTS}
    outputs = {k: tensors["out." + k] for k in reference.OUTPUTS if "out." + k in tensors}
    return inputs, outputs


def timed(run, runs):
    """The median and minimum of `runs` timed calls of `run`, after WARMUP untimed ones (ms)."""
    times = []
    for i in range(WARMUP + runs):
        start = time.perf_counter()
        run()
        ms = (time.perf_counter() - start) * 1e3
        if i >= WARMUP:
            times.append(ms)
    return dict(median_ms=statistics.median(times), min_ms=min(times), runs=runs)


def worst_difference(ours, theirs):
    """The largest absolute difference over the outputs both sides have."""
    import numpy as np
    return max(float(np.abs(np.asarray(ours[k], dtype=np.float64) - theirs[k]).max())
               for k in reference.OUTPUTS if k in theirs)


def torch_outputs(model, inputs):
    import torch
    with torch.inference_mode():
        out = model(dict(inputs))
    return {k: out[k].float().numpy() for k in reference.OUTPUTS}


def config_of(args):
    return json.loads(args.config) if args.config else None


def time_torch(args):
    import torch
    torch.set_num_threads(args.threads)
    model = reference.load_model(args.reference, args.weights, config_of(args))
    inputs, _ = load_inputs(args.inputs)
    with torch.inference_mode():
        result = timed(lambda: model(dict(inputs)), args.runs)
    return dict(engine="torch " + torch.__version__, threads=args.threads, **result)


def ort_session(path, threads):
    import onnxruntime as ort
    options = ort.SessionOptions()
    options.intra_op_num_threads = threads
    options.inter_op_num_threads = 1
    return ort.InferenceSession(path, options, providers=["CPUExecutionProvider"])


def time_ort(args):
    import onnxruntime as ort
    session = ort_session(args.onnx, args.threads)
    inputs, _ = load_inputs(args.inputs)
    feed = {k: v.numpy() for k, v in inputs.items()}
    result = timed(lambda: session.run(None, feed), args.runs)
    return dict(engine="onnxruntime " + ort.__version__, model=os.path.basename(args.onnx),
                threads=args.threads, **result)


def export(args):
    """Exports the reference (with the export-only rewrites) to ONNX, batch size dynamic, and
    checks the export against the unmodified model on the inputs."""
    import torch
    patched = reference.export_copy(args.reference, os.path.join(args.work, "reference_export"))
    inputs, _ = load_inputs(args.inputs)
    original = torch_outputs(reference.load_model(args.reference, args.weights, config_of(args)),
                             inputs)
    torch.backends.mha.set_fastpath_enabled(False)
    model = reference.load_model(patched, args.weights, config_of(args))

    class Positional(torch.nn.Module):
        """The model with positional inputs and a tuple of outputs, as the exporter wants."""
        def __init__(self, inner):
            super().__init__()
            self.inner = inner

        def forward(self, *tensors):
            out = self.inner(dict(zip(reference.INPUTS, tensors)))
            return tuple(out[k] for k in reference.OUTPUTS)

    sample = tuple(inputs[k][:2].contiguous() for k in reference.INPUTS)
    names = list(reference.INPUTS) + list(reference.OUTPUTS)
    tmp = args.onnx + ".tmp"
    torch.onnx.export(Positional(model), sample, tmp, dynamo=False, opset_version=17,
                      input_names=list(reference.INPUTS), output_names=list(reference.OUTPUTS),
                      dynamic_axes={k: {0: "batch"} for k in names})
    session = ort_session(tmp, 1)
    out = session.run(None, {k: v.numpy() for k, v in inputs.items()})
    worst = worst_difference(dict(zip(reference.OUTPUTS, out)), original)
    if worst > TOLERANCE:
        raise SystemExit(f"the ONNX export differs from the model by {worst:.2e}")
    os.replace(tmp, args.onnx)
    result = dict(onnx=args.onnx, worst_difference_to_torch=worst)
    if args.int8:
        from onnxruntime.quantization import QuantType, quantize_dynamic
        quantize_dynamic(args.onnx, args.int8, weight_type=QuantType.QInt8)
        result["int8"] = args.int8
    return result


def check(args):
    """The reference's outputs on the saved inputs against jam's, to TOLERANCE."""
    inputs, jam = load_inputs(args.inputs)
    if len(jam) != len(reference.OUTPUTS):
        raise SystemExit(f"{args.inputs}: no jam outputs (out.*) to check against")
    ours = torch_outputs(reference.load_model(args.reference, args.weights, config_of(args)),
                         inputs)
    worst = worst_difference(ours, jam)
    result = dict(check="torch vs jam", worst_difference=worst, tolerance=TOLERANCE,
                  batch=int(inputs["ego_state"].shape[0]), ok=worst <= TOLERANCE)
    print(json.dumps(result))
    if worst > TOLERANCE:
        raise SystemExit(f"the reference's outputs differ from jam's by {worst:.2e}")
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p, model=True):
        p.add_argument("--inputs", required=True, help="a jam bench --save-inputs file")
        if model:
            p.add_argument("--reference", required=True, help="the reference's checkout")
            p.add_argument("--weights", required=True, help="safetensors weights")
            p.add_argument("--config", help="the JAM(...) arguments as JSON (default: paper)")

    timing = sub.add_parser("time")
    timing.add_argument("engine", choices=["torch", "ort"])
    timing.add_argument("--inputs", required=True)
    timing.add_argument("--reference")
    timing.add_argument("--weights")
    timing.add_argument("--config")
    timing.add_argument("--onnx")
    timing.add_argument("--threads", type=int, required=True)
    timing.add_argument("--runs", type=int, required=True)
    ex = sub.add_parser("export")
    common(ex)
    ex.add_argument("--onnx", required=True)
    ex.add_argument("--int8")
    ex.add_argument("--work", required=True)
    common(sub.add_parser("check"))
    args = parser.parse_args(argv)

    if args.command == "time":
        if args.engine == "torch" and not (args.reference and args.weights):
            parser.error("time torch needs --reference and --weights")
        if args.engine == "ort" and not args.onnx:
            parser.error("time ort needs --onnx")
        result = time_torch(args) if args.engine == "torch" else time_ort(args)
    else:
        result = export(args) if args.command == "export" else check(args)
    if result is not None:
        print(json.dumps(result))


if __name__ == "__main__":
    main()
