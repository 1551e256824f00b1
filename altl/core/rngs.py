"""The session's random generators: one seeded root, split once into named streams.

The learner's stream (tie-breaks, location-query directions) is kept apart from the teacher's
(demonstrations, answer noise) and the scene's, so that replaying a session with recorded answers
reproduces every choice of the learner even though the replay teacher draws nothing.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import TYPE_CHECKING

from altl.core.limits import MAX_SEED
from altl.errors import InputError

if TYPE_CHECKING:  # numpy is imported when generators are made: the command line reads MAX_SEED at start-up
    import numpy as np


@dataclass(frozen=True, eq=False)
class Rngs:
    learner: np.random.Generator
    teacher: np.random.Generator
    scene: np.random.Generator


def make_rngs(seed: int, trial: int = 0) -> Rngs:
    """The generators of trial ``trial`` of a run seeded with ``seed`` (independent of other trials);
    both whole numbers (a NumPy integer too) from 0 to ``MAX_SEED``, else an ``InputError``."""
    for name, value in (("seed", seed), ("trial", trial)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):  # 1.5 would seed as 1
            raise InputError(f"{value!r} is not a whole number", field=name)
        if not 0 <= value <= MAX_SEED:
            raise InputError(f"{value} is not from 0 to {MAX_SEED}", field=name)
    import numpy as np

    root = np.random.default_rng([int(seed), int(trial)])
    learner, teacher, scene = root.spawn(3)
    return Rngs(learner=learner, teacher=teacher, scene=scene)
