"""What a query-selection strategy is: a thin rule over the scored candidates."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from altl.learning.queries import Candidate, best_candidates


@dataclass(frozen=True)
class Choice:
    """A chosen criteria query and how many candidates it was drawn from (``n_best``)."""

    candidate: Candidate
    n_best: int


class Strategy(Protocol):
    """Chooses the criteria queries of one execution from the learner's candidates.

    ``asks`` is false for a strategy that never asks questions (it learns from demonstrations).
    """

    name: str
    asks: bool

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        """The query pairs for one execution (empty: nothing worth asking, the learner stops)."""
        ...


def pick_best(candidates: list[Candidate], rng: np.random.Generator) -> Choice | None:
    """The highest-gain candidate, ties broken uniformly with ``rng`` (design §3)."""
    best = best_candidates(candidates)
    if not best:
        return None
    k = int(rng.integers(len(best))) if len(best) > 1 else 0
    return Choice(best[k], len(best))
