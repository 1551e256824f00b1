"""``feature-only``: feature queries only, highest Eq. 3 gain."""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice, pick_best


class FeatureOnlyStrategy(AskingStrategy):
    name = "feature-only"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        choice = pick_best([c for c in candidates if c.kind == "feature"], rng)
        return [choice] if choice else []
