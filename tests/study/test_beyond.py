"""rrl.study.beyond and its tables: the runs it plans, and the targets judged on hand-made
measures whose verdicts are known."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from rrl import arenas
from rrl.study import beyond, beyond_tables


def test_every_setting_runs_every_place_on_report_seeds_only(tmp_path: Path) -> None:
    ts = beyond.tasks(tmp_path, steps=10, seeds=(1000, 1001))
    assert len(ts) == len(beyond.settings()) * 2 * len(beyond.PLACES) * 2
    for t in ts:
        assert t.seed in arenas.REPORT_SEEDS
        arena = t.config["arena"]
        if "/room/" in t.variant:
            assert arena["family"] is None and arena["name"] == "room"
        else:
            assert arena["family"] in arenas.FAMILIES and arena["seed"] == t.seed
    robust = [t for t in ts if t.variant.endswith("/rrl___robust_")]
    assert robust and all(t.config["network"]["n_features"] == 500 for t in robust)
    no_slide = [t for t in ts if "no_sliding" in t.variant]
    assert no_slide and all(t.config["car"]["slide"] is False for t in no_slide)


def _measures(
    reward: float = 0.3, lasting: float = 100.0, forest_reward: float = 0.3
) -> pd.DataFrame:
    rows = []
    for place in beyond.PLACES:
        for seed in (1000, 1001):
            base = {"arena": place, "seed": seed, "wedged": 0.0, "rocking": 0.0, "distance": 50.0}
            rows.append(
                {
                    **base,
                    "method": "random policy",
                    "experiment": "collision",
                    "hit_rate": 0.12,
                    "final_hit": 0.12,
                    "coverage": 0.5,
                    "lasting": np.nan,
                }
            )
            for method, last in (("rrl, `robust`", lasting), ("rrl, `paper`", 100.0)):
                rows.append(
                    {
                        **base,
                        "method": method,
                        "experiment": "collision",
                        "final_hit": 0.0,
                        "coverage": 0.1,
                        "lasting": last,
                        "hit_rate": 0.01,
                    }
                )
                r = forest_reward if place == "forest" else reward
                rows.append(
                    {
                        **base,
                        "method": method,
                        "experiment": "exploration",
                        "last300_reward": r,
                        "coverage": 0.5,
                        "last100_hits": 0,
                    }
                )
    return pd.DataFrame(rows)


def test_targets_met_everywhere_are_reported_met() -> None:
    s = beyond_tables.table(_measures())
    text = beyond_tables.findings(s)
    assert text.count(f"met in {len(beyond.PLACES)} of {len(beyond.PLACES)} places") == len(
        beyond_tables.TARGETS
    )
    assert "not met" not in text
    assert "Why the exploration targets" not in beyond_tables.section(_measures())


def test_a_missed_target_names_its_place_and_explains() -> None:
    m = _measures(forest_reward=0.1)
    text = beyond_tables.findings(beyond_tables.table(m))
    assert "exploration: IQM reward, last 300: met in 5 of 6 places; not in forest." in text
    assert "Why the exploration targets are not reached" in beyond_tables.section(m)
    # room's bar is 0.22, the families' 0.15
    m = _measures(reward=0.2)
    text = beyond_tables.findings(beyond_tables.table(m))
    assert "IQM reward, last 300: met in 5 of 6 places; not in room." in text


def test_rapid_means_within_a_fifth_of_the_papers_lasting_competence() -> None:
    ok = beyond_tables.findings(beyond_tables.table(_measures(lasting=119.0)))
    late = beyond_tables.findings(beyond_tables.table(_measures(lasting=121.0)))
    assert "`robust` 119 against `paper`'s 100 steps, met." in ok
    assert "`robust` 121 against `paper`'s 100 steps, **not met**." in late


def test_collision_counts_runs_below_a_third_of_the_random_rate_in_the_same_arena() -> None:
    m = _measures()
    sel = (m["method"] == "rrl, `robust`") & (m["experiment"] == "collision")
    m.loc[sel & (m["seed"] == 1000), "final_hit"] = 0.05  # above 0.12 / 3
    s = beyond_tables.table(m)
    row = s[(s["method"] == "rrl, `robust`") & (s["experiment"] == "collision")]
    assert (row["below"] == 0.5).all()
