"""The table drawn in the terminal: the stack at the assembly spot from the side, and the scene.

The side view is a grid of character cells, ``cm_per_row`` high, on the terminal's whole width. A
flat tile covers the rows between its real bottom and top, each rounded to the nearest row boundary
counted from the table top (edges that touch, within a millimetre, round alike): tiles that touch are
drawn in adjacent rows, whatever their thickness. A tilted tile covers the cells whose centres it
covers. A tile is a coloured box with its id and description inside; a circle's ends are drawn
``(`` ``)``, a triangle's ``/`` ``\\``, a square's ``[`` ``]``. The columns are as fine as the labels
need to be read whole (at most ``cm_per_col``) and never so coarse that less than ±``half_width_cm``
is shown; the view widens to take in every tile up to ``max_half_width_cm``, and a tile further out
is marked at the edge with an arrow and listed. ``▼`` on the top row marks one tile, with a word of
what it is. Below the surface a caption says whose stack it is, and the objects parked beside the
stack are drawn on a table line of their own. Given the terminal's height, the whole drawing keeps
to it: the parked objects take a shorter form, then the rows cover more cm each.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import Any

from rich.cells import cell_len
from rich.text import Text

from altl.cli.fitting import wrapped
from altl.cli.looks import cut, ends, fill, name, style
from altl.cli.shelf import shelf_forms
from altl.core.domain import Domain, SceneObject

_TOUCH_CM = 0.1  # tile edges closer than this touch (pymunk lets resting tiles sink into each other a little)
_FLAT = 0.02  # |sin(angle)| below which a tile is drawn as a flat box
_FEWEST_ROWS = 3  # the side view keeps at least this many rows, however short the terminal

Cells = list[list[tuple[str, str]]]


def draw_table(
    domain: Domain,
    tiles: Sequence[Any],
    parked: Sequence[tuple[SceneObject, float, float]] = (),
    *,
    half_width_cm: float = 20.0,
    max_half_width_cm: float = 60.0,
    cm_per_col: float = 0.5,
    cm_per_row: float = 1.0,
    highlight: int | None = None,
    legend: str | None = None,
    caption: str | None = None,
    columns: int | None = None,
    height: int | None = None,
    parked_rows: int | None = None,
    picking: bool = True,
) -> Text:
    """The assembly spot seen from the side, in colour, with a caption and the parked objects.

    Args:
        domain: gives colours, descriptions and the height of the table top.
        tiles: ``TileState``s (x, z, angle, width, thickness in cm; x relative to the assembly spot),
            bottom first.
        parked: ``(object, x, z)`` of the scene objects waiting beside the stack (drawn apart).
        half_width_cm: the view spans this many cm either side of the assembly spot at least.
        max_half_width_cm: the view widens up to this to show every tile; beyond, tiles are arrows.
        cm_per_col: cm per character column at most, where the width allows (without ``columns``,
            exactly that at ``half_width_cm``; the column count stays when the view widens).
        cm_per_row: cm per text row (more when ``height`` needs it).
        highlight: index of the tile to mark with ``▼`` on the top row.
        legend: what ``▼`` marks, written beside it (``just placed``).
        caption: whose stack it is (e.g. "your demonstration"), printed under the surface.
        columns: the terminal's width: the drawing is that many columns wide.
        height: the most lines the drawing may take (the terminal's height less what follows it).
        parked_rows: at most this many lines of parked objects in a detailed form; more take the
            form of ids alone (a question names its object in words).
        picking: the parked objects are to be picked from (a demonstration step); the heading says how.
    """
    surface = domain.surface_cm
    n_cols, half, col_cm = _columns(domain, tiles, parked, half_width_cm, max_half_width_cm, cm_per_col, columns)
    width = columns or n_cols
    view_half = n_cols * col_cm / 2
    off = [t for t in tiles if abs(t.x) - _half_reach(t)[0] >= view_half]
    below = [Text("▔" * n_cols, style="color(94)")]
    if half > half_width_cm or view_half > half_width_cm + 0.5:
        below.append(Text(f"x from {-view_half:.0f} to {view_half:.0f} cm, {col_cm:.3g} cm a column", style="dim"))
    if off:
        listed = "; ".join(f"{name(domain, t.obj)} at x = {t.x:.1f} cm {'◀' if t.x < 0 else '▶'}" for t in off)
        below += wrapped(Text(f"off the view: {listed}", style="yellow"), width)
    if tiles:
        below += wrapped(_stack_caption(domain, tiles, caption), width)
    forms = shelf_forms(domain, parked, width, picking)
    if parked_rows is not None:
        forms = [f for f in forms[:-1] if _object_lines(f) <= parked_rows] + forms[-1:]
    edges = _edges(tiles, surface)
    marked = highlight is not None and 0 <= highlight < len(tiles) and not any(tiles[highlight] is o for o in off)
    rows = _rows_needed(tiles, edges, surface, cm_per_row, marked)
    shelf = forms[0]
    if height is not None:
        shelf = next((f for f in forms if rows + len(below) + len(f) <= height), forms[-1])
        room = max(height - len(below) - len(shelf), _FEWEST_ROWS)
        while tiles and _rows_needed(tiles, edges, surface, cm_per_row, marked) > room:
            cm_per_row *= 1.1  # coarser rows until the stack fits
    view = _view(domain, tiles, off, edges, surface, n_cols, view_half, col_cm, cm_per_row,
                 highlight if marked else None, legend)
    lines = [*view, *below, *shelf]
    text = Text("\n").join(lines)
    if height is None or len(lines) < height:
        text.append("\n")  # a blank line before what follows, where there is room for it
    return text


def _columns(domain: Domain, tiles: Sequence[Any], parked: Sequence[tuple[SceneObject, float, float]],
             half_width_cm: float, max_half_width_cm: float, cm_per_col: float,
             columns: int | None) -> tuple[int, float, float]:
    """The view's columns, the half width the tiles need shown, and the cm of a column."""
    reach = max([half_width_cm] + [abs(t.x) + _half_reach(t)[0] + 1.0 for t in tiles])
    half = min(reach, max_half_width_cm)
    if columns is None:
        n_cols = int(2 * half_width_cm / cm_per_col)
        return n_cols, half, 2 * half / n_cols
    # as fine as the longest label of a tile (placed or parked) needs, as coarse as the view needs
    objects = [t.obj for t in tiles] + [obj for obj, _, _ in parked]
    readable = min([cm_per_col] + [domain.tile(o).width_cm / (cell_len(name(domain, o)) + 2) for o in objects])
    return columns, half, max(2 * half / columns, readable)


def _half_reach(t: Any) -> tuple[float, float]:
    """Half the horizontal and the vertical extent of a (possibly tilted) tile, in cm."""
    c, s = abs(math.cos(t.angle_rad)), abs(math.sin(t.angle_rad))
    return c * t.width_cm / 2 + s * t.thickness_cm / 2, s * t.width_cm / 2 + c * t.thickness_cm / 2


def _flat(t: Any) -> bool:
    return abs(math.sin(t.angle_rad)) < _FLAT


def _edges(tiles: Sequence[Any], surface: float) -> dict[float, float]:
    """Every flat tile's bottom and top, and the table top, each mapped to one height for all the
    edges that touch it: a tile resting on another, sunk into it by the physics, shares its edge."""
    heights = sorted({surface} | {t.z + d * t.thickness_cm / 2 for t in tiles if _flat(t) for d in (-1, 1)})
    groups: list[list[float]] = []
    for z in heights:
        if groups and z - groups[-1][-1] < _TOUCH_CM:
            groups[-1].append(z)
        else:
            groups.append([z])
    return {z: surface if surface in group else sum(group) / len(group) for group in groups for z in group}


def _flat_rows(t: Any, edges: dict[float, float], surface: float, cm_per_row: float) -> tuple[int, int]:
    """The rows (counted from the table top, the top one excluded) a flat tile covers: at least one."""
    bottom, top = (round((edges[t.z + d * t.thickness_cm / 2] - surface) / cm_per_row) for d in (-1, 1))
    bottom = max(bottom, 0)
    return bottom, max(top, bottom + 1)


def _rows_needed(tiles: Sequence[Any], edges: dict[float, float], surface: float, cm_per_row: float,
                 marked: bool) -> int:
    """The rows of the side view: up to the highest tile, and one above it for the marker if there is one."""
    tops = [_flat_rows(t, edges, surface, cm_per_row)[1] if _flat(t)
            else math.ceil((t.z + _half_reach(t)[1] - surface) / cm_per_row) for t in tiles]
    return max([1, *tops]) + marked


def _view(domain: Domain, tiles: Sequence[Any], off: Sequence[Any], edges: dict[float, float], surface: float,
          n_cols: int, half: float, col_cm: float, cm_per_row: float, highlight: int | None,
          legend: str | None) -> list[Text]:
    """The side view's rows, top first."""
    if not tiles:  # nothing stacked yet: no empty rows, just the spot on the surface
        cells: Cells = [[(" ", "")] * n_cols]
        _write(cells[0], n_cols // 2, "▼ assembly spot (empty)", "dim")
        return [_line(cells[0])]
    n_rows = _rows_needed(tiles, edges, surface, cm_per_row, highlight is not None)
    cells = [[(" ", "")] * n_cols for _ in range(n_rows)]
    for k, t in enumerate(tiles):
        if any(t is o for o in off):  # wholly off the view: an arrow at its height
            j = min(n_rows - 1, max(0, int((t.z - surface) / cm_per_row)))
            cells[n_rows - 1 - j][0 if t.x < 0 else n_cols - 1] = ("◀" if t.x < 0 else "▶", style(domain, t.obj))
            continue
        _draw_tile(cells, domain, t, k, edges, surface, half, col_cm, cm_per_row)
    if highlight is not None:
        col = min(n_cols - 1, max(0, int((tiles[highlight].x + half) / col_cm)))
        cells[0][col] = ("▼", "bold")
        if legend:
            if col + 2 + cell_len(legend) <= n_cols:
                _write(cells[0], col + 2, legend, "dim")
            else:  # no room on its right: on its left
                _write(cells[0], max(0, col - 1 - cell_len(legend)), legend[: max(col - 1, 0)], "dim")
    return [_line(row) for row in cells]


def _line(row: list[tuple[str, str]]) -> Text:
    text = Text()
    for ch, st in row:
        text.append(ch, style=st)
    return text


def _write(row: list[tuple[str, str]], col: int, words: str, st: str) -> None:
    """``words`` into ``row`` from ``col``, as far as the row goes (a wide character fills its
    second cell with nothing)."""
    for ch in words:
        size = cell_len(ch)
        if col >= 0 and col + size <= len(row):
            row[col:col + size] = [(ch, st)] + [("", st)] * (size - 1)
        col += size


def _draw_tile(cells: Cells, domain: Domain, t: Any, k: int, edges: dict[float, float], surface: float,
               half: float, col_cm: float, cm_per_row: float) -> None:
    """Fill the cells ``t`` covers, mark its shape at its ends, and write its label on its middle row."""
    n_rows, n_cols = len(cells), len(cells[0])
    covered: dict[int, list[int]] = {}  # row (counted from the table top) → columns
    if _flat(t):
        bottom, top = _flat_rows(t, edges, surface, cm_per_row)
        first = round((t.x - t.width_cm / 2 + half) / col_cm)
        last = max(round((t.x + t.width_cm / 2 + half) / col_cm), first + 1)
        cols = list(range(max(first, 0), min(last, n_cols)))
        covered = {j: cols for j in range(bottom, min(top, n_rows)) if cols}
        label_row = bottom + (top - bottom - 1) // 2
    else:
        c, s = math.cos(t.angle_rad), math.sin(t.angle_rad)
        for j in range(n_rows):
            z = surface + (j + 0.5) * cm_per_row
            for col in range(n_cols):
                dx, dz = -half + (col + 0.5) * col_cm - t.x, z - t.z
                if abs(c * dx + s * dz) <= t.width_cm / 2 and abs(-s * dx + c * dz) <= t.thickness_cm / 2:
                    covered.setdefault(j, []).append(col)
        label_row = int((t.z - surface) // cm_per_row)
    fill_style, label_style, shape = fill(domain, t.obj), style(domain, t.obj), ends(domain, t.obj)
    for j, cols in covered.items():
        row = cells[n_rows - 1 - j]
        for col in cols:
            row[col] = ("█" if k % 2 == 0 else "▓", fill_style)
        if shape is not None and len(cols) >= 2:
            row[min(cols)], row[max(cols)] = (shape[0], label_style), (shape[1], label_style)
    if label_row not in covered:
        return
    first, last = min(covered[label_row]), max(covered[label_row])
    room = last - first - 1
    label = name(domain, t.obj)
    if cell_len(label) > room and t.obj.id is not None:  # the caption under the view names it whole
        label = str(t.obj.id)
    label = cut(label, room)
    _write(cells[n_rows - 1 - label_row], first + (last - first + 1 - cell_len(label)) // 2, label, label_style)


def _stack_caption(domain: Domain, tiles: Sequence[Any], caption: str | None) -> Text:
    """Whose stack it is and what is in it, bottom first (labels in the boxes may be cut)."""
    text = Text()
    text.append(f"{caption or 'the stack'}, bottom first: ", style="bold")
    text.append(", ".join(name(domain, t.obj) for t in tiles))
    twice = [str(i) for i, n in Counter(t.obj.id for t in tiles if t.obj.id is not None).items() if n > 1]
    if twice:
        text.append(f" (object {', '.join(twice)} used more than once: each placement takes a new copy)",
                    style="dim")
    return text


def _object_lines(form: Sequence[Text]) -> int:
    """The lines of a shelf form that show objects (not its heading, not its table lines)."""
    return sum(1 for line in form[1:] if not line.plain.startswith("▔"))
