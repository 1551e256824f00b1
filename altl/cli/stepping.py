"""``altl replay --step``: Table II one row at a time, in a window that keeps its header on screen.

Every step shows the same table, laid out once for all its rows, so its columns keep their widths as
rows are added. When the rows no longer fit the terminal's height, the earliest ones leave the window
(a line above it counts them), and the header stays. A note (an undo, a contradiction) appears with
the row of its iteration. After the last row the whole table is printed, for the scrollback.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Sequence
from typing import Any

from rich.console import Console, Group, RenderableType
from rich.table import Table
from rich.text import Text

from altl.cli.output import out
from altl.cli.table_two import initial_demos, table_two
from altl.cli.typed import typed_line
from altl.core.stops import Stopped, check_stopped

PROMPT = "Enter for the next row, q to stop"


def walk(run: dict[str, Any], title: str, notes: Sequence[tuple[float, str]]) -> None:
    """Show ``run``'s Table II row by row until its end or ``q``. ``notes`` are ``(iteration, text)``:
    each is shown from the first row of an iteration at least its own."""
    console = out()
    trace, before = run["trace"], initial_demos(run)
    first = 0  # the first row in the window: it only moves down, as rows and notes are added
    for k in range(1, len(trace)):
        last = trace[k - 1]["iteration"]
        frame, first = _window(console, run, title, before + k, [t for at, t in notes if at <= last], first)
        console.clear()
        console.print(frame)
        if _next_row(console) == "q":
            return
    console.clear()
    console.print(table_two(run, title=title, notes=[t for _, t in notes]))


def _window(console: Console, run: dict[str, Any], title: str, rows: int, notes: list[str], first: int
            ) -> tuple[RenderableType, int]:
    """The table's first ``rows`` rows, from ``first`` on or later, so that they fit above the prompt."""
    full = table_two(run, title=title).build(console, console.width)  # at this width: a resized terminal too
    parts = full.renderables if isinstance(full, Group) else [full]
    while True:
        above = [Text(f"… {first} row{'s' if first != 1 else ''} above", style="dim")] if first else []
        frame = Group(*above, *(_rows(p, first, rows) if isinstance(p, Table) else p for p in parts),
                      *(Text(note) for note in notes))
        if first >= rows - 1 or len(console.render_lines(frame, pad=False)) < console.height:
            return frame, first
        first += 1


def _rows(table: Table, first: int, last: int) -> Table:
    """A copy of ``table`` (whose columns have their widths) with only its rows from ``first`` to ``last``."""
    part = copy.copy(table)
    part.columns = [dataclasses.replace(c, _cells=c._cells[first:last]) for c in table.columns]
    part.rows = table.rows[first:last]
    return part


def _next_row(console: Console) -> str:
    """The person's word after a row: Enter for the next, ``q`` (or Ctrl-D, the end of input) to stop
    there, the rest of the replay still checked. Ctrl-C ends the line it was pressed on, then altl."""
    try:
        check_stopped()  # a Ctrl-C that a finalizer dropped while the row was drawn: input() would wait on
        console.print(f"[dim]{PROMPT}[/] ", end="")
        return typed_line().strip().lower()  # and one dropped while the prompt was printed
    except EOFError:
        console.print()
        return "q"
    except (KeyboardInterrupt, Stopped):
        console.print()  # the shell's prompt on a line of its own, not after the ^C
        raise
