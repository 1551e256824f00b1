"""Table II and the session's counters, folded from its events.

``Trace`` is a value: ``trace.fold(event)`` returns the next one, so the loop keeps it in its
state and an undo takes it back with everything else.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from altl.core.evolve import evolve
from altl.learning.learner import Learner
from altl.learning.min_answers import demonstrated_bits
from altl.sessions.events import (
    AnswerGiven,
    ContradictionFound,
    CriteriaAsked,
    DemonstrationAsked,
    DemonstrationGiven,
    DemonstrationStarted,
    Event,
    ExecutionStarted,
    IterationStarted,
    LocationAsked,
    ModelUpdated,
    SessionStopped,
)
from altl.sessions.runs import SessionConfig, SessionResult, TraceEntry

ANSWERED = ("label", "feature", "location")  # the kinds of answer counted in ``queries``
# Events after which a criteria row can have no location answer any more.
CLOSING = (IterationStarted, CriteriaAsked, DemonstrationAsked, DemonstrationStarted, ExecutionStarted,
           SessionStopped)


def query_dict(kind: str, obj: int | None = None, feature: str | None = None,
               value: str | None = None) -> dict[str, Any]:
    """A Table II row's query: its kind, the object id and the feature and value asked about."""
    return {"kind": kind, "object": obj, "feature": feature, "value": value}


@dataclass(frozen=True)
class _Row:
    """The row of the query being asked, filled in as its answers come."""

    V: int  # |V| as it was asked
    asked: CriteriaAsked
    answer: bool | None = None
    location: LocationAsked | None = None


@dataclass(frozen=True)
class Trace:
    """What a session did so far.

    Attributes:
        rows: the Table II rows: a demonstration query, a criteria query with its location
            question, or the final row where the learner stopped.
        version_space: |V| before each demonstration given before active learning, and at the start
            of each iteration.
        demos: how many demonstrations were given before active learning (fewer than asked for
            when the teacher quit).
        counts: answers by kind (``demo`` counts demonstration queries).
        executions: how many times the robot executed the task.
        contradictions: every contradiction found (and not taken back), in order.
    """

    rows: tuple[TraceEntry, ...] = ()
    version_space: tuple[int, ...] = ()
    counts: tuple[tuple[str, int], ...] = (("demo", 0), ("label", 0), ("feature", 0), ("location", 0))
    executions: int = 0
    contradictions: tuple[str, ...] = ()
    demos: int = 0
    begun: int | None = None  # |V| as the demonstration being given began
    confidence: float = 0.0
    task_confidence: float = 0.0
    size_now: int = 0  # |V| now: at the start of the iteration, then after each update
    pending: _Row | None = None

    @property
    def queries(self) -> dict[str, int]:
        return dict(self.counts)

    def _count(self, kind: str) -> tuple[tuple[str, int], ...]:
        return tuple((k, n + 1 if k == kind else n) for k, n in self.counts)

    def fold(self, event: Event) -> Trace:
        """The trace after ``event``."""
        if isinstance(event, CLOSING) and self.pending is not None and self.pending.answer is not None:
            # A criteria question whose location question never came (not asked): its row ends here.
            return self._closed().fold(event)
        if isinstance(event, IterationStarted):
            out = evolve(self, version_space=(*self.version_space, event.V), size_now=event.V,
                          confidence=event.pairing.confidence, task_confidence=event.task_confidence)
            if event.stopping:
                row = TraceEntry(event.iteration, event.V, None, None, None, None, None, None,
                                 event.pairing.confidence, task_confidence=event.task_confidence)
                out = evolve(out, rows=(*out.rows, row))
            return out
        if isinstance(event, DemonstrationStarted) and not event.requested:
            return evolve(self, begun=event.V)
        if isinstance(event, DemonstrationGiven) and not event.requested and self.begun is not None:
            # Only a demonstration given has its row: one begun and quit was never seen by the learner.
            return evolve(self, version_space=(*self.version_space, self.begun), demos=self.demos + 1, begun=None)
        if isinstance(event, DemonstrationAsked):  # answered (counted) once the demonstration is given
            row = TraceEntry(event.iteration, event.V, None, None, query_dict("demo"), None, None, None,
                             event.confidence, task_confidence=self.task_confidence)
            return evolve(self, rows=(*self.rows, row))
        if isinstance(event, DemonstrationGiven) and event.requested and self.rows:
            return evolve(self, rows=(*self.rows[:-1], evolve(self.rows[-1], answer=True)), counts=self._count("demo"))
        if isinstance(event, ExecutionStarted):
            return evolve(self, executions=event.execution)
        if isinstance(event, ModelUpdated):
            return evolve(self, size_now=event.total_size)
        if isinstance(event, ContradictionFound):
            return evolve(self, contradictions=(*self.contradictions, event.message))
        if isinstance(event, CriteriaAsked):  # |V| now: an earlier answer of this execution may have changed it
            return evolve(self, pending=_Row(self.size_now, event))
        if isinstance(event, LocationAsked) and self.pending is not None:
            return evolve(self, pending=evolve(self.pending, location=event))
        if isinstance(event, AnswerGiven) and event.kind in ANSWERED:
            return self._answered(event)
        return self

    def _answered(self, event: AnswerGiven) -> Trace:
        out = evolve(self, counts=self._count(event.kind))
        row = self.pending
        if row is None:
            return out
        if event.kind != "location":
            return evolve(out, pending=evolve(row, answer=event.answer))
        return out._closed(event)

    def _closed(self, location: AnswerGiven | None = None) -> Trace:
        """The trace with the pending row written out (with its location answer, when there was one)."""
        row = self.pending
        assert row is not None
        asked, loc = row.asked, row.location
        q = asked.question
        where = None
        if location is not None:
            where = {"point": list(loc.point) if loc else None, "settled": list(location.settled or ()),
                     "answer": location.answer, "deviation": loc.deviation if loc else None}
        entry = TraceEntry(
            asked.iteration, row.V, q.action, asked.label,
            query_dict(q.kind, q.obj.id if asked.names_object else None, asked.feature, asked.value),
            row.answer, asked.gain, asked.n_best, asked.confidence,
            location=where,
            execution=self.executions,
            V_after=self.size_now,
            task_confidence=self.task_confidence,
            again=asked.again,
        )
        return evolve(self, rows=(*self.rows, entry), pending=None)

    def result(self, config: SessionConfig, learner: Learner, stopped_by: str, seconds: float,
               physics_seconds: float, teacher: str, teacher_id: str | None) -> SessionResult:
        """The finished session."""
        queries = self.queries
        return SessionResult(
            config=config,
            learner=learner,
            trace=list(self.rows),
            version_space=list(self.version_space),
            demos=self.demos,
            queries={**queries, "total": sum(queries.values())},
            executions=self.executions,
            bound_bits=demonstrated_bits(learner) if not learner.needs_demonstration else float("nan"),
            stopped_by=stopped_by,
            contradictions=list(self.contradictions),
            seconds=seconds,
            physics_seconds=physics_seconds,
            teacher=teacher,
            teacher_id=teacher_id,
        )
