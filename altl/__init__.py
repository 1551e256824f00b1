"""altl — active task learning (Bullard & Thomaz, *Active Robot Learning for Sequential
Object-directed Tasks*): a robot learns a pick-and-place task from a teacher and asks the most
informative questions it can.

Importing ``altl`` imports nothing heavy: each public name below is loaded from its module when it is
first used (``altl.Learner`` imports numpy, ``altl.Options`` pydantic), so that ``altl --help`` and a
worker process start without them. The CLI (typer, rich), the table (pymunk) and the recorder (mcap)
are imported where they are used.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from altl.core.version import __version__

if TYPE_CHECKING:
    from altl.core.domain import Action, Criteria, Domain, Expectation, SceneObject, Task, Tile
    from altl.core.options import Options
    from altl.errors import AltlError, ContradictionError, InputError, ReplayDivergence, SessionFileError
    from altl.learning.learner import Learner
    from altl.learning.version_space import VersionSpace

# Each public name and the module that defines it.
_WHERE = {
    **dict.fromkeys(["Action", "Criteria", "Domain", "Expectation", "SceneObject", "Task", "Tile"], "altl.core.domain"),
    "Options": "altl.core.options",
    **dict.fromkeys(["AltlError", "ContradictionError", "InputError", "ReplayDivergence", "SessionFileError"],
                    "altl.errors"),
    "Learner": "altl.learning.learner",
    "VersionSpace": "altl.learning.version_space",
}

__all__ = [
    "Action",
    "AltlError",
    "ContradictionError",
    "Criteria",
    "Domain",
    "Expectation",
    "InputError",
    "Learner",
    "Options",
    "ReplayDivergence",
    "SceneObject",
    "SessionFileError",
    "Task",
    "Tile",
    "VersionSpace",
    "__version__",
]


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first use (then cached here)."""
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'altl' has no attribute {name!r}")
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])
