"""The objects parked beside the stack, drawn under the table in the most detailed form that fits.

Three forms, the most detailed first: ``rows`` (each object a chip, its id and description between
its shape's ends, rows of whole chips each on a table line of its own: when every chip fits a line),
``flow`` (the chips as one paragraph wrapped between words, on one table line) and ``ids`` (each
chip its id alone, in its colour and shape, after the heading: the descriptions are a ``?`` away).
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.cells import cell_len
from rich.text import Text

from altl.cli.fitting import wrapped
from altl.cli.looks import ends, name, style
from altl.core.domain import Domain, SceneObject

_LINE = "color(94)"  # the table line's colour


def shelf_forms(domain: Domain, parked: Sequence[tuple[SceneObject, float, float]], width: int,
                picking: bool = True) -> list[list[Text]]:
    """The lines of each form the parked objects can be drawn in at ``width``, the most detailed
    first (no lines at all for an empty scene). ``picking``: the person picks from them (a
    demonstration step), so the heading says how; over a question it only says what they are."""
    if not parked:
        return [[]]
    chips = [_chip(domain, obj, name(domain, obj)) for obj, _, _ in parked]
    heading = "parked beside the stack (pick by id or description):" if picking else "parked beside the stack:"
    forms = []
    if all(cell_len(chip.plain) <= width for chip in chips):
        forms.append([Text(heading), *_rows(chips, width)])
    flow = wrapped(Text(" ").join(chips), width)
    forms.append([Text(heading), *flow, _line(max(cell_len(line.plain) for line in flow))])
    short = Text("parked beside the stack (pick by id or description; ? describes them): " if picking
                 else "parked beside the stack: ")
    forms.append(wrapped(short + Text(" ").join(_chip(domain, obj, str(obj.id)) for obj, _, _ in parked), width))
    return forms


def _chip(domain: Domain, obj: SceneObject, label: str) -> Text:
    left, right = ends(domain, obj) or ("|", "|")
    return Text(f"{left}{label}{right}", style=style(domain, obj))


def _rows(chips: Sequence[Text], width: int) -> list[Text]:
    """Rows of whole chips, each followed by a table line as long as the row."""
    rows: list[list[Text]] = [[]]
    used = 0
    for chip in chips:
        size = cell_len(chip.plain)  # cells: a CJK character takes two
        if rows[-1] and used + 1 + size > width:
            rows.append([])
            used = 0
        rows[-1].append(chip)
        used += size + 1 if used else size
    lines = []
    for row in rows:
        line = Text(" ").join(row)
        lines += [line, _line(min(width, cell_len(line.plain)))]
    return lines


def _line(width: int) -> Text:
    return Text("▔" * width, style=_LINE)
