"""``label-only``: classic pool-based query-by-committee — label queries only, highest vote entropy."""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice, pick_best


class LabelOnlyStrategy(AskingStrategy):
    name = "label-only"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        choice = pick_best([c for c in candidates if c.kind == "label"], rng)
        return [choice] if choice else []
