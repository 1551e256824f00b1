"""What happens in a session, as typed events: the loop emits them, consumers fold them.

The recorder (``wire.py``) turns them into the session file's messages, the trace (``trace.py``)
into Table II and the result; replay (``replay.py``) compares a rerun's recorder messages, not its
events, with the recorded ones (the compared topics, field by field). Events
hold values only (no learner, no table), so two runs that did the same thing emit equal streams.
"""

from __future__ import annotations

from dataclasses import field
from functools import cached_property
from typing import TYPE_CHECKING

from altl.core.domain import Criteria
from altl.core.records import Record
from altl.learning.learner import Learner, Pairing, Update
from altl.learning.posterior import RankedHypotheses
from altl.teachers import FeatureQuestion, LabelQuestion, LocationQuestion, TableSnapshot

if TYPE_CHECKING:
    from altl.sessions.runs import SessionConfig
    from altl.world.table import Placement


UPDATE_HYPOTHESES = 64  # hypotheses an update lists, the most probable first


class IterationEvent(Record):
    """What every event but the first is: a record of something that happened in an iteration.

    Attributes:
        iteration: the iteration's number, from 1 (0 during the demonstrations before the first).
    """

    iteration: int


class SessionStarted(Record):
    """The session begins: its whole config, and who teaches.

    Attributes:
        teacher: who teaches: the teacher's ``kind`` (``oracle``, ``terminal``…; a teacher chosen by name,
            a plug-in's, is that name).
        teacher_id: who the teacher is in a study (``altl teach --teacher-id``), or ``None``.
    """

    config: SessionConfig
    teacher: str
    teacher_id: str | None = None


class IterationStarted(IterationEvent):
    """The state at the start of an iteration and what the learner decided to do in it.

    Attributes:
        iteration: its number, from 1.
        V: |V|, the sum of the actions' version-space sizes.
        pairing: the objects the learner would use now, and its confidence in them.
        demonstration: the learner asks for a demonstration in this iteration.
        stopping: the learner stops here (nothing worth asking).
        bound_bits: Σ log2 |V_i| now: what the answers still have to tell, in bits.
        task_confidence: the probability that every action's most probable criteria are right
            (``1/Π|V_i|`` for the paper's learner).
    """

    V: int
    pairing: Pairing
    demonstration: bool
    stopping: bool
    bound_bits: float
    task_confidence: float = 0.0


class DemonstrationAsked(IterationEvent):
    """The learner asks for the whole task to be shown (``confidence``: of its current pairing)."""

    V: int
    confidence: float


class DemonstrationStarted(IterationEvent):
    """The table is cleared for a demonstration (``requested``: asked for, not one of the first)."""

    V: int
    requested: bool


class DemonstrationGiven(IterationEvent):
    """The teacher showed the task: each step's placement and the table right after it.

    Attributes:
        index: the demonstration's number in the session, from 1.
    """

    index: int
    requested: bool
    placements: tuple[Placement, ...]
    snapshots: tuple[TableSnapshot, ...]


class ExecutionStarted(IterationEvent):
    """The table is cleared and the robot starts executing the task (``execution``: from 1)."""

    execution: int


class ObjectPlaced(IterationEvent):
    """The robot placed an object; ``table`` is the table right after it."""

    placement: Placement
    table: TableSnapshot


class CriteriaAsked(IterationEvent):
    """A label or feature question.

    Attributes:
        label: the action's label.
        feature, value: for a feature question, the attribute's name and the value's.
        names_object: the question is about ``question.obj`` (always for a label question; for a
            feature question, when some scene object carries the value asked about).
        gain: its information gain in bits.
        n_best: how many candidates shared the best gain.
        confidence: the pairing's confidence at the start of the iteration.
        again: why the same question is asked again (an earlier answer went against what the
            learner believed), or ``None`` the first time.
    """

    question: LabelQuestion | FeatureQuestion
    label: str
    feature: str | None
    value: str | None
    names_object: bool
    gain: float
    n_best: int
    confidence: float
    again: str | None = None


class LocationAsked(IterationEvent):
    """"Can it go here?" after placing at ``point``, ``deviation`` of the way to the region's edge."""

    question: LocationQuestion
    label: str
    point: tuple[float, float]
    deviation: float


class AnswerGiven(IterationEvent):
    """A yes/no answer to the latest question of ``kind`` (label, feature, location, contradiction).

    Attributes:
        settled: for a location answer, where the object settled.
        repeated: the loop gave this answer again itself, after an undo took back a later one (a
            replay teacher must not hand it out again).
        seconds: how long the person took, from the question shown to the answer given (``None``
            for a simulated teacher); not compared, so a rerun without the clock is the same event.
    """

    kind: str
    action: int | None
    answer: bool
    teacher: str
    settled: tuple[float, float] | None = None
    repeated: bool = False
    seconds: float | None = field(default=None, compare=False)


class ContradictionFound(IterationEvent):
    """An answer or demonstration would leave the action with no hypothesis (``message`` says how)."""

    action: int
    message: str


class ModelUpdated(IterationEvent):
    """One change to an action's models, and the state they are in after it.

    The action's hypotheses and location model are read from ``learner`` (immutable) only when asked
    for: a session that nobody records never pays for ranking them.

    Attributes:
        cause: demonstration, label, feature, location or execution.
        total_size: |V| after the update.
        contradiction: what the recovery rule made of a contradiction, if there was one.
        learner: the learner right after the update.
        hypotheses: the action's most probable hypotheses (at most 64; for the paper's learner, every
            one left, in mask order), with their posterior ``probabilities``; ``cut`` when more are left.
        mean, cov, n: the action's location model (``mean`` ``None`` before any point).
    """

    action: int
    cause: str
    size_before: int
    size_after: int
    total_size: int
    contradiction: str | None
    learner: Learner = field(repr=False, compare=False)

    @cached_property
    def _ranked(self) -> RankedHypotheses:
        return self.learner.ranked_hypotheses(self.action, UPDATE_HYPOTHESES)

    @property
    def hypotheses(self) -> tuple[Criteria, ...]:
        return tuple(h for h, _ in self._ranked.items)

    @property
    def probabilities(self) -> tuple[float, ...]:
        return tuple(p for _, p in self._ranked.items)

    @property
    def cut(self) -> bool:
        return self._ranked.cut

    @property
    def n(self) -> int:
        return self.learner.locations[self.action].n

    @property
    def mean(self) -> tuple[float, ...] | None:
        loc = self.learner.locations[self.action]
        return tuple(loc.mean.tolist()) if loc.n else None

    @property
    def cov(self) -> tuple[tuple[float, ...], ...]:
        return tuple(tuple(row) for row in self.learner.locations[self.action].cov.tolist())


def model_updated(iteration: int, update: Update, learner: Learner, contradiction: str | None = None) -> ModelUpdated:
    """The event of ``update``, with the models of its action as they are in ``learner`` now."""
    return ModelUpdated(iteration, update.action, update.cause, update.size_before, update.size_after,
                        learner.total_size, contradiction, learner)


class Undone(IterationEvent):
    """The teacher took the last answer back; the session went back to before ``iteration``.

    Attributes:
        took_back: the answer taken back and its question, in words (``None``: nothing to take back).
    """

    teacher: str
    took_back: str | None = None


class NothingTakenBack(IterationEvent):
    """The teacher asked to take an answer back where there is none to take back; the same question is
    asked again (option ``empty_undo: ignored``). Recorded as an answer of kind ``empty-undo``, so that a
    replay counts it towards ``max_undos`` too."""

    teacher: str


class TeacherQuit(IterationEvent):
    """The teacher ended the session (``q``, the end of scripted input, a simulated teacher that cannot
    go on); ``reason`` in the teacher's words."""

    teacher: str
    reason: str


class SessionStopped(IterationEvent):
    """The session ended: converged, confident, no-query, demo-budget, max-iterations, max-undos or
    ``teacher: <why>``."""

    reason: str


Event = (
    SessionStarted | IterationStarted | DemonstrationAsked | DemonstrationStarted | DemonstrationGiven
    | ExecutionStarted | ObjectPlaced | CriteriaAsked | LocationAsked | AnswerGiven | ContradictionFound
    | ModelUpdated | Undone | NothingTakenBack | TeacherQuit | SessionStopped
)
