"""The worked examples run as a user would run them (a user-level test that the package works in
a real planner): OMPL's RRT* with the field as its state validity check and with the information
potential as its objective, and the timing script."""

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import cli_path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_ompl_rrtstar_plans_with_the_field_and_the_point_cloud(tmp_path):
    pytest.importorskip("ompl", reason="OMPL's wheel (pip install ompl) is in requirements-dev.txt")
    out = tmp_path / "top.svg"
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "ompl_rrtstar.py"), "--seconds", "1.5", "--out", str(out)],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    lines = {l.split(":")[0].strip(): l for l in r.stdout.splitlines() if ":" in l}
    assert "exact=True" in lines["field"], r.stdout
    assert "validity checks" in lines["point cloud"], r.stdout
    # Sec. V-B's other use: the information potential as the objective, geometry as validity.
    assert "exact=True" in lines["field (potential)"], r.stdout
    assert all("of its states reach eps" in lines[k] for k in ("field", "field (potential)"))
    assert out.read_text().count("<polyline") == 3


def test_timing_script_prints_the_table():
    cli = cli_path()
    if cli is None:
        pytest.fail("the fif CLI is needed: cargo build --release --bin fif, or set FIF_CLI")
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "timing.py"), "--cli", cli],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [l for l in r.stdout.splitlines() if l.startswith("| det") or l.startswith("| FIM")]
    assert len(rows) == 2 and "n/a" not in r.stdout, r.stdout


def test_the_ompl_example_single_pose_path_is_the_matrix_pose(landmarks):
    import importlib.util

    import numpy as np

    import fif

    spec = importlib.util.spec_from_file_location("ompl_rrtstar", EXAMPLES / "ompl_rrtstar.py")
    ex = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(ex)
    except ImportError:
        pytest.fail("the OMPL example needs ompl (requirements-dev.txt)")
    field = fif.Field.build(landmarks, "gp:30", (-2, -2, -2), (2, 2, 2), 0.5)
    for x, y, z, yaw in [(0.1, -0.3, 0.2, 0.0), (1.0, 0.5, -0.4, 2.5), (-1.2, 1.1, 0.9, -1.7)]:
        want = field.metric(ex.camera_pose(x, y, z, yaw), "logdet")
        got = field.metric_at(ex.camera_pose7(x, y, z, yaw), "logdet")
        assert abs(got - want) <= 1e-9 * abs(want)
