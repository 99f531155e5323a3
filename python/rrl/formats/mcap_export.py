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

import pandas as pd

from .._rrl import ACTION_NAMES, SONAR_NAMES
from ..errors import InvalidRun
from ._deps import require
from .markers import Markers
from .ros2_messages import FRAME_BASE, FRAME_ODOM, SONAR_HEIGHT, Ros2, sonar_frame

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
    ros, markers = Ros2(ts), Markers(ts)
    period = float(car["step_duration"])
    sonars: Sequence[Mapping[str, Any]] = car["sonars"]
    if len(sonars) != len(SONAR_NAMES):
        raise InvalidRun(f"the car has {len(sonars)} sonars, expected {len(SONAR_NAMES)}")

    def stamp(k: int) -> tuple[int, Any]:
        ns = start_ns + round(k * period * 1e9)
        return ns, ros.time(ns)

    ns0, t0 = stamp(0)
    yield Stamped("/tf_static", ns0, ros.tf_static(t0, sonars))
    if arena is not None:
        obstacles = arena.obstacles() if callable(getattr(arena, "obstacles", None)) else arena
        fans = markers.arena(ros.header(t0, FRAME_ODOM), obstacles)
        yield Stamped("/arena", ns0, ros.marker_array(fans))

    cols = {c: metrics[c].to_numpy() for c in metrics.columns}
    prev: tuple[float, float, float] | None = None
    for k in range(len(metrics)):
        ns_k, _ = stamp(k)
        action = int(cols["action"][k])
        yield Stamped("/cmd_vel", ns_k, ros.twist(*command_velocity(action, car)))
        yield Stamped("/rrl/action", ns_k, ros.std("Int8", action))
        yield Stamped("/rrl/action_name", ns_k, ros.std("String", ACTION_NAMES[action]))
        yield Stamped("/rrl/r_internal", ns_k, ros.std("Float32", float(cols["r_internal"][k])))
        yield Stamped("/rrl/prediction", ns_k, ros.std("Float32", float(cols["prediction"][k])))

        ns_a, ta = stamp(k + 1)
        x, y, yaw = (float(cols[c][k]) for c in ("x", "y", "heading"))
        yield Stamped("/tf", ns_a, ros.tf(ta, x, y, yaw))
        v, w = _velocity(prev, (x, y, yaw), period)
        prev = (x, y, yaw)
        yield Stamped("/odom", ns_a, ros.odometry(ta, x, y, yaw, v, w))
        readings = [float(cols[f"sonar_{name}"][k]) for name in SONAR_NAMES]
        for name, sc, reading in zip(SONAR_NAMES, sonars, readings, strict=True):
            yield Stamped(f"/sonar/{name}", ns_a, ros.range(ta, name, sc, reading))
        fans = [
            markers.fan(
                ros.header(ta, sonar_frame(name)),
                i,
                reading,
                float(sc["cone_deg"]),
                reading < float(sc["d_max"]) - 1e-6,
            )
            for i, (name, sc, reading) in enumerate(zip(SONAR_NAMES, sonars, readings, strict=True))
        ]
        yield Stamped("/sonar/cones", ns_a, ros.marker_array(fans))
        for which in ("front", "rear"):
            pressed = bool(cols[f"bumper_{which}"][k])
            yield Stamped(f"/bumper/{which}", ns_a, ros.std("Bool", pressed))
        yield Stamped("/rrl/hit", ns_a, ros.std("Bool", bool(cols["hit"][k])))
        yield Stamped("/rrl/reward", ns_a, ros.std("Float32", float(cols["reward"][k])))


def _velocity(
    prev: tuple[float, float, float] | None, now: tuple[float, float, float], period: float
) -> tuple[float, float]:
    """The car's speed along its heading and its yaw rate over the step from ``prev``
    (zero for the first step: the pose before the first move is not logged)."""
    if prev is None:
        return 0.0, 0.0
    dx, dy = now[0] - prev[0], now[1] - prev[1]
    v = (dx * math.cos(prev[2]) + dy * math.sin(prev[2])) / period
    return v, math.remainder(now[2] - prev[2], 2 * math.pi) / period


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
