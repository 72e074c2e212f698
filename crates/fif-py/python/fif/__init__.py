"""The Fisher Information Field from Python.

A voxel map that answers "how well can a camera at this 6-DoF pose localize against the known
landmarks?" in constant time and differentiably (Zhang & Scaramuzza, *Fisher Information Field:
an Efficient and Differentiable Map for Perception-aware Planning*). The work is done in Rust
(`fif-core`); this package converts numpy arrays in and out.

Conventions (as the Rust crate and the ``fif`` CLI): a pose ``T_wc`` is camera-to-world, given as a
row ``[tx, ty, tz, qw, qx, qy, qz]`` (Hamilton quaternion of ``R_wc``, norm within 1e-6 of 1) or a
4x4 matrix; the camera looks along its z axis (x right, y down); FIMs are ordered
``[delta_t; delta_theta]`` under the global perturbation ``T <- Exp(xi) T``; gradients are with
respect to ``t_wc`` and to ``R_wc <- Exp(dtheta) R_wc``.

Arrays of any real dtype (float32 included) and any memory layout are converted to contiguous
float64. Batches release the GIL and run in parallel; a long batch or build stops on Ctrl-C. A
single pose (shape ``(7,)`` or ``(4, 4)``) gives results without the batch axis; ``metric_at``
answers one pose with plain floats at a fraction of a batch call's overhead (for a planner's
validity checker).

Threads: queries of one map may run from any number of threads at once. A field's update
(``add_landmarks`` / ``remove_landmarks``) waits for the queries running at that moment and the
queries started meanwhile wait for it, so every query sees the field before or after an update,
never half of one. Maps pickle (a field as its file's bytes), so they go to worker processes
(started with ``spawn`` or ``forkserver``: a forked child inherits no worker threads).
"""

from __future__ import annotations

import os as _os

import numpy as _np

from . import _fif
from ._fif import Camera, FieldFileError, Model, Scene, __version__, fit_gp

__all__ = [
    "Camera",
    "Model",
    "Field",
    "PointCloud",
    "Scene",
    "FieldFileError",
    "threshold",
    "Threshold",
    "potential",
    "fit_gp",
    "METRICS",
    "__version__",
]

#: The metrics ``metric()`` takes.
METRICS = ("det", "logdet", "mineig", "trace")


def _float64(x, name):
    """``x`` as contiguous float64, from real numbers only: complex (its imaginary part would be
    dropped), boolean, date/time, text and masked arrays (their mask would be dropped) are
    refused with a ``ValueError`` naming ``name``."""
    if isinstance(x, _np.ma.MaskedArray):
        raise ValueError(f"{name}: a masked array (its mask would be ignored); pass .filled() or .compressed()")
    try:
        raw = _np.asarray(x)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: cannot be read as float64 numbers ({e})") from None
    if raw.dtype.kind not in "fiuO":
        raise ValueError(f"{name}: dtype {raw.dtype} cannot be read as float64 numbers (real floats or integers only)")
    try:
        a = _np.asarray(raw, dtype=_np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: cannot be read as float64 numbers ({e})") from None
    if raw.dtype.kind == "O" and any(isinstance(v, (bool, _np.bool_, complex)) for v in raw.flat):
        raise ValueError(f"{name}: holds booleans or complex numbers, not real numbers")
    return _np.ascontiguousarray(a)


def _path(path, name="path"):
    """A file path from ``str``, ``bytes`` or ``os.PathLike`` (bytes decoded as the OS does)."""
    try:
        return _os.fsdecode(_os.fspath(path))
    except TypeError:
        raise TypeError(f"{name} must be a str, bytes or os.PathLike, got {type(path).__name__}") from None


def _at(at, default):
    """The query mode: ``default`` only for ``None`` (``''``, ``0`` or ``False`` are not a mode)."""
    if at is None:
        return default
    if not isinstance(at, str):
        raise ValueError(f"at must be 'trilinear' or 'nearest', got {at!r}")
    return at


def _points(x, name):
    a = _float64(x, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {a.shape}")
    return a


def _poses(poses):
    """(flat float64 array, batch shape, single) for (M, 7), (M, 4, 4), (7,) or (4, 4)."""
    a = _float64(poses, "poses")
    single = a.shape in ((7,), (4, 4))
    if single:
        a = a[None, ...]
    if not (a.ndim == 2 and a.shape[1] == 7) and not (a.ndim == 3 and a.shape[1:] == (4, 4)):
        raise ValueError(
            "poses must have shape (M, 7) [tx, ty, tz, qw, qx, qy, qz] or (M, 4, 4), "
            f"got {_np.shape(poses)}"
        )
    return a.reshape(-1), list(a.shape), single


def _unbatch(out, single):
    if not single:
        return out
    if isinstance(out, tuple):
        return tuple(o[0] for o in out)
    return out[0]


class _Map:
    """Batch queries shared by :class:`Field` and :class:`PointCloud`."""

    _default_at = "trilinear"

    def fim(self, poses, at=None, outside="raise"):
        """The 6x6 FIMs at ``poses``: shape ``(M, 6, 6)`` (``(6, 6)`` for one pose).

        ``at``: ``"trilinear"`` (default for a field) or ``"nearest"``; the point cloud is exact
        (``"direct"``). ``outside``: ``"raise"`` (default) raises ``ValueError`` for a pose outside
        the field's box; ``"nan"`` gives NaN there (see :meth:`Field.covers` for the mask).
        """
        flat, shape, single = _poses(poses)
        out = self._inner._fim(flat, shape, _at(at, self._default_at), outside)
        return _unbatch(out, single)

    def metric(self, poses, metric="logdet", grad=False, at=None, outside="raise", degenerate="value"):
        """A metric (``"det"``, ``"logdet"``, ``"mineig"``, ``"trace"``) at ``poses``: shape ``(M,)``.

        With ``grad=True``, ``(value (M,), dt_wc (M, 3), dtheta (M, 3))``: the analytic
        gradient with respect to ``t_wc`` and to ``R_wc <- Exp(dtheta) R_wc``.

        ``degenerate``: where the metric is undefined at a pose (``"logdet"`` where det <= 0, e.g.
        too few landmarks in view), ``"value"`` (default) gives numpy's ``log``: ``-inf`` at
        det = 0, NaN below, and NaN gradients, so one such pose never fails the batch
        (``numpy.isfinite`` is the mask); ``"raise"`` raises ``ValueError`` naming the pose.
        """
        flat, shape, single = _poses(poses)
        out = self._inner._metric(
            flat, shape, metric, grad, _at(at, self._default_at), outside, degenerate
        )
        return _unbatch(out, single)

    def metric_at(self, pose, metric="logdet", grad=False, at=None, outside="raise", degenerate="value"):
        """A metric at one pose ``[tx, ty, tz, qw, qx, qy, qz]`` (any sequence of 7 numbers):
        a float, or with ``grad=True`` ``(value, (dx, dy, dz), (rx, ry, rz))`` of floats.

        The same numbers as ``metric(pose, ...)`` (bit for bit) without building arrays; the
        options are ``metric()``'s.
        """
        return self._inner.metric_at(
            pose, metric, grad, _at(at, self._default_at), outside, degenerate
        )

    def trace(self, poses, grad=False, at=None, outside="raise"):
        """``metric(poses, "trace", ...)`` (the only metric of a trace field)."""
        return self.metric(poses, "trace", grad=grad, at=at, outside=outside)


class Field(_Map):
    """A built Fisher Information Field over a box (the same file as ``fif build``)."""

    def __init__(self, inner):
        self._inner = inner

    @classmethod
    def build(
        cls,
        landmarks,
        model,
        box_min,
        box_max,
        res,
        camera=None,
        gp_params=None,
        view_dirs=None,
        view_cone_deg=None,
        range=(0.0, float("inf")),
        sigma=1.0,
        f32=False,
        threads=None,
        memory_budget=None,
        progress=False,
    ):
        """Builds a field from ``(N, 3)`` landmarks.

        ``model``: a string or :class:`Model` (``"quad:0.5"``, ``"gp:70"``, ``"poly:4"``,
        ``"gp-trace:70"``, ...). The lattice is ``box_min + k res`` per axis, both ends included
        (each extent a whole multiple of ``res``). ``camera`` sets the quadratic's and polynomial's
        FoV; ``gp_params`` is the JSON text of a GP parameter file (default: the shipped one for
        N_s). ``view_dirs`` (``(N, 3)``, landmark towards the cameras that saw it) admits a landmark
        only within ``view_cone_deg`` of it (default 60, the original's; without ``view_dirs`` it is
        refused, since it would be ignored); ``range = (min, max)`` admits by distance.
        ``threads``: worker threads (default: all cores). ``memory_budget``: most bytes of factor
        storage (refused above it, before allocation). ``progress``: report lattice points done on
        stderr.
        """
        lm = _points(landmarks, "landmarks")
        dirs = None if view_dirs is None else _points(view_dirs, "view_dirs")
        if view_cone_deg is not None and dirs is None:
            raise ValueError(f"view_cone_deg = {view_cone_deg}: needs view_dirs (without them no cone is applied)")
        cone = 60.0 if view_cone_deg is None else view_cone_deg
        inner = _fif.Field.build(
            lm,
            str(model),
            tuple(float(v) for v in box_min),
            tuple(float(v) for v in box_max),
            float(res),
            camera,
            gp_params,
            dirs,
            float(cone),
            (float(range[0]), float(range[1])),
            float(sigma),
            bool(f32),
            threads,
            memory_budget,
            bool(progress),
        )
        return cls(inner)

    @classmethod
    def from_bytes(cls, data):
        """A field from the bytes of a field file (validated as :meth:`load` validates a file)."""
        return cls(_fif.Field.from_bytes(bytes(data)))

    def to_bytes(self):
        """The field file's bytes (what :meth:`save` writes)."""
        return self._inner.to_bytes()

    def copy(self):
        """An independent copy: updating one leaves the other unchanged."""
        return Field(self._inner.copy())

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()

    def __reduce__(self):
        return (Field.from_bytes, (self.to_bytes(),))

    @classmethod
    def load(cls, path):
        """Loads a field file (checksum and header validated; ``FieldFileError`` if malformed)."""
        return cls(_fif.Field.load(_path(path)))

    def save(self, path):
        """Saves atomically (readable by ``fif eval --field``)."""
        self._inner.save(_path(path))

    def covers(self, positions):
        """Whether each ``(M, 3)`` position (or the positions of ``(M, 7)`` poses) is in the box."""
        a = _float64(positions, "positions")
        if a.ndim == 2 and a.shape[1] == 7:
            a = _np.ascontiguousarray(a[:, :3])
        return self._inner.covers(_points(a, "positions"))

    def add_landmarks(self, landmarks):
        """Adds the contribution of new landmarks (all admitted)."""
        self._inner.add_landmarks(_points(landmarks, "landmarks"))

    def remove_landmarks(self, landmarks):
        """Subtracts landmarks that were added (all admitted)."""
        self._inner.remove_landmarks(_points(landmarks, "landmarks"))

    @property
    def model(self):
        """The model string, e.g. ``"gp:70"`` or ``"quad-trace:0.5"``."""
        return self._inner.model

    @property
    def landmarks(self):
        """Landmarks in the field: built with, plus added, minus removed."""
        return self._inner.landmarks

    @property
    def sigma(self):
        """The bearing noise sigma of the build."""
        return self._inner.sigma

    @property
    def half_fov_deg(self):
        """Half the horizontal FoV (degrees) of the camera the visibility model stands for
        (``None`` for a polynomial given by its coefficients)."""
        return self._inner.half_fov_deg

    @property
    def selector(self):
        """The landmark predicate of the build, as the field file records it."""
        return self._inner.selector

    @property
    def lattice(self):
        """``(box_min, box_max, res, dims)``."""
        return self._inner.lattice_box

    @property
    def precision(self):
        """``"f64"`` or ``"f32"``."""
        return self._inner.precision

    @property
    def nbytes(self):
        """Bytes of factor storage."""
        return self._inner.nbytes

    def __repr__(self):
        return repr(self._inner)


class PointCloud(_Map):
    """The exact map: every landmark through the pinhole camera (linear in the landmarks).

    Its gradients (``metric(..., grad=True)``) hold the visible set fixed: they are the exact
    derivative of the point cloud's metric wherever no landmark crosses the image border or the
    range limits, which is what a central difference at a small step sees (tested to 1e-6
    relative). The rotation gradient is then exactly 0: with the visible set fixed, the FIM of
    eq. ``global_fim_eq`` depends on the camera position only. The exact visibility is a step
    function, so these gradients do not see landmarks entering or leaving the view, and a
    finite difference over a step that crosses the border disagrees with them; the paper's
    differentiable maps (:class:`Field`) are what a gradient-based planner should use.
    """

    _default_at = "direct"

    def __init__(self, landmarks, camera=None, range=(0.0, float("inf")), sigma=1.0):
        lm = _points(landmarks, "landmarks").copy()  # pickled as built, whatever the caller changes
        self._args = (lm, camera, (float(range[0]), float(range[1])), float(sigma))
        self._inner = _fif.PointCloud(*self._args)

    def __reduce__(self):
        return (PointCloud, self._args)

    def __copy__(self):
        # Immutable: a copy may be the same object.
        return self

    def __deepcopy__(self, memo):
        return self

    def visible_count(self, poses):
        """Landmarks inside the image at each pose."""
        flat, shape, single = _poses(poses)
        return _unbatch(self._inner._visible_count(flat, shape), single)


class Threshold:
    """The information threshold ``eps_FIM`` of Sec. V-B for one metric.

    It knows its metric, so a comparison cannot mix a log det with a det: ``thr.admits(values)``
    for values of ``thr.metric`` (``field.metric(poses, thr.metric)``), or ``thr.admits_on(map,
    poses)``. ``float(thr)`` is the number. Comparing it directly with numbers raises
    ``TypeError``.
    """

    __slots__ = ("value", "metric", "model")

    def __init__(self, value, metric, model):
        if metric not in METRICS:
            raise ValueError(f"metric must be one of {METRICS}, got {metric!r}")
        self.value = float(value)
        self.metric = metric
        self.model = str(model)

    def admits(self, values):
        """Whether each value (of this threshold's metric) reaches the threshold (NaN: False)."""
        return _float64(values, "values") >= self.value

    def admits_on(self, info_map, poses, at=None, outside="raise"):
        """Whether ``info_map``'s metric reaches the threshold at each pose."""
        return self.admits(info_map.metric(poses, self.metric, at=at, outside=outside))

    def admits_at(self, info_map, pose, at=None, outside="raise"):
        """Whether ``info_map``'s metric reaches the threshold at one pose ``[tx, ty, tz, qw,
        qx, qy, qz]``: a ``bool`` through :meth:`_Map.metric_at` (the fast path for a planner's
        validity checker; NaN is False)."""
        return info_map.metric_at(pose, self.metric, at=at, outside=outside) >= self.value

    def __float__(self):
        return self.value

    def _refuse(self, other):
        raise TypeError(
            f"compare values of metric {self.metric!r} through Threshold.admits(values) "
            f"(or float(threshold)): a bare comparison cannot tell a log det from a det"
        )

    __lt__ = __le__ = __gt__ = __ge__ = _refuse
    # Let numpy defer to the refusing comparisons instead of comparing element by element.
    __array_ufunc__ = None

    def __repr__(self):
        return f"Threshold({self.value!r}, metric={self.metric!r}, model={self.model!r})"


def threshold(model, metric="logdet", m=10, d_min=1.0, d_max=3.0, sets=50, seed=0, camera=None,
              memory_budget=None):
    """The information threshold ``eps_FIM`` of Sec. V-B (as ``fif threshold``): a
    :class:`Threshold` of ``metric``, whose default is ``metric()``'s (``"logdet"``).

    The ``sets`` x ``m`` landmarks are held together (24 bytes each): a ``ValueError`` naming the
    sizes is raised before any is drawn when they exceed ``memory_budget`` bytes (default: half of
    physical memory, as ``fif threshold``)."""
    value = _fif.threshold(
        str(model), metric, int(m), float(d_min), float(d_max), int(sets), int(seed), camera,
        memory_budget,
    )
    return Threshold(value, metric, model)


def potential(values, epsilon, derivative=False):
    """The information potential of Sec. V-B (or its derivative) at each metric value."""
    v = _float64(values, "values")
    shape = v.shape
    return _fif.potential(v.reshape(-1), float(epsilon), bool(derivative)).reshape(shape)
