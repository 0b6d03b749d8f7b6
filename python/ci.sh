#!/usr/bin/env bash
# CI for the Python package: build the wheel (release, in the workspace's target/), install it
# into a fresh virtual environment, run the pytest suite. pytest's "no tests collected" (exit
# code 5) fails. Tests that need the shared fixtures fail when they are missing under CI=true.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
python="${PYTHON:-python3}"
# A fixed path, recreated each run: the extension's build configuration (which depends on the
# interpreter's path) stays cached in target/ between runs.
work="$root/target/python-ci"
venv="$work/venv"
rm -rf "$venv"
mkdir -p "$work"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off "$here" pytest
# Lanelet2's own package, the oracle of tests/test_lanelet2.py, where PyPI has a wheel for this
# Python (without it those tests are skipped with the reason).
"$venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off lanelet2 \
    || echo "python/ci.sh: lanelet2 could not be installed; its tests are skipped" >&2
# SUMO (its binaries and tools, in a wheel), for the data recipe's test
# (tests/test_training_recipe.py); without it that test is skipped with the reason.
"$venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off eclipse-sumo==1.29.0 \
    || echo "python/ci.sh: eclipse-sumo could not be installed; the recipe's test is skipped" >&2
# Run from outside the source tree, so that `import jam` is the installed package.
cd "$work"
set +e
"$venv/bin/python" -m pytest -p no:cacheprovider -rs "$here/tests"
status=$?
set -e
if [ "$status" -eq 5 ]; then
    echo "python/ci.sh: pytest collected no tests" >&2
    exit 1
fi
exit "$status"
