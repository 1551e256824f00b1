"""The recorder: a session's events as the messages of its MCAP file.

``messages(event)`` gives the ``(topic, message)`` pairs an event is recorded as (none for the
events the file does not carry); ``EventRecorder`` sends them to a writer's ``emit``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from altl.core.domain import SceneObject, Task
from altl.core.version import __version__
from altl.files.foxglove import table_message
from altl.files.messages import (
    AnswerMsg,
    DemonstrationMsg,
    DemoStepMsg,
    IterationMsg,
    LocationStateMsg,
    ObjectMsg,
    QueryMsg,
    SessionMsg,
    UpdateMsg,
)
from altl.sessions.events import (
    AnswerGiven,
    CriteriaAsked,
    DemonstrationAsked,
    DemonstrationGiven,
    Event,
    ExecutionStarted,
    IterationStarted,
    LocationAsked,
    ModelUpdated,
    NothingTakenBack,
    ObjectPlaced,
    SessionStarted,
    TeacherQuit,
    Undone,
)

Emit = Callable[[str, Any], None]
DEMO_TEXT = "Please show me the whole task."


def object_msg(task: Task, obj: SceneObject) -> ObjectMsg:
    return ObjectMsg(obj.id, task.domain.object_values(obj), task.domain.describe(obj))


def _session(event: SessionStarted) -> SessionMsg:
    from altl.files.taskdata import task_to_dict

    c = event.config
    return SessionMsg(
        altl_version=__version__, task=task_to_dict(c.task), scene_name=c.scene_name,
        scene=[object_msg(c.task, o) for o in c.scene], options=c.options.to_dict(), strategy=c.strategy,
        seed=c.seed, trial=c.trial, teacher=event.teacher, noise=c.noise, demos=c.demos, recovery=c.recovery,
        teacher_id=event.teacher_id,
    )


class EventRecorder:
    """Folds events into session-file messages for ``emit(topic, message)``.

    ``tables``: whether to write the ``/altl/table`` snapshots (Foxglove's 3D view of the table).
    """

    def __init__(self, emit: Emit, tables: bool = True) -> None:
        self.emit = emit
        self.tables = tables
        self.task: Task | None = None
        self._cleared = True  # the table was cleared since the last /altl/table message

    def __call__(self, event: Event) -> None:
        for topic, message in self.messages(event):
            self.emit(topic, message)

    def messages(self, event: Event) -> list[tuple[str, Any]]:
        """The messages ``event`` is recorded as, in order."""
        if isinstance(event, SessionStarted):
            self.task = event.config.task
            return [("/altl/session", _session(event))]
        task = self.task
        if task is None:
            raise ValueError("a session's events start with SessionStarted")
        if isinstance(event, IterationStarted):
            p = event.pairing
            ids = [i for i in p.object_ids if i is not None]  # no ids: an empty scene, nothing paired
            return [("/altl/iteration", IterationMsg(event.iteration, event.V, ids, p.confidence, event.stopping,
                                                     event.task_confidence))]
        if isinstance(event, DemonstrationAsked):
            return [("/altl/query", QueryMsg(event.iteration, "demo", None, None, confidence=event.confidence,
                                             text=DEMO_TEXT))]
        if isinstance(event, DemonstrationGiven):
            steps = [
                DemoStepMsg(i, a.label, object_msg(task, p.obj), list(p.commanded), list(p.settled))
                for i, (a, p) in enumerate(zip(task.actions, event.placements, strict=True))
            ]
            out: list[tuple[str, Any]] = [
                ("/altl/demonstration", DemonstrationMsg(event.iteration, event.index, event.requested, steps))
            ]
            if self.tables:  # a demonstration starts on a cleared table
                out += [("/altl/table", table_message(task.domain, s, event.iteration, cleared=k == 0))
                        for k, s in enumerate(event.snapshots)]
                self._cleared = False
            return out
        if isinstance(event, ExecutionStarted):
            self._cleared = True
            return []
        if isinstance(event, ObjectPlaced):
            if not self.tables:
                return []
            cleared, self._cleared = self._cleared, False
            return [("/altl/table", table_message(task.domain, event.table, event.iteration, cleared=cleared))]
        if isinstance(event, CriteriaAsked):
            q = event.question
            asked = object_msg(task, q.obj) if event.names_object else None
            return [("/altl/query", QueryMsg(event.iteration, q.kind, q.action, event.label, asked, event.feature,
                                             event.value, info_gain=event.gain, n_best=event.n_best,
                                             confidence=event.confidence, text=q.text, again=event.again))]
        if isinstance(event, LocationAsked):
            where = event.question
            return [("/altl/query", QueryMsg(event.iteration, "location", where.action, event.label,
                                             object_msg(task, where.obj), point=list(event.point),
                                             deviation=event.deviation, text=where.text))]
        if isinstance(event, AnswerGiven):
            settled = list(event.settled) if event.settled is not None else None
            return [("/altl/answer",
                     AnswerMsg(event.iteration, event.kind, event.action, event.answer, event.teacher, settled,
                               repeated=True if event.repeated else None, seconds=event.seconds))]
        if isinstance(event, TeacherQuit):
            return [("/altl/answer", AnswerMsg(event.iteration, "quit", None, True, event.teacher,
                                               reason=event.reason))]
        if isinstance(event, NothingTakenBack):  # a u that found nothing: kept, so that max_undos replays
            return [("/altl/answer", AnswerMsg(event.iteration, "empty-undo", None, True, event.teacher))]
        if isinstance(event, Undone):
            return [("/altl/answer", AnswerMsg(event.iteration, "undo", None, True, event.teacher,
                                               took_back=event.took_back))]
        if isinstance(event, ModelUpdated):
            hyps = [h.as_mapping(task.domain) for h in event.hypotheses]
            cov = [list(row) for row in event.cov]
            location = LocationStateMsg(list(event.mean) if event.mean is not None else None, cov, event.n)
            return [("/altl/update", UpdateMsg(event.iteration, event.action, event.cause, event.size_before,
                                               event.size_after, hyps, location, event.contradiction,
                                               list(event.probabilities), event.cut))]
        return []
