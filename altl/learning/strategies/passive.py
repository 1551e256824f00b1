"""``passive``: no questions; the teacher demonstrates again until the version spaces converge.

The cap on demonstrations is the ``passive_max_demos`` option: positive examples alone cannot tell
``{red}`` from ``{red, circle}``, so passive learning of conjunctions rarely converges.
"""

from __future__ import annotations

import numpy as np

from altl.core.options import Options
from altl.learning.queries import Candidate
from altl.learning.strategies.base import Choice


class PassiveStrategy:
    name = "passive"
    asks = False

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        return []

    def wants_demonstration(self, converged: bool, demos_asked: int, options: Options) -> bool:
        """Another demonstration until converged, up to ``passive_max_demos`` asked for."""
        return not converged and demos_asked < options.passive_max_demos
