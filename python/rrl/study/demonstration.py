"""docs/RESULTS.md's "Learning by demonstration": rrl's demonstrated step (MODEL.md §1.3)
beside behavioural cloning then PPO (:mod:`rrl.baselines.bc_ppo`), from the two result
files of ``benches/demonstration.py`` (``ours``: rrl, ``theirs``: BC + PPO).

Each file holds, per arena and per number of demonstrated steps, the IQM over seeds of
the reward of the last 300 steps, the median coverage of the last 500, the seeds with at
most 2 hits in the last 100, and the mean reward curve over seeds in windows of 50
steps. "Steps to the same reward" reads those curves (:func:`steps_to`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .tables import markdown

HEADING = "## Learning by demonstration"
DEMOS = ("0", "100", "300", "1000")
WINDOW = 50
Result = dict[str, Any]


def steps_to(curve: list[float], level: float, after: int = 0) -> int | None:
    """The first step at which the mean reward over the 100 steps before it (two
    windows of the curve), all after step ``after`` (the hand-over: the learner's own
    steps), reaches ``level``; ``None`` if it never does."""
    c = np.asarray(curve, dtype=np.float64)
    smooth = (c[1:] + c[:-1]) / 2
    ends = (np.arange(smooth.size) + 2) * WINDOW
    hit = np.flatnonzero((smooth >= level - 1e-12) & (ends - 2 * WINDOW >= after))
    return None if hit.size == 0 else int(ends[hit[0]])


def _final(curve: list[float]) -> float:
    """The mean of the curve over its last 300 steps."""
    return float(np.mean(curve[-300 // WINDOW :]))


def _cell(s: Result) -> str:
    return (
        f"{s['iqm_final_reward']:+.3f} / {s['median_coverage']:.0%} / {s['seeds_at_most_2_hits']}"
    )


def _results_table(ours: Result, theirs: Result) -> str:
    rows = []
    for arena, per in ours["arenas"].items():
        other = theirs["arenas"].get(arena, {})
        row = {"arena": arena, "wander alone": _cell(per["1000"])}
        for d in DEMOS[:-1]:
            row[f"rrl, {d}"] = _cell(per[d])
            if d in other:
                row[f"BC + PPO, {d}"] = _cell(other[d])
        rows.append(row)
    return markdown(pd.DataFrame(rows))


def _steps_table(ours: Result, theirs: Result) -> str:
    rows = []
    for arena, per in ours["arenas"].items():
        other = theirs["arenas"].get(arena, {})
        row = {"arena": arena}
        for d in DEMOS[:-1]:
            if d not in other:
                continue
            a, b = per[d]["curve"], other[d]["curve"]
            level = min(_final(a), _final(b))
            sa, sb = steps_to(a, level, int(d)), steps_to(b, level, int(d))
            row[f"{d} demonstrated: reward"] = f"{level:+.3f}"
            row[f"{d}: rrl / BC + PPO"] = f"{_steps(sa)} / {_steps(sb)}"
        rows.append(row)
    return markdown(pd.DataFrame(rows))


def _steps(n: int | None) -> str:
    return "never" if n is None else str(n)


def section(ours: Result, theirs: Result, figure: Path) -> str:
    """The section's markdown; ``figure`` is the figure's path relative to the document."""
    seeds = len(ours["seed_list"])
    return f"""{HEADING}

`wander` (a reactive demonstrator, `crates/rrl-sim/src/control/demonstrator.rs`) drives
the first 0, 100, 300 or 1000 of 1000 steps under the paper's exploration teacher, the
default car; then the learner drives. **rrl**: the default preset, learning from the
demonstrated steps through its own rule (MODEL.md §1.3). **BC + PPO**: what a user would
otherwise do: the same demonstrated steps cloned into SB3 PPO's policy by maximum
likelihood, then PPO on the car's own steps (`rrl.baselines.bc_ppo`, PPO's settings
those of the PPO rows above). `room` and one arena of each family per seed, {seeds}
report seeds (`rrl.arenas.REPORT_SEEDS[:{seeds}]`); only the demonstrated reward (rho) and
`wander`'s rules were chosen, on tuning seeds. 1000 demonstrated steps is `wander`
alone, the same for both.

Each cell: IQM over seeds of the reward of the last 300 steps / median coverage of the
last 500 steps / seeds (of {seeds}) with at most 2 hits in the last 100.

{_results_table(ours, theirs)}

Steps to the same reward: for each number of demonstrated steps, the reward is the
lower of the two learners' final rewards (the mean over seeds of the last 300 steps),
and each entry is the first step of the run at which the learner's mean reward over
the 100 steps before it, all of them its own (after the demonstration), reaches that
reward (the earliest possible is the demonstrated steps + 100).

{_steps_table(ours, theirs)}

![learning by demonstration]({figure.as_posix()})

Commands: `python benches/demonstration.py` (rrl), `python benches/demonstration.py
--method bc-ppo` (BC + PPO, needs `rrl[sb3]`), `python benches/demonstration.py --doc
docs/RESULTS.md` (this section and its figure, from the two result files).
"""


def _span(lines: list[str]) -> tuple[int, int] | None:
    """Where the section under :data:`HEADING` lies in ``lines``: from its heading up to
    the next ``## `` heading (or the end); ``None`` when there is none."""
    starts = [i for i, line in enumerate(lines) if line.rstrip("\n") == HEADING]
    if not starts:
        return None
    i = starts[0]
    j = next((k for k in range(i + 1, len(lines)) if lines[k].startswith("## ")), len(lines))
    return i, j


def replace_section(doc: str, text: str) -> str:
    """``doc`` with its section under :data:`HEADING` replaced by ``text``, or ``text``
    put before its "## Commands" section."""
    lines = doc.splitlines(keepends=True)
    block = text if text.endswith("\n") else text + "\n"
    span = _span(lines)
    if span is None:
        commands = [i for i, line in enumerate(lines) if line.rstrip("\n") == "## Commands"]
        at = commands[0] if commands else len(lines)
        span = (at, at)
    i, j = span
    return "".join(lines[:i]) + block + "\n" + "".join(lines[j:])


def kept_section(old_doc: str) -> str | None:
    """The section under :data:`HEADING` of ``old_doc`` (``rrl reproduce --full`` keeps
    it: its runs are ``benches/demonstration.py``'s, not the study's)."""
    lines = old_doc.splitlines(keepends=True)
    span = _span(lines)
    if span is None:
        return None
    return "".join(lines[span[0] : span[1]]).rstrip("\n") + "\n"
