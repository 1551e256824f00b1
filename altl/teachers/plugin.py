"""A plug-in's teacher as a session sees it: named as the user chose it.

``altl evaluate --teacher NAME`` runs a plug-in's teacher through ``PluginTeacher``: the session
records ``NAME`` as the teacher (the class's own ``kind``, if it has one, is not used), as the run
JSON and CSV do. The built-in oracle is not wrapped.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from altl.core.domain import Task
from altl.core.options import Options
from altl.teachers.protocol import Answer, Demonstration, Question, Quit, Teacher

if TYPE_CHECKING:
    from altl.world.table import Table


class PluginTeacher:
    """``teacher``, the plug-in teacher called ``name``."""

    def __init__(self, name: str, teacher: Any) -> None:
        self.kind = name
        self.teacher = teacher

    def answer(self, question: Question) -> Answer:
        answer: Answer = self.teacher.answer(question)
        return answer

    def confirm_contradiction(self, message: str) -> Answer:
        answer: Answer = self.teacher.confirm_contradiction(message)
        return answer

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        shown: Demonstration | Quit = self.teacher.demonstrate(table, index)
        return shown


def plugin_teacher(name: str, factory: Callable[..., Any], task: Task, options: Options,
                   rng: np.random.Generator) -> Teacher:
    """The plug-in teacher ``factory(task, options, rng)``, as ``PluginTeacher``."""
    return PluginTeacher(name, factory(task, options, rng))
