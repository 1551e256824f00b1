"""How an object looks in the terminal: its colour, its label's style, its shape's ends and its name."""

from __future__ import annotations

from rich.cells import cell_len
from rich.color import Color, ColorTriplet

from altl.core.domain import Domain, SceneObject

_DEFAULT_COLOR = "grey62"
# The luminance at which black and white text contrast equally with the background: (L+0.05)/0.05 = 1.05/(L+0.05).
_EVEN = 0.179
# How a tile's ends are drawn, by the word of its shape value (the rest: plain blocks).
_ENDS = {"circle": ("(", ")"), "triangle": ("/", "\\"), "square": ("[", "]")}


def style(domain: Domain, obj: SceneObject) -> str:
    """The label's style: white or black on the tile's colour, whichever is easier to read on it."""
    background = fill(domain, obj)
    return f"bold {'black' if _luminance(Color.parse(background).get_truecolor()) > _EVEN else 'white'} on {background}"


def _luminance(rgb: ColorTriplet) -> float:
    """The relative luminance of ``rgb`` (0 black … 1 white), as the WCAG contrast ratio measures it."""
    linear = [v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4 for v in rgb.normalized]
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]


def fill(domain: Domain, obj: SceneObject) -> str:
    """The colour the object is drawn in (a neutral grey when the domain gives it none)."""
    return domain.color(obj) or _DEFAULT_COLOR


def ends(domain: Domain, obj: SceneObject) -> tuple[str, str] | None:
    """The characters its shape is drawn with at either end (``(`` ``)`` for a circle), if any."""
    for value in domain.object_values(obj).values():
        if value in _ENDS:
            return _ENDS[value]
    return None


def name(domain: Domain, obj: SceneObject) -> str:
    """``3 small yellow circle``, or the description alone for an object without an id."""
    words = domain.describe(obj)
    return f"{obj.id} {words}" if obj.id is not None else words


def cut(label: str, room: int) -> str:
    """``label`` cut to ``room`` columns (a CJK character takes two), the cut marked with ``…`` (at
    least one character)."""
    if cell_len(label) <= room:
        return label
    if room <= 1:
        return label[:1]
    kept = ""
    for ch in label:
        if cell_len(kept + ch) > room - 1:
            break
        kept += ch
    return (kept or label[:1]) + "…"
