"""`bash dev/test.sh` says what it installs before it installs anything."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "dev" / "test.sh"


def test_the_script_announces_every_install_before_the_first(tmp_path: Path) -> None:
    text = SCRIPT.read_text()
    head, _, rest = text.partition('step "Python tools"')
    assert "pip install" not in head and "pip install" in rest
    (tmp_path / "dev").mkdir()
    (tmp_path / "dev" / "head.sh").write_text(head)
    out = subprocess.run(
        ["bash", str(tmp_path / "dev" / "head.sh")], capture_output=True, text=True, check=True
    ).stdout
    lines = out.splitlines()
    assert lines[0].startswith("dev/test.sh installs into the Python environment of")
    groups = {
        "rrl's dependencies": "numpy>=1.24",
        "test, lint and build tools": "ruff>=0.6",
        "Ray": "ray>=2.9",
        "rrl, built from this folder": "--force-reinstall",
    }
    for group, example in groups.items():
        (line,) = [ln for ln in lines if ln.strip().startswith(group)]
        assert example in line, line
    # every requirement the script installs is in the announcement
    for req in re.findall(r'"([a-z-]+[<>=][^"]*|types-tqdm)"', head):
        assert req in out, req
    # and the installs use the announced lists, nothing else
    for line in rest.splitlines():
        if "pip install" in line and "--force-reinstall" not in line:
            follow = rest[rest.index(line) :].split("\n", 2)
            assert re.search(r'"\$\{(RUNTIME|TOOLS|BACKENDS)\[@\]\}"', "".join(follow[:2])), line
