"""The simulator's bindings: World, VecWorld, Arena, Teacher, Coding, render, errors."""

from __future__ import annotations

import copy
import math
import threading
from pathlib import Path

import numpy as np
import pytest

import rrl
from rrl import _rrl

ARENAS = rrl.Arena.names()


# ---- errors ---------------------------------------------------------------------------


def test_every_sim_error_maps_to_a_named_class() -> None:
    kinds = dict(_rrl._sim_error_kinds())
    assert "RrlError" not in kinds.values(), "a sim error falls back to the base class"
    assert set(kinds.values()) == {
        "InvalidConfig",
        "InvalidAction",
        "InvalidArena",
        "InvalidInput",
        "BlockedPose",
        "ShapeMismatch",
        "FileError",
        "MissingFile",
        "TooLarge",
    }
    for name in kinds.values():
        cls = getattr(rrl, name)
        assert issubclass(cls, rrl.RrlError)
        assert issubclass(cls, OSError if name in ("FileError", "MissingFile") else ValueError)
    assert issubclass(rrl.MissingFile, FileNotFoundError)
    assert issubclass(rrl.MissingFile, rrl.FileError)


VALID = "[[walls]]\npoints = [[0, 0], [6, 0], [6, 4], [0, 4]]\nclosed = true\n"
START = "[[starts]]\nx = 3.0\ny = 2.0\n"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[[walls]\npoints = [[0, 0], [1, 0]]\n", r"line 1, column 9(.|\n)*unclosed array table"),
        ("[[walls]]\nclosed = true\n" + START, "missing field `points`"),
        (VALID + 'layer = "ceiling"\n' + START, r"line 4(.|\n)*unknown variant `ceiling`"),
        (VALID, "need at least one start"),
        (START, "need at least one obstacle"),
        (VALID + "[[starts]]\nx = 0.0\ny = 0.0\n", r"starts\[0\]: \(0, 0\) is inside an obstacle"),
        (VALID + "[[starts]]\nx = 0.1\ny = 2.0\n", r"starts\[0\]: the car does not fit"),
    ],
)
def test_bad_arena_files_are_rejected_with_the_loaders_message(
    tmp_path: Path, text: str, match: str
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(rrl.InvalidArena, match=match) as err:
        rrl.World(path)
    if "fit" not in match:  # raised by the loader: the message names the file
        assert str(path) in str(err.value)
        with pytest.raises(rrl.InvalidArena, match=match):
            rrl.Arena.from_file(path)
    with pytest.raises(rrl.InvalidArena, match=match):
        rrl.CarEnv(arena=str(path))


def test_missing_and_unknown_arenas() -> None:
    with pytest.raises(rrl.FileError, match=r"nope\.toml"):
        rrl.Arena.from_file("/nope.toml")
    with pytest.raises(rrl.InvalidArena, match="known: room, lab, corridor, clutter"):
        rrl.Arena.builtin("nope")
    with pytest.raises(rrl.InvalidArena, match="unknown arena `nope`; shipped arenas: room"):
        rrl.World("nope")
    with pytest.raises(rrl.InvalidArena, match=r"unknown arena `rom`; did you mean `room`\?"):
        rrl.World("rom")
    with pytest.raises(rrl.MissingArenaFile, match=r"^no arena file `/no/such\.toml`$"):
        rrl.World("/no/such.toml")
    with pytest.raises(rrl.InvalidArena, match="got int"):
        rrl.World(3)  # type: ignore[arg-type]


def test_blocked_pose_and_buffers() -> None:
    w = rrl.World("room")
    with pytest.raises(rrl.BlockedPose, match="overlaps"):
        w.set_pose(0.0, 0.0, 0.0)
    with pytest.raises(rrl.BlockedPose, match="not finite"):
        w.set_pose(math.nan, 1.0, 0.0)
    with pytest.raises(rrl.ShapeMismatch):
        w.encode(np.zeros(21, np.float32))
    with pytest.raises(TypeError):
        w.encode(np.zeros(22, np.float64))  # type: ignore[arg-type]
    with pytest.raises(rrl.ShapeMismatch):
        w.encode(np.zeros(44, np.float32)[::2])
    with pytest.raises(rrl.ShapeMismatch):
        w.read_raw(np.zeros(5, np.float32))


# ---- World ----------------------------------------------------------------------------


@pytest.mark.parametrize("arena", ARENAS)
def test_world_same_seed_same_trajectory(arena: str) -> None:
    a, b = rrl.World(arena, seed=4, sonar_noise=0.05), rrl.World(arena, seed=4, sonar_noise=0.05)
    for act in np.random.default_rng(0).integers(0, 6, size=200):
        oa, ob = a.step(act), b.step(act)
        assert oa.pose == ob.pose and oa.reading == ob.reading and oa.hit == ob.hit


@pytest.mark.parametrize("arena", ARENAS)
def test_world_snapshot_restore_round_trip(arena: str) -> None:
    w = rrl.World(arena, seed=4, sonar_noise=0.05, sonar_dropout=0.1)
    actions = np.random.default_rng(1).integers(0, 6, size=100)
    for act in actions[:50]:
        w.step(act)
    snap = w.snapshot()
    assert snap.pose == w.pose and snap.reading == w.reading
    first = [(o.pose, o.reading) for o in (w.step(a) for a in actions[50:])]
    w.restore(snap)
    again = [(o.pose, o.reading) for o in (w.step(a) for a in actions[50:])]
    assert first == again


def test_world_copy_continues_identically() -> None:
    w = rrl.World("clutter", seed=2, sonar_noise=0.1)
    w.step(1)
    c = copy.deepcopy(w)
    for act in [0, 1, 2, 3, 4, 5]:
        assert w.step(act).reading == c.step(act).reading
    with pytest.raises(rrl.RrlError, match="not picklable"):
        copy.copy(w).__reduce__()


def test_world_pose_set_pose_and_outcome() -> None:
    w = rrl.World("room", seed=0)
    r = w.set_pose(3.0, 2.0, 0.0)
    assert w.pose == (3.0, 2.0, 0.0) and not r.hit and r == w.reading
    o = w.step(1)  # straight forward for 1 s at 0.3 m/s
    assert o.pose[0] == pytest.approx(3.3, abs=1e-5) and o.pose[1] == pytest.approx(2.0)
    assert o.distance_moved == pytest.approx(0.3, abs=1e-5)
    assert o.reading.sonar[1] == pytest.approx(6.0 - 3.3 - 0.225, abs=0.02)
    assert o.bumper_front is False and o.hit is False
    w.set_pose(5.6, 2.0, 0.0)
    assert w.step(1).bumper_front


def test_encode_writes_into_the_given_buffer() -> None:
    w = rrl.World("lab", seed=1)
    buf = np.full(22, -1.0, np.float32)
    out = w.encode(buf)
    assert out is buf
    np.testing.assert_array_equal(buf, w.coding.encode(w.reading))
    raw = np.zeros(7, np.float32)
    assert w.read_raw(raw) is raw
    np.testing.assert_array_equal(raw, w.reading.raw())
    np.testing.assert_array_equal(raw[2:], np.float32(w.reading.sonar))


def test_config_keywords_round_trip() -> None:
    w = rrl.World("room", speed=0.5, sonar_noise=0.01, sonars={"up": {"cone_deg": 10.0}})
    cfg = w.config
    assert cfg["speed"] == 0.5
    assert [s["cone_deg"] for s in cfg["sonars"]] == [30.0, 30.0, 30.0, 10.0, 30.0]
    assert cfg["sonars"][3]["layer"] == "tall"
    assert rrl.World("room", **cfg).config == cfg
    assert rrl.validate_car_config(**cfg) == cfg
    assert "sonar_noise" in rrl.car_config_names()
    assert "sonar_cone_deg" not in cfg  # the five sonars disagree: only `sonars` says
    assert cfg["sonar_noise"] == pytest.approx(0.01)


@pytest.mark.parametrize(
    ("kwargs", "sonar_range", "coding_range"),
    [({}, 3.0, 3.0), ({"d_max": 4.0}, 4.0, 4.0), ({"sonar_d_max": 5.0, "d_max": 3.0}, 5.0, 3.0)],
)
def test_d_max_sets_the_coding_and_the_sonars_unless_they_are_given(
    kwargs: dict[str, float], sonar_range: float, coding_range: float
) -> None:
    w = rrl.World("room", **kwargs)
    assert [s["d_max"] for s in w.config["sonars"]] == [sonar_range] * 5
    assert w.coding.d_max == coding_range
    assert w.config["sonar_d_max"] == sonar_range and w.config["d_max"] == coding_range
    assert rrl.World("room", **w.config).config == w.config


# ---- Coding, Teacher, Arena ---------------------------------------------------------


def test_coding_matches_spec_2() -> None:
    c = rrl.Coding()
    assert (c.k, c.d_max, c.n_inputs) == (4, 3.0, 22)
    reading = rrl.Reading(True, False, [0.0, 1.0, 2.0, 3.0, 10.0])
    x = c.encode(reading)
    centres, sigma = np.arange(4) * 1.0, 0.5
    expected = [1.0, 0.0]
    for d in [0.0, 1.0, 2.0, 3.0, 3.0]:
        expected += list(np.exp(-((d - centres) ** 2) / (2 * sigma**2)))
    np.testing.assert_allclose(x, expected, rtol=1e-6)
    assert rrl.Coding(k=3).n_inputs == 17
    with pytest.raises(rrl.InvalidConfig, match=r"coding\.k"):
        rrl.Coding(k=1)


@pytest.mark.parametrize(
    ("name", "action", "hit", "r"),
    [
        ("policy1", 1, True, -1.0),
        ("1", 1, False, 0.0),
        ("2", 1, True, 0.0),
        ("3A", 4, True, -0.4),
        ("3b", 4, False, 0.8),
        ("exploration", 1, False, 0.3),
        ("exploration", 2, False, 0.1),
        ("exploration", 3, False, -0.8),
        ("exploration", 1, True, -1.0),
    ],
)
def test_teacher_policies_of_spec_4(name: str, action: int, hit: bool, r: float) -> None:
    assert rrl.Teacher(name).reinforcement(action, rrl.Reading(bumper_rear=hit)) == r


def test_teacher_rules_round_trip_and_errors() -> None:
    t = rrl.Teacher("exploration")
    assert rrl.Teacher.from_rules(t.rules()) == t
    assert rrl.Teacher.load("policy3b") == rrl.Teacher()
    custom = rrl.Teacher.from_rules(
        [{"when": {"sonar": {"index": 1, "op": "<", "metres": 0.5}}, "r": -0.2}]
    )
    assert custom.reinforcement(1, rrl.Reading(sonar=[3, 0.3, 3, 3, 3])) == -0.2
    assert custom.reinforcement(1, rrl.Reading()) == 0.0
    with pytest.raises(rrl.InvalidConfig, match="rules"):
        rrl.Teacher.from_rules([{"when": {"actions": [9]}, "r": 1.0}])
    with pytest.raises(rrl.InvalidConfig, match="unknown teacher"):
        rrl.Teacher("policy4")
    with pytest.raises(rrl.InvalidAction):
        t.reinforcement(6, rrl.Reading())


@pytest.mark.parametrize("name", ARENAS)
def test_shipped_arenas_load_every_way(name: str, tmp_path: Path) -> None:
    a = rrl.Arena.builtin(name)
    assert a.name == name and a.n_obstacles == len(a.obstacles()) > 0 and a.n_starts > 0
    path = tmp_path / f"{name}.toml"
    path.write_text(rrl.Arena.builtin_source(name))
    assert rrl.Arena.from_file(path) == a == rrl.Arena.load(name) == rrl.Arena.load(path)
    assert rrl.World(a).arena == a


def test_random_arenas_are_seeded() -> None:
    a, b, c = rrl.Arena.random(3), rrl.Arena.random(3), rrl.Arena.random(4, n_boxes=2)
    assert a == b and a != c
    assert a.name == "random-3"
    assert {o["shape"] for o in a.obstacles()} == {"segment", "box", "circle"}
    rrl.CarEnv(arena=a).reset(seed=0)
    with pytest.raises(rrl.InvalidConfig, match="width"):
        rrl.Arena.random(0, width=0.1)
    with pytest.raises(rrl.InvalidConfig, match="n_boxes: placed only"):
        rrl.Arena.random(0, width=1, height=1, box_size=(0.5, 0.8), clear_radius=0.5)


@pytest.mark.parametrize("name", ARENAS)
def test_free_cells_are_float32_centres_of_unblocked_cells(name: str) -> None:
    a = rrl.Arena.builtin(name)
    cells = a.free_cells()
    assert cells.dtype == np.float32 and cells.ndim == 2 and cells.shape[1] == 2
    (x0, y0), (nx, ny) = a.cell_grid()
    assert 0 < len(cells) <= nx * ny
    assert not any(a.point_blocked(float(x), float(y)) for x, y in cells)
    indices = a.free_cell_indices()
    assert indices.dtype == np.int64 and list(indices) == sorted(indices)
    assert [a.cell_of(float(x), float(y)) for x, y in cells] == list(indices)
    assert (x0, y0) == a.bounds[0]


def test_free_cells_of_room_and_cell_indexing() -> None:
    room = rrl.Arena.builtin("room")
    assert room.free_cells(0.5).shape == (96, 2)
    assert room.free_cells(cell=1.0).shape == (24, 2)
    assert room.cell_grid(0.5) == ((0.0, 0.0), (12, 8))
    assert room.cell_of(5.9, 0.1) == 11 and room.cell_of(0.1, 0.6) == 12
    assert room.cell_of(6.5, 1.0) is None


@pytest.mark.parametrize("cell", [0.0, -1.0, math.nan, math.inf, 1e-5])
def test_bad_cell_sizes_name_cell(cell: float) -> None:
    room = rrl.Arena.builtin("room")
    with pytest.raises(rrl.InvalidConfig, match="cell"):
        room.free_cells(cell)
    with pytest.raises(rrl.InvalidConfig, match="cell"):
        room.cell_of(1.0, 1.0, cell)


# ---- VecWorld and render ----------------------------------------------------------


def test_vec_world_equals_single_worlds() -> None:
    vw = rrl.VecWorld(3, "lab", seed=10)
    singles = [rrl.World("lab", seed=10 + i) for i in range(3)]
    obs = np.zeros((3, 22), np.float32)
    rewards = np.zeros(3)
    teacher = rrl.Teacher()
    for t in range(40):
        actions = np.array([t % 6, (t + 1) % 6, (5 * t) % 6])
        vw.step(actions, None, teacher, rewards)
        vw.encode(obs)
        for i, w in enumerate(singles):
            o = w.step(int(actions[i]))
            np.testing.assert_array_equal(obs[i], w.encode())
            assert rewards[i] == teacher.reinforcement(int(actions[i]), o.reading)
            assert tuple(vw.info()["pose"][i]) == o.pose
    assert vw.world(2).pose == singles[2].pose


def test_vec_world_steps_release_the_gil() -> None:
    # Two threads stepping two VecWorlds: it must neither deadlock nor corrupt state.
    worlds = [rrl.VecWorld(8, "clutter", seed=s) for s in (0, 0)]

    def run(vw: rrl.VecWorld) -> None:
        for t in range(200):
            vw.step(np.full(8, t % 6))

    threads = [threading.Thread(target=run, args=(vw,)) for vw in worlds]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    np.testing.assert_array_equal(worlds[0].info()["pose"], worlds[1].info()["pose"])


def test_render_draws_room_car_and_rays() -> None:
    w = rrl.World("lab", seed=0)
    img = rrl.render(w, 300, 200)
    assert img.shape == (200, 300, 3) and img.dtype == np.uint8
    assert (img == 0).all(axis=-1).any(), "walls"
    assert (img == [210, 40, 40]).all(axis=-1).any(), "car"
    assert (img == [40, 170, 60]).all(axis=-1).any(), "sonar rays"
    vimg = rrl.render(rrl.VecWorld(2, "lab", seed=0), 300, 200, index=0)
    np.testing.assert_array_equal(img, vimg)
    with pytest.raises(rrl.InvalidConfig, match="image size"):
        rrl.render(w, 0, 10)


def test_teacher_toml_errors_are_invalid_config_naming_the_rules() -> None:
    # They were raised as InvalidArena ("arena file: ...").
    with pytest.raises(rrl.InvalidConfig, match=r"teacher rules: .*line 1") as e:
        rrl.Teacher.from_toml("[[rules]\nr = 1")
    assert not isinstance(e.value, rrl.InvalidArena)


def test_teacher_rules_beyond_the_networks_reward_bound_are_refused_by_name() -> None:
    for r in (-1e7, 2e6, 1e300):
        with pytest.raises(rrl.InvalidConfig, match=r"rules\[1\]\.r"):
            rrl.Teacher.from_rules(
                [{"when": {"hit": "front"}, "r": 0.5}, {"when": {"hit": "any"}, "r": r}]
            )


def test_seeds_and_indices_of_the_wrong_type_or_range_are_named_errors() -> None:
    # pyo3's typed arguments raised TypeError or OverflowError, not rrl errors.
    for make in (
        lambda: rrl.World(seed=2.5),  # type: ignore[arg-type]
        lambda: rrl.World(seed=-1),
        lambda: rrl.World().reset(seed=2**64),
        lambda: rrl.VecWorld(2, seed=-3),
        lambda: rrl.VecWorld(2.5),  # type: ignore[arg-type]
        lambda: rrl.VecWorld(2).reset(seed="1"),  # type: ignore[arg-type]
    ):
        with pytest.raises(rrl.InvalidConfig):
            make()
    worlds = rrl.VecWorld(2)
    for bad in (-1, 2, 2**70, 1.0):
        with pytest.raises(rrl.ShapeMismatch):
            worlds.reset_world(bad)  # type: ignore[arg-type]
        with pytest.raises(rrl.ShapeMismatch):
            worlds.world(bad)  # type: ignore[arg-type]
    assert rrl.World(seed=np.uint64(2**63)).seed == 2**63
