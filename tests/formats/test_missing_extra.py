"""Without the ROS extra, rrl imports and the formats say what to install."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import rrl
from rrl import cli


def test_rrl_imports_without_the_extra() -> None:
    code = (
        "import sys\n"
        "for m in ('mcap', 'mcap_ros2', 'rosbags'): sys.modules[m] = None\n"
        "import rrl, rrl.formats, rrl.live, rrl.cli\n"
        "assert 'rosbags.typesys' not in sys.modules\n"
        "try:\n"
        "    rrl.formats.export_run('nowhere')\n"
        "except rrl.MissingDependency as e:\n"
        "    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "pip install 'rrl[ros]'" in out.stdout and "mcap" in out.stdout


def test_missing_extra_is_a_missing_dependency(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    for m in ("mcap", "mcap.writer", "rosbags", "rosbags.typesys", "rosbags.highlevel"):
        monkeypatch.setitem(sys.modules, m, None)
    with pytest.raises(rrl.MissingDependency, match=r"pip install 'rrl\[ros\]'"):
        rrl.formats.import_bag(tmp_path / "x.mcap", rrl.formats.EXAMPLE_MAPPING)
    assert cli.main(["export", str(tmp_path)]) == 1
    assert "rrl[ros]" in capsys.readouterr().err
