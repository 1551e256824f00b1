"""The files of a figure: which picture formats can be written, where its data goes, and matplotlib itself.

Kept apart from the drawing (``plots``) so that a command checks its ``--plot`` before any work, and
knows the CSV beside it, without laying out a figure.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path
from typing import Any, NamedTuple

from altl.errors import AltlError, InputError

# The columns of the data beside a figure, one row per point drawn
CSV_COLUMNS = ("panel", "task", "strategy", "recovery", "noise", "teacher_error", "x", "y", "low", "high", "n",
               "ci_low", "ci_high", "stopped")


def csv_path(path: Path) -> Path:
    """Where the data behind the figure at ``path`` is written."""
    return Path(path).with_suffix(".csv")


class Plotted(NamedTuple):
    """What ``plot_runs`` wrote: the CSV beside the figure, and the characters of the names that the
    font has no glyph for (drawn as boxes: a task named in a script DejaVu Sans lacks)."""

    data: Path
    missing: str


def check_own_data(data: Path, field: str | None = None) -> None:
    """Refuse a file at ``data`` (where a figure's CSV goes, unnamed by the user) that does not start
    with the figure data's header: someone's table. altl's data of an earlier figure is written over."""
    header, head = ",".join(CSV_COLUMNS).encode(), None
    if os.path.isfile(data):  # a FIFO is not opened: reading it would wait for a writer
        with contextlib.suppress(OSError), open(data, "rb") as f:
            head = f.read(len(header) + 2)  # the header and its line's end
    if head is not None and head.rstrip(b"\r\n") != header:
        raise InputError(f"{str(data)!r} exists, and is not the data of an altl figure; the figure's data is written "
                         "beside it under that name (move the file, or name the figure otherwise)", field=field)


def check_plot_file(path: Path) -> None:
    """That matplotlib writes the picture format ``path``'s suffix names, else an ``InputError`` (found
    before the first trial, not after the last); an ``AltlError`` when matplotlib is missing."""
    load_pyplot()
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    formats = set(FigureCanvasBase.get_supported_filetypes())
    tex = matplotlib.rcParams["pgf.texsystem"]
    if not shutil.which(tex):  # pgf is written through LaTeX: without it, savefig fails after the last trial
        formats.discard("pgf")
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in formats:
        why = (f"matplotlib writes .pgf through {tex}, which is not installed" if suffix == "pgf" else
               "the suffix names no picture format matplotlib writes")
        raise InputError(f"{str(path)!r}: {why} (give one of {', '.join(sorted(formats))})", field="plot")


def load_pyplot() -> Any:
    """matplotlib's pyplot on the file-only backend, or an ``AltlError`` naming the extra to install."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise AltlError("--plot needs matplotlib: python -m pip install 'altl[plot]'") from None
    return plt
