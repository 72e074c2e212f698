"""Type stubs of the `fif` package (the Fisher Information Field from Python)."""

from os import PathLike
from typing import Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
METRICS: Tuple[str, ...]

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
Metric = Literal["det", "logdet", "mineig", "trace"]
At = Literal["nearest", "trilinear", "direct"]
Outside = Literal["raise", "nan"]
Degenerate = Literal["value", "raise"]
Vec3 = Sequence[float]

class FieldFileError(ValueError): ...

class Camera:
    def __init__(
        self,
        fx: float = 320.0,
        fy: float = 320.0,
        cx: float = 320.0,
        cy: float = 240.0,
        width: float = 640.0,
        height: float = 480.0,
    ) -> None: ...
    @property
    def half_hfov(self) -> float: ...

class Model:
    def __init__(self, s: str) -> None: ...
    @staticmethod
    def parse(s: str) -> Model: ...
    @property
    def is_trace(self) -> bool: ...

class _Map:
    def fim(self, poses: ArrayLike, at: Optional[At] = None, outside: Outside = "raise") -> F64: ...
    @overload
    def metric(
        self, poses: ArrayLike, metric: Metric = "logdet", grad: Literal[False] = False,
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> F64: ...
    @overload
    def metric(
        self, poses: ArrayLike, metric: Metric, grad: Literal[True],
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> Tuple[F64, F64, F64]: ...
    @overload
    def metric(
        self, poses: ArrayLike, metric: Metric = "logdet", *, grad: Literal[True],
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> Tuple[F64, F64, F64]: ...
    @overload
    def metric_at(
        self, pose: Sequence[float], metric: Metric = "logdet", grad: Literal[False] = False,
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> float: ...
    @overload
    def metric_at(
        self, pose: Sequence[float], metric: Metric, grad: Literal[True],
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> Tuple[float, Tuple[float, float, float], Tuple[float, float, float]]: ...
    @overload
    def metric_at(
        self, pose: Sequence[float], metric: Metric = "logdet", *, grad: Literal[True],
        at: Optional[At] = None, outside: Outside = "raise", degenerate: Degenerate = "value",
    ) -> Tuple[float, Tuple[float, float, float], Tuple[float, float, float]]: ...
    def trace(
        self, poses: ArrayLike, grad: bool = False, at: Optional[At] = None, outside: Outside = "raise"
    ) -> Union[F64, Tuple[F64, F64, F64]]: ...

class Field(_Map):
    @classmethod
    def build(
        cls,
        landmarks: ArrayLike,
        model: Union[str, Model],
        box_min: Vec3,
        box_max: Vec3,
        res: float,
        camera: Optional[Camera] = None,
        gp_params: Optional[str] = None,
        view_dirs: Optional[ArrayLike] = None,
        view_cone_deg: Optional[float] = None,
        range: Tuple[float, float] = (0.0, float("inf")),
        sigma: float = 1.0,
        f32: bool = False,
        threads: Optional[int] = None,
        memory_budget: Optional[int] = None,
        progress: bool = False,
    ) -> Field: ...
    @classmethod
    def load(cls, path: Union[str, PathLike[str]]) -> Field: ...
    @classmethod
    def from_bytes(cls, data: bytes) -> Field: ...
    def to_bytes(self) -> bytes: ...
    def copy(self) -> Field: ...
    def save(self, path: Union[str, PathLike[str]]) -> None: ...
    def covers(self, positions: ArrayLike) -> npt.NDArray[np.bool_]: ...
    def add_landmarks(self, landmarks: ArrayLike) -> None: ...
    def remove_landmarks(self, landmarks: ArrayLike) -> None: ...
    @property
    def model(self) -> str: ...
    @property
    def landmarks(self) -> int: ...
    @property
    def sigma(self) -> float: ...
    @property
    def half_fov_deg(self) -> Optional[float]: ...
    @property
    def selector(self) -> str: ...
    @property
    def lattice(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float], float, Tuple[int, int, int]]: ...
    @property
    def precision(self) -> str: ...
    @property
    def nbytes(self) -> int: ...

class PointCloud(_Map):
    def __init__(
        self,
        landmarks: ArrayLike,
        camera: Optional[Camera] = None,
        range: Tuple[float, float] = (0.0, float("inf")),
        sigma: float = 1.0,
    ) -> None: ...
    def visible_count(self, poses: ArrayLike) -> npt.NDArray[np.uint64]: ...

class Scene:
    @staticmethod
    def warehouse(seed: int = 0) -> Scene: ...
    @staticmethod
    def room(seed: int = 0) -> Scene: ...
    def boxes(self) -> F64: ...
    def signed_distance(self, points: ArrayLike) -> F64: ...

class Threshold:
    value: float
    metric: Metric
    model: str
    def __init__(self, value: float, metric: Metric, model: Union[str, Model]) -> None: ...
    def admits(self, values: ArrayLike) -> npt.NDArray[np.bool_]: ...
    def admits_on(
        self, info_map: _Map, poses: ArrayLike, at: Optional[At] = None, outside: Outside = "raise"
    ) -> npt.NDArray[np.bool_]: ...
    def admits_at(
        self, info_map: _Map, pose: Sequence[float], at: Optional[At] = None, outside: Outside = "raise"
    ) -> bool: ...
    def __float__(self) -> float: ...

def threshold(
    model: Union[str, Model], metric: Metric = "logdet", m: int = 10, d_min: float = 1.0,
    d_max: float = 3.0, sets: int = 50, seed: int = 0, camera: Optional[Camera] = None,
    memory_budget: Optional[int] = None,
) -> Threshold: ...
def fit_gp(
    samples: int, hfov_deg: float = 45.0, landmarks: int = 1000, seed: int = 0, k_s: float = 15.0
) -> str: ...
def potential(values: ArrayLike, epsilon: Union[float, Threshold], derivative: bool = False) -> F64: ...
