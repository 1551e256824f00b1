"""The robot's executions in the loop: each action's object placed on the table, and the questions
the strategy chose asked about it (criteria, then where it settled). ``Session`` takes these from
``Executing``."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from altl.core.domain import SceneObject, Task
from altl.learning.learner import Evidence, Learner, Update
from altl.learning.rounding import learns_from_execution
from altl.learning.strategies import Choice
from altl.sessions import events as ev
from altl.sessions.answering import Answering
from altl.sessions.asked_again import again_reason, asked_key, remember, yes_probability
from altl.sessions.location_questions import answered_here, skips_location
from altl.sessions.questions import criteria_question, location_question
from altl.teachers import FeatureQuestion, Quit, TableSnapshot, Undo
from altl.world.edges import onto_table

if TYPE_CHECKING:
    from altl.world.table import Table  # physics only where a session runs

Interrupted = Undo | Quit | None  # what ends an execution early (None: it went to its end)


class Executing(Answering):
    """Executions and their questions over the loop's ``state`` (see ``Session``)."""

    task: Task
    table: Table
    scene: list[SceneObject]
    by_id: dict[int | None, SceneObject]
    physics_s: float

    @property
    def learner(self) -> Learner:
        return self.state.learner

    # -- executions ------------------------------------------------------------------------------
    def _execute(self, choices: list[Choice], confidence: float) -> Interrupted:
        queried = {c.candidate.action: c for c in choices}
        points = {
            a: self.learner.locations[a].query_point(
                self.rng, self.options.distance_threshold, rule=self.options.location_query)
            for a in sorted(queried)
        }
        t = time.perf_counter()
        self.table.reset()
        self.physics_s += time.perf_counter() - t
        self._emit(ev.ExecutionStarted(self.state.iteration, self.state.trace.executions + 1))
        for i in range(len(self.task.actions)):
            if i in queried:
                point, deviation = points[i]
                flow = self._ask(queried[i], (float(point[0]), float(point[1])), float(deviation), confidence)
                if flow is not None:
                    return flow
                continue
            obj, prob = self.learner.best_object(i, self.scene)
            self._place(obj, tuple(self.learner.locations[i].mean))
            if learns_from_execution(self.learner.spaces[i], self.options, obj, prob):
                before = self.learner.spaces[i].size
                update = self._observe(i, Evidence("execution", True, obj=obj))
                if not isinstance(update, Update):
                    return update
                if update.size_after != before:
                    self._emit_update(update)
        return None

    def _ask(self, choice: Choice, point: tuple[float, float], deviation: float, confidence: float) -> Interrupted:
        c = choice.candidate
        obj = self.by_id.get(c.object_id) if c.object_id is not None else None
        if obj is None:
            obj, _ = self.learner.best_object(c.action, self.scene)
        key, belief = asked_key(choice, obj), yes_probability(self.learner, choice, obj)
        named = obj.id if key[0] == "label" else None  # the object a label question names
        asked = criteria_question(self.task, self.learner, choice, obj, self.state.iteration, confidence,
                                  again=again_reason(self.state.asked, key, named))
        self._emit(asked)
        answer = self._answer(asked.question)
        if not isinstance(answer, bool):
            return answer
        self._set(asked=remember(self.state.asked, key, answer, belief, named))
        if isinstance(asked.question, FeatureQuestion):
            evidence = Evidence("feature", answer, attribute=asked.question.attribute)
        else:
            evidence = Evidence("label", answer, obj=obj)
        update = self._observe(c.action, evidence)
        if not isinstance(update, Update):
            return update
        self._emit_update(update)

        if skips_location(self.options, asked.question, answer):
            # A rejected object never teaches where the action's object goes: the robot puts its best
            # object at its current idea of the place, and asks nothing about it.
            best, _ = self.learner.best_object(c.action, self.scene)
            self._place(best, tuple(self.learner.locations[c.action].mean))
            return None
        placement = self._place(obj, point)
        if answered_here(self.options, self.state.located, c.action, placement.settled):
            return None  # the same settled point again: its answer is known, nothing to ask
        self._set(located=(*self.state.located, (c.action, *placement.settled)))
        where = location_question(self.task, c.action, obj, placement, point, deviation, self.state.iteration)
        self._emit(where)
        accepted = self._answer(where.question, placement.settled)
        if not isinstance(accepted, bool):
            return accepted
        if accepted:
            learner, update = self.learner.observe_location(c.action, placement.settled, "location")
            self._set(learner=learner)
            self._emit_update(update)
        return None

    def _place(self, obj: SceneObject, point: tuple[float, ...]) -> Any:
        """Put ``obj`` at ``point``; a point whose tile would overhang the table's end is moved in to the
        edge (the robot places on the table, whatever its location model says)."""
        t = time.perf_counter()
        placement = self.table.place(obj, (onto_table(self.table, obj, float(point[0])), point[1]))
        self.physics_s += time.perf_counter() - t
        self._emit(ev.ObjectPlaced(self.state.iteration, placement, TableSnapshot.of(self.table)))
        return placement
