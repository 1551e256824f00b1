"""What an action's posterior says: its most probable criteria, how sure it is, and a ranked list.

With the uniform prior and a teacher trusted fully (``ε = 0``) every hypothesis left is equally
probable, so the most probable one is known only when one is left, with probability
``1/|V_i|``: the paper's learner, read as a posterior.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from altl.core.domain import Criteria
from altl.learning.version_space import VersionSpace

MAP_TIE_TOLERANCE = 1e-9  # log-weights closer than this are one maximum (the same logs summed in another order)


@dataclass(frozen=True)
class RankedHypotheses:
    """An action's most probable hypotheses, for the update message.

    Attributes:
        items: ``(criteria, posterior probability)`` pairs, most probable first (equally probable
            ones in mask order, the order of ``VersionSpace.hypotheses``).
        cut: whether more hypotheses are left than ``items`` holds.
        total: how many hypotheses the hard evidence leaves (``|V_i|``).
    """

    items: tuple[tuple[Criteria, float], ...]
    cut: bool
    total: int


def map_probability(space: VersionSpace) -> float:
    """The posterior probability of the most probable hypothesis (``1/|V_i|`` while uniform)."""
    if space.is_uniform:
        return 1.0 / space.size
    if space.masks is None:
        return space.prior.full_map_probability(space.cardinalities, space.allow_empty)
    return float(space.weights().max())


def map_hypothesis(space: VersionSpace) -> Criteria | None:
    """The most probable hypothesis when it is the unique maximum, else ``None``.

    While the posterior is uniform that is only when one hypothesis is left.
    """
    if space.masks is None:
        return None
    if space.log_weights is None:
        return space.criteria_of(int(space.masks[0])) if space.masks.size == 1 else None
    best = unique_argmax(space.log_weights)
    return None if best is None else space.criteria_of(int(space.masks[best]))


def probability(space: VersionSpace, criteria: Criteria) -> float:
    """The posterior probability of ``criteria`` (0 when the hard evidence excludes it).

    Before the first positive example nothing is excluded; this reads only the masks, so it
    answers 0 then.
    """
    k = space.index(criteria)
    return 0.0 if k is None else float(space.weights()[k])


def ranked(space: VersionSpace, limit: int) -> RankedHypotheses:
    """The ``limit`` most probable hypotheses with their posterior probabilities."""
    if space.masks is None:
        return RankedHypotheses((), space.size > 0, space.size)
    w = space.weights()
    order = np.argsort(-w, kind="stable")[:limit]
    items = tuple((space.criteria_of(int(space.masks[k])), float(w[k])) for k in order)
    return RankedHypotheses(items, space.size > len(items), space.size)


def unique_argmax(log_weights: np.ndarray) -> int | None:
    """The index of the largest log-weight when no other is within ``MAP_TIE_TOLERANCE``, else ``None``."""
    if log_weights.size == 0:
        return None
    best = int(np.argmax(log_weights))
    if log_weights.size > 1 and np.partition(log_weights, -2)[-2] >= log_weights[best] - MAP_TIE_TOLERANCE:
        return None
    return best
