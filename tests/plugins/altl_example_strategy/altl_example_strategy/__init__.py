"""An example altl plug-in, installed by the test suite.

``example`` (a strategy): among the candidates with the highest information gain, label queries
before feature queries, ties drawn with the generator altl passes; so it is reproducible by seed
and differs from ``paper`` only in how it breaks ties.

``example-hesitant`` (a teacher): the oracle, drawing one number from its generator before each
answer (a stand-in for a teacher with randomness of its own, which must come from that generator).
"""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate, best_candidates
from altl.learning.strategies.base import AskingStrategy, Choice
from altl.teachers import OracleTeacher, Question, Reply


class LabelFirstStrategy(AskingStrategy):
    name = "example"
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        best = best_candidates(candidates)
        if not best:
            return []
        labels = [c for c in best if c.kind == "label"] or best
        return [Choice(labels[int(rng.integers(len(labels)))], len(labels))]


class HesitantTeacher(OracleTeacher):
    kind = "example-hesitant"

    def answer(self, question: Question) -> Reply:
        self.rng.random()  # its own randomness, from the generator altl passes: reproducible by seed
        return super().answer(question)
