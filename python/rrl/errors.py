"""The exceptions rrl raises. Every one is an :class:`RrlError`; where Python has a
fitting built-in (``ValueError``, ``ArithmeticError``, ``OSError``,
``FileNotFoundError``) the class subclasses it too, so ``except ValueError`` keeps
working. The one exception is :class:`SweepInterrupted`, a
``KeyboardInterrupt`` (Ctrl-C), which ``except Exception`` must not swallow."""

from __future__ import annotations

import errno

__all__ = [
    "BlockedPose",
    "CheckpointError",
    "FileError",
    "InvalidAction",
    "InvalidArena",
    "InvalidConfig",
    "InvalidInput",
    "InvalidRun",
    "InvalidState",
    "MissingArenaFile",
    "MissingDependency",
    "MissingFile",
    "NumericalError",
    "RrlError",
    "RunExists",
    "ShapeMismatch",
    "SweepInterrupted",
    "TooLarge",
]


class RrlError(Exception):
    """Base class of every rrl error."""


class _Reworded(RrlError):
    """An error whose message, when it names an unknown name, gets the closest known
    one (:func:`rrl.suggest.reworded`), whichever layer raised it: Python or Rust."""

    def __init__(self, *args: object) -> None:
        if len(args) == 1 and isinstance(args[0], str):
            from .suggest import reworded

            args = (reworded(args[0])[0],)
        super().__init__(*args)


class InvalidConfig(_Reworded, ValueError):
    """A configuration parameter is unknown, of the wrong type, or out of range.
    The message names the parameter and what it must satisfy; a misspelt name comes
    with the closest valid one."""


class TooLarge(InvalidConfig, MemoryError):
    """Sizes that validate but need more memory than can be had (a network's
    ``n_inputs * n_features``, a ``VecWorld``'s ``num_worlds``, a run's log): refused
    with this error instead of the process aborting. The message names the size."""


class ShapeMismatch(RrlError, ValueError):
    """An array has the wrong length or shape (inputs, or a state key)."""


class InvalidInput(RrlError, ValueError):
    """An input or reward is NaN, infinite, or not a number."""


class InvalidState(RrlError, ValueError):
    """A state handed to ``set_state`` is missing a key, has a wrong dtype, or breaks
    an invariant of MODEL.md §1.1 (weights off their mask, columns not summing to 1, ...)."""


class NumericalError(RrlError, ArithmeticError):
    """A computation overflowed; the step was refused and nothing changed."""


class CheckpointError(RrlError, ValueError):
    """A checkpoint file is truncated, corrupted, of another version or size."""


class InvalidArena(_Reworded, ValueError):
    """An arena file or name that cannot be loaded: a TOML syntax error (the message
    carries the line and column), a missing or bad field (named), an unknown name (with
    the closest shipped one), or a path that does not exist (:class:`MissingArenaFile`)."""

    def __new__(cls, *args: object) -> InvalidArena:
        if cls is InvalidArena and len(args) == 1 and isinstance(args[0], str):
            from .suggest import reworded

            if reworded(args[0])[1]:
                cls = MissingArenaFile
        base = OSError if issubclass(cls, OSError) else ValueError
        return base.__new__(cls, *args)


class InvalidAction(RrlError, ValueError):
    """An action outside MODEL.md §3's ``0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR``."""


class BlockedPose(RrlError, ValueError):
    """A car pose that overlaps a floor obstacle or is not finite."""


class FileError(RrlError, OSError):
    """Reading or writing a file (an arena, a teacher's rules, a checkpoint, a run
    folder) failed; the message names the path. A file that does not exist raises the
    subclass :class:`MissingFile`, also a ``FileNotFoundError``: ``except rrl.FileError``
    catches both, ``except FileNotFoundError`` the missing file only."""


class MissingFile(FileError, FileNotFoundError):
    """A file that does not exist (an arena or teacher file, a checkpoint): a
    :class:`FileError` and a ``FileNotFoundError``; ``errno`` is ``ENOENT``."""

    def __init__(self, *args: object) -> None:
        super().__init__(*args)
        self.errno = errno.ENOENT


class MissingArenaFile(InvalidArena, MissingFile):
    """An arena path that does not exist (``no arena file `...```): an
    :class:`InvalidArena`, as every arena that cannot be loaded, and a
    :class:`MissingFile` (``FileNotFoundError``)."""


class MissingDependency(RrlError, ImportError):
    """An optional package a feature needs is not installed (Ray for ``--backend ray``,
    stable-baselines3 and torch for the deep baselines); the message says what to install."""


class InvalidRun(RrlError, ValueError):
    """A run folder that is not a whole run: half-written, damaged (a file missing,
    truncated or changed since its manifest was written), or holding another run's files
    (metrics of other columns, a network of another size than its config). The message
    names the folder and what is wrong."""


class RunExists(RrlError, FileExistsError):
    """Writing a run would replace something else: a folder holding a different run
    (another config), or files that are not a run's. Pass ``overwrite=True``
    (``--overwrite``) to replace a different run; other files are never removed."""


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by Ctrl-C: every finished run is kept, and running the sweep
    again does the rest. ``done`` and ``total`` count its runs, ``out`` is its folder."""

    def __init__(self, done: int, total: int, out: str) -> None:
        super().__init__(f"{done} of {total} runs done in {out}")
        self.done = done
        self.total = total
        self.out = out
