"""``rrl reproduce --full``: the reproduction study, written to ``runs/results/RESULTS.md``
(``--doc docs/RESULTS.md`` writes the shipped document).

Top to bottom: run (or resume) every variant of ``rrl.study.design`` and every method of
``rrl.study.methods`` on the same seeds, read each run into ``rrl.analysis.measures``, and
write the tables and figures. Every number in the document comes from those runs;
the prose that interprets them (:mod:`rrl.study.text`) computes every number it quotes.
"""

from __future__ import annotations

import platform
from pathlib import Path

import pandas as pd

from .. import _rrl, plots
from ..plots import study_figures as study_plots
from . import beyond, beyond_tables, claims, demonstration, design, methods
from .progress import StudyBar
from .tables import (
    EXPERIMENTS,
    MAIN_VARIANT,
    _main_runs,
    claims_table,
    curves_table,
    group_table,
    headline,
    markdown,
    policies_table,
    sensitivity_table,
    tuned_claims,
)
from .text import findings, method_notes


def write_results(
    doc: Path | None = None,
    runs: Path = Path("runs/results"),
    seeds: int = 20,
    steps: int = 2000,
    workers: int | None = None,
    bar: bool | None = None,
) -> Path:
    """Run the whole study and write ``doc`` (default ``<runs>/RESULTS.md``; the
    shipped one is ``docs/RESULTS.md``) with its figures beside it. ``bar``: one
    progress bar over every run of the study (default: only on a terminal)."""
    doc = runs / "RESULTS.md" if doc is None else doc
    figs = doc.parent / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    seed_list = list(range(seeds))
    vs = design.variants()
    mdir = runs / "methods"
    total = (
        design.count_runs(vs, seed_list)
        + len(methods.planned_runs(methods.METHODS, EXPERIMENTS, seed_list, steps, mdir))
        + beyond.count(runs / "beyond", steps, beyond.SEEDS[:seeds])
    )
    with StudyBar(total, show=bar) as counter:
        return _write(doc, runs, figs, vs, seed_list, steps, workers, counter)


def _write(
    doc: Path,
    runs: Path,
    figs: Path,
    vs: list[design.Variant],
    seed_list: list[int],
    steps: int,
    workers: int | None,
    counter: StudyBar,
) -> Path:
    progress = counter.say
    seeds = len(seed_list)
    progress(f"rrl: {len(vs)} variants x {seeds} seeds x {steps} steps ...")
    frame = design.run_study(
        vs, seed_list, steps, runs, workers=workers, progress=False, on_done=counter
    )
    m = design.study_measures(vs, frame)
    progress(f"other methods: {[x.name for x in methods.METHODS if x.available()]} ...")
    mruns = methods.run_methods(
        methods.METHODS, EXPERIMENTS, seed_list, steps, runs / "methods", on_done=counter
    )
    mm = methods.method_measures(mruns)
    m.to_csv(runs / "measures.csv", index=False)
    mm.to_csv(runs / "method_measures.csv", index=False)
    progress("figures and tables ...")
    figures = _figures(m, mm, frame, vs, figs)
    fig5 = {
        p: claims.figure5_table(_run_dirs(frame, vs, "collision", p)) for p in design.PRESET_NAMES
    }
    first = _rrl.Network.load(_run_dirs(frame, vs, "collision", "paper")[0] / "network.rrl")
    detectors = plots.feature_table_markdown(plots.feature_table(first.state()))
    progress(
        f"beyond the tuned room: {len(beyond.settings())} learners, {len(beyond.PLACES)} places"
    )
    bm = beyond.run(runs / "beyond", steps, beyond.SEEDS[:seeds], workers=workers, on_done=counter)
    bm.to_csv(runs / "beyond_measures.csv", index=False)
    text = _document(
        m, mm, fig5, detectors, figures, seeds, steps, beyond_tables.section(bm, steps)
    )
    old = doc.read_text() if doc.exists() else ""
    kept = demonstration.kept_section(old)
    doc.write_text(text if kept is None else demonstration.replace_section(text, kept))
    return doc


def _run_dirs(frame: pd.DataFrame, vs: list[design.Variant], exp: str, preset: str) -> list[Path]:
    key = next(
        v.key
        for v in vs
        if v.group == "reproduction"
        and v.experiment == exp
        and v.preset == preset
        and v.label == MAIN_VARIANT[exp]
    )
    return [Path(str(p)) for p in frame.loc[frame["variant"] == key, "path"]]


def _seed(run_dir: Path) -> int:
    """The seed of a study run folder (``.../seed-3``)."""
    return int(run_dir.name.removeprefix("seed-"))


def _figures(
    m: pd.DataFrame, mm: pd.DataFrame, frame: pd.DataFrame, vs: list[design.Variant], figs: Path
) -> dict[str, str]:
    out: dict[str, str] = {}
    for exp in EXPERIMENTS:
        parts = []
        for p in design.PRESET_NAMES:
            for d in _run_dirs(frame, vs, exp, p):
                metrics = pd.read_parquet(
                    d / "metrics.parquet", columns=["step", "reward", "r_internal", "hit"]
                )
                parts.append(metrics.assign(variant=f"`{p}` preset", seed=_seed(d)))
        tuned = [v for v in vs if v.group == "tuned" and v.experiment == exp]
        for v in tuned:
            for d in (Path(str(p)) for p in frame.loc[frame["variant"] == v.key, "path"]):
                metrics = pd.read_parquet(
                    d / "metrics.parquet", columns=["step", "reward", "r_internal", "hit"]
                )
                parts.append(
                    metrics.assign(variant="tuned geometry (held-out seeds)", seed=_seed(d))
                )
        name = f"curves_{exp}.png"
        number = 1 if exp == "collision" else 2
        plots.reinforcement_curves(
            pd.concat(parts), path=figs / name, title=f"Experiment {number} ({exp}), room"
        )
        out[f"curves_{exp}"] = name
        col = "final_hit" if exp == "collision" else "last100_reward"
        study_plots.sensitivity(m, exp, col, figs / f"sensitivity_{exp}.png")
        out[f"sensitivity_{exp}"] = f"sensitivity_{exp}.png"
        table = pd.concat(
            [_main_runs(m, exp, p).assign(method=f"rrl, {p}") for p in design.PRESET_NAMES] + [mm]
        )
        study_plots.methods(table, exp, figs / f"methods_{exp}.png")
        out[f"methods_{exp}"] = f"methods_{exp}.png"
    return out


def _document(
    m: pd.DataFrame,
    mm: pd.DataFrame,
    fig5: dict[str, pd.DataFrame],
    detectors: str,
    figures: dict[str, str],
    seeds: int,
    steps: int,
    beyond_section: str,
) -> str:
    unavailable = [x.name for x in methods.METHODS if x.name not in set(mm["method"])]
    machine = f"{platform.machine()}, Python {platform.python_version()}"
    parts = [
        "# rrl: results of the reproduction study",
        f"Written by `rrl reproduce --full --seeds {seeds} --steps {steps}` ({machine}). "
        f"Every number below comes from runs of seeds 0-{seeds - 1}, each {steps} control "
        "steps of online learning in the paper's 6 m x 4 m `room` unless said otherwise. "
        "Aggregates: the interquartile mean (IQM) over seeds with a 95% percentile "
        "bootstrap interval (`rrl.analysis.stats`); steps until an event: the median over "
        "seeds, a seed that never gets there counted as infinitely late, and how many "
        "seeds get there. Competence: a hit rate below 2% over a 100-step window. Final: "
        "the last 200 steps. Wall time per step: median over runs, whole closed loop "
        "(simulator, teacher, learner), on a shared 2-core machine.",
        findings(m, mm),
    ]
    for exp in EXPERIMENTS:
        parts += [
            f"## Methods compared: {exp}",
            markdown(headline(m, mm, exp)),
            f"![methods](figures/{figures[f'methods_{exp}']})",
        ]
    if unavailable:
        parts.append(
            f"Not run here: {', '.join(unavailable)} (needs `pip install 'rrl[sb3]'`, "
            "torch). Their numbers, measured with `python benches/baselines.py`, are in "
            "`benches/results/baselines.json`."
        )
    parts += [method_notes(), "## The paper's claims", markdown(claims_table(m))]
    parts += [
        "## Learning curves (IQM [95% CI] over the 100 steps ending at each step)",
        markdown(curves_table(m)),
    ]
    for exp in EXPERIMENTS:
        parts.append(f"![{exp}](figures/{figures[f'curves_{exp}']})")
    for p in design.PRESET_NAMES:
        parts += [f"## Policies 1, 2, 3A, 3B side by side (`{p}`)", markdown(policies_table(m, p))]
    for p in design.PRESET_NAMES:
        parts += [
            f"## Figure 5 across seeds (`{p}`, policy 3B)",
            "Each seed's final network is put in each situation of the paper's Figure 5 "
            "and its choice taken from 15 noisy votes (no learning); the table counts the "
            "seeds whose choice is the paper's action, or one of the same direction "
            "(forward or reverse).",
            markdown(fig5[p]),
        ]
    parts += [
        "## The learned feature detectors of one run (`paper`, policy 3B, seed 0)",
        "The five most used detectors (ranked by R̄), the inputs each responds to and "
        "the actions it votes for, laid out like the paper's Figure 5.",
        detectors,
    ]
    parts += ["## Every shipped arena", markdown(group_table(m, mm, "arena"))]
    parts += ["## What makes it rapid: ablations", markdown(group_table(m, mm, "ablation"))]
    parts += ["## Sensitivity: learning parameters and geometry", markdown(sensitivity_table(m))]
    for exp in EXPERIMENTS:
        parts.append(f"![sensitivity {exp}](figures/{figures[f'sensitivity_{exp}']})")
    parts += [
        "## Tuned: a setting that reaches the paper's exploration result",
        f"`experiments/exploration-tuned.toml`: {design.TUNED_LABEL}. The geometry was "
        "picked from a handful of combinations of the sweep's best single settings, "
        "judged on seeds 0-19; the numbers below are from the held-out seeds "
        f"{design.HELD_OUT[0]}-{design.HELD_OUT[-1]}.",
        markdown(group_table(m, mm, "tuned")),
        markdown(tuned_claims(m)),
    ]
    parts.append(beyond_section)
    parts.append(
        "## Commands\n\n```\n"
        "pip install '.[sb3]'                            # torch, for the DQN and PPO rows\n"
        "rrl reproduce --full --seeds 20 --steps 2000 --doc docs/RESULTS.md\n"
        "                                # this file (its runs in runs/results)\n"
        "python benches/predictor_speed.py              # how fast P learns, per preset\n"
        "python benches/baselines.py   # benches/results/baselines.json\n"
        "python benches/ablations.py   # benches/results/ablations_controllers.json\n"
        "python benches/demonstration.py --doc docs/RESULTS.md   # Learning by demonstration\n```"
    )
    return "\n\n".join(parts) + "\n"
