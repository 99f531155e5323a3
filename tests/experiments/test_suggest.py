"""A misspelt name is answered with the closest known one, in the same words everywhere
(rrl.suggest), and a missing file is a FileNotFoundError."""

from __future__ import annotations

import errno
import pickle
from pathlib import Path

import pytest

import rrl
from rrl import cli
from rrl.experiment import load_config
from rrl.suggest import closest, unknown


def test_closest_and_unknown() -> None:
    assert closest("teachr", ["arena", "teacher", "speed"]) == "teacher"
    assert closest("ROBST", ["paper", "robust"]) == "robust"
    assert closest("zzzz", ["paper", "robust"]) is None
    assert unknown("arena", "rooom", ["room", "lab"]) == (
        "unknown arena `rooom`; did you mean `room`? (known: room, lab)"
    )
    assert unknown("preset", "zz", ["paper"], known_label="presets") == (
        "unknown preset `zz`; presets: paper"
    )


def test_a_misspelt_key_in_a_toml_file_gets_a_suggestion(tmp_path: Path) -> None:
    path = tmp_path / "typo.toml"
    path.write_text("stpes = 10\n[network]\nalpah = 0.2\n[car]\nsped = 0.3\n")
    with pytest.raises(rrl.InvalidConfig) as err:
        load_config(path)
    text = str(err.value)
    assert "Extra inputs" not in text
    assert "unknown field `network.alpah`; did you mean `alpha`?; `network` has: " in text
    assert "unknown field `stpes`; did you mean `steps`?; top-level fields: " in text
    assert "unknown field `car.sped`; did you mean `speed`?" in text


def test_a_misspelt_key_in_a_stage_names_the_stage_fields() -> None:
    stage = {"policy": "policy1", "until": "forever", "untill": 3}
    with pytest.raises(rrl.InvalidConfig, match=r"did you mean `until`\?; `teacher.stages.0` has"):
        load_config({"teacher": {"stages": [stage]}})


def test_set_presets_families_and_teachers_suggest() -> None:
    with pytest.raises(rrl.InvalidConfig, match=r"unknown field `network.alpah`; did you mean"):
        load_config(None, network__alpah=0.2)
    with pytest.raises(
        rrl.InvalidConfig, match=r"unknown section `netwrok`; did you mean `network`"
    ):
        load_config(None, netwrok__alpha=0.2)
    with pytest.raises(rrl.InvalidConfig, match=r"unknown preset `robst`; did you mean `robust`"):
        load_config(None, preset="robst")
    with pytest.raises(rrl.InvalidConfig, match=r"unknown preset `robst`; did you mean `robust`"):
        load_config({"preset": "robst"})
    with pytest.raises(rrl.InvalidConfig, match=r"family `maz`; did you mean `maze`"):
        load_config({"arena": {"family": "maz", "seed": 1}})
    with pytest.raises(
        rrl.InvalidConfig, match=r"unknown teacher `polcy2`; did you mean `policy2`"
    ):
        rrl.run({"teacher": {"policy": "polcy2"}, "steps": 3})


def test_arena_names_and_paths_in_a_config() -> None:
    with pytest.raises(rrl.InvalidArena, match=r"unknown arena `lba`; did you mean `lab`"):
        rrl.run({"arena": {"name": "lba"}, "steps": 3})
    with pytest.raises(rrl.MissingFile, match=r"no arena file `/no/such/arena\.toml`"):
        rrl.run({"arena": {"name": "/no/such/arena.toml"}, "steps": 3})


def test_the_cli_prints_the_suggestion(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["run", "collision", "--steps", "3", "--set", "network.alpah=0.2"]) == 1
    assert "did you mean `alpha`?" in capsys.readouterr().err
    assert cli.main(["run", "collision", "--steps", "3", "--preset", "papr"]) == 1
    assert "did you mean `paper`?" in capsys.readouterr().err


def test_the_rust_bindings_messages_get_the_suggestion_too() -> None:
    # Raised by rrl._rrl, reworded where the exception is made (rrl.errors)
    with pytest.raises(
        rrl.InvalidConfig, match=r"unknown parameter `alhpa`; did you mean `alpha`\?"
    ):
        rrl.Network(alhpa=0.1)  # type: ignore[call-arg]
    with pytest.raises(rrl.InvalidConfig, match=r"unknown keyword `sped`; did you mean `speed`\?"):
        rrl.World("room", 0, sped=0.3)
    with pytest.raises(rrl.InvalidConfig, match=r"did you mean `policy3b`\? \(known: policy1"):
        rrl.Teacher.load("polcy3b")
    with pytest.raises(rrl.InvalidArena, match=r"did you mean `lab`\? \(known: room, lab"):
        rrl.Arena.builtin("lba")
    with pytest.raises(rrl.InvalidArena, match=r"family `maz`; did you mean `maze`\?"):
        rrl.arenas.family("maz", 1)
    with pytest.raises(FileNotFoundError, match=r"no arena file `/no/arena\.toml`") as err:
        rrl.World("/no/arena.toml")
    assert isinstance(err.value, rrl.InvalidArena) and err.value.errno == errno.ENOENT
    # a message without an unknown name is left as it is, and rewording is idempotent
    assert str(rrl.InvalidConfig("`alpha`: must be finite")) == "`alpha`: must be finite"
    once = str(rrl.InvalidConfig("unknown parameter `mu2`; expected one of: mu, tau"))
    assert once == "unknown parameter `mu2`; did you mean `mu`? (known: mu, tau)"
    assert str(rrl.InvalidConfig(once)) == once
    for e in (rrl.InvalidConfig(once), rrl.MissingArenaFile("no arena file `x.toml`")):
        again = pickle.loads(pickle.dumps(e))
        assert type(again) is type(e) and str(again) == str(e)


def test_a_missing_file_is_a_file_not_found_error_and_a_file_error(tmp_path: Path) -> None:
    for load in (rrl.Network.load, rrl.Arena.from_file):
        with pytest.raises(FileNotFoundError) as err:
            load(str(tmp_path / "nope"))
        assert isinstance(err.value, rrl.FileError) and isinstance(err.value, rrl.MissingFile)
        assert err.value.errno == errno.ENOENT
        assert type(pickle.loads(pickle.dumps(err.value))) is rrl.MissingFile
    other = rrl.FileError("cannot write run folder x: Permission denied (os error 13)")
    assert type(other) is rrl.FileError and not isinstance(other, FileNotFoundError)
    assert issubclass(rrl.MissingFile, rrl.FileError) and issubclass(rrl.MissingFile, OSError)
