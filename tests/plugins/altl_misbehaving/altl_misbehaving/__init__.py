"""Plug-ins with the mistakes plug-in authors make, installed by the test suite (tests/test_plugin_mistakes.py).

Teachers: ``no-kind`` and ``other-kind`` answer as the oracle but do not set ``kind`` (so inherit the
oracle's) or set another one; ``raiser`` raises in ``answer()``; ``says-yes-text``, ``says-none`` and
``says-true`` return what is not an answer; ``no-demo`` returns ``None`` from ``demonstrate()``;
``no-args`` cannot be made with ``(task, options, rng)``; ``quitter`` quits at the first question;
``persona`` names whom it stands for (``teacher_id``), ``bad-id`` does so with a number.
Strategies: ``not-choices`` returns strings, ``raiser`` raises, ``needs-args`` cannot be made with no
arguments.
"""

from __future__ import annotations

from altl.learning.strategies.base import AskingStrategy
from altl.teachers import OracleTeacher, Quit


class NoKind(OracleTeacher):
    pass


class OtherKind(OracleTeacher):
    kind = "something-else"


class Raiser(OracleTeacher):
    def answer(self, question):
        raise ValueError("teacher boom")


class SaysYesText(OracleTeacher):
    def answer(self, question):
        return "yes"


class SaysNone(OracleTeacher):
    def answer(self, question):
        return None


class SaysTrue(OracleTeacher):
    def answer(self, question):
        return True


class NoDemo(OracleTeacher):
    def demonstrate(self, table, index):
        return None


class NoArgs:
    def __init__(self):
        pass


class Quitter(OracleTeacher):
    def answer(self, question):
        return Quit("bored")


class Persona(OracleTeacher):
    teacher_id = "persona-7"


class BadId(OracleTeacher):
    teacher_id = 7


class NotChoices(AskingStrategy):
    name = "not-choices"
    asks = True

    def choose(self, candidates, rng):
        return ["not a choice"]


class RaisingStrategy(AskingStrategy):
    name = "raiser"
    asks = True

    def choose(self, candidates, rng):
        raise RuntimeError("strategy boom")


class NeedsArgs(AskingStrategy):
    name = "needs-args"
    asks = True

    def __init__(self, x):
        self.x = x
