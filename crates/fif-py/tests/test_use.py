"""A map used as planners use it (issue 26, items 5, 7, 9 and 10): one pose at a time with
plain floats, pickled into worker processes and copied, queried from threads while it is
updated, interrupted by Ctrl-C, and reporting what it was built from."""

import copy
import multiprocessing
import pickle
import signal
import subprocess
import sys
import textwrap
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import fif

BOX = dict(box_min=(-2, -2, -2), box_max=(2, 2, 2), res=0.5)


@pytest.fixture()
def field(landmarks):
    return fif.Field.build(landmarks, "gp:30", **BOX)


def maps(field, landmarks):
    return {"field": field, "point cloud": fif.PointCloud(landmarks)}


@pytest.mark.parametrize("which", ["field", "point cloud"])
@pytest.mark.parametrize("metric", ["logdet", "det", "trace", "mineig"])
def test_a_single_pose_gives_the_batch_numbers_as_floats(field, landmarks, poses, which, metric):
    m = maps(field, landmarks)[which]
    values = m.metric(poses, metric)
    value, dt, dr = m.metric(poses, metric, grad=True)
    for i, p in enumerate(poses):
        v = m.metric_at(list(p), metric)
        assert type(v) is float and v == values[i]
        g = m.metric_at(tuple(p), metric, grad=True)
        assert type(g[0]) is float and g[0] == value[i]
        assert g[1] == tuple(dt[i]) and g[2] == tuple(dr[i])
        assert all(type(x) is float for x in g[1] + g[2])
    # A numpy row works as a sequence; an outside pose follows `outside`.
    assert m.metric_at(poses[0], metric) == values[0]


def test_a_single_pose_is_checked_as_a_batch_row(field):
    far = [9.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="outside"):
        field.metric_at(far)
    assert np.isnan(field.metric_at(far, outside="nan"))
    with pytest.raises(ValueError, match="norm"):
        field.metric_at([0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    with pytest.raises((TypeError, ValueError)):
        field.metric_at([0.0, 0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="metric"):
        field.metric_at([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], "volume")


def _logdet_of(args):
    m, poses = args
    return m.metric(poses, "logdet")


@pytest.mark.parametrize("which", ["field", "point cloud"])
def test_maps_pickle_and_copy_to_the_same_numbers(field, landmarks, poses, which):
    m = maps(field, landmarks)[which]
    want = m.metric(poses, "logdet")
    for other in (pickle.loads(pickle.dumps(m)), copy.copy(m), copy.deepcopy(m)):
        assert type(other) is type(m)
        np.testing.assert_array_equal(other.metric(poses, "logdet"), want)
    # Through worker processes (multiprocessing / joblib pickle their arguments), started by
    # 'spawn': a forked child inherits no worker threads, so its large batches would wait for them.
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=spawn) as ex:
        for got in ex.map(_logdet_of, [(m, poses[:10]), (m, poses[10:])]):
            np.testing.assert_array_equal(got, want[: len(got)] if len(got) == 10 else want[10:])


def test_a_field_copy_is_independent_and_bytes_round_trip(field, landmarks, poses):
    before = field.metric(poses, "logdet")
    other = copy.copy(field)
    other.add_landmarks(landmarks[:50])
    np.testing.assert_array_equal(field.metric(poses, "logdet"), before)
    assert not np.array_equal(other.metric(poses, "logdet"), before)
    data = field.to_bytes()
    np.testing.assert_array_equal(fif.Field.from_bytes(data).metric(poses, "logdet"), before)
    with pytest.raises(fif.FieldFileError):
        fif.Field.from_bytes(data[:-9])


def test_camera_and_model_pickle_as_values():
    cam = fif.Camera(fx=400.0, cx=300.0, width=600.0)
    assert repr(pickle.loads(pickle.dumps(cam))) == repr(cam)
    model = fif.Model.parse("quad-trace:0.5")
    assert str(pickle.loads(pickle.dumps(model))) == str(model) == str(fif.Model("quad-trace:0.5"))


def test_queries_from_threads_while_the_field_is_updated(landmarks, poses):
    first, second = landmarks[:150], landmarks[150:]
    field = fif.Field.build(first, "quad:0.5", **BOX)
    before = field.metric(poses, "trace")
    after = fif.Field.build(landmarks, "quad:0.5", **BOX).metric(poses, "trace")
    # Batches of several chunks (fif holds the field for a whole batch).
    reps = 2000
    many = np.repeat(poses, reps, axis=0)
    errors, seen, single = [], [], []

    def query():
        try:
            for _ in range(5):
                seen.append(field.metric(many, "trace").reshape(len(poses), reps))
                single.append([field.metric_at(p, "trace") for p in poses])
        except Exception as e:  # noqa: BLE001 - the test reports any exception
            errors.append(e)

    threads = [threading.Thread(target=query) for _ in range(3)]
    for t in threads:
        t.start()
    for _ in range(3):
        field.add_landmarks(second)
        field.remove_landmarks(second)
    field.add_landmarks(second)
    for t in threads:
        t.join()
    assert not errors, errors
    # Every batch saw the field before or after an update, never half of one.
    for t in seen:
        assert any(np.allclose(t, v[:, None], rtol=1e-9) for v in (before, after))
    # ... and every single-pose call, pose by pose.
    for t in single:
        for i, x in enumerate(t):
            assert np.isclose(x, before[i], rtol=1e-9) or np.isclose(x, after[i], rtol=1e-9)
    np.testing.assert_allclose(field.metric(poses, "trace"), after, rtol=1e-9)
    assert field.landmarks == len(landmarks)


def test_a_field_reports_what_it_was_built_from(landmarks):
    f = fif.Field.build(landmarks, "quad:0.5", sigma=2.0, camera=fif.Camera(fx=400.0), **BOX)
    assert f.landmarks == len(landmarks) and f.sigma == 2.0
    assert abs(f.half_fov_deg - np.degrees(np.arctan(320.0 / 400.0))) < 1e-9
    assert fif.Field.build(landmarks, "gp:30", **BOX).half_fov_deg == 45.0
    f.add_landmarks(landmarks[:7])
    assert f.landmarks == len(landmarks) + 7
    assert "landmarks=307" in repr(f)
    assert f.selector


# A child that starts a long build or batch, says so, and reports how it ended.
CHILD = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import fif
    rng = np.random.default_rng(0)
    lm = rng.uniform(-20, 20, size=(40000, 3))
    what = sys.argv[1]
    if what == "batch":
        cloud = fif.PointCloud(lm)
        poses = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (400000, 1))
    print("ready", flush=True)
    t = time.perf_counter()
    try:
        if what == "build":
            fif.Field.build(lm, "quad:0.5", (-10, -10, -10), (10, 10, 10), 0.5)
        else:
            cloud.metric(poses, "logdet")
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted %.2f" % (time.perf_counter() - t), flush=True)
    """
)


@pytest.mark.parametrize("what", ["build", "batch"])
def test_ctrl_c_stops_a_long_build_or_batch_within_two_seconds(what):
    # Without the interrupt both run for minutes on two cores; with it they stop within a poll
    # (20 ms) and one lattice point or pose (about 1 ms): 2 s leaves room for a loaded machine.
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD, what], stdout=subprocess.PIPE, text=True
    )
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        sent = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=20)
        waited = time.perf_counter() - sent
    finally:
        p.kill()
    assert out.startswith("interrupted"), out
    assert waited < 2.0, f"the interrupt took {waited:.2f} s"
