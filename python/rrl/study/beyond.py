"""The study's "Beyond the tuned room": the presets on arenas nobody tuned for.

Top to bottom: every preset (``paper``, ``fast-predictor``, ``robust``) and every
ablation of ``robust`` (one of its changes undone) runs both of the paper's experiments
in ``room`` and in arena ``s`` of each family of :mod:`rrl.arenas`, for the report seeds
``s`` (network, arena and world all follow ``s``; nobody tuning the learner looked at
these seeds); the baselines drive the same arenas from the same starts. Every run is
read into :func:`rrl.analysis.measures`; :mod:`rrl.study.beyond_tables` checks each place's
numbers against :data:`TARGETS` and writes docs/RESULTS.md's section.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from .. import _rrl, analysis, arenas
from ..experiment import load_config
from ..sweep import Task, run_tasks
from . import methods

PLACES: tuple[str, ...] = ("room", *arenas.FAMILIES)
"""``room`` (the paper's, where the presets were first tuned) and every family."""

PRESETS = ("paper", "fast-predictor", "robust")

SEEDS: tuple[int, ...] = tuple(arenas.REPORT_SEEDS[:20])
"""The report seeds: arena ``s`` of each family, run with network and world seed ``s``."""

EXPERIMENTS = ("collision", "exploration")

ABLATIONS: dict[str, dict[str, Any]] = {
    "robust, 250 features (mu 0.05)": {"network.n_features": 250, "network.mu": 0.05},
    "robust, the paper's mu (0.005 for 500 features)": {"network.mu": 0.005},
    "robust, the paper's alpha_out (0.15)": {"network.alpha_out": 0.15},
    "robust, no direct punishment": {"network.direct_punishment": 0.0},
    "robust, contacts stop the car (no sliding)": {"car.slide": False},
}
"""``robust`` with one of its changes undone. The paper's mu is 0.01 for 250 features;
B.5's step grows with the field's activity, so with 500 the same step is about 0.005."""

BASELINES = ("random policy", "Q-learning (tabular)", "SARSA(lambda) (tile coding)", "PPO (SB3)")
"""The other methods run on the same arenas (PPO needs ``pip install 'rrl[sb3]'``)."""


@dataclass(frozen=True)
class Setting:
    """One learner of the section, run in every place over every seed."""

    label: str
    preset: str
    overrides: dict[str, Any] = field(default_factory=dict)

    def key(self, experiment: str, place: str) -> str:
        """The folder of its runs under the section's run folder."""
        slug = "".join(c if c.isalnum() or c in ".-" else "_" for c in self.label)
        return f"{experiment}/{place}/{slug}"


def settings() -> list[Setting]:
    """The presets, then the ablations of ``robust``."""
    out = [Setting(f"rrl, `{p}`", p) for p in PRESETS]
    return out + [Setting(label, "robust", ov) for label, ov in ABLATIONS.items()]


def _config(st: Setting, experiment: str, place: str, seed: int, steps: int) -> dict[str, Any]:
    where = {"arena.family": place, "arena.seed": seed} if place != "room" else {}
    over = {"preset": st.preset, "steps": steps, **st.overrides, **where}
    return load_config(experiment, **{k.replace(".", "__"): v for k, v in over.items()}).to_dict()


def tasks(out: Path, steps: int, seeds: Sequence[int] = SEEDS) -> list[Task]:
    """One run per setting, experiment, place and seed, each with its resolved config."""
    return [
        Task(_config(st, e, p, s, steps), s, st.key(e, p), str(out / st.key(e, p) / f"seed-{s}"))
        for st in settings()
        for e in EXPERIMENTS
        for p in PLACES
        for s in seeds
    ]


def count(out: Path, steps: int = 2000, seeds: Sequence[int] = SEEDS) -> int:
    """How many runs :func:`run` reports (rrl's and the baselines'), done or not."""
    chosen = [x for x in methods.METHODS if x.name in BASELINES]
    planned = sum(
        len(methods.planned_runs(chosen, EXPERIMENTS, seeds, steps, out / "methods", arena=p))
        for p in PLACES
    )
    return len(settings()) * len(EXPERIMENTS) * len(PLACES) * len(seeds) + planned


def run(
    out: Path,
    steps: int = 2000,
    seeds: Sequence[int] = SEEDS,
    workers: int | None = None,
    on_done: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Run (or resume) every setting and baseline; one row of measures per run, with
    ``method``, ``experiment``, ``arena`` (the place) and ``seed``. ``on_done(n)``: as
    :func:`rrl.sweep.run_tasks`'s."""
    labels = {
        st.key(e, p): (st.label, e, p) for st in settings() for e in EXPERIMENTS for p in PLACES
    }
    frame = run_tasks(tasks(out, steps, seeds), workers=workers, progress=False, on_done=on_done)
    rows = []
    for r in frame.itertuples():
        label, exp, place = labels[str(r.variant)]
        metrics = pd.read_parquet(Path(str(r.path)) / "metrics.parquet")
        head = {"method": label, "kind": "rrl", "experiment": exp, "arena": place}
        rows.append(
            {**head, "seed": int(str(r.seed)), **analysis.measures(metrics, _arena(r.path))}
        )
    chosen = [x for x in methods.METHODS if x.name in BASELINES]
    mruns = []
    for place in PLACES:
        mruns += methods.run_methods(
            chosen,
            EXPERIMENTS,
            seeds,
            steps,
            out / "methods",
            workers=workers or 2,
            arena=place,
            on_done=on_done,
        )
    return pd.concat([pd.DataFrame(rows), methods.method_measures(mruns)], ignore_index=True)


def _arena(path: object) -> _rrl.Arena:
    config = json.loads((Path(str(path)) / "config.json").read_text())
    return _rrl.Arena.load(load_config(config).arena_spec())
