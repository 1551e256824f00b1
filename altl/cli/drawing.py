"""The table drawn in the terminal: the stack at the assembly spot from the side, and the scene.

The side view is a grid of character cells (``cm_per_col`` × ``cm_per_row`` each). A tile is a
coloured box with its id and description inside; a circle's ends are drawn ``(`` ``)``, a
triangle's ``/`` ``\\``, a square's ``[`` ``]``. The view widens (coarser columns) to take in every
tile up to ``max_half_width_cm``; a tile further out is marked at the edge with an arrow and listed.
Below the surface a caption says whose stack it is, and the objects parked beside the stack are
drawn on a table line of their own.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import Any

from rich.cells import cell_len
from rich.color import Color, ColorTriplet
from rich.text import Text

from altl.core.domain import Domain, SceneObject

_DEFAULT_COLOR = "grey62"
# The luminance at which black and white text contrast equally with the background: (L+0.05)/0.05 = 1.05/(L+0.05).
_EVEN = 0.179
# How a tile's ends are drawn, by the word of its shape value (the rest: plain blocks).
_ENDS = {"circle": ("(", ")"), "triangle": ("/", "\\"), "square": ("[", "]")}


def _style(domain: Domain, obj: SceneObject) -> str:
    """The label's style: white or black on the tile's colour, whichever is easier to read on it."""
    fill = _fill(domain, obj)
    return f"bold {'black' if _luminance(Color.parse(fill).get_truecolor()) > _EVEN else 'white'} on {fill}"


def _luminance(rgb: ColorTriplet) -> float:
    """The relative luminance of ``rgb`` (0 black … 1 white), as the WCAG contrast ratio measures it."""
    linear = [v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4 for v in rgb.normalized]
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]


def _fill(domain: Domain, obj: SceneObject) -> str:
    return domain.color(obj) or _DEFAULT_COLOR


def _ends(domain: Domain, obj: SceneObject) -> tuple[str, str] | None:
    for value in domain.object_values(obj).values():
        if value in _ENDS:
            return _ENDS[value]
    return None


def _name(domain: Domain, obj: SceneObject) -> str:
    """``3 small yellow circle``, or the description alone for an object without an id."""
    words = domain.describe(obj)
    return f"{obj.id} {words}" if obj.id is not None else words


def _fit(label: str, room: int) -> str:
    """``label`` cut to ``room`` columns (a CJK character takes two), the cut marked with ``…`` (at
    least one character)."""
    if cell_len(label) <= room:
        return label
    if room <= 1:
        return label[:1]
    cut = ""
    for ch in label:
        if cell_len(cut + ch) > room - 1:
            break
        cut += ch
    return (cut or label[:1]) + "…"


def _half_reach(t: Any) -> tuple[float, float]:
    """Half the horizontal and the vertical extent of a (possibly tilted) tile, in cm."""
    c, s = abs(math.cos(t.angle_rad)), abs(math.sin(t.angle_rad))
    return c * t.width_cm / 2 + s * t.thickness_cm / 2, s * t.width_cm / 2 + c * t.thickness_cm / 2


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
    caption: str | None = None,
    columns: int | None = None,
    parked_rows: int | None = None,
) -> Text:
    """The assembly spot seen from the side, in colour, with a caption and the parked objects.

    Args:
        domain: gives colours, descriptions and the height of the table top.
        tiles: ``TileState``s (x, z, angle, width, thickness in cm; x relative to the assembly spot),
            bottom first.
        parked: ``(object, x, z)`` of the scene objects waiting beside the stack (drawn apart).
        half_width_cm: the view spans this many cm either side of the assembly spot at least.
        max_half_width_cm: the view widens up to this to show every tile; beyond, tiles are arrows.
        cm_per_col: cm per character column at ``half_width_cm``; the column count stays the same
            when the view widens (each column then covers more).
        cm_per_row: cm per text row.
        highlight: index of the tile to mark with ``▼`` on the top row.
        caption: whose stack it is (e.g. "your demonstration"), printed under the surface.
        columns: the terminal's width: a narrower one than the view's columns gets a view that many
            columns wide, each covering more cm.
        parked_rows: at most this many rows of parked objects; more are summed up in one line (a
            question names its object in words: the whole shelf would scroll the stack away).
    """
    surface = domain.surface_cm
    n_cols = min(int(2 * half_width_cm / cm_per_col), columns or 10**6)
    reach = max([half_width_cm] + [abs(t.x) + _half_reach(t)[0] + 1.0 for t in tiles])
    half = min(reach, max_half_width_cm)
    col_cm = 2 * half / n_cols
    top = max([surface + 6.0] + [t.z + _half_reach(t)[1] + cm_per_row for t in tiles])
    n_rows = int(math.ceil((top - surface) / cm_per_row))  # the last row sits on the surface
    cells: list[list[tuple[str, str]]] = [[(" ", "")] * n_cols for _ in range(n_rows)]
    outside: list[str] = []
    for k, t in enumerate(tiles):
        if abs(t.x) - _half_reach(t)[0] >= half:  # wholly off the view: an arrow at its height
            r = min(n_rows - 1, max(0, int((top - t.z) / cm_per_row)))
            left = t.x < 0
            cells[r][0 if left else n_cols - 1] = ("◀" if left else "▶", _style(domain, t.obj))
            outside.append(f"{_name(domain, t.obj)} at x = {t.x:.1f} cm {'◀' if left else '▶'}")
            continue
        _draw_tile(cells, domain, t, k, top, half, col_cm, cm_per_row, highlight == k)
    text = Text()
    if not tiles:  # nothing stacked yet: no empty rows, just the spot on the surface
        cells = [[(" ", "")] * n_cols]
        start = n_cols // 2  # the ▼ over x = 0
        for j, ch in enumerate("▼ assembly spot (empty)"[: n_cols - start]):
            cells[0][start + j] = (ch, "dim")
    for row in cells:
        for ch, style in row:
            text.append(ch, style=style)
        text.append("\n")
    text.append("▔" * n_cols + "\n", style="color(94)")
    if half > half_width_cm:
        text.append(f"x from {-half:.0f} to {half:.0f} cm, {col_cm:g} cm a column\n", style="dim")
    if outside:
        text.append("off the view: " + "; ".join(outside) + "\n", style="yellow")
    if tiles:
        text.append_text(_stack_caption(domain, tiles, caption))
    _draw_parked(text, domain, parked, n_cols, parked_rows)
    return text


def _draw_tile(cells: list[list[tuple[str, str]]], domain: Domain, t: Any, k: int, top: float, half: float,
               col_cm: float, cm_per_row: float, marked: bool) -> None:
    """Fill the cells ``t`` covers, mark its shape at its ends, and write its label on its centre row."""
    n_rows, n_cols = len(cells), len(cells[0])
    style, fill, ends = _style(domain, t.obj), _fill(domain, t.obj), _ends(domain, t.obj)
    c, s = math.cos(t.angle_rad), math.sin(t.angle_rad)
    covered: dict[int, list[int]] = {}
    for r in range(n_rows):
        z = top - (r + 0.5) * cm_per_row
        for col in range(n_cols):
            x = -half + (col + 0.5) * col_cm
            dx, dz = x - t.x, z - t.z
            u, v = c * dx + s * dz, -s * dx + c * dz
            if abs(u) <= t.width_cm / 2 and abs(v) <= t.thickness_cm / 2:
                cells[r][col] = ("█" if k % 2 == 0 else "▓", fill)
                covered.setdefault(r, []).append(col)
    if ends is not None:
        for r, cols in covered.items():
            if len(cols) >= 2:
                cells[r][min(cols)], cells[r][max(cols)] = (ends[0], style), (ends[1], style)
    r0 = int((top - t.z) / cm_per_row)
    if r0 not in covered:
        return
    first, last = min(covered[r0]), max(covered[r0])
    room = last - first - 1
    label = _name(domain, t.obj)
    if cell_len(label) > room and t.obj.id is not None:  # the caption under the view names it whole
        label = str(t.obj.id)
    label = _fit(label, room)
    col = first + (last - first + 1 - cell_len(label)) // 2
    for ch in label:
        width = cell_len(ch)
        if col >= 0 and col + width <= n_cols:  # a wide character fills its second cell with nothing
            cells[r0][col:col + width] = [(ch, style)] + [("", style)] * (width - 1)
        col += width
    if marked and r0 > 0:
        cells[0][(first + last) // 2] = ("▼", "bold")


def _stack_caption(domain: Domain, tiles: Sequence[Any], caption: str | None) -> Text:
    """Whose stack it is and what is in it, bottom first (labels in the boxes may be cut)."""
    text = Text()
    text.append(f"{caption or 'the stack'}, bottom first: ", style="bold")
    text.append(", ".join(_name(domain, t.obj) for t in tiles))
    twice = [str(i) for i, n in Counter(t.obj.id for t in tiles if t.obj.id is not None).items() if n > 1]
    if twice:
        text.append(f" (object {', '.join(twice)} used more than once: each placement takes a new copy)",
                    style="dim")
    text.append("\n")
    return text


def _draw_parked(text: Text, domain: Domain, parked: Sequence[tuple[SceneObject, float, float]],
                 n_cols: int, most_rows: int | None = None) -> None:
    """The parked objects as tiles side by side on a table line of their own, wrapped at ``n_cols``;
    past ``most_rows`` rows of them, one line says how many there are."""
    if not parked:
        return
    rows = _parked_rows(domain, parked, n_cols)
    if most_rows is not None and len(rows) > most_rows:
        ids = [str(obj.id) for obj, _, _ in parked]
        text.append(f"parked beside the stack: {len(parked)} objects, ids {', '.join(ids)} (each demonstration "
                    "step shows them all)\n", style="dim")
        return
    text.append("parked beside the stack (pick by id or description):\n")
    for row in rows:
        for j, (chip, style) in enumerate(row):
            if j:
                text.append(" ")
            text.append(chip, style=style)
        text.append("\n")
        text.append("▔" * min(n_cols, sum(cell_len(c) + 1 for c, _ in row) - 1) + "\n", style="color(94)")


def _parked_rows(domain: Domain, parked: Sequence[tuple[SceneObject, float, float]],
                 n_cols: int) -> list[list[tuple[str, str]]]:
    """The parked objects' chips (their name in their shape's ends, and their style), in rows of ``n_cols``."""
    rows: list[list[tuple[str, str]]] = [[]]
    used = 0
    for obj, _, _ in parked:
        ends = _ends(domain, obj) or ("|", "|")
        chip = f"{ends[0]}{_name(domain, obj)}{ends[1]}"
        if rows[-1] and used + 1 + cell_len(chip) > n_cols:  # cells: a CJK character takes two
            rows.append([])
            used = 0
        rows[-1].append((chip, _style(domain, obj)))
        used += cell_len(chip) + 1 if used else cell_len(chip)
    return rows
