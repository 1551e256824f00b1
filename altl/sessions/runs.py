"""What defines a session and what it yields: its config, its Table II rows, its result."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from altl.core.domain import SceneObject, Task
from altl.core.options import Options, require_learnable
from altl.errors import InputError
from altl.learning.learner import Learner
from altl.learning.recovery import RECOVERY_RULES


@dataclass(frozen=True)
class SessionConfig:
    """What defines a session; recorded whole in ``/altl/session``."""

    task: Task
    scene_name: str
    scene: tuple[SceneObject, ...]
    options: Options
    strategy: str = "paper"
    seed: int = 0
    trial: int = 0
    demos: int = 1
    noise: float = 0.0
    recovery: str = "rebuild"

    def __post_init__(self) -> None:
        if self.demos < 0:
            raise InputError("must be 0 or more", field="demos")
        if not 0.0 <= self.noise <= 1.0:  # NaN too: the session file's JSON cannot hold it
            raise InputError(f"{self.noise} is not a probability in [0, 1]", field="noise")
        if self.recovery not in RECOVERY_RULES:
            raise InputError(f"unknown rule {self.recovery!r} ({', '.join(RECOVERY_RULES)})", field="recovery")
        if not self.scene:
            raise InputError(f"scene {self.scene_name!r} has no objects", field="scene")
        require_learnable(self.task, self.options)


@dataclass(frozen=True)
class TraceEntry:
    """One row of the paper's Table II.

    Attributes:
        iteration: the iteration it happened in.
        V: |V| as the question was asked: at the start of the iteration, less what the answers
            and executed actions of the same execution before it ruled out.
        action, label: the action asked about (``None`` for a demonstration query or the stop).
        query: ``{"kind", "object", "feature", "value"}`` of the question (``None`` at the stop).
        answer: the teacher's answer to it.
        info_gain, n_best: the query's information gain and how many candidates shared it.
        confidence: the pairing's confidence at the start of the iteration.
        location: the location question of the same step: query point, where the object settled,
            the answer and how far towards the region's edge the point was.
        execution: which execution of the task the step belonged to.
        V_after: |V| after the answers.
        task_confidence: the probability, at the start of the iteration, that every action's most
            probable criteria are right.
        again: why the question was asked a second time (``None`` the first time).
    """

    iteration: int
    V: int
    action: int | None
    label: str | None
    query: dict[str, Any] | None
    answer: bool | None
    info_gain: float | None
    n_best: int | None
    confidence: float
    location: dict[str, Any] | None = None
    execution: int | None = None
    V_after: int | None = None
    task_confidence: float | None = None
    again: str | None = None


@dataclass
class SessionResult:
    """What a session did and learned."""

    config: SessionConfig
    learner: Learner
    trace: list[TraceEntry]
    version_space: list[int]
    demos: int  # demonstrations given before active learning
    queries: dict[str, int]
    executions: int
    bound_bits: float
    stopped_by: str
    contradictions: list[str] = field(default_factory=list)
    seconds: float = 0.0
    physics_seconds: float = 0.0
    teacher: str = "oracle"  # the teacher's kind, as the session file records it
    teacher_id: str | None = None  # who taught, when the teacher says (a person's id)

    @property
    def converged(self) -> bool:
        return self.learner.converged

    @property
    def confidence(self) -> float:
        """The learner's probability that every action's learned criteria are right, at the end."""
        return self.learner.confidence()

    @property
    def correct(self) -> bool:
        """The learned criteria equal the ground truth for every action."""
        return all(
            self.learner.learned_criteria(i) == action.criteria
            for i, action in enumerate(self.config.task.actions)
        )
