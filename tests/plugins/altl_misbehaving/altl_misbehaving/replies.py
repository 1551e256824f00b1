"""Plug-ins whose replies are of the right class but wrong inside, or run their own code when altl
checks them.

``yes-says-maybe``: a teacher that answers with a ``Yes`` whose ``value`` is ``"maybe"``;
``eq-raises``: a strategy that asks as ``paper`` but returns its candidates as a ``Candidate`` subclass
whose ``__eq__`` raises.
"""

from __future__ import annotations

from dataclasses import asdict

from altl.learning.queries import Candidate
from altl.learning.strategies.base import Choice
from altl.learning.strategies.paper import PaperStrategy
from altl.teachers import OracleTeacher, Yes


class _Maybe(Yes):
    value = "maybe"


class YesSaysMaybe(OracleTeacher):
    def answer(self, question):
        return _Maybe()


class _Touchy(Candidate):
    def __eq__(self, other):
        raise RuntimeError("eq boom")

    __hash__ = None


class EqRaises(PaperStrategy):
    name = "eq-raises"

    def choose(self, candidates, rng):
        return [Choice(_Touchy(**asdict(c.candidate)), c.n_best) for c in super().choose(candidates, rng)]
