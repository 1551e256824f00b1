"""The names an option's help lists — strategies, teachers, recovery rules — read from the live
registries when the help is shown, so that a list never goes stale when altl or a plug-in adds one.

A help text marks the place with ``{strategies}``, ``{teachers}`` or ``{recovery_rules}``; a command
made with ``NamedHelp`` fills the marks in as it formats its help (and only then: the registries
import numpy and look up the installed plug-ins, which the command line does not do to start).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rich.markup import escape
from typer.core import TyperCommand

PLUGINS = "one an installed plug-in adds"


def _strategies() -> str:
    from altl.learning.strategies import BUILT_IN, strategy_names

    return _with_plugins(strategy_names(), BUILT_IN)


def _teachers() -> str:
    from altl.teachers.registry import BUILT_IN, teacher_names

    return _with_plugins(teacher_names(), BUILT_IN)


def _recovery_rules() -> str:
    from altl.learning.recovery import RECOVERY_RULES

    return listed([*RECOVERY_RULES])


MARKS: dict[str, Callable[[], str]] = {
    "{strategies}": _strategies,
    "{teachers}": _teachers,
    "{recovery_rules}": _recovery_rules,
}


def listed(names: list[str]) -> str:
    """``a, b or c`` (each name as text, not markup: a plug-in chooses its own)."""
    shown = [escape(n) for n in names]
    return shown[0] if len(shown) == 1 else f"{', '.join(shown[:-1])} or {shown[-1]}"


def _with_plugins(names: list[str], built_in: frozenset[str]) -> str:
    """``a, b, or one an installed plug-in adds``, ending in the names of those installed (or registered
    from Python) if any are: ``…adds: x, y``."""
    added = [escape(n) for n in names if n not in built_in]
    own = ", ".join(escape(n) for n in names if n in built_in)
    return f"{own}, or {PLUGINS}: {', '.join(added)}" if added else f"{own}, or {PLUGINS}"


def filled(text: str) -> str:
    """``text`` with each mark replaced by the names it stands for, as registered now."""
    for mark, names in MARKS.items():
        if mark in text:
            text = text.replace(mark, names())
    return text


class NamedHelp(TyperCommand):
    """A command whose options' help may name the live registries' names (see ``MARKS``)."""

    def format_help(self, ctx: Any, formatter: Any) -> None:
        params: list[Any] = list(self.params)  # options and Typer's arguments have a help; Click's do not
        texts = [(p, p.help) for p in params if isinstance(getattr(p, "help", None), str)]
        try:
            for param, text in texts:
                param.help = filled(text)
            super().format_help(ctx, formatter)
        finally:  # the marks stay: a later help in this process lists what is registered then
            for param, text in texts:
                param.help = text
