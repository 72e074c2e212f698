"""The input policy of the Python layer (issue 29, cause 4): numbers come in as real numbers or
not at all, a mode is a mode, a path is the path given, and the library's refusals hold here as
in the CLI."""

import os

import numpy as np
import pytest

import fif

BOX = dict(box_min=(-2, -2, -2), box_max=(2, 2, 2), res=1.0)


@pytest.fixture()
def field(landmarks):
    return fif.Field.build(landmarks, "quad:0.5", **BOX)


@pytest.mark.parametrize(
    "bad, why",
    [
        (lambda a: a.astype(complex) + 1j, "complex"),
        (lambda a: a > 0, "bool"),
        (lambda a: np.zeros(a.shape, dtype="datetime64[s]"), "datetime64"),
        (lambda a: a.astype(str), "<U"),
        (lambda a: np.ma.masked_less(a, 0.0), "masked"),
    ],
)
def test_arrays_that_are_not_real_numbers_are_refused_naming_the_argument(landmarks, bad, why):
    with pytest.raises(ValueError, match=rf"landmarks: .*{why}"):
        fif.Field.build(bad(landmarks), "quad:0.5", **BOX)


def test_integers_and_float32_are_real_numbers(landmarks, poses, field):
    p32 = poses.astype(np.float32)
    assert np.array_equal(field.metric(p32, "trace"), field.metric(p32.astype(np.float64), "trace"))
    ints = np.round(landmarks * 10).astype(np.int64)
    fif.Field.build(ints, "quad:0.5", box_min=(-20, -20, -20), box_max=(20, 20, 20), res=10.0)


@pytest.mark.parametrize("at", ["", 0, False])
def test_a_mode_that_is_falsy_is_not_the_default(poses, field, at):
    with pytest.raises(ValueError, match="at"):
        field.metric(poses, "trace", at=at)
    with pytest.raises(ValueError, match="at"):
        field.fim(poses, at=at)


def test_bytes_and_pathlike_paths_name_the_same_file(tmp_path, poses, field):
    p = tmp_path / "f.fif"
    field.save(os.fsencode(str(p)))
    assert p.exists(), "bytes are decoded as the OS does, not written to a file named b'...'"
    assert not any(x.name.startswith("b'") for x in tmp_path.iterdir())
    back = fif.Field.load(p)
    assert np.array_equal(back.metric(poses, "trace"), field.metric(poses, "trace"))
    with pytest.raises(TypeError, match="path"):
        field.save(3)


def test_gp_parameters_with_another_model_are_refused_by_the_library(landmarks):
    text = fif.fit_gp(10, landmarks=40, seed=1)
    with pytest.raises(ValueError, match="gp models only"):
        fif.Field.build(landmarks, "quad:0.5", gp_params=text, **BOX)
    fif.Field.build(landmarks, "gp:10", gp_params=text, **BOX)


def test_a_view_cone_without_view_directions_is_refused(landmarks, poses):
    with pytest.raises(ValueError, match="view_cone_deg.*view_dirs"):
        fif.Field.build(landmarks, "quad:0.5", view_cone_deg=30.0, **BOX)
    dirs = -landmarks / np.linalg.norm(landmarks, axis=1, keepdims=True)
    # The GP's visibility is positive, so every admitted landmark adds information.
    wide = fif.Field.build(landmarks, "gp:30", view_dirs=dirs, **BOX)
    narrow = fif.Field.build(landmarks, "gp:30", view_dirs=dirs, view_cone_deg=10.0, **BOX)
    # The cone is applied: a narrower one admits fewer landmarks, so less information.
    a, b = narrow.metric(poses, "trace"), wide.metric(poses, "trace")
    assert np.all(a <= b + 1e-12) and np.any(a < b)


_MEMORY_SCRIPT = r"""
import resource, sys
import numpy as np
import fif

rng = np.random.default_rng(0)
field = fif.Field.build(rng.uniform(-2, 2, (200, 3)), "quad:0.5",
                        box_min=(-2, -2, -2), box_max=(2, 2, 2), res=1.0)
m = 2_000_000
poses = np.zeros((m, 7))
poses[:, 3] = 1.0
# A parallel batch first, so that the thread pool and its allocator arenas exist before the limit.
field.fim(poses[:20_000])
# Room for the poses as the library holds them (96 bytes each) and little more: the results of
# an FIM batch (288 bytes a pose) cannot be allocated.
vm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmSize:")) * 1024
limit = vm + 96 * m + (200 << 20)
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
try:
    field.fim(poses)
except MemoryError as e:
    print("MemoryError:", e)
    sys.exit(0)
print("no error")
"""


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux's /proc")
def test_a_batch_too_large_for_memory_raises_memory_error_not_an_abort(tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-c", _MEMORY_SCRIPT], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, f"exit {r.returncode}: {r.stdout} {r.stderr[-2000:]}"
    assert "MemoryError:" in r.stdout and "batch's results" in r.stdout, r.stdout


_THRESHOLD_SCRIPT = r"""
import fif
try:
    # 1e6 sets of 1e5 landmarks: 2.4 TB, beyond any default budget (half of physical memory).
    fif.threshold("quad:0.5", m=100_000, sets=1_000_000)
except ValueError as e:
    print("ValueError:", e)
"""


def test_threshold_sets_beyond_the_memory_budget_are_refused_before_they_are_drawn():
    import subprocess
    import sys

    # In a child: without the check the sets are drawn until the machine refuses (an abort).
    r = subprocess.run([sys.executable, "-c", _THRESHOLD_SCRIPT], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, f"exit {r.returncode}: {r.stdout} {r.stderr[-2000:]}"
    assert "ValueError:" in r.stdout and "sets 1000000 x m 100000" in r.stdout, r.stdout
    assert "memory budget" in r.stdout, r.stdout
    # An explicit budget, as Field.build's: 50 x 10 landmarks are 12,000 bytes.
    with pytest.raises(ValueError, match="memory budget"):
        fif.threshold("quad:0.5", m=10, sets=50, memory_budget=11_999)
    assert float(fif.threshold("quad:0.5", m=10, sets=50, memory_budget=12_000)) == float(
        fif.threshold("quad:0.5", m=10, sets=50)
    )
