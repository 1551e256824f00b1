"""A plug-in's teacher as a session sees it: named as the user chose it, its replies checked.

``altl evaluate --teacher NAME`` runs a plug-in's teacher through ``PluginTeacher``: the session
records ``NAME`` as the teacher (the class's own ``kind``, if it has one, is not used) and the plug-in's
``teacher_id``, if it has one, as who taught; every call
into the plug-in is checked where it returns, so that a mistake of the plug-in is a ``PluginError``
naming it and the call, not a failure somewhere in the loop. The built-in oracle is not wrapped.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from altl.core.domain import Domain, Task
from altl.core.options import Options
from altl.core.plugins import call_plugin, make_plugin, plugin_attribute, returned, shown
from altl.core.text import is_name
from altl.errors import PluginError
from altl.teachers.protocol import Answer, Demonstration, Question, Quit, Teacher, reply_problem

if TYPE_CHECKING:
    from altl.world.table import Table

METHODS = ("answer", "demonstrate", "confirm_contradiction")


class PluginTeacher:
    """``teacher``, the plug-in teacher called ``name``, for sessions of a task of ``actions`` actions."""

    def __init__(self, name: str, teacher: Any, actions: int, domain: Domain) -> None:
        self.kind = name
        self.teacher = teacher
        self.actions = actions
        self.domain = domain
        self.teacher_id = plugin_attribute("teacher", name, teacher, "teacher_id")  # as altl teach --teacher-id
        if self.teacher_id is not None and not is_name(self.teacher_id):
            raise PluginError(f"plug-in teacher {name!r} has teacher_id {shown(self.teacher_id)}: it is None or "
                              "a non-empty string without control characters (as --teacher-id)")

    def answer(self, question: Question) -> Answer:
        return self._answer("answer()", self.teacher.answer, question)

    def confirm_contradiction(self, message: str) -> Answer:
        return self._answer("confirm_contradiction()", self.teacher.confirm_contradiction, message)

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        from altl.teachers.demo_check import problem  # the world's types: imported where a plug-in demonstrates

        shown_ = call_plugin("teacher", self.kind, "demonstrate()", self.teacher.demonstrate, table, index)
        if isinstance(shown_, Quit):
            return self._checked("demonstrate()", shown_)
        if not isinstance(shown_, Demonstration):
            raise returned("teacher", self.kind, "demonstrate()", shown_, "a Demonstration or Quit")
        # what the check reads of the plug-in's objects may run its code (a property): its mistake too
        what = call_plugin("teacher", self.kind, "demonstrate()", problem, shown_, self.domain, self.actions)
        if what is not None:
            raise PluginError(f"plug-in teacher {self.kind!r} returned a Demonstration from demonstrate() that "
                              f"cannot be used: {what}")
        return shown_

    def _answer(self, call: str, method: Callable[..., Any], *args: Any) -> Answer:
        return self._checked(call, call_plugin("teacher", self.kind, call, method, *args))

    def _checked(self, call: str, answer: Any) -> Any:
        """``answer``, which the plug-in returned from ``call``, if it is one (``reply_problem``)."""
        what = call_plugin("teacher", self.kind, call, reply_problem, answer)
        if what is not None:
            raise PluginError(f"plug-in teacher {self.kind!r} returned {shown(answer)} from {call}{what}")
        return answer


def plugin_teacher(name: str, factory: Callable[..., Any], task: Task, options: Options,
                   rng: np.random.Generator) -> Teacher:
    """The plug-in teacher ``factory(task, options, rng)``, as ``PluginTeacher``.

    Raises:
        PluginError: the factory raised, or gave something without the teacher's methods.
    """
    teacher = make_plugin("teacher", name, factory, "task, options, rng", task, options, rng)
    missing = [m for m in METHODS if not callable(plugin_attribute("teacher", name, teacher, m))]
    if missing:
        raise PluginError(f"plug-in teacher {name!r} gave {shown(teacher)}, which has no "
                          f"{', '.join(f'{m}()' for m in missing)} (see docs/api.md)")
    return PluginTeacher(name, teacher, len(task.actions), task.domain)
