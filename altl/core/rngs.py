"""The session's random generators: one seeded root, split once into named streams.

The learner's stream (tie-breaks, location-query directions) is kept apart from the teacher's
(demonstrations, answer noise) and the scene's, so that replaying a session with recorded answers
reproduces every choice of the learner even though the replay teacher draws nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Rngs:
    learner: np.random.Generator
    teacher: np.random.Generator
    scene: np.random.Generator


def make_rngs(seed: int, trial: int = 0) -> Rngs:
    """The generators of trial ``trial`` of a run seeded with ``seed`` (independent of other trials)."""
    root = np.random.default_rng([int(seed), int(trial)])
    learner, teacher, scene = root.spawn(3)
    return Rngs(learner=learner, teacher=teacher, scene=scene)
