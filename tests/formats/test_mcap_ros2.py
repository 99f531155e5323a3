"""``rrl export`` writes a run as ROS 2 messages in MCAP, which both pure-Python readers
(mcap-ros2-support and rosbags) read back message by message; ``rrl import`` reads
bags and MCAP files through a mapping, and refuses a mapping the bag does not fit."""

from __future__ import annotations

import json
import math
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import cli
from rrl.formats import EXAMPLE_MAPPING, FOXGLOVE_LAYOUT, TOPICS, export_run, import_bag

pytest.importorskip("mcap")
pytest.importorskip("mcap_ros2")
pytest.importorskip("rosbags")

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

STEPS = 120
SONARS = tuple(rrl.SONAR_NAMES)


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> tuple[rrl.Run, Path]:
    folder = tmp_path_factory.mktemp("export") / "run"
    r = rrl.run("exploration", seed=5, steps=STEPS, car__step_duration=0.5)
    r.save(folder)
    return rrl.load(folder), export_run(folder)


def _mcap_messages(path: Path) -> dict[str, list[tuple[int, Any]]]:
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            assert schema.name == TOPICS[channel.topic]
            out[channel.topic].append((message.log_time, decoded))
    return out


def _stamp_ns(header: Any) -> int:
    return int(header.stamp.sec) * 10**9 + int(header.stamp.nanosec)


def _check(run: rrl.Run, msgs: dict[str, list[tuple[int, Any]]]) -> None:
    """Every message against the run's metrics and car configuration."""
    m, car = run.metrics, run.world().config
    period_ns = round(car["step_duration"] * 1e9)
    assert period_ns == 500_000_000  # read from the run's config, not assumed
    assert Counter({t: len(v) for t, v in msgs.items()}) == Counter(
        {t: (1 if t in ("/tf_static", "/arena") else STEPS) for t in TOPICS}
    )
    ((t0, arena),) = msgs["/arena"]
    assert t0 == 0 and len(arena.markers) == len(run.world().arena.obstacles())
    assert {mk.header.frame_id for mk in arena.markers} == {"odom"}
    ((t0, static),) = msgs["/tf_static"]
    assert t0 == 0
    frames = {tf.child_frame_id: tf for tf in static.transforms}
    assert set(frames) == {f"sonar_{s}" for s in SONARS}
    for s, sc in zip(SONARS, car["sonars"], strict=True):
        tf = frames[f"sonar_{s}"]
        assert tf.header.frame_id == "base_link"
        assert (tf.transform.translation.x, tf.transform.translation.y) == pytest.approx(
            (sc["mount_x"], sc["mount_y"])
        )
        q, yaw = tf.transform.rotation, math.radians(sc["mount_deg"])
        assert (q.x, q.y, q.z, q.w) == pytest.approx((0, 0, math.sin(yaw / 2), math.cos(yaw / 2)))
    for k in range(STEPS):
        before, after = k * period_ns, (k + 1) * period_ns
        t, action = msgs["/rrl/action"][k]
        assert (t, action.data) == (before, m.action[k])
        assert msgs["/rrl/action_name"][k][1].data == rrl.ACTION_NAMES[m.action[k]]
        t, cmd = msgs["/cmd_vel"][k]
        assert t == before and math.copysign(1, cmd.linear.x) == (1 if m.action[k] < 3 else -1)
        t, r_int = msgs["/rrl/r_internal"][k]
        assert t == before and r_int.data == np.float32(m.r_internal[k])
        t, reward = msgs["/rrl/reward"][k]
        assert t == after and reward.data == np.float32(m.reward[k])
        t, tfm = msgs["/tf"][k]
        (odom_base,) = tfm.transforms
        assert t == after == _stamp_ns(odom_base.header)
        assert (odom_base.header.frame_id, odom_base.child_frame_id) == ("odom", "base_link")
        assert odom_base.transform.translation.x == np.float32(m.x[k])
        assert odom_base.transform.translation.y == np.float32(m.y[k])
        q = odom_base.transform.rotation
        assert 2 * math.atan2(q.z, q.w) == pytest.approx(float(m.heading[k]), abs=1e-6)
        t, odom = msgs["/odom"][k]
        assert t == after and odom.pose.pose.position.x == np.float32(m.x[k])
        for s, sc in zip(SONARS, car["sonars"], strict=True):
            t, rng = msgs[f"/sonar/{s}"][k]
            assert t == after == _stamp_ns(rng.header)
            assert rng.header.frame_id == f"sonar_{s}"
            assert rng.radiation_type == 0  # ULTRASOUND
            assert rng.field_of_view == np.float32(math.radians(sc["cone_deg"]))
            assert (rng.min_range, rng.max_range) == (
                np.float32(sc["d_min"]),
                np.float32(sc["d_max"]),
            )
            assert rng.range == m[f"sonar_{s}"][k]
        t, cones = msgs["/sonar/cones"][k]
        assert t == after and [mk.id for mk in cones.markers] == list(range(5))
        for s, mk in zip(SONARS, cones.markers, strict=True):
            assert mk.header.frame_id == f"sonar_{s}" and mk.ns == "sonar" and mk.type == 11
            rim = max(math.hypot(p.x, p.y) for p in mk.points)
            assert rim == pytest.approx(float(m[f"sonar_{s}"][k]), rel=1e-6)
        for b in ("front", "rear"):
            t, pressed = msgs[f"/bumper/{b}"][k]
            assert t == after and pressed.data == bool(m[f"bumper_{b}"][k])
        assert msgs["/rrl/hit"][k][1].data == bool(m.hit[k])


def test_export_reads_back_with_mcap_ros2(exported: tuple[rrl.Run, Path]) -> None:
    run, path = exported
    assert path.name == "run.mcap" and path.with_suffix("").is_dir()  # beside the run
    _check(run, _mcap_messages(path))


def test_export_reads_back_with_rosbags(exported: tuple[rrl.Run, Path]) -> None:
    run, path = exported
    msgs: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    with AnyReader([path]) as reader:
        for conn, t, raw in reader.messages():
            msgs[conn.topic].append((t, reader.deserialize(raw, conn.msgtype)))
    _check(run, msgs)


def test_export_carries_the_run_config(exported: tuple[rrl.Run, Path]) -> None:
    _, path = exported
    with open(path, "rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    assert meta["rrl"]["seed"] == "5" and meta["rrl"]["control_period_s"] == "0.5"
    assert json.loads(meta["rrl"]["config_json"])["steps"] == STEPS


def test_foxglove_layout_names_exported_topics() -> None:
    layout = json.loads(FOXGLOVE_LAYOUT.read_text())
    panels = layout["configById"]
    assert {p.split("!")[0] for p in panels} >= {"3D", "Plot"}
    three_d = next(v for k, v in panels.items() if k.startswith("3D!"))
    assert three_d["followTf"] == "base_link"
    assert {"/sonar/cones", "/arena", "/odom"} <= set(three_d["topics"])
    assert set(three_d["topics"]) <= set(TOPICS)
    paths = [p["value"] for v in panels.values() for p in v.get("paths", [])]
    assert "/rrl/reward.data" in paths and "/rrl/r_internal.data" in paths
    assert all(p.split(".")[0] in TOPICS for p in paths)


def test_an_export_imports_back_as_a_drive(exported: tuple[rrl.Run, Path], tmp_path: Path) -> None:
    run, path = exported
    out = tmp_path / "drive.parquet"
    drive = import_bag(path, EXAMPLE_MAPPING, out)
    assert drive.equals(pd.read_parquet(out))
    m = run.metrics
    # Row i is command k = i + 1 with what was sensed before it: the outcome of step k - 1.
    assert len(drive) == STEPS - 1
    assert drive.attrs["skipped"] == {"stops": 0, "before_sensors": 1}
    np.testing.assert_array_equal(drive.action, m.action[1:])
    for c in [*(f"sonar_{s}" for s in SONARS), "bumper_front", "bumper_rear"]:
        np.testing.assert_array_equal(drive[c], m[c][:-1], err_msg=c)
        assert drive[c].dtype == m[c].dtype
    np.testing.assert_allclose(drive.time, 0.5 * np.arange(len(drive)))


def _robot_bag(path: Path, storage: Any) -> None:
    """A small recording of a made-up robot: its own topic names, Range with REP 117
    infinities, a Float32 sonar, Bool bumpers, TwistStamped commands with a stop."""
    ts = get_typestore(Stores.ROS2_HUMBLE)
    t = ts.types
    time = t["builtin_interfaces/msg/Time"]

    def header(ns: int, frame: str) -> Any:
        return t["std_msgs/msg/Header"](
            stamp=time(sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame
        )

    def rng(ns: int, value: float) -> Any:
        return t["sensor_msgs/msg/Range"](
            header=header(ns, "s"),
            radiation_type=0,
            field_of_view=0.5,
            min_range=0.1,
            max_range=4.0,
            range=value,
        )

    def cmd(ns: int, vx: float, wz: float) -> Any:
        v3 = t["geometry_msgs/msg/Vector3"]
        return t["geometry_msgs/msg/TwistStamped"](
            header=header(ns, "base"),
            twist=t["geometry_msgs/msg/Twist"](
                linear=v3(x=vx, y=0.0, z=0.0), angular=v3(x=0.0, y=0.0, z=wz)
            ),
        )

    with Writer(path, version=9, storage_plugin=storage) as w:
        conns = {
            name: w.add_connection(name, typ, typestore=ts)
            for name, typ in (
                ("/us/l", "sensor_msgs/msg/Range"),
                ("/us/f", "sensor_msgs/msg/Range"),
                ("/us/r", "sensor_msgs/msg/Range"),
                ("/us/back", "std_msgs/msg/Float32"),
                ("/bump/f", "std_msgs/msg/Bool"),
                ("/bump/r", "std_msgs/msg/Bool"),
                ("/cmd", "geometry_msgs/msg/TwistStamped"),
            )
        }

        def put(topic: str, ns: int, msg: Any) -> None:
            w.write(conns[topic], ns, ts.serialize_cdr(msg, conns[topic].msgtype))

        s = 10**9
        put("/cmd", 0, cmd(0, 0.2, 0.0))  # before any sensor: left out
        for i, (left, f, r) in enumerate(
            [(1.0, math.inf, 0.5), (1.1, 2.0, -math.inf), (1.2, 1.5, 0.4)]
        ):
            ns = (i + 1) * s
            put("/us/l", ns, rng(ns, left))
            put("/us/f", ns, rng(ns, f))
            put("/us/r", ns, rng(ns, r))
            put("/us/back", ns, t["std_msgs/msg/Float32"](data=2.5 - i))
            put("/bump/f", ns, t["std_msgs/msg/Bool"](data=i == 2))
            put("/bump/r", ns, t["std_msgs/msg/Bool"](data=False))
        put("/cmd", 1 * s + 10, cmd(1 * s + 10, 0.3, 0.45))  # left forward
        put("/cmd", 2 * s + 10, cmd(2 * s + 10, 0.0, 0.4))  # a stop: left out
        put("/cmd", 2 * s + 20, cmd(2 * s + 20, -0.25, 0.5))  # right reverse (turns ccw)
        put("/cmd", 3 * s + 10, cmd(3 * s + 10, 0.3, -0.05))  # straight forward
        put("/cmd", 3 * s + 20, cmd(3 * s + 20, -0.3, -0.4))  # left reverse


ROBOT_MAPPING = """
[sonar]
left = "/us/l"
forward = "/us/f"
right = { topic = "/us/r", field = "range" }
up = { constant = 4.0 }
rear = "/us/back"

[bumper]
front = "/bump/f"
rear = "/bump/r"

[command]
topic = "/cmd"
speed = 0.3
yaw_rate = 0.45

[range]
d_min = 0.1
d_max = 4.0
"""


@pytest.mark.parametrize("storage", ["SQLITE3", "MCAP"])
def test_import_a_robot_bag(tmp_path: Path, storage: str) -> None:
    bag = tmp_path / "bag"
    _robot_bag(bag, getattr(StoragePlugin, storage))
    mapping = tmp_path / "robot.toml"
    mapping.write_text(ROBOT_MAPPING)
    drive = import_bag(bag, mapping)
    assert list(drive.columns) == list(rrl.formats.DRIVE_COLUMNS)
    assert [rrl.ACTION_NAMES[a] for a in drive.action] == ["LF", "RR", "SF", "LR"]
    assert drive.attrs["skipped"] == {"stops": 1, "before_sensors": 1}
    np.testing.assert_allclose(drive.sonar_left, [1.0, 1.1, 1.2, 1.2])
    np.testing.assert_allclose(drive.sonar_forward, [4.0, 2.0, 1.5, 1.5])  # +inf: no echo
    np.testing.assert_allclose(drive.sonar_right, [0.5, 0.1, 0.4, 0.4])  # -inf: too close
    np.testing.assert_allclose(drive.sonar_up, 4.0)
    np.testing.assert_allclose(drive.sonar_rear, [2.5, 1.5, 0.5, 0.5])
    assert list(drive.bumper_front) == [False, False, True, True]
    np.testing.assert_allclose(drive.time, [0.0, 1.00000001, 2.0, 2.00000001])


def test_a_mapping_the_bag_does_not_fit_is_refused(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    _robot_bag(bag, StoragePlugin.SQLITE3)
    mapping = tmp_path / "m.toml"
    mapping.write_text(ROBOT_MAPPING.replace('"/us/l"', '"/sonar/left"'))
    with pytest.raises(rrl.InvalidConfig, match=r"no topic /sonar/left \(mapped to sonar.left\)"):
        import_bag(bag, mapping)
    mapping.write_text(ROBOT_MAPPING.replace('rear = "/us/back"\n', ""))
    with pytest.raises(rrl.InvalidConfig, match=r"no source for sonar\.rear"):
        import_bag(bag, mapping)
    mapping.write_text(ROBOT_MAPPING.replace("[range]", "[range]\nd_maxx = 3"))
    with pytest.raises(rrl.InvalidConfig, match=r"unknown key.*d_maxx"):
        import_bag(bag, mapping)
    mapping.write_text(ROBOT_MAPPING.replace('topic = "/cmd"', 'topic = "/us/back"'))
    with pytest.raises(rrl.InvalidConfig, match="/us/back is std_msgs/msg/Float32, not one of"):
        import_bag(bag, mapping)
    with pytest.raises(rrl.FileError, match="does not exist"):
        import_bag(tmp_path / "nothing.mcap", EXAMPLE_MAPPING)


def test_cli_export_and_import(
    exported: tuple[rrl.Run, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, path = exported
    out = tmp_path / "again.mcap"
    assert cli.main(["export", str(path.with_suffix("")), "--format", "mcap", "-o", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    assert out.read_bytes() == path.read_bytes()  # deterministic
    drive = tmp_path / "d.parquet"
    assert cli.main(["import", str(out), "--map", str(EXAMPLE_MAPPING), "-o", str(drive)]) == 0
    assert f"{STEPS - 1} steps" in capsys.readouterr().out
    mapping = tmp_path / "bad.toml"
    mapping.write_text(EXAMPLE_MAPPING.read_text().replace("/cmd_vel", "/cmd_vel_nav"))
    assert cli.main(["import", str(out), "--map", str(mapping), "-o", str(drive)]) == 1
    assert "no topic /cmd_vel_nav (mapped to command)" in capsys.readouterr().err
