#!/usr/bin/env bash
# The Python package's CI: build it into a fresh virtualenv with pip (as a user installs it:
# `pip install ./python`), install the test requirements from PyPI, and run the pytest suite.
#
# usage: python/ci.sh            (PYTHON picks the interpreter, default python3 >= 3.9)
#
# The virtualenv is made anew under the repository's target/ (BOLT_PY_VENV overrides), and
# cargo builds into target/ as well (CARGO_TARGET_DIR), so the crates the core build compiled
# are reused.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
venv="${BOLT_PY_VENV:-$repo/target/python-ci-venv}"
python="${PYTHON:-python3}"

rm -rf "$venv"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$repo/target}"
"$venv/bin/python" -m pip install --quiet "$here" -r "$here/requirements-test.txt"
cd "$here"
# The pytest script, not `python -m pytest`: that would put this directory on sys.path, and the
# source tree's bolt/ (without the compiled extension) would shadow the installed package.
"$venv/bin/pytest" -q -p no:cacheprovider tests
