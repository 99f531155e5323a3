"""``rrl reproduce``: the paper's two experiments with one preset, in a report folder.

The quick version of ``rrl reproduce --full`` (:mod:`rrl.study.results`): only the
reproduction variants of :mod:`rrl.study.design` (policies 1, 2, 3A, 3B and exploration),
10 seeds by default, one preset. Every claim of MODEL.md §5 is judged by the rules of
:mod:`rrl.study.claims`, so the report and ``docs/RESULTS.md`` can never disagree on what
"matched" means. The folder holds ``report.md``, ``claims.json``, the figures, and the
run directories behind every number (``runs/``; a second call resumes).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from .. import _rrl, plots
from ..errors import InvalidConfig
from ..suggest import unknown
from . import design
from .progress import StudyBar
from .tables import curves_table, markdown, policies_table, preset_claims


def _metrics(frame: pd.DataFrame, keys: dict[str, str]) -> pd.DataFrame:
    """The per-step metrics of the runs of the given variant keys, labelled."""
    parts = []
    for row in frame[frame["variant"].isin(keys)].itertuples():
        m = pd.read_parquet(Path(str(row.path)) / "metrics.parquet")
        parts.append(m.assign(variant=keys[str(row.variant)], seed=row.seed))
    return pd.concat(parts, ignore_index=True)


def reproduce(
    out: Path,
    seeds: int = 10,
    steps: int = 2000,
    preset: str = "paper",
    bar: bool | None = None,
) -> Path:
    """Run the experiments and write ``out/report.md`` with figures; returns its path.
    ``bar``: a progress bar over the runs (default: only on a terminal)."""
    if preset not in design.PRESET_NAMES:
        raise InvalidConfig(unknown("preset", preset, design.PRESET_NAMES, known_label="presets"))
    out.mkdir(parents=True, exist_ok=True)
    vs = [v for v in design.variants() if v.group == "reproduction" and v.preset == preset]
    seed_list = list(range(seeds))
    with StudyBar(design.count_runs(vs, seed_list), show=bar, desc="reproduce") as counter:
        counter.say(f"policies 1, 2, 3A, 3B and exploration x {seeds} seeds ({preset}) ...")
        frame = design.run_study(
            vs, seed_list, steps, out / "runs", progress=False, on_done=counter
        )
    m = design.study_measures(vs, frame)
    table = preset_claims(m, preset)

    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    collision = {v.key: v.label for v in vs if v.experiment == "collision"}
    exploration = {v.key: v.label for v in vs if v.experiment == "exploration"}
    plots.reinforcement_curves(
        _metrics(frame, collision),
        path=figs / "policies.png",
        title=f"Experiment 1 (collision avoidance) under each policy, preset {preset}",
    )
    plots.reinforcement_curves(
        _metrics(frame, exploration),
        path=figs / "exploration.png",
        title=f"Experiment 2 (exploration), preset {preset}",
    )
    first = {
        exp: Path(str(frame.loc[frame["variant"] == key, "path"].iloc[0]))
        for exp, key in (
            ("collision", next(k for k, lab in collision.items() if lab == "policy 3B")),
            ("exploration", next(iter(exploration))),
        )
    }
    arena = _rrl.Arena.load("room")
    for exp, run_dir in first.items():
        m0 = pd.read_parquet(run_dir / "metrics.parquet")
        what = "collision, policy 3B" if exp == "collision" else "exploration"
        plots.paths(
            m0.assign(seed=0),
            arena,
            arena.bounds,
            path=figs / f"{exp}_paths.png",
            title=f"{what}, preset {preset}, arena room",
        )
    net = _rrl.Network.load(first["collision"] / "network.rrl")
    features = plots.feature_table_markdown(plots.feature_table(net.state()))

    text = f"""# rrl reproduces Fagg, Lotspeich, Hoff & Bekey (`{preset}` preset)

Command: `rrl reproduce --out {out} --seeds {seeds} --steps {steps} --preset {preset}`.
Seeds 0-{seeds - 1}, {steps} steps each, in the paper's `room`. Aggregates: the IQM over
seeds with a 95% bootstrap interval; steps until an event: the median, a seed that never
gets there counted as infinitely late. The rule that decides "matched" is in the last
column (the same rules as `docs/RESULTS.md`, written by `rrl reproduce --full`).

{markdown(table)}

## Learning curves (IQM [95% CI] over the 100 steps ending at each step)

{markdown(curves_table(m, (preset,)))}

## Experiment 1: collision avoidance

![policies](figures/policies.png)

{markdown(policies_table(m, preset))}

Paths of policy 3B, seed 0, first and last 100 steps (hits marked):

![paths](figures/collision_paths.png)

Most used feature detectors of policy 3B, seed 0 (the paper's Figure 5):

{features}

## Experiment 2: exploration

![exploration](figures/exploration.png)

![exploration paths](figures/exploration_paths.png)
"""
    report = out / "report.md"
    report.write_text(text)
    (out / "claims.json").write_text(json.dumps(table.to_dict(orient="records"), indent=2) + "\n")
    return report
