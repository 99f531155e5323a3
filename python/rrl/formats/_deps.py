"""The optional libraries of :mod:`rrl.formats`, imported only when a command needs them.

``pip install 'rrl[ros]'`` installs them (``mcap``, ``mcap-ros2-support``, ``rosbags``:
pure-Python readers and writers of MCAP and ROS 2 bags; no ROS install). Without them
rrl imports and runs as before, and :func:`require` raises
:class:`rrl.MissingDependency` naming the pip command.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from ..errors import MissingDependency

__all__ = ["PIP_EXTRA", "require"]

PIP_EXTRA = "pip install 'rrl[ros]'"
"""What installs the libraries this package needs."""

_DISTRIBUTIONS = {
    "mcap": "mcap",
    "mcap_ros2": "mcap-ros2-support",
    "rosbags": "rosbags",
}


def require(module: str, what: str) -> ModuleType:
    """Import ``module`` (``mcap``, ``mcap_ros2.decoder``, ``rosbags.typesys``, ...) or
    raise :class:`rrl.MissingDependency` saying that ``what`` needs it and how to
    install it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        top = module.split(".")[0]
        dist = _DISTRIBUTIONS.get(top, top)
        raise MissingDependency(
            f"{what} needs the `{dist}` package, which is not installed ({e}); "
            f"install rrl's ROS extra: {PIP_EXTRA} (or: pip install mcap mcap-ros2-support "
            "rosbags)"
        ) from None
