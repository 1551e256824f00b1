"""Query-selection strategies: what a strategy is (``base.py``), one module per built-in strategy,
and the registry by name, with plug-in loading and ``register_strategy`` (``registry.py``), whose
names this package re-exports."""

from altl.learning.strategies.base import Choice, Strategy, pick_best
from altl.learning.strategies.registry import (
    BUILT_IN,
    ENTRY_POINT_GROUP,
    STRATEGIES,
    get_strategy,
    plugin_strategies,
    register_strategy,
    shadowed_strategies,
    strategy_names,
)

__all__ = ["BUILT_IN", "ENTRY_POINT_GROUP", "STRATEGIES", "Choice", "Strategy", "get_strategy", "plugin_strategies",
           "pick_best", "register_strategy", "shadowed_strategies", "strategy_names"]
