"""``per-action``: one query pair for every undecided action in each execution.

The extension the paper proposes in §III: within an action the paper's rule picks the query.
"""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice, pick_best


class PerActionStrategy(AskingStrategy):
    name = "per-action"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        out = []
        for action in sorted({c.action for c in candidates}):
            choice = pick_best([c for c in candidates if c.action == action], rng)
            if choice:
                out.append(choice)
        return out
