"""Valid calls of the `fif` package, type-checked against its stubs by `test_stubs.py` (mypy,
strict). Every call here also runs in the tests; the annotations are what the stubs promise."""

from typing import Tuple

import numpy as np
import numpy.typing as npt

import fif


def usage() -> None:
    lm = np.random.default_rng(0).uniform(-5, 5, size=(100, 3))
    field: fif.Field = fif.Field.build(lm, "gp:30", (-2, -2, -2), (2, 2, 2), 0.5)
    cloud = fif.PointCloud(lm, camera=fif.Camera(fx=400.0))
    poses = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (4, 1))
    values: npt.NDArray[np.float64] = field.metric(poses)
    v, dp, dr = field.metric(poses, grad=True)
    v2, dp2, dr2 = cloud.metric(poses, "trace", True)
    one: float = field.metric_at([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    g: Tuple[float, Tuple[float, float, float], Tuple[float, float, float]] = field.metric_at(
        poses[0].tolist(), "det", grad=True
    )
    thr: fif.Threshold = fif.threshold("gp:30")
    ok: npt.NDArray[np.bool_] = thr.admits(values)
    pot: npt.NDArray[np.float64] = fif.potential(field.metric(poses, "det"), fif.threshold("gp:30", "det"))
    copy: fif.Field = field.copy()
    n: int = copy.landmarks
    fov = field.half_fov_deg
    data: bytes = field.to_bytes()
    again = fif.Field.from_bytes(data)
    model: fif.Model = fif.Model("quad:0.5")
    params: str = fif.fit_gp(10, hfov_deg=50.0)
    print(v, dp, dr, v2, dp2, dr2, one, g, ok, pot, n, fov, again, model, params, field.fim(poses))


if __name__ == "__main__":
    usage()
