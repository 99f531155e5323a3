"""The visualization_msgs markers of an export: each sonar's cone out to its reading,
and the arena's obstacles, for 3D viewers that draw markers but not ``Range``
messages (see :mod:`rrl.formats.mcap_export`)."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


def quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


_SONAR_RGB = (
    (0.31, 0.47, 0.65),
    (0.95, 0.56, 0.17),
    (0.35, 0.63, 0.31),
    (0.69, 0.48, 0.63),
    (0.46, 0.72, 0.70),
)
_LAYER_Z = {"both": (0.0, 0.40), "floor": (0.0, 0.15), "tall": (0.25, 0.40)}
"""Nominal (bottom, top) heights (m) of the arena's obstacles by layer, for the markers."""
_FAN_SEGMENTS = 8


class Markers:
    """Builds visualization_msgs/msg/Marker messages with every field filled."""

    def __init__(self, ts: Any) -> None:
        t = ts.types
        self.t = t
        self.Marker = t["visualization_msgs/msg/Marker"]

    def point(self, x: float, y: float, z: float = 0.0) -> Any:
        return self.t["geometry_msgs/msg/Point"](x=x, y=y, z=z)

    def marker(
        self,
        header: Any,
        ns: str,
        ident: int,
        kind: int,
        *,
        xyz: tuple[float, float, float] = (0.0, 0.0, 0.0),
        yaw: float = 0.0,
        scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
        rgba: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0),
        points: Sequence[Any] = (),
        frame_locked: bool = False,
    ) -> Any:
        t = self.t
        qx, qy, qz, qw = quaternion(yaw)
        return self.Marker(
            header=header,
            ns=ns,
            id=ident,
            type=kind,
            action=self.Marker.ADD,
            pose=t["geometry_msgs/msg/Pose"](
                position=self.point(*xyz),
                orientation=t["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw),
            ),
            scale=t["geometry_msgs/msg/Vector3"](x=scale[0], y=scale[1], z=scale[2]),
            color=t["std_msgs/msg/ColorRGBA"](r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]),
            lifetime=t["builtin_interfaces/msg/Duration"](sec=0, nanosec=0),
            frame_locked=frame_locked,
            points=list(points),
            colors=[],
            texture_resource="",
            texture=t["sensor_msgs/msg/CompressedImage"](
                header=header, format="", data=np.zeros(0, dtype=np.uint8)
            ),
            uv_coordinates=[],
            text="",
            mesh_resource="",
            mesh_file=t["visualization_msgs/msg/MeshFile"](
                filename="", data=np.zeros(0, dtype=np.uint8)
            ),
            mesh_use_embedded_materials=False,
        )

    def fan(self, header: Any, ident: int, reading: float, cone_deg: float, heard: bool) -> Any:
        """A sonar's cone, out to ``reading``, in its own frame (looking along x)."""
        half = math.radians(cone_deg) / 2.0
        angles = [-half + 2 * half * i / _FAN_SEGMENTS for i in range(_FAN_SEGMENTS + 1)]
        rim = [self.point(reading * math.cos(a), reading * math.sin(a)) for a in angles]
        points = []
        for a, b in itertools.pairwise(rim):
            points += [self.point(0.0, 0.0), a, b]
        r, g, b_ = _SONAR_RGB[ident % len(_SONAR_RGB)]
        return self.marker(
            header,
            "sonar",
            ident,
            self.Marker.TRIANGLE_LIST,
            rgba=(r, g, b_, 0.45 if heard else 0.12),
            points=points,
            frame_locked=True,
        )

    def arena(self, header: Any, obstacles: Sequence[Mapping[str, Any]]) -> list[Any]:
        """One marker per obstacle, in the arena's frame."""
        out = []
        for i, o in enumerate(obstacles):
            layer = str(o.get("layer", "both"))
            z0, z1 = _LAYER_Z.get(layer, _LAYER_Z["both"])
            grey = {"both": 0.35, "floor": 0.55, "tall": 0.8}.get(layer, 0.35)
            rgba = (grey, grey, grey, 0.9)
            kind = o.get("kind", o.get("shape"))
            mid = (z0 + z1) / 2.0
            if kind == "segment":
                (ax, ay), (bx, by) = o["a"], o["b"]
                pts = [self.point(ax, ay, mid), self.point(bx, by, mid)]
                out.append(
                    self.marker(
                        header,
                        layer,
                        i,
                        self.Marker.LINE_LIST,
                        scale=(0.04, 0.0, 0.0),
                        rgba=rgba,
                        points=pts,
                    )
                )
            elif kind == "box":
                (cx, cy), (hx, hy) = o["center"], o["half_extents"]
                out.append(
                    self.marker(
                        header,
                        layer,
                        i,
                        self.Marker.CUBE,
                        xyz=(cx, cy, mid),
                        yaw=float(o.get("rotation", 0.0)),
                        scale=(2 * hx, 2 * hy, z1 - z0),
                        rgba=rgba,
                    )
                )
            elif kind == "circle":
                (cx, cy), d = o["center"], 2 * max(float(o["radius"]), 0.01)
                out.append(
                    self.marker(
                        header,
                        layer,
                        i,
                        self.Marker.CYLINDER,
                        xyz=(cx, cy, mid),
                        scale=(d, d, z1 - z0),
                        rgba=rgba,
                    )
                )
            elif kind == "polygon" and "points" in o:
                ring = [self.point(float(x), float(y), mid) for x, y in o["points"]]
                out.append(
                    self.marker(
                        header,
                        layer,
                        i,
                        self.Marker.LINE_STRIP,
                        scale=(0.03, 0.0, 0.0),
                        rgba=rgba,
                        points=[*ring, ring[0]],
                    )
                )
        return out
