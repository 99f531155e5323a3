"""The mapping of ``rrl import``: which topic of a recording is which of rrl's sensors,
and where the commands are (:func:`load_mapping`, used by :mod:`rrl.formats.bag_import`).

A small TOML file (``mapping.example.toml`` beside this module is one to copy):

.. code-block:: toml

    [sonar]                    # each: sensor_msgs/msg/Range (its `range`, m)
    left = "/sonar/left"       #   or std_msgs/msg/Float32 / Float64 (`data`, m)
    forward = "/sonar/front"
    right = "/sonar/right"
    up = { constant = 3.0 }    # a robot without it: always "no echo" (d_max)
    rear = { topic = "/rear", field = "range" }

    [bumper]                   # each: std_msgs/msg/Bool (`data`)
    front = "/bumper/front"
    rear = "/bumper/rear"

    [command]                  # geometry_msgs/msg/Twist or TwistStamped
    topic = "/cmd_vel"
    speed = 0.30               # m/s of the forward/reverse actions (rrl's car: 0.30)
    yaw_rate = 0.466           # rad/s of the turning ones (rrl's car: 0.466)
    min_speed = 0.01           # |linear.x| below this is a stop, not an rrl action

    [range]                    # optional: what REP 117's -inf / +inf read as (m)
    d_min = 0.15
    d_max = 3.0

A sensor is a topic (a string), ``{ topic = "...", field = "a.b" }`` to read another
field of the message (dotted), or ``{ constant = value }``. Every one of the five
sonars and two bumpers must be mapped: a missing one, an unknown key, or a topic the
recording does not have is refused with :class:`rrl.InvalidConfig` naming it.

"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._rrl import SONAR_NAMES
from ..errors import FileError, InvalidConfig

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["EXAMPLE_MAPPING", "BagMapping", "Source", "load_mapping"]

EXAMPLE_MAPPING = Path(__file__).with_name("mapping.example.toml")
"""A mapping to copy, for the topics ``rrl export`` writes."""


@dataclass(frozen=True)
class Source:
    """Where one sensor comes from: a topic and a field, or a constant."""

    name: str
    """The sensor as the mapping names it (``sonar.left``)."""
    topic: str | None = None
    field: str | None = None
    constant: float | None = None


@dataclass(frozen=True)
class BagMapping:
    """A parsed mapping file."""

    sonars: tuple[Source, ...]
    bumpers: tuple[Source, ...]
    command: str
    speed: float = 0.30
    yaw_rate: float = 0.30 * math.tan(math.radians(25.0)) / 0.30
    min_speed: float = 0.01
    d_min: float = 0.15
    d_max: float = 3.0
    path: str = field(default="mapping")


def _keys(where: str, table: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise InvalidConfig(
            f"{where}: unknown key(s) {', '.join(unknown)} (allowed: {', '.join(allowed)})"
        )


def _source(path: str, name: str, value: Any) -> Source:
    if isinstance(value, str):
        return Source(name, topic=value)
    if isinstance(value, Mapping):
        _keys(f"{path}: {name}", value, ("topic", "field", "constant"))
        if "constant" in value:
            c = value["constant"]
            if "topic" in value:
                raise InvalidConfig(f"{path}: {name} has both a topic and a constant")
            if not isinstance(c, int | float):
                raise InvalidConfig(f"{path}: {name}.constant must be a number or a boolean")
            return Source(name, constant=float(c))
        if not isinstance(value.get("topic"), str):
            raise InvalidConfig(f'{path}: {name} needs `topic = "/..."` (or a constant)')
        fld = value.get("field")
        if fld is not None and not isinstance(fld, str):
            raise InvalidConfig(f"{path}: {name}.field must be a string (a.b.c)")
        return Source(name, topic=value["topic"], field=fld)
    raise InvalidConfig(
        f'{path}: {name} must be a topic ("/..."), {{ topic = ..., field = ... }} or '
        f"{{ constant = ... }}, got {value!r}"
    )


def _number(path: str, table: Mapping[str, Any], key: str, default: float) -> float:
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v < 0:
        raise InvalidConfig(f"{path}: {key} must be a non-negative number, got {v!r}")
    return float(v)


def load_mapping(path: str | os.PathLike[str]) -> BagMapping:
    """Read and check a mapping file (see the module's documentation)."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileError(f"mapping file {str(p)!r} does not exist") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise InvalidConfig(f"{p}: {e}") from None
    where = str(p)
    _keys(where, data, ("sonar", "bumper", "command", "range"))
    tables: dict[str, Mapping[str, Any]] = {}
    for t in ("sonar", "bumper", "command", "range"):
        v = data.get(t, {})
        if not isinstance(v, Mapping):
            raise InvalidConfig(f"{where}: `{t}` must be a table ([{t}])")
        tables[t] = v
    _keys(f"{where}: [sonar]", tables["sonar"], tuple(SONAR_NAMES))
    _keys(f"{where}: [bumper]", tables["bumper"], ("front", "rear"))
    _keys(f"{where}: [command]", tables["command"], ("topic", "speed", "yaw_rate", "min_speed"))
    _keys(f"{where}: [range]", tables["range"], ("d_min", "d_max"))
    missing = [f"sonar.{s}" for s in SONAR_NAMES if s not in tables["sonar"]]
    missing += [f"bumper.{b}" for b in ("front", "rear") if b not in tables["bumper"]]
    if "topic" not in tables["command"]:
        missing.append("command.topic")
    if missing:
        raise InvalidConfig(
            f"{where}: no source for {', '.join(missing)}; every sensor needs a topic "
            "(or `{ constant = ... }` for one the robot lacks), and the commands a topic"
        )
    if not isinstance(tables["command"]["topic"], str):
        raise InvalidConfig(f'{where}: command.topic must be a topic name ("/cmd_vel")')
    defaults = BagMapping((), (), "")
    out = BagMapping(
        sonars=tuple(_source(where, f"sonar.{s}", tables["sonar"][s]) for s in SONAR_NAMES),
        bumpers=tuple(
            _source(where, f"bumper.{b}", tables["bumper"][b]) for b in ("front", "rear")
        ),
        command=tables["command"]["topic"],
        speed=_number(where, tables["command"], "speed", defaults.speed),
        yaw_rate=_number(where, tables["command"], "yaw_rate", defaults.yaw_rate),
        min_speed=_number(where, tables["command"], "min_speed", defaults.min_speed),
        d_min=_number(where, tables["range"], "d_min", defaults.d_min),
        d_max=_number(where, tables["range"], "d_max", defaults.d_max),
        path=where,
    )
    if out.speed == 0 or out.yaw_rate == 0:
        raise InvalidConfig(f"{where}: command.speed and command.yaw_rate must be positive")
    return out
