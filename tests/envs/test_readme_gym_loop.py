"""The README's gym loop prints what its comment says it prints."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_the_readmes_gym_loop_shows_what_the_readme_says() -> None:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    (loop,) = [b for b in blocks if "print(np.mean(rewards[:100])" in b]
    said = re.search(r"print\(.*\)\s+#\s*(\S+)\s+(\S+)\s+(\d+)", loop)
    assert said is not None
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec("import numpy as np\nimport rrl\n" + loop, {})
    first, last, hits = out.getvalue().split()
    assert f"{float(first):+.2f}" == f"{float(said.group(1)):+.2f}"
    assert f"{float(last):+.2f}" == f"{float(said.group(2)):+.2f}"
    assert int(hits) == int(said.group(3))
    text = " ".join(README.read_text().split())
    assert f"(all {hits} hits fall in them)" in text
