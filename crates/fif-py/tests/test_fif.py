"""The `fif` package: equal to the CLI, gradients equal to finite differences, and numpy input
handled as numpy users expect (dtypes, layouts, shapes, empty arrays, clear exceptions)."""

import subprocess

import numpy as np
import pytest

import fif
from conftest import read_eval, write_csv

BOX = dict(box_min=(-2, -2, -2), box_max=(2, 2, 2), res=0.5)


def rot(axis_angle):
    """Rotation matrix of a rotation vector (Rodrigues)."""
    a = np.asarray(axis_angle, dtype=float)
    th = np.linalg.norm(a)
    if th == 0:
        return np.eye(3)
    k = a / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def quat_to_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def to_matrices(poses):
    out = np.zeros((len(poses), 4, 4))
    for i, p in enumerate(poses):
        out[i, :3, :3] = quat_to_matrix(p[3:])
        out[i, :3, 3] = p[:3]
        out[i, 3, 3] = 1
    return out


def run(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("model", ["gp:30", "quad:0.5", "poly:4"])
def test_field_equals_the_cli(tmp_path, fif_cli, landmarks, poses, model):
    lm, ps = tmp_path / "lm.csv", tmp_path / "poses.csv"
    write_csv(lm, ["x", "y", "z"], landmarks)
    write_csv(ps, ["tx", "ty", "tz", "qw", "qx", "qy", "qz"], poses)
    field = fif.Field.build(landmarks, model, **BOX)
    # Save in Python, evaluate with the CLI.
    f = tmp_path / "py.fif"
    field.save(f)
    out = tmp_path / "eval.csv"
    run(fif_cli, "eval", "--field", f, "--poses", ps, "--at", "trilinear", "--out", out)
    cli = read_eval(out)
    fim = field.fim(poses)
    assert fim.shape == (len(poses), 6, 6)
    np.testing.assert_allclose(fim.reshape(len(poses), 36), cli[:, 1:37], rtol=1e-12, atol=0)
    np.testing.assert_allclose(field.metric(poses, "det"), cli[:, 37], rtol=1e-12)
    np.testing.assert_allclose(field.metric(poses, "trace"), cli[:, 39], rtol=1e-12)
    # Build with the CLI, load in Python: the same factors.
    g = tmp_path / "cli.fif"
    run(fif_cli, "build", "--landmarks", lm, "--model", model, "--min", "-2,-2,-2", "--max", "2,2,2", "--res", "0.5", "--out", g)
    np.testing.assert_array_equal(fif.Field.load(g).fim(poses), fim)


def test_point_cloud_equals_the_cli(tmp_path, fif_cli, landmarks, poses):
    lm, ps, out = tmp_path / "lm.csv", tmp_path / "poses.csv", tmp_path / "pc.csv"
    write_csv(lm, ["x", "y", "z"], landmarks)
    write_csv(ps, ["tx", "ty", "tz", "qw", "qx", "qy", "qz"], poses)
    run(fif_cli, "eval", "--landmarks", lm, "--poses", ps, "--model", "pc", "--out", out)
    cli = read_eval(out)
    pc = fif.PointCloud(landmarks)
    np.testing.assert_allclose(pc.fim(poses).reshape(-1, 36), cli[:, 1:37], rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(pc.metric(poses, "mineig"), cli[:, 38], rtol=1e-9, atol=1e-12)


def test_threshold_equals_the_cli(fif_cli):
    text = run(fif_cli, "threshold", "--model", "gp:70", "--metric", "det", "--seed", "3")
    eps_cli = float(text.strip().splitlines()[1].split(",")[7])
    assert float(fif.threshold("gp:70", "det", seed=3)) == eps_cli


@pytest.mark.parametrize("kind", ["field", "point cloud"])
@pytest.mark.parametrize("metric", ["logdet", "trace", "mineig"])
def test_gradients_match_central_differences(landmarks, poses, metric, kind):
    # The point cloud's gradient holds the visible set fixed, which is what a central difference
    # at this step sees (no landmark crosses the image border within 1e-6); its rotation
    # gradient is exactly 0 (eq. global_fim_eq depends on the position only for a fixed set).
    if kind == "field":
        field = fif.Field.build(landmarks, "gp:30", **BOX)
    else:
        field = fif.PointCloud(landmarks)
        finite = np.isfinite(field.metric(poses, "logdet"))
        assert finite.sum() >= 8, "the pose fixture has too few localizable poses"
        poses = poses[finite]
    mats = to_matrices(poses[:8])
    v, dp, dr = field.metric(mats, metric, grad=True)
    h = 1e-6
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        plus, minus = mats.copy(), mats.copy()
        plus[:, :3, 3] += e
        minus[:, :3, 3] -= e
        fd = (field.metric(plus, metric) - field.metric(minus, metric)) / (2 * h)
        np.testing.assert_allclose(dp[:, j], fd, rtol=1e-5, atol=1e-6 * np.abs(v).max())
        # Left perturbation of the rotation: R <- Exp(+-h e_j) R, position fixed.
        plus, minus = mats.copy(), mats.copy()
        plus[:, :3, :3] = rot(e) @ mats[:, :3, :3]
        minus[:, :3, :3] = rot(-e) @ mats[:, :3, :3]
        fd = (field.metric(plus, metric) - field.metric(minus, metric)) / (2 * h)
        np.testing.assert_allclose(dr[:, j], fd, rtol=1e-5, atol=1e-6 * np.abs(v).max())
    np.testing.assert_allclose(v, field.metric(poses[:8], metric), rtol=1e-12)


def test_progress_is_reported_on_stderr(landmarks, poses, capfd):
    quiet = fif.Field.build(landmarks, "quad:0.5", **BOX)
    loud = fif.Field.build(landmarks, "quad:0.5", progress=True, **BOX)
    err = capfd.readouterr().err
    assert "building 729/729 lattice points" in err
    np.testing.assert_array_equal(quiet.fim(poses), loud.fim(poses))


def test_matrices_and_quaternions_give_the_same_answers(landmarks, poses):
    field = fif.Field.build(landmarks, "quad:0.5", **BOX)
    np.testing.assert_allclose(field.fim(to_matrices(poses)), field.fim(poses), rtol=1e-12, atol=1e-12)


def test_dtypes_layouts_and_shapes(landmarks, poses):
    field = fif.Field.build(landmarks.astype(np.float32), "quad:0.5", **BOX)
    ref = fif.Field.build(landmarks.astype(np.float32).astype(np.float64), "quad:0.5", **BOX)
    np.testing.assert_array_equal(field.fim(poses), ref.fim(poses))
    # float32 poses are converted; a non-contiguous view equals its copy.
    wide = np.zeros((len(poses), 14))
    wide[:, ::2] = poses
    view = wide[:, ::2]
    assert not view.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(field.fim(view), field.fim(np.ascontiguousarray(view)))
    np.testing.assert_allclose(field.fim(poses.astype(np.float32)), field.fim(poses.astype(np.float32).astype(float)))
    # One pose: no batch axis. No poses: empty results.
    assert field.fim(poses[0]).shape == (6, 6)
    assert np.ndim(field.metric(poses[0], "det")) == 0
    assert field.fim(np.zeros((0, 7))).shape == (0, 6, 6)
    assert field.metric(np.zeros((0, 7)), "det").shape == (0,)
    v, dp, dr = field.metric(np.zeros((0, 4, 4)), "det", grad=True)
    assert v.shape == (0,) and dp.shape == (0, 3) and dr.shape == (0, 3)


def test_bad_input_raises_clear_exceptions(tmp_path, landmarks, poses):
    field = fif.Field.build(landmarks, "quad:0.5", **BOX)
    with pytest.raises(ValueError, match="shape"):
        field.fim(np.zeros((3, 6)))
    with pytest.raises(ValueError, match="row 1.*norm"):
        bad = poses[:3].copy()
        bad[1, 3:] = [0.9, 0, 0, 0]
        field.fim(bad)
    with pytest.raises(ValueError, match="float64"):
        field.fim([["a"] * 7])
    with pytest.raises(ValueError, match="rotation"):
        m = to_matrices(poses[:2])
        m[0, 0, 0] = 2.0
        field.fim(m)
    with pytest.raises(ValueError, match="landmarks must have shape"):
        fif.Field.build(landmarks[:, :2], "quad:0.5", **BOX)
    with pytest.raises(ValueError, match="v_alpha"):
        fif.Field.build(landmarks, "quad:2", **BOX)
    with pytest.raises(ValueError, match="metric"):
        field.metric(poses, "volume")
    with pytest.raises(ValueError, match="memory budget"):
        fif.Field.build(landmarks, "gp:150", box_min=(-5, -5, -5), box_max=(5, 5, 5), res=0.1, memory_budget=1 << 20)
    with pytest.raises(ValueError, match="trace"):
        fif.Field.build(landmarks, "gp-trace:30", **BOX).fim(poses)
    with pytest.raises(FileNotFoundError):
        fif.Field.load(tmp_path / "missing.fif")
    f = tmp_path / "f.fif"
    field.save(f)
    b = bytearray(f.read_bytes())
    b[40] ^= 1
    f.write_bytes(bytes(b))
    with pytest.raises(fif.FieldFileError):
        fif.Field.load(f)
    with pytest.raises(ValueError, match="camera.cx"):
        fif.Camera(cx=700)


def test_outside_the_box_raises_or_gives_nan_with_a_mask(landmarks, poses):
    field = fif.Field.build(landmarks, "quad:0.5", **BOX)
    far = poses[:4].copy()
    far[1, 0] = 9.0
    with pytest.raises(ValueError, match="row 1.*outside"):
        field.metric(far, "det")
    v = field.metric(far, "det", outside="nan")
    mask = field.covers(far)
    assert mask.tolist() == [True, False, True, True]
    assert np.isnan(v[1]) and np.all(np.isfinite(v[mask]))


def test_incremental_update_equals_a_rebuild(landmarks, poses):
    a, b = landmarks[:200], landmarks[200:]
    field = fif.Field.build(a, "gp:30", **BOX)
    field.add_landmarks(b)
    full = fif.Field.build(landmarks, "gp:30", **BOX)
    np.testing.assert_allclose(field.fim(poses), full.fim(poses), rtol=1e-10, atol=1e-12)
    field.remove_landmarks(b)
    np.testing.assert_allclose(field.fim(poses), fif.Field.build(a, "gp:30", **BOX).fim(poses), rtol=1e-9, atol=1e-10)


def test_potential_and_scene():
    p = fif.potential([2.0, 1.0, 0.5, -1.0], 1.0)
    assert p[0] == 0 and p[1] == 0 and p[2] == pytest.approx(25.0) and p[3] > p[2]
    d = fif.potential([0.5], 1.0, derivative=True)
    assert d[0] == pytest.approx(-100.0)
    s = fif.Scene.warehouse(0)
    boxes = s.boxes()
    assert boxes.ndim == 3 and boxes.shape[1:] == (2, 3)
    c = boxes[0].mean(axis=0)
    assert s.signed_distance(c[None, :])[0] < 0


def test_the_readme_example_runs(tmp_path, monkeypatch):
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    text = (Path(__file__).resolve().parents[3] / "README.md").read_text()
    block = text.split("## From Python", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    assert 5 <= len(block.strip().splitlines()) <= 14
    exec(compile(block, "README.md", "exec"), {})
