"""Shared fixtures: seeded landmarks and poses, and the `fif` CLI for the cross-checks."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]


def cli_path():
    """The `fif` binary: $FIF_CLI, else the workspace's release build, else `fif` on PATH."""
    for p in (os.environ.get("FIF_CLI"), ROOT / "target" / "release" / "fif", shutil.which("fif")):
        if p and Path(p).is_file():
            return str(p)
    return None


@pytest.fixture(scope="session")
def fif_cli():
    p = cli_path()
    if p is None:
        pytest.fail(
            "the fif CLI is needed for the cross-checks: build it (cargo build --release --bin fif) "
            "or set FIF_CLI"
        )
    return p


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q


@pytest.fixture()
def landmarks():
    rng = np.random.default_rng(3)
    return rng.uniform([-5, -5, -2.5], [5, 5, 2.5], size=(300, 3))


@pytest.fixture()
def poses():
    rng = np.random.default_rng(4)
    t = rng.uniform(-1.4, 1.4, size=(25, 3))
    return np.hstack([t, random_rotations(rng, 25)])


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def read_eval(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data
