"""A plug-in's strategy as a session sees it: named as the user chose it, what it returns checked.

Every strategy that is not built in (an entry point's, or one given to ``register_strategy``) runs as
``PluginStrategy``: what it raises and what it returns that the loop cannot use is a ``PluginError``
naming it and the call, where it returns, not a failure somewhere in the loop.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from altl.core.options import Options
from altl.core.plugins import call_plugin, make_plugin, plugin_attribute, returned, shown
from altl.errors import PluginError
from altl.learning.queries import Candidate
from altl.learning.strategies.base import Choice, Strategy

NEEDED = ("choose", "wants_demonstration")


class PluginStrategy:
    """``strategy``, the plug-in strategy called ``name``, which ``asks`` questions (or not)."""

    def __init__(self, name: str, strategy: Any, asks: bool) -> None:
        self.name = name
        self.strategy = strategy
        self.asks = asks

    def choose(self, candidates: list[Candidate], rng: np.random.Generator) -> list[Choice]:
        chosen = call_plugin("strategy", self.name, "choose()", self.strategy.choose, candidates, rng)
        # comparing what it chose with the candidates may run its code (a Candidate subclass's __eq__)
        what = call_plugin("strategy", self.name, "choose()", self._problem, chosen, candidates)
        if what is not None:
            raise what
        return list(chosen)

    def _problem(self, chosen: object, candidates: list[Candidate]) -> PluginError | None:
        """What is wrong with ``chosen``, returned by ``choose(candidates)``, or ``None``."""
        if not isinstance(chosen, (list, tuple)):
            return returned("strategy", self.name, "choose()", chosen, "a list of Choice")
        actions = set()
        for choice in chosen:
            if not isinstance(choice, Choice):
                return returned("strategy", self.name, "choose()", choice, "a Choice (in its list)")
            if not any(choice.candidate == c for c in candidates):
                return PluginError(f"plug-in strategy {self.name!r} chose {shown(choice.candidate)}, which is not "
                                   "one of the candidates choose() was given")
            if isinstance(choice.n_best, bool) or not isinstance(choice.n_best, int) or choice.n_best < 1:
                return PluginError(f"plug-in strategy {self.name!r} chose {shown(choice)}: n_best must be a whole "
                                   "number of at least 1")
            if choice.candidate.action in actions:
                return PluginError(f"plug-in strategy {self.name!r} chose two questions for action "
                                   f"{choice.candidate.action} in one execution (one per action at most)")
            actions.add(choice.candidate.action)
        return None

    def wants_demonstration(self, converged: bool, demos_asked: int, options: Options) -> bool:
        wants = call_plugin("strategy", self.name, "wants_demonstration()", self.strategy.wants_demonstration,
                            converged, demos_asked, options)
        if not isinstance(wants, (bool, np.bool_)):
            raise returned("strategy", self.name, "wants_demonstration()", wants, "True or False")
        return bool(wants)


def plugin_strategy(name: str, factory: Callable[[], Any]) -> Strategy:
    """The strategy ``factory()`` makes, as ``PluginStrategy`` called ``name``.

    Raises:
        PluginError: the factory raised, or gave something that is not a strategy.
    """
    strategy = make_plugin("strategy", name, factory, "")
    missing = [f"{m}()" for m in NEEDED if not callable(plugin_attribute("strategy", name, strategy, m))]
    asks = plugin_attribute("strategy", name, strategy, "asks")
    if not isinstance(asks, bool):
        missing.append("asks (True or False)")
    if missing:
        raise PluginError(f"plug-in strategy {name!r} gave {shown(strategy)}, which has no {', '.join(missing)} "
                          "(subclass AskingStrategy; see docs/api.md)")
    return PluginStrategy(name, strategy, asks)
