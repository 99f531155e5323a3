"""rrl.CarEnv / ``rrl/CarSonar-v0``: Gymnasium's contract over every shipped arena."""

from __future__ import annotations

import importlib.util
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rrl

ARENAS = rrl.Arena.names()
OBS_MODES = ("coded", "raw")
# check_env on a gym.make env always warns that it is wrapped (Gymnasium's own
# advice to check env.unwrapped); every other warning is still an error.
WRAPPED = "ignore:.*is different from the unwrapped version"


def rollout(env: gym.Env[Any, Any], seed: int, n: int = 200) -> list[Any]:
    """(obs, reward, terminated, truncated, info) for ``n`` seeded random actions."""
    obs, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    out: list[Any] = [(obs, info)]
    for _ in range(n):
        out.append(env.step(env.action_space.sample()))
    return out


def assert_same(a: Any, b: Any) -> None:
    assert gym.utils.env_checker.data_equivalence(a, b, exact=True)


@pytest.mark.parametrize("obs_mode", OBS_MODES)
@pytest.mark.parametrize("arena", ARENAS)
def test_check_env_passes_on_the_unwrapped_env(arena: str, obs_mode: str) -> None:
    env = gym.make(rrl.ENV_ID, arena=arena, obs_mode=obs_mode)
    check_env(env.unwrapped)


@pytest.mark.filterwarnings(WRAPPED)
@pytest.mark.parametrize("obs_mode", OBS_MODES)
@pytest.mark.parametrize("arena", ARENAS)
def test_check_env_passes_on_gym_make(arena: str, obs_mode: str) -> None:
    check_env(gym.make(rrl.ENV_ID, arena=arena, obs_mode=obs_mode, render_mode="rgb_array"))


@pytest.mark.parametrize("obs_mode", OBS_MODES)
def test_check_env_passes_on_a_directly_built_env(obs_mode: str) -> None:
    check_env(rrl.CarEnv("clutter", obs_mode=obs_mode, render_mode="rgb_array"))


@pytest.mark.parametrize("obs_mode", OBS_MODES)
def test_stable_baselines3_checker_passes(obs_mode: str) -> None:
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3_checker.check_env(rrl.CarEnv("lab", obs_mode=obs_mode), warn=True)


def test_registration() -> None:
    spec = gym.spec(rrl.ENV_ID)
    assert spec.max_episode_steps == 2000
    assert spec.vector_entry_point == "rrl.envs:CarVectorEnv"
    env = gym.make(rrl.ENV_ID)
    assert isinstance(env.unwrapped, rrl.CarEnv)
    assert env.unwrapped.arena.name == "room"
    assert env.observation_space.shape == (22,)
    assert env.action_space == gym.spaces.Discrete(6)


def test_types_are_what_checkers_want() -> None:
    env = gym.make(rrl.ENV_ID, arena="lab")
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == (22,)
    assert set(info) == {"pose", "bumper_front", "bumper_rear", "hit", "sonar", "distance_moved"}
    obs, reward, terminated, truncated, info = env.step(1)
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    assert reward in (0.8, -1.0)
    assert info["pose"].dtype == np.float32 and info["pose"].shape == (3,)
    assert info["sonar"].dtype == np.float32 and info["sonar"].shape == (5,)
    assert type(info["hit"]) is bool


@pytest.mark.parametrize("obs_mode", OBS_MODES)
@pytest.mark.parametrize("arena", ARENAS)
def test_same_seed_same_rollout(arena: str, obs_mode: str) -> None:
    a = rollout(gym.make(rrl.ENV_ID, arena=arena, obs_mode=obs_mode), seed=7)
    b = rollout(gym.make(rrl.ENV_ID, arena=arena, obs_mode=obs_mode), seed=7)
    assert_same(a, b)
    c = rollout(gym.make(rrl.ENV_ID, arena=arena, obs_mode=obs_mode), seed=8)
    assert not gym.utils.env_checker.data_equivalence(a, c)


@pytest.mark.parametrize("arena", ARENAS)
def test_unseeded_reset_continues_the_worlds_generator(arena: str) -> None:
    env = rrl.CarEnv(arena)
    world = rrl.World(arena, seed=5)
    env.reset(seed=5)
    world.reset(5)
    for _ in range(3):
        obs, _ = env.reset()
        world.reset()
        np.testing.assert_array_equal(obs, world.encode())


@pytest.mark.parametrize("arena", ARENAS)
def test_python_env_agrees_with_the_rust_world(arena: str) -> None:
    env = gym.make(rrl.ENV_ID, arena=arena, sonar_noise=0.02, teacher="exploration")
    world = rrl.World(arena, sonar_noise=0.02)
    teacher = rrl.Teacher("exploration")
    obs, info = env.reset(seed=11)
    world.reset(11)
    np.testing.assert_array_equal(obs, world.encode())
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = int(rng.integers(6))
        obs, reward, _, _, info = env.step(a)
        outcome = world.step(a)
        np.testing.assert_array_equal(obs, world.encode())
        assert reward == teacher.reinforcement(a, outcome.reading)
        assert tuple(info["pose"]) == outcome.pose
        assert info["hit"] == outcome.hit


def test_raw_observation_is_the_reading() -> None:
    env = rrl.CarEnv("lab", obs_mode="raw")
    obs, info = env.reset(seed=3)
    assert obs.shape == (7,)
    np.testing.assert_array_equal(obs[2:], info["sonar"])
    high = env.observation_space.high  # type: ignore[attr-defined]
    np.testing.assert_array_equal(high, [1, 1, 3, 3, 3, 3, 3])


def test_keywords_reach_the_world() -> None:
    env = rrl.CarEnv(speed=0.5, sonar_cone_deg=20, units_per_sonar=3, d_max=4.0)
    cfg = env.world.config
    assert cfg["speed"] == 0.5 and cfg["units_per_sonar"] == 3 and cfg["d_max"] == 4.0
    assert all(s["cone_deg"] == 20 and s["d_max"] == 4.0 for s in cfg["sonars"])
    assert env.observation_space.shape == (2 + 5 * 3,)
    check_env(env)


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"sped": 0.5}, rrl.InvalidConfig, "unknown keyword `sped`"),
        ({"speed": 99.0}, rrl.InvalidConfig, "speed"),
        ({"speed": "fast"}, rrl.InvalidConfig, "`speed`: expected a number"),
        ({"units_per_sonar": 1}, rrl.InvalidConfig, "coding.k"),
        ({"sonars": {"top": {}}}, rrl.InvalidConfig, "unknown sonar `top`"),
        ({"sonars": {"up": {"cone": 3}}}, rrl.InvalidConfig, r"sonars\[up\].cone"),
        ({"obs_mode": "pixels"}, rrl.InvalidConfig, "obs_mode"),
        ({"teacher": "policy9"}, rrl.InvalidConfig, "unknown teacher `policy9`"),
        ({"arena": "nowhere"}, rrl.InvalidArena, "unknown arena `nowhere`; shipped arenas: room"),
        ({"arena": "rooom"}, rrl.InvalidArena, "unknown arena `rooom`; did you mean `room`?"),
        ({"arena": "/no/such/room.toml"}, rrl.MissingArenaFile, "no arena file `/no/such/room"),
        ({"teacher": "polcy1"}, rrl.InvalidConfig, "did you mean `policy1`?"),
        ({"teacher": "/no/rules.toml"}, rrl.MissingFile, "no teacher file `/no/rules.toml`"),
        (
            {"teachr": "policy1"},
            rrl.InvalidConfig,
            r"unknown keyword `teachr`; did you mean `teacher`\?",
        ),
        (
            {"sped": 0.5},
            rrl.InvalidConfig,
            r"did you mean `speed`\? \(known: arena, obs_mode, teacher",
        ),
        ({"render_mode": "ansi"}, rrl.InvalidConfig, "render_mode"),
    ],
)
def test_bad_keywords_name_themselves(kwargs: dict[str, Any], exc: type, match: str) -> None:
    with pytest.raises(exc, match=match):
        gym.make(rrl.ENV_ID, **kwargs)


@pytest.mark.parametrize("action", [6, -1, 2.5, "1"])
def test_invalid_action_is_named_and_moves_nothing(action: Any) -> None:
    env = rrl.CarEnv("lab")
    env.reset(seed=0)
    before = env.world.snapshot()
    with pytest.raises(rrl.InvalidAction):
        env.step(action)
    assert env.world.snapshot() == before


@pytest.mark.parametrize(
    ("teacher", "hit_r", "free_r"),
    [("1", -1.0, 0.0), ("2", 0.0, 0.8), ("3A", -0.4, 0.8), ("policy3b", -1.0, 0.8)],
)
def test_teacher_names_pick_the_policy(teacher: str, hit_r: float, free_r: float) -> None:
    env = rrl.CarEnv("corridor", teacher=teacher)
    env.reset(seed=0)
    seen: set[tuple[bool, float]] = set()
    for _ in range(300):
        _, r, _, _, info = env.step(env.action_space.sample())
        seen.add((info["hit"], r))
    assert seen <= {(True, hit_r), (False, free_r)}
    assert (False, free_r) in seen


def test_teacher_from_toml_rules_text_and_file(tmp_path: Any) -> None:
    rules = '[[rules]]\nwhen = { hit = "any" }\nr = -2.0\n[[rules]]\nwhen = "otherwise"\nr = 0.5\n'
    path = tmp_path / "t.toml"
    path.write_text(rules)
    for spec in (rules, str(path), path):
        env = rrl.CarEnv(teacher=spec)
        env.reset(seed=0)
        _, r, *_ = env.step(1)
        assert r in (-2.0, 0.5)


def test_episodes_are_truncated_never_terminated() -> None:
    env = gym.make(rrl.ENV_ID, arena="corridor", max_episode_steps=30)
    env.reset(seed=0)
    for t in range(1, 31):
        _, _, terminated, truncated, _ = env.step(1)  # drives into the wall and stays
        assert terminated is False
        assert truncated is (t == 30)
    # The registered TimeLimit is the only truncation: the env under it never truncates.
    assert isinstance(env, gym.wrappers.TimeLimit) or any(
        isinstance(w, gym.wrappers.TimeLimit) for w in _wrappers(env)
    )
    direct = rrl.CarEnv("corridor")
    direct.reset(seed=0)
    assert not any(direct.step(1)[3] for _ in range(2500))
    limited = gym.wrappers.TimeLimit(rrl.CarEnv("corridor"), max_episode_steps=5)
    limited.reset(seed=0)
    assert [limited.step(1)[3] for _ in range(5)] == [False] * 4 + [True]
    with pytest.raises(rrl.InvalidConfig, match=r"max_episode_steps.*gym\.make|TimeLimit"):
        rrl.CarEnv(max_episode_steps=100)


def _wrappers(env: gym.Env[Any, Any]) -> list[gym.Env[Any, Any]]:
    out = []
    while isinstance(env, gym.Wrapper):
        out.append(env)
        env = env.env
    return out


@pytest.mark.parametrize("arena", ARENAS)
def test_rgb_array_render_is_a_picture(arena: str) -> None:
    env = gym.make(rrl.ENV_ID, arena=arena, render_mode="rgb_array", render_size=(200, 120))
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray)
    assert frame.shape == (120, 200, 3) and frame.dtype == np.uint8
    colours = np.unique(frame.reshape(-1, 3), axis=0)
    assert len(colours) >= 3  # background, walls, car (and rays)
    assert (frame == [210, 40, 40]).all(axis=-1).any(), "the car is drawn"


def test_human_render_needs_matplotlib() -> None:
    if importlib.util.find_spec("matplotlib") is not None:
        pytest.skip("matplotlib is installed")
    assert "human" not in rrl.CarEnv.metadata["render_modes"]
    with pytest.raises(gym.error.DependencyNotInstalled, match="matplotlib"):
        rrl.CarEnv(render_mode="human")


def test_human_render_draws_into_a_matplotlib_figure() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")  # headless: draws without showing or pausing
    import matplotlib.pyplot as plt

    env = rrl.CarEnv("lab", render_mode="human")
    before = len(plt.get_fignums())
    env.reset(seed=0)
    _, _, _, _, _ = env.step(1)
    assert env.render() is None
    assert len(plt.get_fignums()) == before + 1
    env.close()
    assert len(plt.get_fignums()) == before
