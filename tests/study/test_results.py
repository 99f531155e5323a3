"""`rrl reproduce --full` end to end on a tiny budget: every section, table and figure
of docs/RESULTS.md is written, and a second run resumes instead of redoing."""

from __future__ import annotations

from pathlib import Path

import pytest

from rrl import cli, study
from rrl.study import beyond, methods
from rrl.study.tables import EXPERIMENTS
from rrl.sweep import run_tasks


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # Run as a user would, from a folder of theirs, without --doc or --runs: everything
    # lands under runs/, nothing in a docs/ folder of the current directory.
    root = tmp_path_factory.mktemp("results")
    args = ["reproduce", "--full", "--seeds", "1", "--steps", "150", "--workers", "2"]
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(root)
        assert cli.main(args) == 0
    assert not (root / "docs").exists()
    return root / "runs" / "results" / "RESULTS.md"


def test_the_document_has_every_section_and_figure(written: Path) -> None:
    text = written.read_text()
    for heading in (
        "## Summary",
        "## Methods compared: collision",
        "## Methods compared: exploration",
        "## The paper's claims",
        "## Learning curves",
        "## Figure 5 across seeds (`paper`, policy 3B)",
        "## The learned feature detectors of one run",
        "## Every shipped arena",
        "## What makes it rapid: ablations",
        "## Sensitivity: learning parameters and geometry",
        "## Tuned",
        "## Beyond the tuned room",
        "### `robust` against the targets",
        "### What each change of `robust` does",
        "## Commands",
    ):
        assert heading in text, heading
    for png in ("curves_collision", "sensitivity_exploration", "methods_collision"):
        assert (written.parent / "figures" / f"{png}.png").stat().st_size > 1000
        assert f"figures/{png}.png" in text
    for m in methods.METHODS:
        assert m.name in text if m.available() else "Not run here: " in text, m.name
    for label in study.ABLATIONS:
        assert label in text
    for label in beyond.ABLATIONS:
        assert label in text
    for place in beyond.PLACES:
        assert f"| {place} |" in text, place
    assert "--seeds 1 --steps 150" in text


def test_the_progress_bar_counts_every_run_of_the_study(written: Path) -> None:
    from rrl.study import design

    runs = written.parent
    seeds = [0]
    on_disk = len(list(runs.rglob("summary.json"))) + len(list(runs.rglob("seed-*.parquet")))
    total = (
        design.count_runs(study.variants(), seeds)
        + len(methods.planned_runs(methods.METHODS, EXPERIMENTS, seeds, 150, runs / "methods"))
        + beyond.count(runs / "beyond", 150, beyond.SEEDS[:1])
    )
    assert total == on_disk
    counted: list[int] = []
    study.run_study(
        study.variants(), seeds, 150, runs, workers=2, progress=False, on_done=counted.append
    )
    assert sum(counted) == design.count_runs(study.variants(), seeds)  # resumed: all at once


def test_a_second_run_reuses_the_finished_runs(written: Path) -> None:
    runs = written.parent
    before = {p: p.stat().st_mtime_ns for p in runs.rglob("summary.json")}
    cached = {p: p.stat().st_mtime_ns for p in (runs / "methods").rglob("*.parquet")}
    assert before and cached
    frame = study.run_study(study.variants(), [0], 150, runs, workers=2, progress=False)
    methods.run_methods(methods.METHODS, ("collision", "exploration"), [0], 150, runs / "methods")
    beyond_tasks = beyond.tasks(runs / "beyond", 150, beyond.SEEDS[:1])
    again = run_tasks(beyond_tasks, workers=2, progress=False)
    assert len(frame) + len(again) == len(before)
    assert {p: p.stat().st_mtime_ns for p in runs.rglob("summary.json")} == before
    assert {p: p.stat().st_mtime_ns for p in (runs / "methods").rglob("*.parquet")} == cached
