"""Plug-ins with the mistakes plug-in authors make, installed by the test suite (tests/test_plugin_mistakes.py).

Teachers: ``no-kind`` and ``other-kind`` answer as the oracle but do not set ``kind`` (so inherit the
oracle's) or set another one; ``raiser`` raises in ``answer()``; ``says-yes-text``, ``says-none`` and
``says-true`` return what is not an answer; ``no-demo`` returns ``None`` from ``demonstrate()``;
``no-args`` cannot be made with ``(task, options, rng)``; ``quitter`` quits at the first question;
``persona`` names whom it stands for (``teacher_id``), ``bad-id`` does so with a number;
``ctrl-c-in-finalizer`` sends this process Ctrl-C from a finalizer at its second answer (as a signal
that lands in one of pymunk's garbage-collection callbacks), so that Python drops the interrupt there;
``exits`` calls ``sys.exit(0)`` in ``answer()``, ``gen-exit`` raises ``GeneratorExit`` there and
``interrupts-itself`` ``KeyboardInterrupt``, while ``ctrl-c-in-answer`` sends this process a real Ctrl-C
and waits in ``answer()`` for it to arrive; ``id-raises`` has a ``teacher_id`` property that raises,
``getattr-raises`` a ``__getattr__`` that raises ``KeyError``, and ``says-odd`` answers with an object
whose ``repr()`` raises; ``always-undo`` answers every question with ``Undo()``.
Strategies: ``not-choices`` returns strings, ``raiser`` raises, ``needs-args`` cannot be made with no
arguments, ``exits`` calls ``sys.exit(0)`` in ``choose()``, ``asks-raises`` has an ``asks`` property
that raises.
``chatty`` (a teacher and a strategy, in ``altl_misbehaving.chatty``) prints to stdout.
``altl_misbehaving.demos`` holds the teachers whose demonstrations are wrong inside, ``.texts`` those
whose words are not one line of text, ``.replies`` the plug-ins whose replies are wrong inside.
"""

from __future__ import annotations

import os
import signal
import sys
import time

from altl.learning.strategies.base import AskingStrategy
from altl.teachers import OracleTeacher, Quit, Undo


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


class _InterruptsWhenFreed:
    def __del__(self):
        os.kill(os.getpid(), signal.SIGINT)
        deadline = time.monotonic() + 2
        while time.monotonic() < deadline:  # the handler runs here, inside the finalizer
            pass


class CtrlCInFinalizer(OracleTeacher):
    answers = 0

    def answer(self, question):
        CtrlCInFinalizer.answers += 1
        if CtrlCInFinalizer.answers == 2:
            _InterruptsWhenFreed()  # freed at once
        return super().answer(question)


class Exits(OracleTeacher):
    def answer(self, question):
        sys.exit(0)


class GenExit(OracleTeacher):
    def answer(self, question):
        raise GeneratorExit()


class InterruptsItself(OracleTeacher):
    def answer(self, question):
        raise KeyboardInterrupt()


class CtrlCInAnswer(OracleTeacher):
    def answer(self, question):
        os.kill(os.getpid(), signal.SIGINT)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:  # the handler runs here, inside the plug-in's call
            pass
        return super().answer(question)


class IdRaises(OracleTeacher):
    @property
    def teacher_id(self):
        raise RuntimeError("id boom")


class GetattrRaises(OracleTeacher):
    def __getattr__(self, name):
        raise KeyError(name)


class _Odd:
    def __repr__(self):
        raise ValueError("no repr")


class SaysOdd(OracleTeacher):
    def answer(self, question):
        return _Odd()


class AlwaysUndo(OracleTeacher):
    def answer(self, question):
        return Undo()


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


class ExitingStrategy(AskingStrategy):
    name = "exits"
    asks = True

    def choose(self, candidates, rng):
        sys.exit(0)


class AsksRaises(AskingStrategy):
    name = "asks-raises"

    @property
    def asks(self):
        raise RuntimeError("asks boom")

    def choose(self, candidates, rng):
        return []
