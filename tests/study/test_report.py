"""The pieces of ``docs/RESULTS.md``'s text: its Markdown tables (``rrl.study.tables``)
and the settings of the other methods (``rrl.study.text``), read from their configs."""

from __future__ import annotations

import numpy as np
import pandas as pd

from rrl.study import PRESET_NAMES as PRESETS
from rrl.study import tables, text


def test_a_table_is_markdown_with_one_row_per_row() -> None:
    frame = pd.DataFrame({"method": ["rrl", "random"], "hit rate": ["1.0%", "9.5%"]})
    assert tables.markdown(frame).splitlines() == [
        "| method | hit rate |",
        "|---|---|",
        "| rrl | 1.0% |",
        "| random | 9.5% |",
    ]


def test_the_headline_reads_the_censored_median_and_the_iqm_of_each_method() -> None:
    runs = pd.DataFrame(
        {
            "method": ["Q-learning (tabular)"] * 4,
            "experiment": ["collision"] * 4,
            "competence": [100.0, 200.0, 300.0, np.nan],
            "lasting": [np.nan] * 4,
            "final_hit": [0.1, 0.1, 0.1, 0.1],
            "final_reward": [0.5, 0.5, 0.5, 0.5],
            "us_per_step": [10.0, 10.0, 10.0, 10.0],
        }
    )
    m = pd.concat(
        [runs.assign(group="reproduction", preset=p, variant="policy 3B") for p in PRESETS]
    )
    rows = tables.headline(m, runs, "collision")
    assert list(rows["method"]) == [
        *(f"rrl, `{p}` preset" for p in PRESETS),
        "Q-learning (tabular)",
    ]
    q = rows.iloc[-1]
    assert q["steps to competence"] == "250 (3/4 seeds)"  # never counts as latest
    assert q["lasting competence"] == "never (0/4 seeds)"
    assert q["final hit rate"].startswith("10.0% [10.0, 10.0]")


def test_method_notes_list_every_methods_settings() -> None:
    notes = text.method_notes()
    assert "**random policy**: uniformly random actions" in notes
    assert "**Q-learning (tabular)**" in notes and "alpha = 0.3" in notes
    assert "**SARSA(lambda) (tile coding)**" in notes
    assert "**localist code (rrl's rule)**" in notes
    assert "**distributed (backprop actor-critic)**" in notes
    # the deep baselines' configs import without torch: their settings are listed anyway
    assert "**DQN (SB3)**" in notes and "**PPO (SB3)**" in notes
    assert "not available" not in notes
