"""Query-selection strategies by name (``--strategy``): the built-in ones and plug-ins.

A separate package adds a strategy by declaring an entry point in the ``altl.strategies`` group::

    [project.entry-points."altl.strategies"]
    my-strategy = "my_package.module:MyStrategy"

The object named is called with no arguments and must give a ``Strategy`` (its ``name`` is the
entry point's name). A plug-in runs with the same generators and is recorded like a built-in
strategy, as ``PluginStrategy`` (what it returns is checked); a plug-in with a built-in strategy's
name is not used (the built-in one wins; ``shadowed_strategies`` says so, and the command line warns).
"""

from __future__ import annotations

from collections.abc import Callable

from altl.core.plugins import loaded_factory, registrable, shadowed, usable
from altl.errors import InputError
from altl.learning.strategies.base import Strategy
from altl.learning.strategies.one_kind import FeatureOnlyStrategy, LabelOnlyStrategy
from altl.learning.strategies.paper import PaperStrategy
from altl.learning.strategies.passive import PassiveStrategy
from altl.learning.strategies.per_action import PerActionStrategy
from altl.learning.strategies.plugin import plugin_strategy
from altl.learning.strategies.uniform import RandomStrategy

ENTRY_POINT_GROUP = "altl.strategies"

STRATEGIES: dict[str, Callable[[], Strategy]] = {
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
BUILT_IN = frozenset(STRATEGIES)  # run as they are; any other is checked (PluginStrategy)


def plugin_strategies() -> dict[str, Callable[[], Strategy]]:
    """The strategies installed packages add, by entry-point name (not loaded until used)."""
    return {name: _loader(name, plugin.load) for name, plugin in usable(ENTRY_POINT_GROUP, STRATEGIES).items()}


def shadowed_strategies() -> list[str]:
    """A sentence for each installed plug-in strategy that is not used (named like a built-in one, or
    like an earlier plug-in), naming its package."""
    return shadowed("strategy", ENTRY_POINT_GROUP, STRATEGIES)


def _loader(name: str, load: Callable[[], object]) -> Callable[[], Strategy]:
    def make() -> Strategy:
        return plugin_strategy(name, loaded_factory("strategy", name, load))

    return make


def register_strategy(name: str, factory: Callable[[], Strategy]) -> None:
    """Make ``factory()`` the strategy called ``name`` in this process (for use from Python; a
    package that others install declares an entry point instead). Worker processes started with
    ``--workers`` do not see it.

    Raises:
        InputError: ``name`` is taken by a built-in strategy or an earlier registration.
    """
    registrable("strategy", name, factory)
    if name in STRATEGIES:
        raise InputError(f"there is already a strategy called {name!r}", field="strategy")
    STRATEGIES[name] = factory


def strategy_names() -> list[str]:
    """Every strategy ``get_strategy`` knows: the built-in ones, then the plug-ins."""
    return [*STRATEGIES, *plugin_strategies()]


def get_strategy(name: str) -> Strategy:
    """The strategy called ``name``; an ``InputError`` listing the known ones otherwise, a
    ``PluginError`` when a plug-in's cannot be made."""
    if name in BUILT_IN:
        return STRATEGIES[name]()
    if name in STRATEGIES:  # register_strategy's
        return plugin_strategy(name, STRATEGIES[name])
    plugins = plugin_strategies()
    if name in plugins:
        return plugins[name]()
    raise InputError(f"unknown strategy {name!r} (known: {', '.join(strategy_names())})", field="strategy")

