"""Plug-ins: loading what an installed package declares under one of altl's entry-point groups, and
the words for a plug-in that misbehaves."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from altl.errors import InputError, PluginError


def loaded_factory(kind: str, name: str, load: Callable[[], object], field: str) -> Callable[..., Any]:
    """The callable a plug-in's entry point names; a broken plug-in is an ``InputError`` (the user's
    input, not altl's bug) naming the ``kind`` (strategy, teacher) and the option ``field``."""
    try:
        factory = load()
    except Exception as e:  # whatever the plug-in's import raises
        raise InputError(f"the plug-in {kind} {name!r} could not be loaded ({type(e).__name__}: {e})",
                         field=field) from None
    if not callable(factory):
        raise InputError(f"the plug-in {kind} {name!r} names {factory!r}, which cannot be called", field=field)
    return factory


def shown(value: object, limit: int = 60) -> str:
    """``value`` as a plug-in's mistake is quoted: its repr, cut to ``limit`` characters."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def raised(kind: str, name: str, call: str, error: Exception) -> PluginError:
    """The ``PluginError`` for an exception a plug-in raised in ``call`` (``answer()``); raise it
    ``from error``, so that ``--debug`` shows the plug-in's traceback."""
    said = str(error)
    return PluginError(f"plug-in {kind} {name!r} raised {type(error).__name__} in {call}"
                       + (f": {said[:300]}" if said else ""), raised=True)


def returned(kind: str, name: str, call: str, value: object, expected: str) -> PluginError:
    """The ``PluginError`` for a plug-in whose ``call`` returned ``value``, which is not ``expected``."""
    return PluginError(f"plug-in {kind} {name!r} returned {shown(value)} from {call}, not {expected}")
