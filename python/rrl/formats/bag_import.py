"""``rrl import BAG --map mapping.toml -o drive.parquet``: a real robot's recording as
an rrl drive.

``BAG`` is a ROS 2 bag (a folder with ``metadata.yaml``, sqlite3 or MCAP storage) or a
bare MCAP file (both tested), or a ROS 1 ``.bag`` (rosbags reads those too; not tested
here); it is read with the pure-Python ``rosbags`` library (``pip install 'rrl[ros]'``),
no ROS install. The mapping, a small TOML file (``mapping.example.toml`` beside this
module is one to copy), says which topic is which of rrl's sensors and where the
commands are; its format is in :mod:`rrl.formats.bag_mapping`.

The drive has one row per command (a Twist message), in time order; the sensors are
each topic's latest message at or before the command (what the robot had sensed when
it was commanded). Commands before every mapped topic has spoken, and stops
(``|linear.x| < min_speed``: rrl has no stop action), are left out. A command is
mapped to the nearest of the six actions in ``(linear.x / speed, angular.z /
yaw_rate)``, the actions being ``LF (+1, +1)``, ``SF (+1, 0)``, ``RF (+1, -1)``,
``LR (-1, -1)``, ``SR (-1, 0)``, ``RR (-1, +1)``: steering left in reverse turns the
car clockwise, as rrl's simulator does.

Columns (the sensor and action columns of a run's ``metrics.parquet``, same names and
dtypes): ``step`` (int64), ``time`` (float64, s since the first row's command),
``sonar_left`` .. ``sonar_rear`` (float32, m), ``bumper_front``, ``bumper_rear``
(bool), ``action`` (int64, 0 LF .. 5 RR).
"""

from __future__ import annotations

import bisect
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._rrl import ACTION_NAMES, SONAR_NAMES
from ..errors import FileError, InvalidConfig, InvalidInput
from ._deps import require
from .bag_mapping import EXAMPLE_MAPPING, BagMapping, Source, load_mapping

__all__ = [
    "ACTION_VECTORS",
    "DRIVE_COLUMNS",
    "EXAMPLE_MAPPING",
    "BagMapping",
    "Source",
    "import_bag",
    "load_mapping",
    "nearest_action",
]

ACTION_VECTORS = np.array(
    [(1.0, 1.0), (1.0, 0.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 0.0), (-1.0, 1.0)]
)
"""Each action's (speed, yaw rate) in units of the mapping's ``speed`` and ``yaw_rate``."""

DRIVE_COLUMNS = (
    "step",
    "time",
    *(f"sonar_{s}" for s in SONAR_NAMES),
    "bumper_front",
    "bumper_rear",
    "action",
)

_DEFAULT_FIELD = {
    "sensor_msgs/msg/Range": "range",
    "std_msgs/msg/Float32": "data",
    "std_msgs/msg/Float64": "data",
    "std_msgs/msg/Bool": "data",
    "std_msgs/msg/UInt8": "data",
    "std_msgs/msg/Int8": "data",
    "std_msgs/msg/Int32": "data",
}
_TWISTS = ("geometry_msgs/msg/Twist", "geometry_msgs/msg/TwistStamped")


def nearest_action(linear_x: float, angular_z: float, speed: float, yaw_rate: float) -> int:
    """The action (0 LF .. 5 RR) nearest a commanded velocity, in units of ``speed``
    (m/s) and ``yaw_rate`` (rad/s)."""
    v = np.array([linear_x / speed, angular_z / yaw_rate])
    return int(np.argmin(((ACTION_VECTORS - v) ** 2).sum(axis=1)))


def _field(msg: Any, dotted: str, where: str) -> Any:
    value = msg
    for part in dotted.split("."):
        if not hasattr(value, part):
            raise InvalidInput(f"{where}: the message has no field `{dotted}`")
        value = getattr(value, part)
    return value


@dataclass
class _Series:
    times: list[int] = field(default_factory=list)
    values: list[float] = field(default_factory=list)

    def at(self, t: int) -> float | None:
        i = bisect.bisect_right(self.times, t) - 1
        return None if i < 0 else self.values[i]


def import_bag(
    bag: str | os.PathLike[str],
    mapping: str | os.PathLike[str] | BagMapping,
    out: str | os.PathLike[str] | None = None,
) -> pd.DataFrame:
    """Read ``bag`` through ``mapping`` into a drive (see the module's documentation);
    write it to ``out`` (Parquet) when given. Returns the drive, with
    ``attrs["skipped"]`` counting the commands left out (``stops``, ``before_sensors``)."""
    highlevel = require("rosbags.highlevel", "importing a ROS bag")
    typesys = require("rosbags.typesys", "importing a ROS bag")
    m = mapping if isinstance(mapping, BagMapping) else load_mapping(mapping)
    path = Path(bag)
    if not path.exists():
        raise FileError(f"recording {str(path)!r} does not exist")
    sources = [s for s in (*m.sonars, *m.bumpers) if s.topic is not None]
    series: dict[str, _Series] = {s.name: _Series() for s in sources}
    commands: list[tuple[int, float, float]] = []
    try:
        reader = highlevel.AnyReader(
            [path], default_typestore=typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)
        )
    except Exception as e:  # rosbags' own errors: not a bag, unknown storage
        raise FileError(f"{path}: not a readable ROS bag or MCAP file ({e})") from None
    with reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        lacking = [(s.name, s.topic) for s in sources if s.topic not in types]
        if m.command not in types:
            lacking.append(("command", m.command))
        if lacking:
            raise InvalidConfig(
                f"{m.path}: the recording {path} has no topic "
                + ", ".join(f"{t} (mapped to {n})" for n, t in lacking)
                + f"; its topics: {', '.join(sorted(types)) or 'none'}"
            )
        if types[m.command] not in _TWISTS:
            raise InvalidConfig(
                f"{m.path}: command topic {m.command} is {types[m.command]}, "
                f"not one of {', '.join(_TWISTS)}"
            )
        fields: dict[str, str] = {}
        for s in sources:
            assert s.topic is not None
            fld = s.field or _DEFAULT_FIELD.get(types[s.topic])
            if fld is None:
                raise InvalidConfig(
                    f"{m.path}: {s.name}: topic {s.topic} is {types[s.topic]}; say which "
                    'field holds the value: { topic = ..., field = "..." }'
                )
            fields[s.name] = fld
        by_topic: dict[str, list[Source]] = {}
        for s in sources:
            assert s.topic is not None
            by_topic.setdefault(s.topic, []).append(s)
        wanted = [c for c in reader.connections if c.topic in by_topic or c.topic == m.command]
        for conn, t, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == m.command:
                twist = msg.twist if conn.msgtype.endswith("TwistStamped") else msg
                commands.append((t, float(twist.linear.x), float(twist.angular.z)))
            for s in by_topic.get(conn.topic, ()):
                value = _field(msg, fields[s.name], f"{s.name} ({conn.topic}, {conn.msgtype})")
                if isinstance(value, bool | np.bool_):
                    value = float(value)
                if not isinstance(value, int | float | np.integer | np.floating):
                    raise InvalidInput(
                        f"{s.name}: field `{fields[s.name]}` of {conn.topic} is not a number"
                    )
                series[s.name].times.append(t)
                series[s.name].values.append(float(value))
    return _drive(m, series, commands, out)


def _drive(
    m: BagMapping,
    series: Mapping[str, _Series],
    commands: list[tuple[int, float, float]],
    out: str | os.PathLike[str] | None,
) -> pd.DataFrame:
    for name, ser in series.items():  # rosbags yields in time order; keep it sure
        if any(b < a for a, b in zip(ser.times, ser.times[1:], strict=False)):
            order = np.argsort(ser.times, kind="stable")
            ser.times[:] = [ser.times[i] for i in order]
            ser.values[:] = [ser.values[i] for i in order]
        if not ser.times:
            raise InvalidInput(f"{m.path}: {name}'s topic has no messages in the recording")
    commands.sort(key=lambda c: c[0])
    rows: list[dict[str, Any]] = []
    stops = early = 0
    for t, vx, wz in commands:
        if abs(vx) < m.min_speed:
            stops += 1
            continue
        row: dict[str, Any] = {"t": t}
        for src in (*m.sonars, *m.bumpers):
            value = src.constant if src.topic is None else series[src.name].at(t)
            if value is None:
                break
            row[src.name] = value
        else:
            row["action"] = nearest_action(vx, wz, m.speed, m.yaw_rate)
            rows.append(row)
            continue
        early += 1
    if not rows:
        raise InvalidInput(
            f"{m.path}: no command of the recording gives a row ({len(commands)} commands: "
            f"{stops} stops, {early} before every sensor had a message)"
        )
    t0 = rows[0]["t"]
    cols: dict[str, Any] = {
        "step": np.arange(len(rows), dtype=np.int64),
        "time": np.array([(r["t"] - t0) / 1e9 for r in rows], dtype=np.float64),
    }
    for s in SONAR_NAMES:
        v = np.array([r[f"sonar.{s}"] for r in rows], dtype=np.float64)
        v = np.where(np.isposinf(v), m.d_max, np.where(np.isneginf(v), m.d_min, v))
        cols[f"sonar_{s}"] = v.astype(np.float32)
    for b in ("front", "rear"):
        cols[f"bumper_{b}"] = np.array([bool(r[f"bumper.{b}"]) for r in rows], dtype=bool)
    cols["action"] = np.array([r["action"] for r in rows], dtype=np.int64)
    drive = pd.DataFrame(cols, columns=list(DRIVE_COLUMNS))
    if drive[[f"sonar_{s}" for s in SONAR_NAMES]].isna().to_numpy().any():
        raise InvalidInput(f"{m.path}: a sonar reads NaN in the recording")
    drive.attrs["skipped"] = {"stops": stops, "before_sensors": early}
    drive.attrs["actions"] = {
        ACTION_NAMES[a]: int(n)
        for a, n in zip(*np.unique(cols["action"], return_counts=True), strict=True)
    }
    if out is not None:
        o = Path(out)
        tmp = o.with_name(o.name + ".part")
        drive.to_parquet(tmp, index=False)
        os.replace(tmp, o)
    return drive
