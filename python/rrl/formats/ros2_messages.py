"""The ROS 2 messages of an export, built from rosbags' typestore (ROS 2 Humble's
definitions): one method per kind of message that :func:`rrl.formats.mcap_export.messages`
writes, so that the export itself reads as a list of topics and what goes in each."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .._rrl import SONAR_NAMES
from .markers import quaternion

__all__ = ["FRAME_BASE", "FRAME_ODOM", "SONAR_HEIGHT", "Ros2", "sonar_frame"]

FRAME_ODOM = "odom"
FRAME_BASE = "base_link"
SONAR_HEIGHT = {"left": 0.10, "forward": 0.10, "right": 0.10, "up": 0.20, "rear": 0.10}
"""Nominal heights (m) of the sonar frames above ``base_link`` (the simulator is planar)."""


def sonar_frame(name: str) -> str:
    """The frame id of sonar ``name`` (``sonar_left``, ...)."""
    return f"sonar_{name}"


class Ros2:
    """Builders of the export's messages from a rosbags typestore ``ts``."""

    def __init__(self, ts: Any) -> None:
        self.types = ts.types
        self._zeros36 = np.zeros(36, dtype=np.float64)

    def _t(self, name: str) -> Any:
        return self.types[name]

    def time(self, ns: int) -> Any:
        """A ``builtin_interfaces/msg/Time`` of ``ns`` nanoseconds."""
        return self._t("builtin_interfaces/msg/Time")(
            sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000
        )

    def header(self, time: Any, frame: str) -> Any:
        return self._t("std_msgs/msg/Header")(stamp=time, frame_id=frame)

    def vector(self, x: float, y: float = 0.0, z: float = 0.0) -> Any:
        return self._t("geometry_msgs/msg/Vector3")(x=x, y=y, z=z)

    def quat(self, yaw: float) -> Any:
        x, y, z, w = quaternion(yaw)
        return self._t("geometry_msgs/msg/Quaternion")(x=x, y=y, z=z, w=w)

    def twist(self, v: float, w: float) -> Any:
        """A ``geometry_msgs/msg/Twist``: ``v`` m/s along x, ``w`` rad/s about z."""
        return self._t("geometry_msgs/msg/Twist")(
            linear=self.vector(v), angular=self.vector(0.0, 0.0, w)
        )

    def _transform(self, time: Any, parent: str, child: str, xyz: Any, yaw: float) -> Any:
        transform = self._t("geometry_msgs/msg/Transform")(
            translation=self.vector(*xyz), rotation=self.quat(yaw)
        )
        return self._t("geometry_msgs/msg/TransformStamped")(
            header=self.header(time, parent), child_frame_id=child, transform=transform
        )

    def tf_static(self, time: Any, sonars: Sequence[Mapping[str, Any]]) -> Any:
        """``base_link -> sonar_<s>`` at each sonar's mount point and yaw."""
        return self._t("tf2_msgs/msg/TFMessage")(
            transforms=[
                self._transform(
                    time,
                    FRAME_BASE,
                    sonar_frame(name),
                    (float(sc["mount_x"]), float(sc["mount_y"]), SONAR_HEIGHT[name]),
                    math.radians(float(sc["mount_deg"])),
                )
                for name, sc in zip(SONAR_NAMES, sonars, strict=True)
            ]
        )

    def tf(self, time: Any, x: float, y: float, yaw: float) -> Any:
        """``odom -> base_link`` at the car's pose."""
        return self._t("tf2_msgs/msg/TFMessage")(
            transforms=[self._transform(time, FRAME_ODOM, FRAME_BASE, (x, y, 0.0), yaw)]
        )

    def odometry(self, time: Any, x: float, y: float, yaw: float, v: float, w: float) -> Any:
        """The pose and the twist over the step, no covariances."""
        t = self._t
        pose = t("geometry_msgs/msg/Pose")(
            position=t("geometry_msgs/msg/Point")(x=x, y=y, z=0.0), orientation=self.quat(yaw)
        )
        return t("nav_msgs/msg/Odometry")(
            header=self.header(time, FRAME_ODOM),
            child_frame_id=FRAME_BASE,
            pose=t("geometry_msgs/msg/PoseWithCovariance")(pose=pose, covariance=self._zeros36),
            twist=t("geometry_msgs/msg/TwistWithCovariance")(
                twist=self.twist(v, w), covariance=self._zeros36
            ),
        )

    def range(self, time: Any, name: str, sonar: Mapping[str, Any], reading: float) -> Any:
        """Sonar ``name``'s reading as a ``sensor_msgs/msg/Range`` in its own frame."""
        Range = self._t("sensor_msgs/msg/Range")
        return Range(
            header=self.header(time, sonar_frame(name)),
            radiation_type=Range.ULTRASOUND,
            field_of_view=math.radians(float(sonar["cone_deg"])),
            min_range=float(sonar["d_min"]),
            max_range=float(sonar["d_max"]),
            range=reading,
        )

    def std(self, kind: str, data: Any) -> Any:
        """A ``std_msgs/msg/<kind>`` (Bool, Float32, Int8, String) holding ``data``."""
        return self._t(f"std_msgs/msg/{kind}")(data=data)

    def marker_array(self, markers: list[Any]) -> Any:
        return self._t("visualization_msgs/msg/MarkerArray")(markers=markers)
