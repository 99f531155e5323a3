"""What the README says the gym loop shows and lasting_competence returns holds."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def _run_snippet(marker: str, prelude: str = "") -> tuple[str, str]:
    """The README's one Python block holding ``marker``, and what it prints when run."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    (snippet,) = [b for b in blocks if marker in b]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(prelude + snippet, {})
    return snippet, out.getvalue()


def test_the_readmes_gym_loop_shows_what_the_readme_says() -> None:
    loop, printed = _run_snippet("print(np.mean(rewards[:100])", "import numpy as np\nimport rrl\n")
    said = re.search(r"print\(.*\)\s+#\s*(\S+)\s+(\S+)\s+(\d+)", loop)
    assert said is not None
    first, last, hits = printed.split()
    assert f"{float(first):+.2f}" == f"{float(said.group(1)):+.2f}"
    assert f"{float(last):+.2f}" == f"{float(said.group(2)):+.2f}"
    assert int(hits) == int(said.group(3))
    text = " ".join(README.read_text().split())
    assert f"(all {hits} hits fall in them)" in text


def test_lasting_competence_is_what_the_readme_says() -> None:
    import numpy as np
    import pandas as pd

    from rrl import analysis

    def metrics(hit_steps: list[int], steps: int = 400) -> pd.DataFrame:
        hit = np.zeros(steps, dtype=bool)
        hit[hit_steps] = True
        return pd.DataFrame({"step": np.arange(steps), "hit": hit})

    text = " ".join(README.read_text().split())
    assert "stays below 2% (at most one hit in any 100 steps)" in text
    assert "99 is the least it can be" in text
    assert analysis.lasting_competence(metrics([])) == 99  # the first window ends at 99
    assert analysis.lasting_competence(metrics([50])) == 99  # one hit in 100: below 2%
    # two hits within 100 steps (at 150 and 160): the rate stays below 2% only from the
    # step where the window no longer holds both, 150 + 100
    assert analysis.lasting_competence(metrics([150, 160])) == 250
    assert analysis.lasting_competence(metrics([398, 399])) is None  # does not end so


def test_the_readmes_demonstration_snippet_prints_what_it_says() -> None:
    snippet, printed = _run_snippet("demonstration__source")
    said = re.search(r"print\(.*\)\s+#\s*(\d+):", snippet)
    assert said is not None
    assert printed.split() == [said.group(1)]
