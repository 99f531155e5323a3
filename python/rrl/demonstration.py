"""Learning by demonstration (the paper's future work; MODEL.md §1.3).

A demonstration is driven by someone other than the network: the shipped reactive
demonstrator ``wander`` (rules from the reading now to an action, in a teacher's rule
format; ``rrl._rrl.demonstrator_rules("wander")`` prints them) or a demonstrator of
one's own in a ``*.toml`` file of such rules, either of which drives the car in the
Rust loop, or a **recorded drive**, replayed here through the network's
demonstrated step (``net.step(inputs, reward, action=a)``).

A recorded drive is a table, one row per control step, of the reading the action was
chosen on and the action:

* ``bumper_front``, ``bumper_rear`` (bool), ``sonar_left``, ``sonar_forward``,
  ``sonar_right``, ``sonar_up``, ``sonar_rear`` (raw ranges, m): coded by the
  network's own coding (MODEL.md §2), so a drive recorded with another car's sonars,
  or with another coding, is usable;
* ``action``: an index 0..5 or a name of MODEL.md §3 (``LF``, ``SF``, ...);
* optional ``x``, ``y``, ``heading``, the pose the action was chosen at (for plots and
  coverage).

It is a Parquet file (what ``rrl drive`` writes), a Minari dataset
(``minari:<dataset_id>``, :mod:`rrl.minari_io`, an optional extra), or any rrl run
folder, whose metrics
(each row the reading *after* its action) are shifted into this form. The teacher's R
for a recorded action is computed from the reading that follows it. Coded inputs
(``input_0``, ``input_1``, ...) in a file are not used; a count of them that does not
match the network's coding is refused, since it says the drive was coded for another
network. A table that lacks a column, or holds an action that is not one, is refused
naming what is missing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import _rrl
from .errors import InvalidConfig

__all__ = ["DEMONSTRATORS", "SENSOR_COLUMNS", "demonstrator_spec", "load_recording", "replay"]

DEMONSTRATORS: tuple[str, ...] = ("wander",)
"""The shipped demonstrators, driven in the Rust loop."""

SONAR_COLUMNS = ("sonar_left", "sonar_forward", "sonar_right", "sonar_up", "sonar_rear")
SENSOR_COLUMNS: tuple[str, ...] = ("bumper_front", "bumper_rear", *SONAR_COLUMNS)
"""The raw sensor columns a recorded drive needs, besides ``action``."""


def demonstrator_spec(source: str, base_dir: str | None = None) -> str | None:
    """What the Rust loop drives with for ``source``: a shipped demonstrator's name, or
    the text of a demonstrator's TOML rules file (``*.toml``, in the teacher's rule
    format with an ``action`` per rule; checked here); ``None`` for a recorded drive."""
    if source.lower() in DEMONSTRATORS:
        return source.lower()
    if not source.endswith(".toml"):
        return None
    path = Path(source)
    if not path.is_absolute() and base_dir is not None and not path.exists():
        path = Path(base_dir) / path
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise InvalidConfig(f"demonstrator file {str(path)!r} cannot be read: {e}") from None
    try:
        _rrl.demonstrator_rules(text)
    except Exception as e:
        raise InvalidConfig(f"demonstrator file {str(path)!r}: {e}") from None
    return text


def load_recording(
    source: str | Path, n_inputs: int | None = None, base_dir: str | None = None
) -> pd.DataFrame:
    """A recorded drive as a table of :data:`SENSOR_COLUMNS`, ``action`` (int 0..5) and
    ``x``, ``y``, ``heading`` (NaN when not recorded): a Parquet file or a run folder.
    ``n_inputs``: the network's, checked against coded columns the file may carry."""
    if str(source).startswith("minari:"):
        from .minari_io import read_minari

        name = str(source)[len("minari:") :]
        return _checked(read_minari(name), f"minari:{name}", n_inputs)
    path = Path(source)
    if not path.is_absolute() and base_dir is not None and not path.exists():
        path = Path(base_dir) / path
    if path.is_dir():
        from .runs import read_metrics

        table = _from_run(read_metrics(path))
    elif path.is_file():
        try:
            table = pd.read_parquet(path)
        except Exception as e:  # pyarrow raises its own types for a file that is not Parquet
            raise InvalidConfig(
                f"recorded drive {str(path)!r} is not a Parquet file: {e}"
            ) from None
    else:
        raise InvalidConfig(
            f"demonstration source {str(source)!r} is neither a demonstrator "
            f"({', '.join(DEMONSTRATORS)}), a run folder nor a Parquet file"
        )
    return _checked(table, str(path), n_inputs)


def _from_run(m: pd.DataFrame) -> pd.DataFrame:
    """A run's metrics (row t: action t and the reading after it) as a drive (row t:
    the reading action t was chosen on): the reading of row t-1 with the action of row
    t, within an episode (the first step's reading is not logged)."""
    prev = m.shift(1)
    keep = (m["episode"] == prev["episode"]).to_numpy()
    out = prev.loc[keep, list(SENSOR_COLUMNS)].copy()
    for c in ("bumper_front", "bumper_rear"):
        out[c] = out[c].astype(bool)
    out["action"] = m.loc[keep, "action"].to_numpy()
    for c in ("x", "y", "heading"):  # where the action was chosen: after the one before
        out[c] = prev.loc[keep, c].to_numpy()
    return out.reset_index(drop=True)


def _checked(table: pd.DataFrame, where: str, n_inputs: int | None) -> pd.DataFrame:
    missing = [c for c in (*SENSOR_COLUMNS, "action") if c not in table.columns]
    if missing:
        raise InvalidConfig(
            f"recorded drive {where!r} lacks column(s) {', '.join(missing)} "
            f"(a drive needs {', '.join((*SENSOR_COLUMNS, 'action'))})"
        )
    coded = [c for c in table.columns if str(c).startswith("input_")]
    if coded and n_inputs is not None and len(coded) != n_inputs:
        raise InvalidConfig(
            f"recorded drive {where!r} was coded for {len(coded)} inputs, this network's "
            f"coding has {n_inputs} (units_per_sonar); drop the input_* columns to have "
            "its raw readings coded anew"
        )
    if len(table) == 0:
        raise InvalidConfig(f"recorded drive {where!r} has no rows")
    names = list(_rrl.ACTION_NAMES)
    raw = table["action"]
    if raw.dtype == object or pd.api.types.is_string_dtype(raw):
        unknown = sorted({str(a) for a in raw if str(a).upper() not in names})
        if unknown:
            raise InvalidConfig(
                f"recorded drive {where!r} has action name(s) {', '.join(unknown)}; "
                f"actions are {', '.join(names)} or 0..5"
            )
        action = np.array([names.index(str(a).upper()) for a in raw], np.int64)
    else:
        values = raw.to_numpy()
        if not np.issubdtype(values.dtype, np.integer) or values.min() < 0 or values.max() > 5:
            bad = values[~np.isin(values, np.arange(6))][:3].tolist()
            raise InvalidConfig(
                f"recorded drive {where!r} has action(s) {bad}; actions are 0..5 or "
                f"{', '.join(names)}"
            )
        action = values.astype(np.int64)
    out = pd.DataFrame(
        {c: table[c].astype(bool).to_numpy() for c in ("bumper_front", "bumper_rear")}
    )
    for c in SONAR_COLUMNS:
        v = table[c].to_numpy(np.float64)
        bad_rows = np.flatnonzero(~np.isfinite(v) | (v < 0))
        if len(bad_rows):
            raise InvalidConfig(
                f"recorded drive {where!r}: {c} is negative or not finite at row {bad_rows[0]}"
            )
        out[c] = v.astype(np.float32)
    out["action"] = action
    for c in ("x", "y", "heading"):
        out[c] = table[c].to_numpy(np.float32) if c in table.columns else np.float32(np.nan)
    return out


def _reading(row: Any) -> _rrl.Reading:
    return _rrl.Reading(
        bool(row.bumper_front),
        bool(row.bumper_rear),
        [float(getattr(row, c)) for c in SONAR_COLUMNS],
    )


def replay(
    net: _rrl.Network,
    coding: _rrl.Coding,
    teacher: _rrl.Teacher,
    drive: pd.DataFrame,
    steps: int,
    reward: float,
) -> dict[str, Any]:
    """Step ``net`` through the first ``steps`` rows of ``drive`` with its actions given
    (MODEL.md §1.3, rho = ``reward``); the teacher's R for each action is computed from
    the next row's reading. Needs ``steps + 1`` rows (the last one only for the
    reading after the last action). Returns a log shaped as ``run_loop``'s, with
    ``demonstrated`` all true; the network's traces are reset at the end, since the
    car it drives next is not where the recording left off."""
    if len(drive) < steps + 1:
        raise InvalidConfig(
            f"demonstration.steps = {steps} needs a recorded drive of {steps + 1} rows "
            f"(the reading after the last action), this one has {len(drive)}"
        )
    log: dict[str, list[Any]] = {
        k: []
        for k in (
            "reward",
            "r_internal",
            "prediction",
            "action",
            "hit",
            "bumper_front",
            "bumper_rear",
            "x",
            "y",
            "heading",
            "sonar",
            "stage",
            "episode",
            "n_winners",
            "demonstrated",
        )
    }
    rows = list(drive.iloc[: steps + 1].itertuples(index=False))
    r: float | None = None
    x = np.zeros(coding.n_inputs, np.float32)
    for t in range(steps):
        now, after = rows[t], rows[t + 1]
        coding.encode(_reading(now), x)
        action = int(now.action)
        net.step(x, r, action=action, demonstration_reward=reward)
        report = net.last_step()
        reading = _reading(after)
        r = teacher.reinforcement(action, reading)
        for k, v in (
            ("reward", r),
            ("r_internal", report["r_internal"]),
            ("prediction", report["prediction"]),
            ("action", action),
            ("hit", reading.hit),
            ("bumper_front", reading.bumper_front),
            ("bumper_rear", reading.bumper_rear),
            ("x", after.x),
            ("y", after.y),
            ("heading", after.heading),
            ("stage", 0),
            ("episode", 0),
            ("n_winners", int(report["winners"].sum())),
            ("demonstrated", True),
        ):
            log[k].append(v)
        log["sonar"].extend(reading.sonar)
    net.reset_traces()
    return log
