#!/usr/bin/env bash
# Makes the side-by-side harness's venv in the work folder ($JAM_BENCH_DIR, default
# ~/.cache/jam-bench): numpy, safetensors, torch, onnx and onnxruntime from PyPI.
#   usage: benches/reference/setup.sh [PYTHON]     (PYTHON: the interpreter to base it on)
set -eu
work=${JAM_BENCH_DIR:-$HOME/.cache/jam-bench}
python=${1:-python3}
mkdir -p "$work"
if [ ! -x "$work/venv/bin/python" ]; then
  "$python" -m venv "$work/venv"
fi
"$work/venv/bin/python" -m pip install --quiet --upgrade pip
"$work/venv/bin/python" -m pip install --quiet numpy safetensors torch onnx onnxruntime
"$work/venv/bin/python" -c 'import numpy, safetensors, torch, onnx, onnxruntime as o; print("venv ready:", "torch", torch.__version__, "onnxruntime", o.__version__)'
echo "work folder: $work"
