#!/usr/bin/env python3
"""Side-by-side latency: jam commands against the reference PyTorch model and its ONNX Runtime
export, interleaved round by round on the same input tensors. See README.md.

    python3 benches/reference/side_by_side.py --reference ../JAM --weights W.safetensors \\
        --scenario S.tfrecord --batch 8 --threads 2 --rounds 3 --runs 10 \\
        --jam f32="target/release/jam bench" --jam int8="target/release/jam bench --precision int8"

Each jam command is run with `--weights W --input INPUTS --batch B --threads T --iters RUNS
--json` appended and must print a JSON line with `median_ms` last. INPUTS is the batch the
first jam command wrote with `--save-inputs` from the scenario file; every engine times it.
Prints a short table, then one JSON line: the median over rounds of each engine's per-round
median, and the ratios of each jam command to the first one and to each reference engine.
Only needs the standard library; the reference engines run in the work folder's venv.
"""
import argparse
import hashlib
import json
import os
import shlex
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ENGINES = os.path.join(HERE, "engines.py")
# The reference engines, in the order they run in each round.
REFERENCE_ENGINES = ("torch", "ort", "ort_int8")


def work_folder():
    """$JAM_BENCH_DIR, else ~/.cache/jam-bench: the venv, the exports and the inputs."""
    return os.environ.get("JAM_BENCH_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "jam-bench")


def jam_spec(text):
    """`NAME=COMMAND` -> (NAME, [argv...])."""
    name, sep, command = text.partition("=")
    name = name.strip()
    if not sep or not name or not command.strip():
        raise argparse.ArgumentTypeError(f"--jam {text!r}: expected NAME=COMMAND")
    if not name.replace("_", "").replace("-", "").isalnum():
        raise argparse.ArgumentTypeError(f"--jam {text!r}: NAME is letters, digits, - and _")
    if name in REFERENCE_ENGINES:
        raise argparse.ArgumentTypeError(f"--jam {text!r}: {name} names a reference engine")
    return name, shlex.split(command)


def positive(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text}: must be at least 1")
    return value


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--reference", required=True,
                   help="a checkout of github.com/LinFunster/JAM (with model/JAM.py)")
    p.add_argument("--weights", required=True, help="safetensors weights (jam's names)")
    p.add_argument("--scenario", required=True,
                   help="any input jam bench reads: WOMD .tfrecord, scene .json/.npz, "
                        "tensor .safetensors")
    p.add_argument("--jam", action="append", type=jam_spec, required=True, metavar="NAME=CMD",
                   help="a jam bench command (repeatable; the first is the baseline of the "
                        "ratios and writes the inputs)")
    p.add_argument("--batch", type=positive, default=1)
    p.add_argument("--threads", type=positive, default=2)
    p.add_argument("--rounds", type=positive, default=5)
    p.add_argument("--runs", type=positive, default=15, help="timed runs per engine per round")
    p.add_argument("--engines", default="torch,ort",
                   help="reference engines, comma-separated, of torch, ort, ort_int8 "
                        "(or 'none'); default torch,ort")
    p.add_argument("--check", action="store_true",
                   help="first compare the reference's outputs with jam's on the inputs (1e-4)")
    p.add_argument("--config", help="the reference's JAM(...) arguments as JSON "
                                    "(default: the paper configuration)")
    p.add_argument("--work", default=work_folder(),
                   help="work folder (default $JAM_BENCH_DIR or ~/.cache/jam-bench)")
    p.add_argument("--python", help="the venv's python (default WORK/venv/bin/python)")
    args = p.parse_args(argv)
    names = [n for n, _ in args.jam]
    if len(set(names)) != len(names):
        p.error("--jam names must differ")
    engines = [] if args.engines == "none" else [e.strip() for e in args.engines.split(",")]
    unknown = [e for e in engines if e not in REFERENCE_ENGINES]
    if unknown or len(set(engines)) != len(engines):
        p.error(f"--engines {args.engines}: each of {', '.join(REFERENCE_ENGINES)} at most once")
    args.engines = [e for e in REFERENCE_ENGINES if e in engines]
    args.python = args.python or os.path.join(args.work, "venv", "bin", "python")
    return args


def median_of(stdout, what):
    """`median_ms` of the last JSON line of `stdout`."""
    for line in reversed(stdout.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return float(json.loads(line)["median_ms"])
            except (ValueError, KeyError, TypeError):
                break
    raise RuntimeError(f"{what}: no JSON line with median_ms at the end of its output")


def run(argv, env=None, what=None):
    """Runs `argv`; its stdout, or an error naming `what` with the end of its stderr."""
    p = subprocess.run(argv, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"{what or argv[0]} failed ({p.returncode}): {p.stderr[-800:]}")
    return p.stdout


def rounds(engines, count, measure):
    """`count` rounds; each measures every engine once, in order. `engines` is a list of
    names; `measure(name)` returns that engine's median (ms). -> {name: [ms per round]}"""
    per_round = {name: [] for name in engines}
    for _ in range(count):
        for name in engines:
            per_round[name].append(measure(name))
    return per_round


def summary(per_round, jam_names, reference_names):
    """The median over rounds per engine, and the ratios `A_over_B` of each jam command A to
    the first jam command and to each reference engine B."""
    medians = {name: statistics.median(v) for name, v in per_round.items()}
    ratios = {}
    for name in jam_names:
        for other in [jam_names[0]] + list(reference_names):
            if other != name:
                ratios[f"{name}_over_{other}"] = medians[name] / medians[other]
    return medians, ratios


def table(medians, ratios, per_round):
    lines = [f"{'engine':<12} {'median':>10}   per round (ms)"]
    for name, ms in medians.items():
        rounds_ms = " ".join(f"{v:.1f}" for v in per_round[name])
        lines.append(f"{name:<12} {ms:>8.2f} ms   {rounds_ms}")
    lines += [f"{name:<24} {r:.3f}" for name, r in ratios.items()]
    return "\n".join(lines)


def digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()[:16]


class Harness:
    """The commands of one side-by-side run."""

    def __init__(self, args):
        self.args = args
        self.env = dict(os.environ, RAYON_NUM_THREADS=str(args.threads),
                        OMP_NUM_THREADS=str(args.threads))
        os.makedirs(args.work, exist_ok=True)
        self.inputs = os.path.join(args.work, f"inputs_b{args.batch}.safetensors")
        tag = digest(args.weights) + ("" if not args.config else "_" + hashlib.sha256(
            args.config.encode()).hexdigest()[:8])
        self.onnx = os.path.join(args.work, f"reference_{tag}.onnx")
        self.onnx_int8 = os.path.join(args.work, f"reference_{tag}_int8.onnx")

    def jam_argv(self, command, source, iters, extra=()):
        a = self.args
        return command + ["--weights", a.weights, "--input", source, "--batch", str(a.batch),
                          "--threads", str(a.threads), "--iters", str(iters), "--json",
                          *extra]

    def model_args(self):
        a = self.args
        extra = ["--config", a.config] if a.config else []
        return ["--reference", a.reference, "--weights", a.weights, *extra]

    def save_inputs(self):
        name, command = self.args.jam[0]
        run(self.jam_argv(command, self.args.scenario, 1, ["--save-inputs", self.inputs]),
            self.env, f"jam command {name} with --save-inputs")

    def export(self):
        int8 = "ort_int8" in self.args.engines
        if os.path.exists(self.onnx) and (not int8 or os.path.exists(self.onnx_int8)):
            return
        extra = ["--int8", self.onnx_int8] if int8 else []
        out = run([self.args.python, ENGINES, "export", *self.model_args(), "--inputs",
                   self.inputs, "--onnx", self.onnx, "--work", self.args.work, *extra],
                  self.env, "the ONNX export")
        print(out.strip(), file=sys.stderr)

    def check(self):
        out = run([self.args.python, ENGINES, "check", *self.model_args(), "--inputs",
                   self.inputs], self.env, "the check against the reference")
        print(out.strip(), file=sys.stderr)

    def measure(self, name):
        a = self.args
        jams = dict(a.jam)
        if name in jams:
            argv = self.jam_argv(jams[name], self.inputs, a.runs)
        elif name == "torch":
            argv = [a.python, ENGINES, "time", "torch", *self.model_args()]
        else:
            model = self.onnx if name == "ort" else self.onnx_int8
            argv = [a.python, ENGINES, "time", "ort", "--onnx", model]
        if name not in jams:
            argv += ["--inputs", self.inputs, "--threads", str(a.threads), "--runs", str(a.runs)]
        return median_of(run(argv, self.env, name), name)


def main(argv=None):
    args = parse_args(argv)
    harness = Harness(args)
    try:
        harness.save_inputs()
        if args.check:
            harness.check()
        if any(e.startswith("ort") for e in args.engines):
            harness.export()
        names = [n for n, _ in args.jam]
        per_round = rounds(names + args.engines, args.rounds, harness.measure)
    except RuntimeError as e:
        sys.exit(f"side_by_side: {e}")
    medians, ratios = summary(per_round, names, args.engines)
    print(table(medians, ratios, per_round))
    print(json.dumps(dict(batch=args.batch, threads=args.threads, rounds=args.rounds,
                          runs=args.runs, scenario=os.path.basename(args.scenario),
                          weights=os.path.basename(args.weights), median_ms=medians,
                          ratios=ratios, per_round=per_round,
                          commands={n: shlex.join(c) for n, c in args.jam})))


if __name__ == "__main__":
    main()
