"""The command line: Typer commands, what they draw, and the teacher at the terminal.

This is the only layer that prints, reads the terminal and exits. ``altl.cli.entry`` is the program
itself; the package imports the commands only when ``app`` or ``main`` is asked for, so that the
entry point can catch a stop before those (slow) imports.
"""

from __future__ import annotations

from typing import Any

__all__ = ["app", "main"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        import importlib

        module = importlib.import_module("altl.cli.app")
        # importing it made ``app`` the submodule; the package's ``app`` is the Typer app, as before
        globals().update(app=module.app, main=module.main)
        return globals()[name]
    raise AttributeError(f"module 'altl.cli' has no attribute {name!r}")
