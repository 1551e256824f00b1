"""Simulated teachers by name (``altl evaluate --teacher``): the oracle and plug-ins.

A separate package adds a teacher by declaring an entry point in the ``altl.teachers`` group::

    [project.entry-points."altl.teachers"]
    my-teacher = "my_package.module:MyTeacher"

The object named is called as ``factory(task, options, rng)`` — the task with its ground truth,
the session's options and the teacher's own generator (every random draw of the teacher comes from
it, so the same seed gives the same runs) — and must give a ``Teacher``. ``--noise`` wraps it in
``NoisyTeacher`` like the oracle. A plug-in (or a ``register_teacher`` one) runs as ``PluginTeacher``:
recorded by its name, its replies checked. A plug-in named like a built-in teacher is not used (the
built-in wins; ``shadowed_teachers`` says so, and the command line warns).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from altl.core.domain import Task
from altl.core.options import Options
from altl.core.plugins import loaded_factory, registrable, shadowed, usable
from altl.errors import AltlError, InputError
from altl.teachers.oracle import OracleTeacher
from altl.teachers.plugin import plugin_teacher
from altl.teachers.protocol import Teacher

ENTRY_POINT_GROUP = "altl.teachers"
TeacherFactory = Callable[[Task, Options, np.random.Generator], Teacher]

TEACHERS: dict[str, TeacherFactory] = {"oracle": OracleTeacher}
BUILT_IN = frozenset(TEACHERS)  # run as they are; any other is checked (PluginTeacher)


def plugin_teachers() -> dict[str, Callable[[], TeacherFactory]]:
    """The teachers installed packages add, by entry-point name: each a loader of its factory."""
    return {name: plugin.load for name, plugin in usable(ENTRY_POINT_GROUP, TEACHERS).items()}


def shadowed_teachers() -> list[str]:
    """A sentence for each installed plug-in teacher that is not used (named like a built-in one, or
    like an earlier plug-in), naming its package."""
    return shadowed("teacher", ENTRY_POINT_GROUP, TEACHERS)


def teacher_names() -> list[str]:
    """Every teacher ``make_teacher`` knows: the built-in ones, then the plug-ins."""
    return [*TEACHERS, *plugin_teachers()]


def teacher_factory(name: str) -> TeacherFactory:
    """The factory of the teacher called ``name``.

    Raises:
        InputError: no such teacher, or its plug-in cannot be loaded or called.
    """
    if name in TEACHERS:
        return TEACHERS[name]
    plugins = plugin_teachers()
    if name not in plugins:
        raise InputError(f"unknown teacher {name!r} (known: {', '.join(teacher_names())})", field="teacher")
    return loaded_factory("teacher", name, plugins[name])


def make_teacher(name: str, task: Task, options: Options, rng: np.random.Generator) -> Teacher:
    """The teacher called ``name`` for one session of ``task`` drawing from ``rng``; one that is not
    built in is a ``PluginTeacher`` called ``name``. Its ``kind`` is ``name``: the session file
    records the kind, the run JSON the name, and the two must agree.

    Raises:
        InputError: see ``teacher_factory``.
        PluginError: a plug-in's factory raised or gave no teacher.
        AltlError: a built-in teacher's ``kind`` is not its name (its class forgot ``kind = NAME``, and
            inherited another's).
    """
    factory = teacher_factory(name)
    teacher = factory(task, options, rng) if name in BUILT_IN else plugin_teacher(name, factory, task, options, rng)
    if teacher.kind != name:  # a PluginTeacher is always called by its name: only a built-in one can miss
        raise AltlError(f"built-in teacher {name!r} has kind {teacher.kind!r}, which its session files would "
                        f"record: give its class kind = {name!r} (TEACHERS in altl/teachers/registry.py)")
    return teacher


def register_teacher(name: str, factory: TeacherFactory) -> None:
    """Make ``factory`` the teacher called ``name`` in this process (for use from Python).

    Raises:
        InputError: ``name`` is already taken.
    """
    registrable("teacher", name, factory)
    if name in TEACHERS:
        raise InputError(f"there is already a teacher called {name!r}", field="teacher")
    TEACHERS[name] = factory
