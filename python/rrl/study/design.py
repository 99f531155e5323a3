"""The study behind ``docs/RESULTS.md``, as lists of variants.

A :class:`Variant` is a shipped experiment, a label and the overrides that make it:
the paper's experiments (policies 1, 2, 3A, 3B and exploration), the ablations, a
one-at-a-time sensitivity sweep of the learning parameters and of the simulator's
geometry, and every shipped arena. Each group is run from both presets (``paper``
and ``fast-predictor``), on the same seeds. :func:`run_study` turns the variants into
sweep tasks (one run directory per variant and seed) and runs them on one pool, so an
interrupted study resumes; :func:`study_measures` reads every run back into one row of
``rrl.analysis.measures``.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from .. import _rrl, analysis
from ..config import PRESETS
from ..experiment import load_config
from ..sweep import Task, run_tasks

PRESET_NAMES = ("paper", "fast-predictor")

POLICIES = {"policy1": "policy 1", "policy2": "policy 2", "policy3a": "policy 3A"}

ABLATIONS: dict[str, dict[str, Any]] = {
    "full rule": {},
    "no predictor (R' = R)": {"network.mu": 0.0},
    "no eligibility memory (kappa = 0)": {"network.tau": 0.0, "network.tau_out": 0.0},
    "no solidification (accum_rate = 0)": {"network.accum_rate": 0.0},
    "global winner-take-all (N = 249)": {"network.neighborhood": 249},
}
"""Config-level ablations, each alone. ``mu = 0`` keeps W̄ at 0, so P = 0 and
R' = R exactly (eq. 20); ``tau = 0`` gives kappa = exp(-1/tau) = 0 (eq. 14-15); a reach
of 249 makes the whole 250-unit field one winner-take-all (eq. 2)."""

SENSITIVITY: dict[str, list[Any]] = {
    "network.mu": [0.0, 0.003, 0.01, 0.03, 0.05, 0.1, 0.2],
    "network.tau": [0.0, 0.5, 1.0, 2.0, 4.0],
    "network.lambda_": [0.5, 0.7, 0.85, 0.95],
    "network.upsilon": [0.0, 0.25, 0.5, 0.75, 0.9],
    "network.noise_a": [0.05, 0.15, 0.3, 0.5],
    "network.accum_rate": [0.0, 0.02, 0.05, 0.1, 0.2],
    "car.speed": [0.15, 0.3, 0.45, 0.6],
    "car.steering_deg": [15.0, 25.0, 35.0],
    "car.sonar_cone_deg": [15.0, 30.0, 45.0, 60.0],
    "car.d_max": [1.5, 3.0, 4.5],
    "room.scale": [0.67, 1.0, 1.5, 2.0],
}
"""One axis at a time, the others at the preset's values. ``network.tau`` moves tau and
tau' together; ``car.d_max`` is the sonar range and the coding's span together;
``room.scale`` scales the paper's 6 m x 4 m room (the car and its turning circle,
0.64 m in radius, stay the same)."""

ARENAS = ("room", "lab", "corridor", "clutter")

TUNED_CAR: dict[str, Any] = {"car.steering_deg": 35.0, "car.sonar_cone_deg": 60.0}
"""The geometry of ``experiments/exploration-tuned.toml``: a tighter turning circle
(0.43 m in radius instead of 0.64 m) and wider sonar cones. Chosen from a handful of
combinations of the sweep's best single settings on seeds 0-19, so it is reported on
the held-out seeds :data:`HELD_OUT`."""
TUNED_LABEL = "fast-predictor, steering 35 deg, sonar cone 60 deg"
HELD_OUT = tuple(range(20, 60))


@dataclass(frozen=True)
class Variant:
    """One setting of the study, run over every seed."""

    group: str
    """``reproduction``, ``ablation``, ``sensitivity``, ``arena`` or ``tuned``."""
    experiment: str
    """A shipped experiment (``collision`` or ``exploration``)."""
    preset: str
    label: str
    overrides: dict[str, Any] = field(default_factory=dict)
    axis: str = ""
    """The sensitivity axis (``network.mu``), else empty."""
    value: float = float("nan")
    seeds: tuple[int, ...] | None = None
    """Seeds of its own (held-out seeds for a setting chosen on the study's), else the study's."""

    @property
    def key(self) -> str:
        """The variant's folder under the study's runs."""
        slug = "".join(c if c.isalnum() or c in ".=-" else "_" for c in self.label)
        return f"{self.experiment}/{self.group}/{self.preset}/{slug}"


def variants() -> list[Variant]:
    """Every variant of the study, in report order."""
    out: list[Variant] = []
    for preset in PRESET_NAMES:
        for exp in ("collision", "exploration"):
            out.append(
                Variant("reproduction", exp, preset, "policy 3B" if exp == "collision" else exp)
            )
        for policy, label in POLICIES.items():
            out.append(
                Variant("reproduction", "collision", preset, label, {"teacher.policy": policy})
            )
        for exp in ("collision", "exploration"):
            for label, ov in ABLATIONS.items():
                out.append(Variant("ablation", exp, preset, label, ov))
            for axis, values in SENSITIVITY.items():
                if axis.removeprefix("network.") in PRESETS[preset].changes:
                    continue  # the preset's own axis is the same runs as from `paper`
                for v in values:
                    out.append(
                        Variant("sensitivity", exp, preset, f"{axis}={v}", _axis(axis, v), axis, v)
                    )
            for arena in ARENAS:
                out.append(Variant("arena", exp, preset, arena, {"arena.name": arena}))
    for exp in ("collision", "exploration"):
        out.append(Variant("tuned", exp, "fast-predictor", TUNED_LABEL, TUNED_CAR, seeds=HELD_OUT))
    return out


def _axis(axis: str, value: Any) -> dict[str, Any]:
    if axis == "network.tau":
        return {"network.tau": value, "network.tau_out": value}
    if axis == "car.d_max":
        return {"car.d_max": value, "car.sonar_d_max": value}
    if axis == "room.scale":
        return {"room.scale": value}  # resolved into an arena file by _resolve
    return {axis: value}


def scaled_room(scale: float) -> str:
    """The paper's 6 m x 4 m room scaled by ``scale``, as arena TOML."""
    w, h = 6.0 * scale, 4.0 * scale
    return f"""name = "room-x{scale}"
description = "The paper's room scaled by {scale}: {w:.2f} m x {h:.2f} m"
[[walls]]
points = [[0.0, 0.0], [{w}, 0.0], [{w}, {h}], [0.0, {h}]]
closed = true
layer = "both"
[[start_regions]]
min = [0.6, 0.6]
max = [{w - 0.6}, {h - 0.6}]
heading_deg = [-180.0, 180.0]
"""


def _resolve(v: Variant, steps: int, out: Path) -> dict[str, Any]:
    overrides = {"preset": v.preset, "steps": steps, **v.overrides}
    scale = overrides.pop("room.scale", None)
    if scale is not None:
        path = out / "arenas" / f"room-x{scale}.toml"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(scaled_room(float(scale)))
        overrides["arena.name"] = str(path.resolve())
    return load_config(v.experiment, **overrides).to_dict()


def study_tasks(vs: Sequence[Variant], seeds: Sequence[int], steps: int, out: Path) -> list[Task]:
    """One sweep task per variant and seed, each with its resolved config."""
    tasks = []
    for v in vs:
        config = _resolve(v, steps, out)
        for s in v.seeds or seeds:
            tasks.append(Task(config, s, v.key, str(out / v.key / f"seed-{s}")))
    return tasks


def run_study(
    vs: Sequence[Variant],
    seeds: Sequence[int],
    steps: int,
    out: Path,
    workers: int | None = None,
    progress: bool = True,
    on_done: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) the variants over the seeds; one summary row per run.
    ``on_done(n)``: as :func:`rrl.sweep.run_tasks`'s."""
    return run_tasks(
        study_tasks(vs, seeds, steps, out), workers=workers, progress=progress, on_done=on_done
    )


def count_runs(vs: Sequence[Variant], seeds: Sequence[int]) -> int:
    """How many runs :func:`run_study` makes of ``vs`` over ``seeds``."""
    return sum(len(v.seeds or seeds) for v in vs)


def study_measures(vs: Sequence[Variant], frame: pd.DataFrame) -> pd.DataFrame:
    """``analysis.measures`` of every run of ``frame`` (from :func:`run_study`), with
    the variant's fields and the wall time per step."""
    by_key = {v.key: v for v in vs}
    arenas: dict[str, _rrl.Arena] = {}  # one arena per variant: read it once
    rows = []
    for r in frame.itertuples():
        v = by_key[str(r.variant)]
        path = Path(str(r.path))
        metrics = pd.read_parquet(path / "metrics.parquet")
        if v.key not in arenas:
            arenas[v.key] = _arena(path)
        row = {
            "group": v.group,
            "experiment": v.experiment,
            "preset": v.preset,
            "variant": v.label,
            "axis": v.axis,
            "value": v.value,
            "seed": int(str(r.seed)),
            "us_per_step": 1e6 * float(str(r.wall_time)) / len(metrics),
        }
        rows.append({**row, **analysis.measures(metrics, arenas[v.key])})
    return pd.DataFrame(rows)


def _arena(run_dir: Path) -> _rrl.Arena:
    config = json.loads((run_dir / "config.json").read_text())
    return _rrl.Arena.load(load_config(config).arena_spec())
