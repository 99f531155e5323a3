"""``rrl export RUN --format mcap``: a run folder as an MCAP file of ROS 2 messages.

The file is for Foxglove (``foxglove_layout.json`` is a layout for it) and any MCAP
reader; rosbag2's MCAP storage plugin should play it too (not tried here: no ROS
install). Messages are CDR-encoded with their ``ros2msg`` schemas embedded (ROS 2
Humble's definitions, from rosbags), so no ROS install is needed to read them.

Time: the run's step ``k`` starts at ``t_k = start + k * T``, with ``T`` the control
period (the car's ``step_duration``, s). The action and what the network computed
choosing it (R', the prediction) are stamped ``t_k``; what the car sensed and did
after the move (pose, sonars, bumpers, hit, the teacher's R) is stamped ``t_{k+1}``.

==================  ============================  ==========  ======================
topic               type                          stamp       content
==================  ============================  ==========  ======================
/tf_static          tf2_msgs/msg/TFMessage        start       base_link -> sonar_<s>
/tf                 tf2_msgs/msg/TFMessage        t_{k+1}     odom -> base_link
/odom               nav_msgs/msg/Odometry         t_{k+1}     pose; twist over step k
/sonar/<s>          sensor_msgs/msg/Range         t_{k+1}     frame ``sonar_<s>``
/bumper/front       std_msgs/msg/Bool             t_{k+1}     pressed
/bumper/rear        std_msgs/msg/Bool             t_{k+1}     pressed
/rrl/hit            std_msgs/msg/Bool             t_{k+1}     either bumper
/rrl/reward         std_msgs/msg/Float32          t_{k+1}     the teacher's R
/cmd_vel            geometry_msgs/msg/Twist       t_k         the action's velocity
/rrl/action         std_msgs/msg/Int8             t_k         0 LF .. 5 RR
/rrl/action_name    std_msgs/msg/String           t_k         ``LF`` .. ``RR``
/rrl/r_internal     std_msgs/msg/Float32          t_k         R' (eq. 20)
/rrl/prediction     std_msgs/msg/Float32          t_k         the predictor's output
/sonar/cones        visualization_msgs/msg/       t_{k+1}     each cone out to its
                    MarkerArray                               reading (``sonar_<s>``)
/arena              visualization_msgs/msg/       start       the obstacles (``odom``)
                    MarkerArray
==================  ============================  ==========  ======================

The markers are for viewers that draw markers but not ``Range`` messages (Foxglove's
3D panel has no ``Range`` renderer: its layout schema, in foxglove-sdk, has settings
for markers, poses, scans and clouds, none for ranges; RViz draws both):
``/sonar/cones`` holds one triangle fan per sonar (namespace ``sonar``, id its index in
``rrl.SONAR_NAMES``), brighter when it hears an echo; ``/arena`` one marker per obstacle
(walls as lines, boxes as cubes, legs as cylinders; namespace the obstacle's layer),
nominal heights as below.

``/cmd_vel`` is the action as a velocity command: ``linear.x`` the car's ``speed``
(negative in reverse), ``angular.z`` its nominal yaw rate ``speed * tan(steering) /
wheelbase`` (left forward and right reverse turn counter-clockwise), so that
``rrl import`` with ``mapping.example.toml`` reads an export back as a drive.

``<s>`` is each of ``rrl.SONAR_NAMES`` (left, forward, right, up, rear). Each Range
has ``radiation_type`` ULTRASOUND, ``field_of_view`` the sonar's cone (rad),
``min_range``/``max_range`` its ``d_min``/``d_max``, and ``range`` the reading as rrl
logs it: clamped to ``[min_range, max_range]``, ``max_range`` meaning no echo (REP 117's
``+inf`` is not used, so that a file reads back to the run's numbers).

Frames: ``odom`` is the arena's frame (m, rad); ``base_link`` the car's centre, x
forward, y left. ``sonar_<s>`` sits at the sonar's mount point and yaw from the car's
configuration, looking along its x axis. The simulator is planar; the frames' heights
(``SONAR_HEIGHT``: 0.10 m, the ``up`` sonar 0.20 m) are nominal, for the 3D view only.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._rrl import ACTION_NAMES, SONAR_NAMES
from ..errors import InvalidRun
from ._deps import require
from .markers import Markers, quaternion

__all__ = [
    "FRAME_BASE",
    "FRAME_ODOM",
    "SONAR_HEIGHT",
    "TOPICS",
    "Stamped",
    "command_velocity",
    "export_run",
    "messages",
    "sonar_frame",
    "write_mcap",
]

FRAME_ODOM = "odom"
FRAME_BASE = "base_link"
SONAR_HEIGHT = {"left": 0.10, "forward": 0.10, "right": 0.10, "up": 0.20, "rear": 0.10}
"""Nominal heights (m) of the sonar frames above ``base_link`` (the simulator is planar)."""

TOPICS: dict[str, str] = {
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/odom": "nav_msgs/msg/Odometry",
    **{f"/sonar/{s}": "sensor_msgs/msg/Range" for s in SONAR_NAMES},
    "/bumper/front": "std_msgs/msg/Bool",
    "/bumper/rear": "std_msgs/msg/Bool",
    "/rrl/hit": "std_msgs/msg/Bool",
    "/rrl/reward": "std_msgs/msg/Float32",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/rrl/action": "std_msgs/msg/Int8",
    "/rrl/action_name": "std_msgs/msg/String",
    "/rrl/r_internal": "std_msgs/msg/Float32",
    "/rrl/prediction": "std_msgs/msg/Float32",
    "/sonar/cones": "visualization_msgs/msg/MarkerArray",
    "/arena": "visualization_msgs/msg/MarkerArray",
}
"""Every topic an export writes, with its ROS 2 message type."""


def sonar_frame(name: str) -> str:
    """The frame id of sonar ``name`` (``sonar_left``, ...)."""
    return f"sonar_{name}"


@dataclass(frozen=True)
class Stamped:
    """One message to write: its topic, log time (ns) and the rosbags message object."""

    topic: str
    time_ns: int
    message: Any


def command_velocity(action: int, car: Mapping[str, Any]) -> tuple[float, float]:
    """(linear.x m/s, angular.z rad/s) of ``action`` for a car of configuration ``car``."""
    speed = float(car["speed"])
    yaw_rate = speed * math.tan(math.radians(float(car["steering_deg"]))) / float(car["wheelbase"])
    forward = 1.0 if action < 3 else -1.0
    turn = (1.0, 0.0, -1.0)[action % 3]  # left, straight, right (steering)
    return forward * speed, forward * turn * yaw_rate


def messages(
    metrics: pd.DataFrame,
    car: Mapping[str, Any],
    *,
    arena: Any = None,
    start_ns: int = 0,
    typestore: Any = None,
) -> Iterator[Stamped]:
    """The messages of a run's ``metrics`` (``metrics.parquet``'s columns) for a car of
    configuration ``car`` (``rrl.World(...).config``: ``step_duration``, ``sonars``),
    in time order. ``arena``: the :class:`rrl.Arena` (or a list of obstacle dicts) for
    ``/arena``, left out when None. ``typestore``: a rosbags typestore (default ROS 2
    Humble's)."""
    typesys = require("rosbags.typesys", "exporting to MCAP")
    ts = typestore or typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)
    t = ts.types
    Time, Header = t["builtin_interfaces/msg/Time"], t["std_msgs/msg/Header"]
    Vector3, Quaternion = t["geometry_msgs/msg/Vector3"], t["geometry_msgs/msg/Quaternion"]
    Transform, TransformStamped = (
        t["geometry_msgs/msg/Transform"],
        t["geometry_msgs/msg/TransformStamped"],
    )
    TFMessage, Range = t["tf2_msgs/msg/TFMessage"], t["sensor_msgs/msg/Range"]
    Bool, Float32, Int8, String = (
        t["std_msgs/msg/Bool"],
        t["std_msgs/msg/Float32"],
        t["std_msgs/msg/Int8"],
        t["std_msgs/msg/String"],
    )
    Odometry, Point, Pose, Twist = (
        t["nav_msgs/msg/Odometry"],
        t["geometry_msgs/msg/Point"],
        t["geometry_msgs/msg/Pose"],
        t["geometry_msgs/msg/Twist"],
    )
    PoseCov, TwistCov = (
        t["geometry_msgs/msg/PoseWithCovariance"],
        t["geometry_msgs/msg/TwistWithCovariance"],
    )

    period = float(car["step_duration"])
    sonars: Sequence[Mapping[str, Any]] = car["sonars"]
    if len(sonars) != len(SONAR_NAMES):
        raise InvalidRun(f"the car has {len(sonars)} sonars, expected {len(SONAR_NAMES)}")

    def stamp(k: int) -> tuple[int, Any]:
        ns = start_ns + round(k * period * 1e9)
        return ns, Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    def header(time: Any, frame: str) -> Any:
        return Header(stamp=time, frame_id=frame)

    def quat(yaw: float) -> Any:
        x, y, z, w = quaternion(yaw)
        return Quaternion(x=x, y=y, z=z, w=w)

    ns0, t0 = stamp(0)
    statics = [
        TransformStamped(
            header=header(t0, FRAME_BASE),
            child_frame_id=sonar_frame(name),
            transform=Transform(
                translation=Vector3(
                    x=float(sc["mount_x"]), y=float(sc["mount_y"]), z=SONAR_HEIGHT[name]
                ),
                rotation=quat(math.radians(float(sc["mount_deg"]))),
            ),
        )
        for name, sc in zip(SONAR_NAMES, sonars, strict=True)
    ]
    yield Stamped("/tf_static", ns0, TFMessage(transforms=statics))
    markers = Markers(ts)
    MarkerArray = t["visualization_msgs/msg/MarkerArray"]
    if arena is not None:
        obstacles = arena.obstacles() if callable(getattr(arena, "obstacles", None)) else arena
        yield Stamped(
            "/arena", ns0, MarkerArray(markers=markers.arena(header(t0, FRAME_ODOM), obstacles))
        )

    cols = {c: metrics[c].to_numpy() for c in metrics.columns}
    n = len(metrics)
    zeros36 = np.zeros(36, dtype=np.float64)
    prev: tuple[float, float, float] | None = None
    for k in range(n):
        ns_k, _tk = stamp(k)
        action = int(cols["action"][k])
        vx, wz = command_velocity(action, car)
        yield Stamped(
            "/cmd_vel",
            ns_k,
            Twist(linear=Vector3(x=vx, y=0.0, z=0.0), angular=Vector3(x=0.0, y=0.0, z=wz)),
        )
        yield Stamped("/rrl/action", ns_k, Int8(data=action))
        yield Stamped("/rrl/action_name", ns_k, String(data=ACTION_NAMES[action]))
        yield Stamped("/rrl/r_internal", ns_k, Float32(data=float(cols["r_internal"][k])))
        yield Stamped("/rrl/prediction", ns_k, Float32(data=float(cols["prediction"][k])))

        ns_a, ta = stamp(k + 1)
        x, y, yaw = (float(cols[c][k]) for c in ("x", "y", "heading"))
        yield Stamped(
            "/tf",
            ns_a,
            TFMessage(
                transforms=[
                    TransformStamped(
                        header=header(ta, FRAME_ODOM),
                        child_frame_id=FRAME_BASE,
                        transform=Transform(
                            translation=Vector3(x=x, y=y, z=0.0), rotation=quat(yaw)
                        ),
                    )
                ]
            ),
        )
        if prev is None:  # the pose before the first move is not logged
            v = w = 0.0
        else:
            dx, dy = x - prev[0], y - prev[1]
            v = (dx * math.cos(prev[2]) + dy * math.sin(prev[2])) / period
            w = math.remainder(yaw - prev[2], 2 * math.pi) / period
        prev = (x, y, yaw)
        yield Stamped(
            "/odom",
            ns_a,
            Odometry(
                header=header(ta, FRAME_ODOM),
                child_frame_id=FRAME_BASE,
                pose=PoseCov(
                    pose=Pose(position=Point(x=x, y=y, z=0.0), orientation=quat(yaw)),
                    covariance=zeros36,
                ),
                twist=TwistCov(
                    twist=Twist(
                        linear=Vector3(x=v, y=0.0, z=0.0), angular=Vector3(x=0.0, y=0.0, z=w)
                    ),
                    covariance=zeros36,
                ),
            ),
        )
        for name, sc in zip(SONAR_NAMES, sonars, strict=True):
            yield Stamped(
                f"/sonar/{name}",
                ns_a,
                Range(
                    header=header(ta, sonar_frame(name)),
                    radiation_type=Range.ULTRASOUND,
                    field_of_view=math.radians(float(sc["cone_deg"])),
                    min_range=float(sc["d_min"]),
                    max_range=float(sc["d_max"]),
                    range=float(cols[f"sonar_{name}"][k]),
                ),
            )
        fans = []
        for i, (name, sc) in enumerate(zip(SONAR_NAMES, sonars, strict=True)):
            reading = float(cols[f"sonar_{name}"][k])
            heard = reading < float(sc["d_max"]) - 1e-6
            fans.append(
                markers.fan(header(ta, sonar_frame(name)), i, reading, float(sc["cone_deg"]), heard)
            )
        yield Stamped("/sonar/cones", ns_a, MarkerArray(markers=fans))
        for which in ("front", "rear"):
            yield Stamped(f"/bumper/{which}", ns_a, Bool(data=bool(cols[f"bumper_{which}"][k])))
        yield Stamped("/rrl/hit", ns_a, Bool(data=bool(cols["hit"][k])))
        yield Stamped("/rrl/reward", ns_a, Float32(data=float(cols["reward"][k])))


def write_mcap(
    metrics: pd.DataFrame,
    car: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    arena: Any = None,
    start_ns: int = 0,
    metadata: Mapping[str, str] | None = None,
) -> Path:
    """Write ``metrics`` of a car of configuration ``car`` as an MCAP file at ``path``
    (see the module's table of topics); returns the path. ``metadata`` goes into the
    file's ``rrl`` metadata record (the run's name, seed, ...); ``arena`` (an
    :class:`rrl.Arena`) is drawn in ``/arena`` when given (otherwise that topic has no
    message)."""
    writer_mod = require("mcap.writer", "exporting to MCAP")
    typesys = require("rosbags.typesys", "exporting to MCAP")
    ts = typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)
    out = Path(path)
    tmp = out.with_name(out.name + ".part")
    with open(tmp, "wb") as f:
        writer = writer_mod.Writer(f, compression=writer_mod.CompressionType.ZSTD)
        writer.start(profile="ros2", library="rrl")
        channels: dict[str, int] = {}
        for topic, msgtype in TOPICS.items():
            text, _ = ts.generate_msgdef(msgtype, ros_version=2)
            schema = writer.register_schema(name=msgtype, encoding="ros2msg", data=text.encode())
            channels[topic] = writer.register_channel(
                topic=topic, message_encoding="cdr", schema_id=schema
            )
        sequence = 0
        for m in messages(metrics, car, arena=arena, start_ns=start_ns, typestore=ts):
            data = ts.serialize_cdr(m.message, TOPICS[m.topic])
            writer.add_message(
                channel_id=channels[m.topic],
                log_time=m.time_ns,
                publish_time=m.time_ns,
                data=bytes(data),
                sequence=sequence,
            )
            sequence += 1
        if metadata:
            writer.add_metadata("rrl", {str(k): str(v) for k, v in metadata.items()})
        writer.finish()
    os.replace(tmp, out)
    return out


def export_run(
    run: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    start_ns: int = 0,
) -> Path:
    """Export the run folder ``run`` (checked as :func:`rrl.load` checks it) as an MCAP
    file, ``out`` or ``<run>.mcap`` beside the folder (not in it: a run folder holds
    only its own files); returns its path."""
    require("mcap.writer", "exporting to MCAP")  # before the run is read
    require("rosbags.typesys", "exporting to MCAP")
    from ..runs import load

    r = load(Path(run))
    world = r.world()
    folder = Path(run).resolve()
    path = Path(out) if out is not None else folder.with_name(folder.name + ".mcap")
    meta = {
        "experiment": r.config.name,
        "seed": str(r.config.seed),
        "steps": str(r.config.steps),
        "arena": r.config.arena.name,
        "control_period_s": repr(float(world.config["step_duration"])),
        "config_json": r.config.to_json(),
    }
    return write_mcap(
        r.metrics, world.config, path, arena=world.arena, start_ns=start_ns, metadata=meta
    )
