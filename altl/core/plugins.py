"""Plug-ins: what installed packages declare under one of altl's entry-point groups, loading it, and
the words for a plug-in that misbehaves.

A plug-in is used by its entry point's name. A name altl's own strategies or teachers have is
reserved: the built-in one is always used (so ``paper`` and ``oracle`` mean the same everywhere, and a
session recorded with them replays the same), and ``shadowed`` says which plug-ins are so left out,
for the command line to warn about. Of two plug-ins with one name, the first found is used.

Whatever a plug-in's code raises is its mistake, named as such: ``SystemExit`` (``sys.exit()``),
``GeneratorExit`` and a ``KeyboardInterrupt`` it raised itself too, which would otherwise end the
command as if it had finished, or been interrupted; only a stop from outside (Ctrl-C, SIGTERM:
``altl.core.stops.signalled``) goes on as a stop. What a plug-in's code prints goes to stderr: stdout
carries altl's results (``--json -``, ``--csv -``), which a plug-in's ``print()`` would corrupt.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Collection, Iterator
from contextlib import contextmanager, redirect_stdout
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any

from altl.core.stops import signalled
from altl.core.text import is_name, one_line
from altl.errors import InputError, PluginError


@dataclass(frozen=True)
class Plugin:
    """One entry point: its ``name``, the ``distribution`` (package and version) that declares it, and
    ``load``, which imports what it names."""

    name: str
    distribution: str
    load: Callable[[], Any]


def installed(group: str) -> list[Plugin]:
    """Every entry point of ``group``, in the order the installed packages are found."""
    found = []
    for ep in entry_points(group=group):
        dist = getattr(ep, "dist", None)
        who = f"{dist.name} {dist.version}" if dist is not None else "an unknown package"
        found.append(Plugin(ep.name, who, ep.load))
    return found


def usable(group: str, builtins: Collection[str]) -> dict[str, Plugin]:
    """The plug-ins of ``group`` that are used, by name: none named like a built-in, the first of a name."""
    out: dict[str, Plugin] = {}
    for plugin in installed(group):
        if plugin.name not in builtins and plugin.name not in out:
            out[plugin.name] = plugin
    return out


def shadowed(kind: str, group: str, builtins: Collection[str]) -> list[str]:
    """One sentence for each plug-in of ``group`` that is never used (``kind``: strategy, teacher),
    saying which package declares it and what is used instead."""
    first: dict[str, Plugin] = {}
    lines = []
    for plugin in installed(group):
        if plugin.name in builtins:
            lines.append(f"the plug-in {kind} {plugin.name!r} of {plugin.distribution} is not used: altl's "
                         f"built-in {kind} {plugin.name!r} has that name and wins (rename the entry point)")
        elif plugin.name in first:
            lines.append(f"the plug-in {kind} {plugin.name!r} of {plugin.distribution} is not used: the one of "
                         f"{first[plugin.name].distribution} has that name and is used")
        else:
            first[plugin.name] = plugin
    return lines


@contextmanager
def _printing_to_stderr() -> Iterator[None]:
    """Within the block, ``print()`` and ``sys.stdout`` write to stderr (in the main thread: the threads
    of a Dask worker share one ``sys.stdout``, and write no results to it)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with redirect_stdout(sys.stderr):
        yield


def loaded_factory(kind: str, name: str, load: Callable[[], object]) -> Callable[..., Any]:
    """The callable a plug-in's entry point names; a broken plug-in is an ``InputError`` (the user's
    input, not altl's bug) naming the ``kind`` (strategy, teacher), which is also its field."""
    try:
        with _printing_to_stderr():
            factory = load()
    except BaseException as e:  # whatever the plug-in's import raises (sys.exit() too), but a stop from outside
        if signalled(e):
            raise
        raise InputError(f"the plug-in {kind} {name!r} could not be loaded ({_type(e)}: {_said(e)})",
                         field=kind) from None
    if not callable(factory):
        raise InputError(f"the plug-in {kind} {name!r} names {shown(factory)}, which cannot be called", field=kind)
    return factory


def shown(value: object) -> str:
    """``value`` as a plug-in's mistake is quoted: its repr as one line (``one_line``), cut to 60
    characters (a plug-in's ``__repr__`` that raises is named instead)."""
    text, failed = _plugin_text(repr, value)
    return one_line(text if failed is None else f"a {_type(value)} whose repr() raised {_type(failed)}", 60)


def _plugin_text(render: Callable[[Any], str], value: object) -> tuple[str, BaseException | None]:
    """``render(value)``, which runs the plug-in's ``__repr__`` or ``__str__`` (its printing sent to
    stderr), and ``None``; or ``""`` and what it raised (a stop from outside goes on stopping)."""
    try:
        with _printing_to_stderr():
            return render(value), None
    except BaseException as e:
        if signalled(e):
            raise
        return "", e


def call_plugin(kind: str, name: str, call: str, method: Callable[..., Any], *args: Any) -> Any:
    """``method(*args)``, a plug-in's own method; what it raises is the ``PluginError`` of ``raised``."""
    try:
        with _printing_to_stderr():
            return method(*args)
    except BaseException as e:  # whatever the plug-in raises is its mistake, named as such (sys.exit() too)
        if signalled(e):
            raise
        raise raised(kind, name, call, e) from e


def plugin_attribute(kind: str, name: str, obj: object, attribute: str) -> Any:
    """``obj.attribute`` of a plug-in's object, ``None`` where it has none: a property or a
    ``__getattr__`` is the plug-in's code, and what it raises (but ``AttributeError``, no such
    attribute) is the ``PluginError`` of ``raised``."""
    return call_plugin(kind, name, attribute, getattr, obj, attribute, None)


def make_plugin(kind: str, name: str, factory: Callable[..., Any], params: str, *args: Any) -> Any:
    """``factory(*args)``, the plug-in's object made; what the factory raises is a ``PluginError``
    saying it could not be made (``params``: how the call is shown, e.g. ``task, options, rng``)."""
    try:
        with _printing_to_stderr():
            return factory(*args)
    except BaseException as e:
        if signalled(e):
            raise
        what = _qualname(factory)
        raise PluginError(f"plug-in {kind} {name!r} could not be made: {what}({params}) raised "
                          f"{_type(e)}: {_said(e)}", raised=True) from e


def raised(kind: str, name: str, call: str, error: BaseException) -> PluginError:
    """The ``PluginError`` for an exception a plug-in raised in ``call`` (``answer()``); raise it
    ``from error``, so that ``--debug`` shows the plug-in's traceback."""
    said = _said(error)
    return PluginError(f"plug-in {kind} {name!r} raised {_type(error)} in {call}"
                       + (f": {said}" if said else ""), raised=True)


def _said(error: BaseException) -> str:
    """What ``error`` says, as one line (``one_line``: escaped, cut to 300 characters); a ``SystemExit``
    as the call that raises it. Its ``__str__`` is the plug-in's code: one that raises is named instead."""
    if isinstance(error, SystemExit):
        return f"sys.exit({shown(error.code)})"
    text, failed = _plugin_text(str, error)
    return one_line(text) if failed is None else f"its str() raised {_type(failed)}"


def _type(value: object) -> str:
    """The name of ``value``'s class, as one line (a class made with ``type()`` may be named anything)."""
    return one_line(type(value).__name__, 80)


def _qualname(factory: object) -> str:
    """How a plug-in's factory is named: its ``__qualname__`` (read safely: a metaclass may compute it),
    else its repr as ``shown`` quotes it."""
    try:
        name = getattr(factory, "__qualname__", None)
    except BaseException as e:
        if signalled(e):
            raise
        name = None
    return one_line(name, 80) if isinstance(name, str) else shown(factory)


def returned(kind: str, name: str, call: str, value: object, expected: str) -> PluginError:
    """The ``PluginError`` for a plug-in whose ``call`` returned ``value``, which is not ``expected``."""
    return PluginError(f"plug-in {kind} {name!r} returned {shown(value)} from {call}, not {expected}")


def registrable(kind: str, name: object, factory: object) -> None:
    """``InputError`` unless ``name`` is a non-empty string of one line and ``factory`` can be called:
    what ``register_strategy`` and ``register_teacher`` take (a name is recorded and listed)."""
    if not is_name(name) or not callable(factory):
        raise InputError(f"register_{kind} takes a name (a non-empty string of one line) and a factory, got "
                         f"{name!r:.60} and {factory!r:.60}")
