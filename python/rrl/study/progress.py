"""One progress bar for a whole study (``rrl reproduce``), over its several phases.

Each phase (the variants, the other methods, the arenas beyond the room) tells the bar
of its finished runs through ``on_done(n)``; runs finished by an earlier call count at
once, so a resumed study starts where it stopped. The bar is drawn only on a terminal
(``tqdm`` on stderr); elsewhere (a log, CI) the phases' one-line messages are all.
"""

from __future__ import annotations

import shutil
import sys
from types import TracebackType
from typing import Any

__all__ = ["StudyBar"]


class StudyBar:
    """A count of a study's runs: call it with ``n`` finished runs; :meth:`say` prints a
    line above the bar (or alone, without one). ``show``: draw the bar (default: only
    when stderr is a terminal)."""

    def __init__(self, total: int, *, show: bool | None = None, desc: str = "study") -> None:
        self.total = total
        self.done = 0
        self.shown = sys.stderr.isatty() if show is None else show
        self._bar: Any = None
        if self.shown:
            from tqdm import tqdm

            # The size from shutil, which falls back to 80 x 24 where the terminal reports
            # none (a pty of size 0 x 0: tqdm's own reading then hides the bar).
            size = shutil.get_terminal_size()
            self._bar = tqdm(
                total=total,
                unit="run",
                desc=desc,
                ncols=size.columns,
                nrows=size.lines,
                file=sys.stderr,
            )

    def __call__(self, n: int) -> None:
        self.done += n
        if self._bar is not None:
            self._bar.update(n)

    def say(self, text: str) -> None:
        """``text`` on its own line, above the bar when there is one."""
        if self._bar is not None:
            self._bar.write(text, file=sys.stdout)
        else:
            print(text)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> StudyBar:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
