"""rrl.CarVectorEnv: N cars stepped in Rust equal N CarEnvs stepped alike."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.wrappers import TimeLimit

import rrl

ARENAS = rrl.Arena.names()


def sync_envs(n: int, max_episode_steps: int, **kwargs: Any) -> SyncVectorEnv:
    """``n`` single envs, each truncated by Gymnasium's ``TimeLimit`` (as ``gym.make``)."""
    return SyncVectorEnv(
        [lambda: TimeLimit(rrl.CarEnv(**kwargs), max_episode_steps) for _ in range(n)]
    )


@pytest.mark.parametrize("obs_mode", ["coded", "raw"])
@pytest.mark.parametrize("arena", ARENAS)
def test_native_batch_equals_sync_vector_of_single_envs(arena: str, obs_mode: str) -> None:
    # short episodes, so that autoreset (NEXT_STEP) happens several times
    kw: dict[str, Any] = {
        "arena": arena,
        "obs_mode": obs_mode,
        "max_episode_steps": 13,
        "sonar_noise": 0.01,
    }
    native, sync = rrl.CarVectorEnv(num_envs=3, **kw), sync_envs(3, **kw)
    assert native.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"]
    a, b = native.reset(seed=42), sync.reset(seed=42)
    assert data_equivalence(a, b, exact=True)
    rng = np.random.default_rng(1)
    n_truncated = 0
    for _ in range(60):
        actions = rng.integers(0, 6, size=3)
        a, b = native.step(actions), sync.step(actions)
        assert data_equivalence(a, b, exact=True)
        n_truncated += int(a[3].sum())
    assert n_truncated == 3 * 4


def test_spaces_dtypes_and_metadata() -> None:
    envs = rrl.CarVectorEnv(num_envs=4, arena="lab")
    assert envs.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP
    assert envs.single_action_space == gym.spaces.Discrete(6)
    assert envs.action_space == gym.spaces.MultiDiscrete([6] * 4)
    assert envs.observation_space.shape == (4, 22)
    obs, info = envs.reset(seed=0)
    assert obs in envs.observation_space and obs.dtype == np.float32
    obs, rew, term, trunc, info = envs.step(envs.action_space.sample())
    assert obs in envs.observation_space
    assert rew.dtype == np.float64 and rew.shape == (4,)
    assert term.dtype == np.bool_ and trunc.dtype == np.bool_ and not term.any()
    assert info["pose"].shape == (4, 3) and info["sonar"].shape == (4, 5)
    assert info["_hit"].all()


def test_make_vec_uses_the_native_entry_point() -> None:
    envs = gym.make_vec(
        rrl.ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", arena="corridor"
    )
    assert isinstance(envs.unwrapped, rrl.CarVectorEnv)
    assert envs.unwrapped.max_episode_steps == 2000
    obs, _ = envs.reset(seed=3)
    assert obs.shape == (2, 22)
    short = gym.make_vec(rrl.ENV_ID, num_envs=2, max_episode_steps=4)
    short.reset(seed=0)
    flags = [short.step(np.array([1, 4]))[3].tolist() for _ in range(5)]
    assert flags == [[False, False]] * 3 + [[True, True], [False, False]]


def test_autoreset_next_step_ignores_the_action_and_gives_zero_reward() -> None:
    envs = rrl.CarVectorEnv(num_envs=2, arena="room", max_episode_steps=2)
    envs.reset(seed=9)
    envs.step(np.array([1, 1]))
    _, _, _, trunc, _ = envs.step(np.array([1, 1]))
    assert trunc.all()
    # the reset step: any action (even an invalid one) is ignored
    obs, rew, term, trunc, info = envs.step(np.array([99, 99]))
    assert not trunc.any() and not term.any()
    np.testing.assert_array_equal(rew, 0.0)
    np.testing.assert_array_equal(info["distance_moved"], 0.0)
    single = rrl.CarEnv("room")
    single.reset(seed=9)
    single.step(1)
    single.step(1)
    np.testing.assert_array_equal(obs[0], single.reset()[0])


def test_seeds_and_reset_mask() -> None:
    envs = rrl.CarVectorEnv(num_envs=3, arena="lab")
    a, _ = envs.reset(seed=[5, 6, 7])
    b, _ = envs.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    envs.step(np.array([1, 1, 1]))
    moved = envs.step(np.array([1, 1, 1]))[0]
    c, _ = envs.reset(seed=5, options={"reset_mask": np.array([True, False, False])})
    np.testing.assert_array_equal(c[0], a[0])
    np.testing.assert_array_equal(c[1:], moved[1:])
    with pytest.raises(rrl.ShapeMismatch):
        envs.reset(seed=[1, 2])


def test_invalid_actions_raise_before_any_car_moves() -> None:
    envs = rrl.CarVectorEnv(num_envs=2, arena="lab")
    envs.reset(seed=0)
    before = envs.worlds.info()["pose"]
    with pytest.raises(rrl.InvalidAction):
        envs.step(np.array([1, 6]))
    with pytest.raises(rrl.ShapeMismatch):
        envs.step(np.array([1, 1, 1]))
    np.testing.assert_array_equal(envs.worlds.info()["pose"], before)


def test_render_gives_one_frame_per_car() -> None:
    envs = rrl.CarVectorEnv(num_envs=2, render_mode="rgb_array", render_size=(90, 60))
    envs.reset(seed=0)
    frames = envs.render()
    assert frames is not None and len(frames) == 2
    assert all(f.shape == (60, 90, 3) and f.dtype == np.uint8 for f in frames)


def test_a_wrong_batch_size_is_refused_before_any_world_moves() -> None:
    # `rewards` of the wrong length was refused only after the worlds had moved.
    worlds = rrl.VecWorld(3, "lab", seed=1)
    before = worlds.info()["pose"]
    teacher = rrl.Teacher("3b")
    for kwargs in (
        {"teacher": teacher, "rewards": np.zeros(2)},
        {"teacher": teacher, "rewards": np.zeros(4)},
        {"rewards": np.zeros(3)},
        {"teacher": teacher},
        {"active": [True, False]},
    ):
        with pytest.raises(rrl.RrlError):
            worlds.step(np.array([1, 1, 1]), **kwargs)
        np.testing.assert_array_equal(worlds.info()["pose"], before, err_msg=str(kwargs))
    with pytest.raises(rrl.ShapeMismatch):
        worlds.step(np.array([1, 1]))
    np.testing.assert_array_equal(worlds.info()["pose"], before)


def test_a_refused_step_after_an_episode_end_does_not_reset_the_car_twice() -> None:
    # The autoreset ran before the actions were checked, so the retry reset the car
    # again (another start from its generator).
    def run(fail_once: bool) -> np.ndarray:
        envs = rrl.CarVectorEnv(num_envs=2, arena="room", max_episode_steps=2)
        envs.reset(seed=3)
        envs.step(np.array([1, 1]))
        envs.step(np.array([1, 1]))  # both truncate: the next step resets them
        envs.step(np.array([1, 1]))  # the reset step
        envs.step(np.array([2, 2]))
        envs.step(np.array([2, 2]))  # truncate again: car 0 and 1 reset next
        if fail_once:
            with pytest.raises(rrl.ShapeMismatch):
                envs.step(np.array([1, 1, 1]))
        obs = envs.step(np.array([4, 4]))[0]
        return np.vstack([obs, envs.step(np.array([0, 0]))[0]])

    np.testing.assert_array_equal(run(True), run(False))


@pytest.mark.parametrize("mode", ["coded", "raw"])
def test_observations_written_into_arrays_of_any_memory_order_are_the_same(mode: str) -> None:
    # A Fortran-ordered `out` was filled in memory order, scrambling the rows.
    worlds = rrl.VecWorld(4, "clutter", seed=2)
    worlds.step(np.array([0, 1, 2, 3]))
    width = worlds.n_inputs if mode == "coded" else rrl.N_RAW
    write = worlds.encode if mode == "coded" else worlds.read_raw
    ref = np.empty((4, width), np.float32)
    write(ref)
    for out in (
        np.empty((4, width), np.float32, order="F"),
        np.empty((width, 4), np.float32).T,
        np.empty((4, 2 * width), np.float32)[:, ::2],
    ):
        write(out)
        np.testing.assert_array_equal(out, ref)
    with pytest.raises(rrl.ShapeMismatch):
        write(np.empty((4, width), np.float64))


def test_the_vector_env_checks_its_episode_length_as_it_truncates_itself() -> None:
    from rrl.envs.common import check_max_episode_steps

    check_max_episode_steps(None)
    check_max_episode_steps(1)
    for bad in (0, -3):
        with pytest.raises(rrl.InvalidConfig, match="max_episode_steps"):
            rrl.CarVectorEnv(num_envs=2, max_episode_steps=bad)
