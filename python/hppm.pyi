"""HPPM Studio's planner for planar robot arms (homotopy continuation, the HPPM-PRA method) from Python.

Type stub of the compiled module (python/Module.cpp); docs/python.md has a worked example.
"""

from typing import Any, Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
Status = str  # 'reached_goal' | 'other_root' | 'returned_below_zero' | 'diverged' | 'corrector_failed'
#               | 'max_steps' | 'cancelled' | 'unsafe'

class ScenarioError(ValueError):
    """A scenario that cannot be loaded or planned, with the hppm CLI's message
    ("case.json: arm.links[2].length: must be > 0")."""

    field: Optional[str]
    """The JSON path of the offending value ("arm.links[2].length"), when known."""

class CancelToken:
    """Cancels long calls from any thread: pass cancel=token, call token.cancel() elsewhere."""

    def __init__(self) -> None: ...
    def cancel(self) -> None: ...
    def reset(self) -> None: ...
    @property
    def cancelled(self) -> bool: ...

class Link:
    """One rigid link: name, length (> 0) and parent: the index of the link whose tip is its base, -1 = the
    arm's base, None = the link before it in the list (a chain; resolved when assigned to Scenario.links)."""

    name: str
    length: float
    parent: Optional[int]
    limits: Optional[tuple[float, float]]  # (lo, hi) rad on the angle relative to the parent's; None = free
    def __init__(
        self,
        length: float = 1.0,
        name: str = "",
        parent: Optional[int] = None,
        limits: Optional[tuple[float, float]] = None,
    ) -> None: ...

class Obstacle:
    """A circle or a superellipse ((x/a)^e + (y/b)^e <= 1) with its signed repulsion P."""

    shape: str  # 'circle' | 'superellipse'
    name: str
    center: FloatArray
    radius: float
    semi_axes: FloatArray
    exponent: int
    repulsion: float
    def __init__(
        self,
        shape: str = "circle",
        center: ArrayLike = (0.0, 0.0),
        radius: float = 1.0,
        semi_axes: ArrayLike = (1.0, 1.0),
        exponent: int = 4,
        repulsion: float = 0.0,
        name: str = "",
    ) -> None: ...
    @staticmethod
    def circle(center: ArrayLike, radius: float, repulsion: float = 0.0, name: str = "") -> Obstacle: ...
    @staticmethod
    def superellipse(
        center: ArrayLike, semi_axes: ArrayLike, exponent: int = 4, repulsion: float = 0.0, name: str = ""
    ) -> Obstacle: ...

class PlannerSettings:
    """The scenario's planner settings (the file's "planner" object); scenario.planner is a view."""

    aux: Optional[FloatArray]
    points_per_link: list[int]
    sphere_radius: float
    safety_margin: float
    max_steps: int
    corrector: str  # 'broyden' | 'newton' (the full tracker's; setting it sets tracker = 'full')
    tracker: str  # 'plane' | 'full'
    adaptive_radius: bool
    step_guard: bool
    first_crossing: bool
    max_crossings: int
    lambda_min: float
    limit_repulsion: float

class Scenario:
    """A planning problem: arm, start / via / goal poses (absolute link angles, rad), obstacles, settings."""

    name: str
    description: str
    start: FloatArray
    goal: FloatArray
    base: FloatArray
    links: list[Link]
    limits: list[Optional[tuple[float, float]]]  # every link's joint range (a list; assign a list)
    self_collision: bool  # arm.self_collision: links that share no joint may not come within the margin
    via: list[FloatArray]
    obstacles: list[Obstacle]
    planner: PlannerSettings
    @property
    def dof(self) -> int: ...
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @staticmethod
    def load(path: str, check_collisions: bool = True) -> Scenario: ...
    @staticmethod
    def from_dict(data: dict[str, Any], check_collisions: bool = True) -> Scenario: ...
    @staticmethod
    def from_json(text: str, source: str = "json", check_collisions: bool = True) -> Scenario: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def save(self, path: str) -> None: ...
    def copy(self) -> Scenario: ...
    def check(self) -> None: ...
    def forward(self, w: ArrayLike) -> FloatArray:
        """Link ends for pose w: v x 2 x 2, [k, 0] = base and [k, 1] = tip of link k."""

class VerifyResult:
    @property
    def ok(self) -> bool: ...
    @property
    def collision_free(self) -> bool: ...
    @property
    def gap_free(self) -> bool: ...
    @property
    def starts_at_start(self) -> bool: ...
    @property
    def ends_at_goal(self) -> bool: ...
    @property
    def max_joint_step(self) -> float: ...
    @property
    def min_clearance(self) -> float: ...
    @property
    def first_collision(self) -> Optional[dict[str, Any]]: ...
    @property
    def cancelled(self) -> bool: ...
    @property
    def reason(self) -> str: ...
    @property
    def report(self) -> dict[str, Any]: ...
    def __bool__(self) -> bool: ...

class PlanResult:
    @property
    def status(self) -> Status: ...
    @property
    def reason(self) -> str: ...
    @property
    def ok(self) -> bool: ...
    @property
    def spheres(self) -> int: ...
    @property
    def rejected(self) -> int: ...
    @property
    def guard_rejections(self) -> int: ...
    @property
    def corrector_iterations(self) -> int: ...
    @property
    def crossings(self) -> int: ...
    @property
    def lambda_min_reached(self) -> float: ...
    @property
    def seconds(self) -> float: ...
    @property
    def track_seconds(self) -> float: ...
    @property
    def verify_seconds(self) -> float: ...
    @property
    def path(self) -> FloatArray:
        """N x v absolute link angles, start .. goal."""
    @property
    def lambdas(self) -> FloatArray: ...
    @property
    def segments(self) -> npt.NDArray[np.int32]: ...
    @property
    def verify(self) -> VerifyResult: ...
    @property
    def report(self) -> dict[str, Any]:
        """The JSON report of `hppm plan --report` (same fields)."""
    @property
    def scenario(self) -> Scenario: ...
    def __bool__(self) -> bool: ...

class TuneResult:
    @property
    def ok(self) -> bool: ...
    @property
    def status(self) -> str:
        """'tuned', 'not_found' or 'cancelled'."""
    @property
    def reason(self) -> str: ...
    @property
    def scenario(self) -> Optional[Scenario]: ...
    @property
    def plan(self) -> Optional[PlanResult]: ...
    @property
    def log(self) -> list[str]: ...
    @property
    def vias_inserted(self) -> int: ...
    @property
    def guide_found(self) -> bool: ...
    @property
    def seconds(self) -> float: ...
    @property
    def planes_tried(self) -> int: ...
    def __bool__(self) -> bool: ...

class CSpace:
    """A 2-D slice of C-space: grids are ny x nx, row k at y[k]; imshow(grid, origin='lower', extent=...)."""

    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def extent(self) -> Tuple[float, float, float, float]: ...
    @property
    def mask(self) -> npt.NDArray[np.bool_]: ...
    @property
    def field(self) -> npt.NDArray[np.float32]: ...
    @property
    def g(self) -> Optional[FloatArray]: ...
    @property
    def zero_set(self) -> list[FloatArray]: ...
    @property
    def zero_set_blocked(self) -> list[FloatArray]: ...
    @property
    def path(self) -> list[FloatArray]: ...
    @property
    def start(self) -> Optional[Tuple[float, float]]: ...
    @property
    def goal(self) -> Optional[Tuple[float, float]]: ...
    @property
    def crossings(self) -> FloatArray: ...
    @property
    def is_plane(self) -> bool: ...
    @property
    def title(self) -> str: ...
    @property
    def note(self) -> str: ...
    @property
    def xlabel(self) -> str: ...
    @property
    def ylabel(self) -> str: ...

def builtins() -> list[str]: ...
def plan(
    scenario: Scenario,
    *,
    paper: bool = False,
    adaptive: Optional[bool] = None,
    tracker: Optional[str] = None,
    corrector: Optional[str] = None,
    first_crossing: Optional[bool] = None,
    step_guard: Optional[bool] = None,
    radius: Optional[float] = None,
    lambda_min: Optional[float] = None,
    max_steps: Optional[int] = None,
    time_limit: Optional[float] = None,
    cancel: Optional[CancelToken] = None,
) -> PlanResult:
    """Plans and verifies (hppm plan); releases the GIL; cancel / time_limit / Ctrl-C stop it."""

def verify(
    scenario: Scenario, path: ArrayLike, *, max_step: float = 0.1, cancel: Optional[CancelToken] = None
) -> VerifyResult: ...
def tune(
    scenario: Scenario,
    *,
    budget_s: float = 30.0,
    seed: int = 1,
    split: bool = True,
    guide: bool = True,
    keep_working: bool = False,
    cancel: Optional[CancelToken] = None,
    progress: Optional[Callable[[dict[str, Any]], None]] = None,
) -> TuneResult: ...
def cspace_plane(
    scenario: Scenario,
    *,
    segment: int = 0,
    size: Union[int, Tuple[int, int]] = 256,
    window: Optional[Tuple[float, float, float, float]] = None,
    plan: Union[bool, PlanResult, None] = True,
    threads: int = 2,
    cancel: Optional[CancelToken] = None,
) -> CSpace: ...
def cspace_joints(
    scenario: Scenario,
    i: Union[int, str],
    j: Union[int, str],
    *,
    at: Optional[ArrayLike] = None,
    size: Union[int, Tuple[int, int]] = 256,
    window: Optional[Tuple[float, float, float, float]] = None,
    plan: Union[bool, PlanResult, None] = True,
    threads: int = 2,
    cancel: Optional[CancelToken] = None,
) -> CSpace: ...
