"""The session files of a batch (``evaluate --record``): every trial's file is named before the first
trial runs, every name is checked free then, and when the batch stops the files of the trials it does
not keep are removed, so that the folder holds a finished session for exactly the runs reported.

A trial's file is ``<task>-<strategy>[-<teacher>]-n<noise>[-e<teacher error>][-r<recovery>]-s<seed>-t<trial>.mcap``
in the ``--record`` folder (docs/evaluate.md).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

from altl.errors import InputError, SessionFileExists
from altl.files.recording import file_stem


class Trial(Protocol):
    """What of a trial (the runner's ``TrialSpec``) its file's name shows."""

    @property
    def strategy(self) -> str: ...
    @property
    def noise(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def trial(self) -> int: ...
    @property
    def recovery(self) -> str: ...
    @property
    def teacher_error(self) -> float | None: ...
    @property
    def teacher(self) -> str: ...


def number(x: float) -> str:
    """``x`` as a file name shows it: ``0.1``, ``0`` (``:g``), unless that would give two values one name
    (``0.1000001`` is ``0.1`` to ``:g``): then every digit."""
    short = f"{x:g}"
    return short if float(short) == x else repr(x)


def session_name(spec: Trial, task_name: str) -> str:
    """The file name of ``spec``'s session: what tells the runs of a batch apart."""
    eps = "" if spec.teacher_error is None else f"-e{number(spec.teacher_error)}"
    who = "" if spec.teacher == "oracle" else f"-{spec.teacher}"
    rule = "" if spec.recovery == "rebuild" else f"-r{spec.recovery}"  # rules compared side by side
    stem = file_stem(f"{task_name}-{spec.strategy}{who}")
    return f"{stem}-n{number(spec.noise)}{eps}{rule}-s{spec.seed}-t{spec.trial:04d}.mcap"


def check_free(files: Sequence[Path | None]) -> None:
    """That no planned file exists yet (a link too, even one pointing nowhere) and no two runs plan one
    file: refused before any trial runs, rather than at the trial that meets it.

    Raises:
        SessionFileExists: a planned file exists.
        InputError: two runs of the batch would write the same file.
    """
    seen: set[Path] = set()
    for path in files:
        if path is None:
            continue
        if path in seen:
            raise InputError(f"two runs of the batch would write {path}", field="record")
        seen.add(path)
        if os.path.lexists(path):
            raise SessionFileExists(str(path))


def remove_unkept(files: Sequence[Path | None], runs: Sequence[dict[str, Any] | None], started: Sequence[bool],
                  foreign: set[str]) -> None:
    """Remove the file of every trial that may have started (``started``) and whose run is not kept
    (``runs[k]`` is ``None``): cut off by a stop, or finished after the batch stopped listening.

    ``foreign`` names files another process made (a trial found them in its way): they are left alone,
    as are the files of trials that never started.
    """
    for path, run, began in zip(files, runs, started, strict=True):
        if path is None or run is not None or not began or str(path) in foreign:
            continue
        with contextlib.suppress(OSError):  # the folder went away or is read-only now: nothing more to do
            path.unlink(missing_ok=True)
