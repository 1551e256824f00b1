"""Plug-ins named like altl's built-in teacher (``oracle``) and strategy (``paper``), installed by the
test suite (tests/test_plugin_mistakes.py). Both raise when used, so a run that succeeds used the
built-in ones."""

from __future__ import annotations

from altl.learning.strategies.base import AskingStrategy
from altl.teachers import OracleTeacher


class NotTheOracle(OracleTeacher):
    def answer(self, question):
        raise RuntimeError("the plug-in 'oracle' was used")


class NotThePaper(AskingStrategy):
    name = "paper"
    asks = True

    def choose(self, candidates, rng):
        raise RuntimeError("the plug-in 'paper' was used")
