"""altl — active task learning (Bullard & Thomaz, *Active Robot Learning for Sequential
Object-directed Tasks*): a robot learns a pick-and-place task from a teacher and asks the most
informative questions it can.

Importing ``altl`` loads the learner only: the CLI (typer, rich), the table (pymunk) and the
recorder (mcap) are imported where they are used.
"""

from __future__ import annotations

from altl.core.domain import Action, Criteria, Domain, Expectation, SceneObject, Task, Tile
from altl.core.options import Options
from altl.core.version import __version__
from altl.errors import AltlError, ContradictionError, InputError, ReplayDivergence, SessionFileError
from altl.learning.learner import Learner
from altl.learning.version_space import VersionSpace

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
