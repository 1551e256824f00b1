"""Query-selection strategies, by name (``--strategy``)."""

from __future__ import annotations

from altl.errors import InputError
from altl.learning.strategies.base import Choice, Strategy, pick_best
from altl.learning.strategies.feature_only import FeatureOnlyStrategy
from altl.learning.strategies.label_only import LabelOnlyStrategy
from altl.learning.strategies.paper import PaperStrategy
from altl.learning.strategies.passive import PassiveStrategy
from altl.learning.strategies.per_action import PerActionStrategy
from altl.learning.strategies.uniform import RandomStrategy

STRATEGIES: dict[str, type] = {
    s.name: s
    for s in (
        PaperStrategy,
        PerActionStrategy,
        LabelOnlyStrategy,
        FeatureOnlyStrategy,
        RandomStrategy,
        PassiveStrategy,
    )
}


def get_strategy(name: str) -> Strategy:
    """The strategy called ``name``; an ``InputError`` listing the known ones otherwise."""
    try:
        return STRATEGIES[name]()
    except KeyError:
        raise InputError(
            f"unknown strategy {name!r} (known: {', '.join(STRATEGIES)})", field="--strategy"
        ) from None


__all__ = ["STRATEGIES", "Choice", "Strategy", "get_strategy", "pick_best"]
