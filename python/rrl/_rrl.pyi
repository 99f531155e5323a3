"""Type stubs of the native module ``rrl._rrl`` (checked by ``mypy.stubtest``)."""

from collections.abc import Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "PARAMETER_NAMES",
    "STATE_KEYS",
    "Network",
    "__version__",
    "_error_kinds",
    "paper_config",
    "validate_config",
]

__version__: str
STATE_KEYS: list[str]
PARAMETER_NAMES: list[str]

def paper_config() -> dict[str, Any]:
    """Appendix D's parameters: the defaults of ``rrl.NetworkConfig``."""

def validate_config(**params: Any) -> dict[str, Any]:
    """The resolved configuration; raises ``InvalidConfig`` naming a bad parameter."""

def _error_kinds() -> list[tuple[str, str]]: ...

@final
class Network:
    """The learning controller of SPEC 1."""

    def __new__(
        cls,
        n_inputs: int = 22,
        n_features: int = 250,
        n_actions: int = 6,
        seed: int = 0,
        **params: Any,
    ) -> Network: ...
    def step(self, inputs: npt.ArrayLike | Sequence[float], reward: float | None = None) -> int:
        """One step of SPEC 1.2; returns the action."""
    def act(self, inputs: npt.ArrayLike | Sequence[float]) -> int:
        """The action the network would choose, without learning."""
    def last_step(self) -> dict[str, Any]:
        """``z, f, winners, g, votes`` (arrays), ``r_internal, prediction``, ``action``."""
    def state(self) -> dict[str, np.ndarray]:
        """SPEC 1.1's state as numpy arrays."""
    def set_state(self, state: dict[str, Any]) -> None:
        """Replace the state after checking it."""
    def reset_traces(self) -> None:
        """Start a new episode."""
    def plasticity(self) -> npt.NDArray[np.float32]:
        """M_j of eq. 23 for every feature."""
    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def seed(self) -> int: ...
    @property
    def n_inputs(self) -> int: ...
    @property
    def n_features(self) -> int: ...
    @property
    def n_actions(self) -> int: ...
    def copy(self) -> Network: ...
    def __copy__(self) -> Network: ...
    def __deepcopy__(self, memo: Any, /) -> Network: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
