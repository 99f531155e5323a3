"""The ``rrl`` command line: ``rrl run | sweep | plot | reproduce | demo``.

Every command prints what it wrote; ``rrl COMMAND --help`` explains its options.
Configs are the TOML files of ``experiments/`` (or a shipped name: ``collision``,
``exploration``, ``policies``, ``staged``); ``--set section.field=value`` overrides
any field, e.g. ``--set network.alpha=0.2 --set arena.name=lab``.

No command replaces a run silently: the default folders are named for what
distinguishes runs (experiment, preset, seed, steps when not the file's, ``--set``
values), and writing over a folder that holds a different run needs ``--overwrite``.
Errors print one line, ``rrl: ...``, and exit 1; Ctrl-C exits 130.
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Sequence

from ..errors import RrlError, SweepInterrupted
from .parser import parser

__all__ = ["main", "parser"]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rrl`` command."""
    args = parser().parse_args(argv)
    for name in ("steps", "block", "seeds"):
        value = getattr(args, name, None)
        if value is not None and value <= 0:
            print(f"rrl: --{name} must be positive", file=sys.stderr)
            return 2
    try:
        code: int = args.func(args)
    except SweepInterrupted as e:
        again = shlex.join(["rrl", *(sys.argv[1:] if argv is None else argv)])
        print(
            f"rrl: interrupted: {e.done} of {e.total} runs done; resume: {again}", file=sys.stderr
        )
        return 130
    except KeyboardInterrupt:
        print("rrl: interrupted", file=sys.stderr)
        return 130
    except (RrlError, OSError) as e:
        print(f"rrl: {e}", file=sys.stderr)
        return 1
    return code
