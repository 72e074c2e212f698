"""The type stubs accept the package's valid calls (issue 26, item 8): mypy --strict on a typed
usage file that also runs."""

import subprocess
import sys
from pathlib import Path

USAGE = Path(__file__).parent / "typing" / "usage.py"


def test_the_usage_file_runs():
    r = subprocess.run([sys.executable, str(USAGE)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_mypy_accepts_the_valid_calls_and_rejects_a_wrong_one(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(USAGE)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    # The stubs are really read: a wrong call is an error.
    bad = tmp_path / "bad.py"
    bad.write_text("import fif\nx: str = fif.Field.load('f').metric_at([0.0] * 7)\n")
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(bad)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and "incompatible type" in r.stdout.lower() + r.stderr.lower(), r.stdout
