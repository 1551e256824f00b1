"""``label-only`` and ``feature-only``: the highest-gain query of one kind.

``label-only`` is pool-based query-by-committee: label queries only, the highest gain, which is the
vote entropy (Eq. 1) for a learner that trusts every answer and, with an assumed teacher error
ε > 0, the expected information of the answer under that noise (``answer_information``);
``feature-only`` asks feature queries only, the highest gain so computed from Eq. 3.
"""

from __future__ import annotations

import numpy as np

from altl.learning.queries import Candidate
from altl.learning.strategies.base import AskingStrategy, Choice, pick_best


class OneKindStrategy(AskingStrategy):
    """The best candidate among those whose ``kind`` is the class's ``kind``."""

    name: str
    kind: str
    asks = True

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        choice = pick_best([c for c in candidates if c.kind == self.kind], rng)
        return [choice] if choice else []


class LabelOnlyStrategy(OneKindStrategy):
    name = "label-only"
    kind = "label"


class FeatureOnlyStrategy(OneKindStrategy):
    name = "feature-only"
    kind = "feature"
