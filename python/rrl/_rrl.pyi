"""Type stubs of the native module ``rrl._rrl`` (checked by ``mypy.stubtest``)."""

import os
from collections.abc import Mapping, Sequence
from typing import Any, Literal, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ACTION_DESCRIPTIONS",
    "ACTION_NAMES",
    "DEMONSTRATION_REWARD",
    "N_ACTIONS",
    "N_RAW",
    "PARAMETER_NAMES",
    "SONAR_NAMES",
    "STATE_KEYS",
    "Arena",
    "Coding",
    "Network",
    "Reading",
    "Snapshot",
    "StepOutcome",
    "Teacher",
    "VecWorld",
    "World",
    "__version__",
    "_error_kinds",
    "_sim_error_kinds",
    "car_config_names",
    "demonstrator_rules",
    "paper_config",
    "render",
    "run_loop",
    "validate_car_config",
    "validate_config",
]

__version__: str
STATE_KEYS: list[str]
PARAMETER_NAMES: list[str]
ACTION_NAMES: list[str]
DEMONSTRATION_REWARD: float
ACTION_DESCRIPTIONS: list[str]

def paper_config() -> dict[str, Any]:
    """Appendix D's parameters: the defaults of ``rrl.NetworkConfig``."""

def validate_config(**params: Any) -> dict[str, Any]:
    """The resolved configuration; raises ``InvalidConfig`` naming a bad parameter."""

def _error_kinds() -> list[tuple[str, str]]: ...
def _sim_error_kinds() -> list[tuple[str, str]]: ...

N_ACTIONS: int
N_RAW: int
SONAR_NAMES: list[str]

def car_config_names() -> list[str]:
    """Every car, sensor and coding keyword ``World`` accepts."""

def validate_car_config(**config: Any) -> dict[str, Any]:
    """The resolved car config; raises ``InvalidConfig`` naming a bad keyword."""

def render(
    world: World | VecWorld, width: int = 480, height: int = 320, index: int = 0
) -> npt.NDArray[np.uint8]:
    """The world drawn as a (height, width, 3) uint8 image."""

@final
class Arena:
    """An obstacle layout and its start poses. Immutable."""

    @staticmethod
    def builtin(name: str) -> Arena:
        """A shipped arena by name."""
    @staticmethod
    def from_file(path: str | os.PathLike[str]) -> Arena:
        """Read and validate an arena TOML file."""
    @staticmethod
    def from_toml(text: str) -> Arena:
        """Parse and validate an arena from TOML text."""
    @staticmethod
    def load(spec: _ArenaSpec) -> Arena:
        """A shipped arena's name, else a file path."""
    @staticmethod
    def random(
        seed: int,
        *,
        width: float | None = None,
        height: float | None = None,
        n_boxes: int | None = None,
        n_legs: int | None = None,
        box_size: tuple[float, float] | None = None,
        leg_radius: tuple[float, float] | None = None,
        tall_fraction: float | None = None,
        clear_radius: float | None = None,
    ) -> Arena:
        """A random walled room with boxes and legs."""
    @staticmethod
    def family(name: str, seed: int) -> Arena:
        """Arena ``seed`` of family ``name`` (``Arena.families()``), named ``{name}-{seed}``."""
    @staticmethod
    def families() -> list[str]:
        """Names of the seeded arena families."""
    @staticmethod
    def names() -> list[str]:
        """Names of the shipped arenas."""
    @staticmethod
    def builtin_source(name: str) -> str:
        """The TOML source of a shipped arena."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def bounds(self) -> tuple[tuple[float, float], tuple[float, float]]: ...
    @property
    def n_obstacles(self) -> int: ...
    @property
    def n_starts(self) -> int: ...
    def obstacles(self) -> list[dict[str, Any]]:
        """The obstacles as dicts (``shape``, ``layer`` and geometry)."""
    def starts(self) -> list[dict[str, Any]]:
        """The start poses and regions as dicts."""
    def point_blocked(self, x: float, y: float) -> bool:
        """True when the point lies inside a floor-level obstacle."""
    def free_cells(self, cell: float = 0.5) -> npt.NDArray[np.float32]:
        """Centres (m) of the free ``cell``-m grid cells, shape (n, 2), in index order."""
    def free_cell_indices(self, cell: float = 0.5) -> npt.NDArray[np.int64]:
        """Indices (ascending) of the free cells, as ``cell_of`` numbers them."""
    def cell_grid(self, cell: float = 0.5) -> tuple[tuple[float, float], tuple[int, int]]:
        """The grid's origin (bounds minimum, m) and shape ``(nx, ny)``."""
    def cell_of(self, x: float, y: float, cell: float = 0.5) -> int | None:
        """Index ``iy * nx + ix`` of the cell holding (x, y), None outside the grid."""
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __copy__(self) -> Arena: ...
    def __deepcopy__(self, memo: Any, /) -> Arena: ...

_ArenaSpec = Arena | str | os.PathLike[str]

@final
class Coding:
    """MODEL.md §2's sensor coding: bumpers, then ``k`` Gaussian units per sonar."""

    def __new__(cls, k: int = 4, d_max: float = 3.0) -> Coding: ...
    @property
    def k(self) -> int: ...
    @property
    def d_max(self) -> float: ...
    @property
    def n_inputs(self) -> int: ...
    def encode(
        self, reading: Reading, out: npt.NDArray[np.float32] | None = None
    ) -> npt.NDArray[np.float32]:
        """The coded reading, into ``out`` when given."""
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Teacher:
    """MODEL.md §4's reinforcement policy: an ordered list of rules. Immutable."""

    def __new__(cls, name: str = "policy3b") -> Teacher: ...
    @staticmethod
    def load(spec: Teacher | str | os.PathLike[str]) -> Teacher:
        """A name, TOML rules text, a path, or a Teacher."""
    @staticmethod
    def from_toml(text: str) -> Teacher:
        """Parse ``[[rules]]`` from TOML text."""
    @staticmethod
    def from_file(path: str | os.PathLike[str]) -> Teacher:
        """Read a TOML file of ``[[rules]]``."""
    @staticmethod
    def from_rules(rules: Sequence[dict[str, Any]]) -> Teacher:
        """Rules as Python data."""
    def rules(self) -> list[dict[str, Any]]:
        """The rules as Python data."""
    @staticmethod
    def names() -> list[str]:
        """Names of the shipped policies."""
    def reinforcement(self, action: int, reading: Reading) -> float:
        """R for ``action`` given the reading after it."""
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __copy__(self) -> Teacher: ...
    def __deepcopy__(self, memo: Any, /) -> Teacher: ...

@final
class Reading:
    """Bumpers (touched during the last step) and sonar ranges (m)."""

    def __new__(
        cls,
        bumper_front: bool = False,
        bumper_rear: bool = False,
        sonar: Sequence[float] = ...,
    ) -> Reading: ...
    @property
    def bumper_front(self) -> bool: ...
    @property
    def bumper_rear(self) -> bool: ...
    @property
    def sonar(self) -> tuple[float, float, float, float, float]: ...
    @property
    def hit(self) -> bool: ...
    def raw(self) -> npt.NDArray[np.float32]:
        """``[bumper_front, bumper_rear, left, forward, right, up, rear]``."""
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class StepOutcome:
    """Everything one control step reports."""

    @property
    def reading(self) -> Reading: ...
    @property
    def pose(self) -> tuple[float, float, float]: ...
    @property
    def bumper_front(self) -> bool: ...
    @property
    def bumper_rear(self) -> bool: ...
    @property
    def hit(self) -> bool: ...
    @property
    def distance_moved(self) -> float: ...

@final
class Snapshot:
    """A saved world state, for ``World.restore``."""

    @property
    def pose(self) -> tuple[float, float, float]: ...
    @property
    def reading(self) -> Reading: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...

def run_loop(
    world: World,
    network: Network,
    stages: Sequence[tuple[Teacher, dict[str, Any] | None]],
    steps: int,
    episode_steps: int | None = None,
    record_g: bool = False,
    demonstration: tuple[str, int, float, int] | None = None,
) -> dict[str, npt.NDArray[Any]]:
    """The closed loop in Rust (GIL released); the per-step log as numpy arrays.
    ``demonstration = (demonstrator, steps, reward, seed)``: the first ``steps`` steps
    are the demonstrator's (MODEL.md §1.3)."""

def demonstrator_rules(spec: str) -> str:
    """A demonstrator (shipped name or TOML rules), checked; its rules as JSON."""

@final
class World:
    """One car in an arena, stepped one action at a time."""

    def __new__(cls, arena: _ArenaSpec | None = None, seed: int = 0, **config: Any) -> World: ...
    def reset(self, seed: int | None = None) -> Reading:
        """Put the car at a start; re-seed first when ``seed`` is given."""
    def step(self, action: int | np.integer[Any]) -> StepOutcome:
        """Hold ``action`` for one control step."""
    @property
    def pose(self) -> tuple[float, float, float]: ...
    def set_pose(self, x: float, y: float, heading: float) -> Reading:
        """Move the car; raises ``BlockedPose`` if it would overlap an obstacle."""
    @property
    def reading(self) -> Reading: ...
    def snapshot(self) -> Snapshot:
        """Save pose, reading and generator state."""
    def restore(self, snapshot: Snapshot) -> None:
        """Restore a snapshot."""
    def encode(self, out: npt.NDArray[np.float32] | None = None) -> npt.NDArray[np.float32]:
        """The last reading coded (MODEL.md §2), into ``out`` when given."""
    def read_raw(self, out: npt.NDArray[np.float32] | None = None) -> npt.NDArray[np.float32]:
        """The last reading raw (bumpers, then ranges in m), into ``out`` when given."""
    @property
    def n_inputs(self) -> int: ...
    @property
    def coding(self) -> Coding: ...
    @property
    def arena(self) -> Arena: ...
    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def seed(self) -> int: ...
    def clearance_at(self, x: float, y: float, heading: float, cap: float = 1.0) -> float:
        """Signed clearance (m) of the car at a pose."""
    def sonar_rays(self, s: int) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """World-frame rays of sonar ``s``."""
    def copy(self) -> World: ...
    def __copy__(self) -> World: ...
    def __deepcopy__(self, memo: Any, /) -> World: ...
    def __reduce__(self) -> tuple[Any, ...]: ...

@final
class VecWorld:
    """N worlds stepped in one call with the GIL released."""

    def __new__(
        cls, num_worlds: int, arena: _ArenaSpec | None = None, seed: int = 0, **config: Any
    ) -> VecWorld: ...
    def __len__(self) -> int: ...
    @property
    def num_worlds(self) -> int: ...
    @property
    def n_inputs(self) -> int: ...
    def reset(self, seed: int | None = None) -> None:
        """Reset every world (world ``i`` seeded with ``seed + i``)."""
    def reset_world(self, index: int, seed: int | None = None) -> None:
        """Reset world ``index`` alone."""
    def step(
        self,
        actions: npt.ArrayLike,
        active: Sequence[bool] | None = None,
        teacher: Teacher | None = None,
        rewards: npt.NDArray[np.float64] | None = None,
        reset: Sequence[bool] | None = None,
    ) -> None:
        """Reset the ``reset`` worlds, step the (active) ones; write the teacher's R
        into ``rewards``. Every argument is checked before any world moves."""
    def encode(self, out: npt.NDArray[np.float32]) -> None:
        """Code every world's reading into ``out`` (N, n_inputs)."""
    def read_raw(self, out: npt.NDArray[np.float32]) -> None:
        """Every world's raw reading into ``out`` (N, 7)."""
    def info(self) -> dict[str, npt.NDArray[Any]]:
        """The last outcome of every world as arrays."""
    def world(self, index: int) -> World:
        """A copy of world ``index``."""

@final
class Network:
    """The learning controller of MODEL.md §1."""

    def __new__(
        cls,
        n_inputs: int = 22,
        n_features: int = 250,
        n_actions: int = 6,
        seed: int = 0,
        **params: Any,
    ) -> Network: ...
    def step(
        self,
        inputs: npt.ArrayLike | Sequence[float],
        reward: float | None = None,
        action: int | None = None,
        demonstration_reward: float | None = None,
    ) -> int:
        """One step of MODEL.md §1.2; returns the action. With ``action``, MODEL.md
        §1.3's demonstrated step: that action is taken and the controller also learns
        from ``demonstration_reward`` (default ``DEMONSTRATION_REWARD``)."""
    def act(self, inputs: npt.ArrayLike | Sequence[float]) -> int:
        """The action the network would choose, without learning."""
    def last_step(self) -> dict[str, Any]:
        """``z, f, winners, g, votes`` (arrays), ``r_internal, prediction``, ``action``."""
    def state(self) -> dict[str, np.ndarray]:
        """MODEL.md §1.1's state as numpy arrays."""
    def set_state(self, state: Mapping[str, Any]) -> None:
        """Replace the state after checking it."""
    def reset_traces(self) -> None:
        """Start a new episode."""
    def plasticity(self) -> npt.NDArray[np.float32]:
        """M_j of eq. 23 for every feature."""
    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def layout(self) -> Literal["dense", "packed"]: ...
    @property
    def seed(self) -> int | None: ...
    @property
    def n_inputs(self) -> int: ...
    @property
    def n_features(self) -> int: ...
    @property
    def n_actions(self) -> int: ...
    def save(self, path: str | os.PathLike[str]) -> None:
        """Save a checkpoint atomically (config, state and generator)."""
    @staticmethod
    def load(path: str | os.PathLike[str]) -> Network:
        """Load a checkpoint; bad files raise ``CheckpointError``."""
    def to_bytes(self) -> bytes:
        """The checkpoint as bytes."""
    def to_json(self) -> str:
        """The checkpoint as JSON, for inspection."""
    @staticmethod
    def from_bytes(data: bytes) -> Network:
        """A network from checkpoint bytes."""
    def copy(self) -> Network: ...
    def __copy__(self) -> Network: ...
    def __deepcopy__(self, memo: Any, /) -> Network: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
