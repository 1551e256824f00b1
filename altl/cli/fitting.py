"""Tables fitted to the width they are printed at: a value is wrapped between its words or moved, never cut.

rich fits a table that is too wide by narrowing its widest columns, below their longest word if need
be, and then cuts what no longer fits (``10…`` for ``100%``); a column it narrows to nothing vanishes.
Here every column keeps at least its longest word (a column that must not wrap, its longest value),
and the columns that do not fit beside the first ones move to a further table below, which repeats
the columns that tell its rows apart (``#``, the iteration). The widths are computed here and given
to rich as fixed widths, so rich itself cuts nothing.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import io
from collections.abc import Callable, Iterable, Sequence

from rich.cells import cell_len
from rich.console import Console, ConsoleOptions, Group, JustifyMethod, RenderableType, RenderResult
from rich.measure import Measurement
from rich.style import Style, StyleType
from rich.table import Column, Table
from rich.text import Text, TextType

_WIDE = 10**6  # measuring: no limit


class Phrases:
    """A cell that wraps only between its phrases (``<Feature,`` ``obj 2,`` ``color: red>``), each
    kept whole on one line, so that ``obj`` and its id, or an attribute and its value, stay together."""

    def __init__(self, phrases: Iterable[str]) -> None:
        self.phrases = [p for p in phrases if p]

    def __str__(self) -> str:
        return " ".join(self.phrases)

    def __rich_measure__(self, console: Console, options: ConsoleOptions) -> Measurement:
        return Measurement(max((cell_len(p) for p in self.phrases), default=0), cell_len(str(self)))

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        lines: list[str] = []
        for phrase in self.phrases:
            if lines and cell_len(lines[-1]) + 1 + cell_len(phrase) <= options.max_width:
                lines[-1] += " " + phrase
            else:
                lines.append(phrase)
        yield Text("\n".join(lines))


class AtWidth:
    """A renderable made when it is printed, for the width it is printed at (``build(console, width)``)."""

    def __init__(self, build: Callable[[Console, int], RenderableType]) -> None:
        self.build = build

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield self.build(console, options.max_width)


def _span(console: Console, column: Column) -> tuple[int, int]:
    """The narrowest and the widest a column's header and cells can be: its longest word (or, for a
    column that does not wrap, its longest value) and its longest value."""
    options = console.options.update(width=_WIDE)
    sizes = [Measurement.get(console, options, c) for c in (column.header, *column.cells)]
    widest = max(m.maximum for m in sizes)
    narrowest = widest if column.no_wrap else max(m.minimum for m in sizes)
    return max(narrowest, column.min_width or 0), max(widest, column.min_width or 0)


def _part(table: Table, columns: Sequence[Column], widths: Sequence[int], title: TextType | None,
          caption: TextType | None) -> Table:
    """A copy of ``table`` with only ``columns``, at ``widths``, and its rows."""
    part = copy.copy(table)
    part.title, part.caption = title, caption
    part.columns = [dataclasses.replace(c, width=w, _index=i, _cells=list(c.cells))
                    for i, (c, w) in enumerate(zip(columns, widths, strict=True))]
    part.rows = list(table.rows)
    return part


def _total(console: Console, table: Table, columns: Sequence[Column], widths: Sequence[int]) -> int:
    """The width ``table`` with ``columns`` at ``widths`` takes, borders and padding included."""
    part = _part(table, columns, widths, None, None)
    return Measurement.get(console, console.options.update(width=_WIDE), part).maximum


def fits(console: Console, table: Table, width: int) -> bool:
    """Whether ``table`` fits ``width`` in one piece with every column at least its longest word."""
    spans = [_span(console, c) for c in table.columns]
    return _total(console, table, table.columns, [lo for lo, _ in spans]) <= width


def fit(console: Console, table: Table, width: int, keep: int = 1, link: int = 1) -> Group:
    """``table`` as one or more tables that each fit ``width``.

    Each column gets its widest value's width, less where the table would be too wide: the widest
    columns that may wrap are narrowed first, never below their longest word. The columns that do not
    fit then go, in their order, to a further table (titled ``(continued)``) that starts with the
    table's first ``link`` columns; the first ``keep`` columns are always in the first table. Split
    so, the title goes over the first table and the caption under the last, each as wide as ``width``.
    A table whose first columns alone are too wide for ``width`` is printed as rich fits it (folded
    where it must be).
    """
    columns = list(table.columns)
    spans = [_span(console, c) for c in columns]
    groups: list[list[int]] = [list(range(min(keep, len(columns))))]
    for i in range(len(groups[0]), len(columns)):
        current = groups[-1]
        if _total(console, table, [columns[k] for k in (*current, i)], [spans[k][0] for k in (*current, i)]) <= width:
            current.append(i)
        elif len(current) > link:  # something to move beside the link columns: start the next table
            groups.append([*range(link), i])
        else:
            current.append(i)
    one = len(groups) == 1  # several: the title over them and the caption under them take the full width
    parts: list[RenderableType] = [] if one else _annotation(console, table.title, table.title_style,
                                                             "table.title", table.title_justify)
    for n, group in enumerate(groups):
        cols = [columns[k] for k in group]
        widths = _narrowed(console, table, cols, [spans[k] for k in group], width)
        title = table.title if one else "(continued)" if n else None
        caption = table.caption if one else None
        if widths is None:  # not even the first columns fit: let rich fold them
            part = _part(table, cols, [spans[k][1] for k in group], title, caption)
            for c in part.columns:
                c.width, c.overflow = None, "fold"
        else:
            part = _part(table, cols, widths, title, caption)
        if n and _open_bottom(parts[-1]):  # a boxed table ends with its bottom line: a blank line after it
            parts.append(Text())
        parts.append(part)
    if not one:
        parts += _annotation(console, table.caption, table.caption_style, "table.caption", table.caption_justify)
    return Group(*parts)


def _annotation(console: Console, text: TextType | None, style: StyleType | None, default: str,
                justify: JustifyMethod) -> list[RenderableType]:
    """A table's title or caption (``text``) printed on its own, as the table would print it."""
    if text is None:
        return []
    shown = console.render_str(text, style=Style.pick_first(style, default), highlight=False) \
        if isinstance(text, str) else text
    shown.justify = justify
    return [shown]


def _narrowed(console: Console, table: Table, columns: Sequence[Column], spans: Sequence[tuple[int, int]],
              width: int) -> list[int] | None:
    """The widths of ``columns`` in ``width``: each its widest, the widest of those that wrap narrowed
    first, one cell at a time, never below its narrowest; ``None`` when even the narrowest is too wide."""
    widths = [hi for _, hi in spans]
    excess = _total(console, table, columns, widths) - width
    while excess > 0:
        shrinkable = [k for k, (lo, _) in enumerate(spans) if widths[k] > lo]
        if not shrinkable:
            return None
        k = max(shrinkable, key=lambda j: (widths[j], j))
        widths[k] -= 1
        excess -= 1
    return widths


def _open_bottom(part: RenderableType) -> bool:
    """Whether ``part`` is a table whose bottom edge is drawn (a line of box characters, not of spaces)."""
    edge = part.box if isinstance(part, Table) and part.show_edge else None
    return edge is not None and bool((edge.bottom_left + edge.bottom + edge.bottom_right).strip())


def wrapped(text: Text, width: int) -> list[Text]:
    """``text`` as the lines rich prints it in at ``width``, wrapped between words (a word longer
    than the width is folded), so that what is drawn above a prompt can be counted in lines."""
    return list(text.wrap(_measuring_console(), max(width, 1), justify="default", overflow="fold"))


@functools.cache
def _measuring_console() -> Console:
    return Console(file=io.StringIO(), width=_WIDE, color_system=None)
