"""What a query-selection strategy is: a thin rule over the scored candidates."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from altl.core.options import Options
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

    def wants_demonstration(self, converged: bool, demos_asked: int, options: Options) -> bool:
        """Whether to ask for a demonstration although the learner itself needs none.

        Args:
            converged: every action's version space has one hypothesis left.
            demos_asked: demonstrations asked for so far in the session.
            options: the session's options.
        """
        ...


class AskingStrategy:
    """The demonstration rule of a strategy that asks questions: only when the learner needs one."""

    def wants_demonstration(self, converged: bool, demos_asked: int, options: Options) -> bool:
        return False


def pick_best(candidates: list[Candidate], rng: np.random.Generator) -> Choice | None:
    """The highest-gain candidate, ties broken uniformly with ``rng``."""
    best = best_candidates(candidates)
    if not best:
        return None
    k = int(rng.integers(len(best))) if len(best) > 1 else 0
    return Choice(best[k], len(best))
