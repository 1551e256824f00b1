"""Naming the line of a task file's field after the task has loaded, for problems found later.

A value can load fine and still not work (a tile off the table is found on the table, not in the
YAML); the file is read again and the problem's field looked up, so it is reported as
``file:line:column`` like any loading error.
"""

from __future__ import annotations

from pathlib import Path

from altl.core.validation import Problem
from altl.errors import InputError
from altl.files.yamlnodes import read_yaml


def locate_in(path: str | Path, problem: Problem) -> InputError:
    """``problem`` as an ``InputError`` at its field in the file at ``path`` (the nearest enclosing
    field the file has, when the exact one was reshaped by the schema)."""
    try:
        return read_yaml(Path(path)).locate(problem)
    except InputError as e:  # the file changed since it was loaded: name the file at least
        return InputError(problem.message, where=e.where or str(path))
