#!/usr/bin/env bash
# Creates .venv (or $FIF_VENV) with the pinned Python dependencies of the COLMAP bridge, using
# the same python3 that pyo3 links against (PYO3_PYTHON, else python3 on PATH). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYO3_PYTHON:-python3}"
VENV="${FIF_VENV:-.venv}"
command -v "$PY" >/dev/null || { echo "setup: $PY not found (install Python 3.11 with pip)"; exit 1; }
"$PY" -c 'import sys; assert sys.version_info >= (3, 9), sys.version' \
  || { echo "setup: $PY is older than 3.9"; exit 1; }
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r requirements.txt
"$VENV/bin/python" -c 'import pycolmap; print("setup: pycolmap", pycolmap.__version__, "in", __import__("sys").prefix)'
