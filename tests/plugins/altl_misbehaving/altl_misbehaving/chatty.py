"""Plug-ins that print to stdout, as plug-in authors debug: as they are imported, as each is made, and
at every call (``chatty``, a teacher that answers as the oracle and a strategy that asks as ``paper``)."""

from __future__ import annotations

import sys

from altl.learning.strategies.paper import PaperStrategy
from altl.teachers import OracleTeacher

print("chatty: imported")


class Chatty(OracleTeacher):
    def __init__(self, task, options, rng):
        print("chatty: made")
        super().__init__(task, options, rng)

    def answer(self, question):
        print("asked:", question.text)
        return super().answer(question)


class ChattyStrategy(PaperStrategy):
    name = "chatty"

    def choose(self, candidates, rng):
        sys.stdout.write(f"choosing from {len(candidates)}\n")
        return super().choose(candidates, rng)
