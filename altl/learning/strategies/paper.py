"""``paper``: the highest information gain over label and feature queries of every action (the paper's rule)."""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice, pick_best


class PaperStrategy(AskingStrategy):
    name = "paper"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        choice = pick_best(candidates, rng)
        return [choice] if choice else []
