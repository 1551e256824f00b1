"""``random``: uniform among all queries with positive gain (the baseline active learning must beat)."""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice


class RandomStrategy(AskingStrategy):
    name = "random"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        if not candidates:
            return []
        return [Choice(candidates[int(rng.integers(len(candidates)))], len(candidates))]
