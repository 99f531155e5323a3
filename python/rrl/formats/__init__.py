"""Robotics file formats: a run as an MCAP file of ROS 2 messages, and a ROS 2 bag (or
MCAP) recording of a real robot as an rrl drive.

- :func:`export_run` / ``rrl export RUN --format mcap``: :mod:`rrl.formats.mcap_export`
  (its table lists every topic, type, frame and stamp); ``foxglove_layout.json``
  (:data:`FOXGLOVE_LAYOUT`) is a Foxglove layout that shows it.
- :func:`import_bag` / ``rrl import BAG --map mapping.toml -o drive.parquet``:
  :mod:`rrl.formats.bag_import`; :data:`EXAMPLE_MAPPING` is a mapping to copy.

Both need the optional pure-Python libraries ``mcap``, ``mcap-ros2-support`` and
``rosbags`` (``pip install 'rrl[ros]'``); without them this package still imports, and
calling either raises :class:`rrl.MissingDependency` naming the pip command.
"""

from __future__ import annotations

from pathlib import Path

from ._deps import PIP_EXTRA
from .bag_import import DRIVE_COLUMNS, EXAMPLE_MAPPING, BagMapping, import_bag, load_mapping
from .mcap_export import TOPICS, export_run, write_mcap

__all__ = [
    "DRIVE_COLUMNS",
    "EXAMPLE_MAPPING",
    "FOXGLOVE_LAYOUT",
    "PIP_EXTRA",
    "TOPICS",
    "BagMapping",
    "export_run",
    "import_bag",
    "load_mapping",
    "write_mcap",
]

FOXGLOVE_LAYOUT = Path(__file__).with_name("foxglove_layout.json")
"""A Foxglove layout for an exported run: the 3D panel (tf, the sonar cone markers, the
arena, the odometry) following ``base_link``; plots of R, R' and the prediction, and of
the five ranges; the bumpers, hits and the action as state transitions."""
