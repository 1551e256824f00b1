"""Plug-ins: loading what an installed package declares under one of altl's entry-point groups."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from altl.errors import InputError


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
