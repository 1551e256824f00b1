"""The oracle: a simulated teacher that answers from the task's ground truth."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from altl.core.domain import Expectation, SceneObject, Task
from altl.core.options import Options
from altl.teachers.protocol import (
    Answer,
    Demonstration,
    FeatureQuestion,
    LabelQuestion,
    Question,
    Quit,
    TableSnapshot,
    Yes,
    reply,
)
from altl.world.edges import on_table

if TYPE_CHECKING:
    from altl.world.table import Placement, Table

MAX_STEP_TRIES = 40  # draws from E_i for one step before the demonstration is started again
MAX_DEMO_ATTEMPTS = 25  # whole demonstrations tried before the oracle gives up (it quits the session)
X_DRIFT_CM = 0.05  # how far from its release x a tile landing flat may settle (measured: < 0.01 cm)
GAVE_UP = "could not demonstrate the task with "  # how the oracle's reason for quitting starts


def gave_up_advice(stopped_by: str, demo_objects: str = "keep") -> str:
    """What to try when a run stopped (its ``stopped_by``) because the oracle's demonstration did not
    settle (``OracleTeacher.demonstrate``, also in a plug-in that inherits it), under the
    ``demo_objects`` option it ran with; empty for any other reason a teacher quit, to which it does
    not apply. ``altl validate`` settles stacks released at the means, never the teacher's spread of
    release points, and the advice claims no more of it."""
    if not stopped_by.removeprefix("teacher: ").startswith(GAVE_UP):
        return ""
    checked = ("altl validate warns of stacks the task allows that settle outside the expectations when released "
               "at their means")
    if demo_objects == "redraw":
        return (f"demo_objects is already redraw (a demonstration the task file writes is still given as written); "
                f"{checked}; a wider z std or a larger accept_radius leaves a stack more room, a narrower x std "
                "staggers it less")
    return f"{checked}; --set demo_objects=redraw lets the teacher try other objects"


class OracleTeacher:
    """Answers from the ground truth; wrap it in ``NoisyTeacher`` for one that errs.

    Demonstrations: the task file's demonstrations first, in order, then for each action an object
    drawn from the domain that meets the action's criteria. Each is released at a point drawn from
    E_i, kept only when it actually settles inside the accepted region (Mahalanobis ≤ r_accept); a
    point whose tile would lie off the table is a draw that failed, as one that settles outside it.
    When a whole attempt fails, the next tries the same objects again (option ``demo_objects: keep``,
    so that every earlier run is reproduced) or draws new ones (``redraw``: a stack that the objects'
    thicknesses make too tall never fits, however often it is tried).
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
        return action.expectation.accepts(settled, self.options.accept_radius)

    def answer(self, question: Question) -> Answer:  # a subclass may also answer Undo or Quit
        return reply(self.truth(question))

    def confirm_contradiction(self, message: str) -> Answer:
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

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        """The demonstration, or ``Quit`` when no attempt settled: the session then stops there (a run
        of many is lost alone, not the batch), saying why."""
        objects = self.demo_objects(index)
        drawn = index >= len(self.task.demonstrations)  # the task file's demonstrations are as written
        for attempt in range(MAX_DEMO_ATTEMPTS):
            if attempt and drawn and self.options.demo_objects == "redraw":  # these objects may not stack
                objects = self.demo_objects(index)
            done = self._try_demonstration(table, objects)
            if done is not None:
                return done
        names = ", ".join(self.task.domain.describe(obj) for obj, _ in objects)
        return Quit(f"{GAVE_UP}{names}: in {MAX_DEMO_ATTEMPTS} attempts no stack "
                    "settled with every tile inside its accepted region")

    def _try_demonstration(
        self, table: Table, objects: list[tuple[SceneObject, tuple[float, float] | None]]
    ) -> Demonstration | None:
        """One attempt from the empty table; ``None`` when some step cannot be placed acceptably
        on the stack built so far (the whole demonstration is then drawn again).

        With the ``stable`` demo rule a point drawn is released only where the tile is predicted to
        land flat on the stack's top and settle inside the accepted region (``flat_landing``); the
        ``any`` rule releases every point drawn. A try is placed on the stack itself and taken back
        when it settles outside the accepted region, so the stack is rebuilt only after a rejected
        try, never copied for every one.
        """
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
                if not on_table(table, obj, x):  # a draw past the table's edge: another is drawn
                    continue
                if self.options.demo_rule == "stable" and not self._may_stay(table, obj, x, e):
                    continue
                placement = table.place(obj, (x, z))
                if e.accepts(placement.settled, self.options.accept_radius):
                    placements.append(placement)
                    snapshots.append(TableSnapshot.of(table))
                    break
                table.take_back_last()
            else:
                return None
        return Demonstration(table, tuple(placements), tuple(snapshots))

    def _may_stay(self, table: Table, obj: SceneObject, x: float, e: Expectation) -> bool:
        """Whether a tile released at ``x`` is predicted to stay on the stack and settle inside the
        accepted region of ``e``, allowing for how far below the prediction it may settle."""
        from altl.world.landing import SINK_PER_CONTACT_CM, flat_landing

        tile = self.task.domain.tile(obj)
        z_rest = flat_landing(table, tile, x)
        if z_rest is None:
            return False
        # The point of the box the tile may settle in that lies nearest the mean (the metric is
        # diagonal, so clamping each coordinate finds it): accepted anywhere in it is possible.
        low = z_rest - SINK_PER_CONTACT_CM * (len(table.placements) + 1)
        # (min/max of floats rather than np.clip: the same value, without numpy's call on scalars.)
        nearest = (min(max(float(e.mean[0]), x - X_DRIFT_CM), x + X_DRIFT_CM), min(max(float(e.mean[1]), low), z_rest))
        return e.accepts(nearest, self.options.accept_radius)
