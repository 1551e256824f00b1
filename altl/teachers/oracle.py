"""The oracle: a simulated teacher that answers from the task's ground truth."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from altl.core.domain import SceneObject, Task
from altl.core.options import Options
from altl.errors import AltlError
from altl.teachers.protocol import (
    Demonstration,
    FeatureQuestion,
    LabelQuestion,
    Question,
    Reply,
    TableSnapshot,
    Yes,
    reply,
)

if TYPE_CHECKING:
    from altl.world.table import Placement, Table

MAX_STEP_TRIES = 40  # draws from E_i for one step before the demonstration is started again
MAX_DEMO_ATTEMPTS = 25  # whole demonstrations tried before the oracle gives up (an AltlError)


class OracleTeacher:
    """Answers from the ground truth; wrap it in ``NoisyTeacher`` for one that errs.

    Demonstrations: the task file's demonstrations first, in order, then for each action an object
    drawn from the domain that meets the action's criteria. Each is released at a point drawn from
    E_i, kept only when it actually settles inside the accepted region (Mahalanobis ≤ r_accept).
    """

    kind = "oracle"

    def __init__(self, task: Task, options: Options, rng: np.random.Generator) -> None:
        self.task = task
        self.options = options
        self.rng = rng

    def truth(self, question: Question) -> bool:
        """The true answer to ``question``."""
        action = self.task.actions[question.action]
        if isinstance(question, LabelQuestion):
            return action.criteria.accepts(question.obj)
        if isinstance(question, FeatureQuestion):
            return action.criteria.constrains(question.attribute)
        settled = question.placement.settled
        return bool(action.expectation.mahalanobis(settled) <= self.options.accept_radius)

    def answer(self, question: Question) -> Reply:
        return reply(self.truth(question))

    def confirm_contradiction(self, message: str) -> Reply:
        return Yes()  # a simulated teacher stands by its answer; the learner's recovery rule applies

    def demo_objects(self, index: int) -> list[tuple[SceneObject, tuple[float, float] | None]]:
        if index < len(self.task.demonstrations):
            return [(step.obj, step.at) for step in self.task.demonstrations[index]]
        domain = self.task.domain
        out: list[tuple[SceneObject, tuple[float, float] | None]] = []
        for action in self.task.actions:
            fixed = action.criteria.as_mapping(domain)
            out.append((domain.random_object(self.rng, fixed=fixed), None))
        return out

    def demonstrate(self, table: Table, index: int) -> Demonstration:
        objects = self.demo_objects(index)
        for _ in range(MAX_DEMO_ATTEMPTS):
            done = self._try_demonstration(table, objects)
            if done is not None:
                return done
        raise AltlError(
            f"the simulated teacher could not demonstrate {self.task.name!r}: in {MAX_DEMO_ATTEMPTS} attempts "
            "no stack settled with every tile inside its accepted region (check the expectations with "
            "altl validate)"
        )

    def _try_demonstration(
        self, table: Table, objects: list[tuple[SceneObject, tuple[float, float] | None]]
    ) -> Demonstration | None:
        """One attempt from the empty table; ``None`` when some step cannot be placed acceptably
        on the stack built so far (the whole demonstration is then drawn again)."""
        table = table.copy()
        placements: list[Placement] = []
        snapshots: list[TableSnapshot] = []
        for action, (obj, at) in zip(self.task.actions, objects, strict=True):
            if at is not None:  # the task file says where: the teacher does just that
                placements.append(table.place(obj, at))
                snapshots.append(TableSnapshot.of(table))
                continue
            e = action.expectation
            for _ in range(MAX_STEP_TRIES):
                x, z = (float(v) for v in self.rng.normal(e.mean, e.std))
                point = (x, z)
                trial = table.copy()
                placement = trial.place(obj, point)
                if e.mahalanobis(placement.settled) <= self.options.accept_radius:
                    table = trial
                    placements.append(placement)
                    snapshots.append(TableSnapshot.of(table))
                    break
            else:
                return None
        return Demonstration(table, tuple(placements), tuple(snapshots))


