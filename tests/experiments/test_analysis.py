"""rrl.analysis on hand-made metrics: each statistic on a case whose answer is known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from rrl import analysis


def frame(**cols: object) -> pd.DataFrame:
    n = len(next(iter(cols.values())))  # type: ignore[arg-type]
    base = {
        "step": np.arange(n),
        "reward": np.zeros(n),
        "r_internal": np.zeros(n),
        "action": np.ones(n, int),
        "hit": np.zeros(n, bool),
        "bumper_front": np.zeros(n, bool),
        "x": np.zeros(n),
        "y": np.zeros(n),
    }
    base.update(cols)  # type: ignore[arg-type]
    return pd.DataFrame(base)


def test_steps_to_competence_is_the_first_clean_window() -> None:
    hit = np.zeros(400, bool)
    hit[:150:5] = True  # a hit every 5th step until 150
    m = frame(hit=hit)
    t = analysis.steps_to_competence(m, rate=0.02, window=100)
    assert t is not None and 145 <= t <= 250
    assert analysis.steps_to_competence(frame(hit=np.ones(300, bool))) is None


def test_departure_step_finds_a_lasting_gap_and_includes_the_last_start() -> None:
    reward = np.full(300, 0.8)
    r_int = np.where(np.arange(300) >= 100, 0.0, 0.8)
    assert analysis.departure_step(
        frame(reward=reward, r_internal=r_int), gap=0.1, window=50
    ) in range(100, 120)
    assert analysis.departure_step(frame(reward=reward, r_internal=reward)) is None
    # A gap that lasts exactly `window` steps at the very end still counts.
    late = np.where(np.arange(300) >= 299, 0.0, 0.8)
    assert analysis.departure_step(frame(reward=reward, r_internal=late), gap=0.1, window=1) == 299


def test_level_off_needs_a_curve_that_moved() -> None:
    rising = np.minimum(np.arange(1000) / 300, 1.0)
    t = analysis.level_off_step(frame(reward=rising), tol=0.1, window=100)
    assert t is not None and 250 <= t <= 400
    assert analysis.level_off_step(frame(reward=np.full(1000, 0.5))) is None


def test_circling_and_dominant_action() -> None:
    m = frame(action=np.array([2] * 190 + [1] * 10))
    assert analysis.dominant_action(m, last=200) == (2, pytest.approx(0.95))
    assert analysis.circling(m)
    assert not analysis.circling(frame(action=np.array([1] * 200)))  # straight is not circling


def test_bump_and_back_up_cycles_are_detected() -> None:
    # forward-hit, reverse, forward-hit, reverse, ...
    actions = np.array([1, 4] * 50)
    front = np.array([True, False] * 50)
    m = frame(action=actions, bumper_front=front, hit=front)
    assert analysis.bump_and_back_up_rate(m, last=100) > 0.9
    # hits followed by no reverse are not cycles
    m2 = frame(action=np.ones(100, int), bumper_front=front, hit=front)
    assert analysis.bump_and_back_up_rate(m2, last=100) == 0.0


def test_room_span_uses_the_longer_side() -> None:
    m = frame(x=np.linspace(0.5, 5.5, 100), y=np.full(100, 2.0))
    assert analysis.room_span(m, ((0.0, 0.0), (6.0, 4.0)), last=100) == pytest.approx(5 / 6)


class _Cells:
    """A 2 m x 1 m arena whose free cells are all but the last column."""

    bounds = ((0.0, 0.0), (2.0, 1.0))

    def free_cells(self, cell: float = 0.5) -> np.ndarray:
        xs, ys = np.meshgrid([0.25, 0.75, 1.25], [0.25, 0.75])
        return np.column_stack([xs.ravel(), ys.ravel()]).astype(np.float32)


def test_coverage_counts_free_cells_visited_by_the_centre() -> None:
    # the centre visits (0.3, 0.3), (0.6, 0.3), (1.8, 0.3): cells (0,0), (1,0) and
    # (3,0), the last one not free -> 2 of 6 free cells
    m = frame(x=np.array([0.3, 0.6, 1.8, 0.3]), y=np.full(4, 0.3))
    assert analysis.coverage(m, _Cells(), last=4) == pytest.approx(2 / 6)
    assert analysis.coverage(m, _Cells(), last=1) == pytest.approx(1 / 6)


@pytest.mark.parametrize(
    ("actions", "expected"),
    [
        ([1, 4] * 100, 1.0),  # SF, SR: rocking in place
        ([2, 5] * 100, 1.0),  # RF, RR retrace each other's arc
        ([1] * 200, 0.0),  # straight ahead
        ([1, 3] * 100, 0.0),  # SF, LR: not each other's inverse, the car creeps away
        ([0, 1, 2] * 66 + [0, 1], 0.0),
        ([1, 4] * 50 + [1] * 100, 0.5),
    ],
)
def test_rocking_index(actions: list[int], expected: float) -> None:
    m = frame(action=np.array(actions))
    assert analysis.rocking_index(m, last=200) == pytest.approx(expected, abs=0.011)


def test_wedged_needs_fifty_hits_in_a_row() -> None:
    hits = np.zeros(600, bool)
    hits[100:149] = True  # 49 in a row
    assert analysis.longest_hit_streak(frame(hit=hits), last=500) == 49
    assert not analysis.wedged(frame(hit=hits))
    hits[300:350] = True
    assert analysis.longest_hit_streak(frame(hit=hits), last=500) == 50
    assert analysis.wedged(frame(hit=hits))


def test_distance_travelled_sums_the_path() -> None:
    m = frame(x=np.array([0.0, 0.3, 0.3, 0.0]), y=np.array([0.0, 0.0, 0.4, 0.4]))
    assert analysis.distance_travelled(m) == pytest.approx(1.0)
    assert analysis.distance_travelled(m, last=1) == pytest.approx(0.3)


def test_lasting_competence_needs_the_hit_rate_to_stay_low_to_the_end() -> None:
    hit = np.zeros(600, bool)
    hit[:100:4] = True  # early hits: below 2% (one hit) from the window 93-192 on
    hit[[350, 352]] = True  # two late hits: 2% until the window 351-450
    m = frame(hit=hit)
    assert analysis.steps_to_competence(m) == 192
    assert analysis.lasting_competence(m) == 450
    hit[590] = True  # the last window holds a hit, but 1% < 2%
    assert analysis.lasting_competence(frame(hit=hit)) == 450
    hit[595:] = True  # 6% at the end: never lastingly competent
    assert analysis.lasting_competence(frame(hit=hit)) is None
