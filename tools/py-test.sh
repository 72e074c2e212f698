#!/usr/bin/env bash
# Builds the fif Python package (crates/fif-py) into .venv with maturin and runs its tests
# (pytest: equality with the CLI, gradients, numpy handling, the OMPL and timing examples).
# Needs the venv (tools/setup-venv.sh) and the fif CLI (FIF_CLI, else target/release/fif).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${FIF_VENV:-.venv}"
VENV="$(cd "$VENV" && pwd)"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r crates/fif-py/requirements-dev.txt
(cd crates/fif-py && VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" maturin develop --release --quiet)
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
export FIF_CLI="${FIF_CLI:-$TARGET/release/fif}"
"$VENV/bin/python" -m pytest -q crates/fif-py/tests
