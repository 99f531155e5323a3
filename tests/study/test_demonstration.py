"""docs/RESULTS.md's "Learning by demonstration": the section, its figure and the
reading of "steps to the same reward", on small made-up results."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from rrl.plots.demonstration_curves import demonstration_curves
from rrl.study import demonstration as demo


def result(level: float, arenas: tuple[str, ...] = ("room", "maze")) -> dict[str, Any]:
    def one(d: int) -> dict[str, Any]:
        curve = [level * min(1.0, (i + 1) / 10) for i in range(20)]
        return {
            "iqm_final_reward": level,
            "median_coverage": 0.5,
            "seeds_at_most_2_hits": 7,
            "curve": curve,
        }

    return {
        "seed_list": [1000, 1001, 1002],
        "arenas": {a: {str(d): one(d) for d in (0, 100, 300, 1000)} for a in arenas},
    }


def test_steps_to_reads_the_first_100_steps_whose_mean_reaches_the_level() -> None:
    assert demo.steps_to([0.0, 0.0, 0.2, 0.2], 0.2) == 200
    assert demo.steps_to([0.0, 0.2, 0.2, 0.2], 0.1) == 100
    assert demo.steps_to([0.0, 0.1, 0.1], 0.2) is None


def test_the_section_names_every_arena_both_learners_and_the_commands() -> None:
    text = demo.section(result(0.1), result(0.05), Path("figures/demonstration.png"))
    assert text.startswith(demo.HEADING + "\n")
    for word in ("| room |", "| maze |", "BC + PPO, 300", "rrl, 300", "wander alone"):
        assert word in text
    assert "python benches/demonstration.py" in text
    assert "![learning by demonstration](figures/demonstration.png)" in text


def test_the_section_replaces_its_old_text_or_goes_before_the_commands() -> None:
    doc = "# R\n\n## A\n\na\n\n## Commands\n\nc\n"
    new = demo.replace_section(doc, f"{demo.HEADING}\n\nfirst\n")
    assert new.index("first") < new.index("## Commands") and "## A\n\na" in new
    again = demo.replace_section(new, f"{demo.HEADING}\n\nsecond\n")
    assert "first" not in again and again.count(demo.HEADING) == 1
    assert "## Commands\n\nc\n" in again
    assert demo.kept_section(again) == f"{demo.HEADING}\n\nsecond\n"
    assert demo.kept_section(doc) is None


def test_the_figure_has_a_panel_per_arena_a_title_and_a_key(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    path = tmp_path / "d.png"
    fig = demonstration_curves(result(0.1), result(0.05), path)
    assert path.stat().st_size > 0
    assert [ax.get_title() for ax in fig.axes] == ["room", "maze"]
    assert "Learning by demonstration" in fig.texts[0].get_text()  # the suptitle
    keys = {t.get_text() for legend in fig.legends for t in legend.get_texts()}
    assert keys == {
        "rrl, 0 demonstrated",
        "BC + PPO, 0 demonstrated",
        "rrl, 100 demonstrated",
        "BC + PPO, 100 demonstrated",
        "rrl, 300 demonstrated",
        "BC + PPO, 300 demonstrated",
        "wander alone",
    }


def test_steps_to_counts_only_the_learners_own_steps() -> None:
    # During the demonstration the reward is the demonstrator's: not the learner's.
    curve = [0.2, 0.2, 0.2, 0.2, 0.0, 0.0, 0.2, 0.2]
    assert demo.steps_to(curve, 0.2) == 100
    assert demo.steps_to(curve, 0.2, after=200) == 400
    assert demo.steps_to(curve, 0.2, after=250) == 400
    assert demo.steps_to(curve, 0.2, after=300) == 400
    assert demo.steps_to(curve, 0.2, after=301) is None
