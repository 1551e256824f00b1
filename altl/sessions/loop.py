"""The loop of one session: demonstrations, then iterations of query → execute → update, to the stop.

The loop decides and reports: every step is an event (``altl.sessions.events``) sent to the
listeners (the recorder, a collector, or nobody) and folded into the session's ``Trace``, which
becomes the ``SessionResult``. Everything an undo takes back is one frozen ``LoopState``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from altl.core.domain import SceneObject
from altl.core.rngs import Rngs
from altl.errors import AltlError, ContradictionError
from altl.learning.learner import Evidence, Learner, Update
from altl.learning.recovery import get_policy
from altl.learning.strategies import Choice, get_strategy
from altl.sessions import events as ev
from altl.sessions.asked_again import again_reason, asked_key, remember, yes_probability
from altl.sessions.questions import criteria_question, location_question
from altl.sessions.runs import SessionConfig, SessionResult
from altl.sessions.state import Given, LoopState, undo_target
from altl.teachers import FeatureQuestion, Question, Quit, TableSnapshot, Teacher, Undo, Yes

Listener = Callable[[ev.Event], None]
SAME_POINT_CM = 0.01  # settled points closer than this are one point: a question about it is not asked twice


@dataclass(frozen=True)
class _Stop:
    """The learner has nothing worth asking: the session stops."""


Flow = Undo | Quit | _Stop | None  # what ends an iteration early (None: it went to its end)


class Session:
    """Runs one session of ``config`` with ``teacher``; see ``run``.

    Args:
        listen: called with every event as it happens (e.g. ``EventRecorder``); none by default.
    """

    def __init__(self, config: SessionConfig, teacher: Teacher, rngs: Rngs, listen: Listener | None = None) -> None:
        from altl.world.table import Table  # physics only where a session runs

        self.config = config
        self.task = config.task
        self.options = config.options
        self.teacher = teacher
        self.rng = rngs.learner
        self.listeners: list[Listener] = [listen] if listen is not None else []
        self.strategy = get_strategy(config.strategy)
        self.policy = get_policy(config.recovery)
        self.table = Table(self.task.domain, config.scene, rest_rule=self.options.rest_rule)
        self.scene = list(config.scene)
        self.by_id = {o.id: o for o in self.scene}
        self.state = LoopState(Learner.start(self.task, self.options))
        self._saved: list[LoopState] = []  # the state at the end of each iteration before this one
        self._again: list[Given] = []  # answers to give again after an undo, before asking the teacher
        self._take_back = 1  # how many of the iteration's last answers the next undo takes back
        self.physics_s = 0.0

    @property
    def learner(self) -> Learner:
        return self.state.learner

    @property
    def iteration(self) -> int:
        return self.state.iteration

    def _set(self, **changes: Any) -> None:
        self.state = replace(self.state, **changes)

    def _emit(self, event: ev.Event) -> None:
        self._set(trace=self.state.trace.fold(event))
        for listen in self.listeners:
            listen(event)

    # -- the loop --------------------------------------------------------------------------------
    def run(self) -> SessionResult:
        """Demonstrations, then iterations until no query is worth asking (or the teacher stops)."""
        t0 = time.perf_counter()
        self._emit(ev.SessionStarted(self.config, self.teacher.kind, getattr(self.teacher, "teacher_id", None)))
        stopped_by = self._run()
        self._emit(ev.SessionStopped(self.state.iteration, stopped_by))
        return self.state.trace.result(self.config, self.learner, stopped_by, time.perf_counter() - t0,
                                       self.physics_s)

    def _run(self) -> str:
        for _ in range(self.config.demos):
            quit_ = self._initial_demonstration()
            if quit_ is not None:
                return f"teacher: {quit_.reason}" if quit_.reason else "teacher"
        while self.state.iteration < self.options.max_iterations:
            flow = self._iterate()
            if isinstance(flow, Quit):
                return f"teacher: {flow.reason}" if flow.reason else "teacher"
            if isinstance(flow, Undo):
                self._undo()
            elif isinstance(flow, _Stop):
                return self._why_stopped()
        return "max-iterations"

    def _why_stopped(self) -> str:
        learner = self.learner
        if learner.converged:
            return "converged"  # one hypothesis per action: what the paper's learner stops at
        return "confident" if learner.done else "no-query"

    def _iterate(self) -> Flow:
        """One iteration, to its end or to what ended it."""
        self._saved.append(replace(self.state, rng=self.rng.bit_generator.state))
        self._set(iteration=self.state.iteration + 1, answers=0, given=())
        s, learner = self.state, self.state.learner
        pairing = learner.pairing(self.scene)
        V = learner.total_size
        wants_demo = (
            learner.needs_demonstration
            or (pairing.confidence < self.options.confidence_threshold
                and s.demo_queries < self.options.max_demo_queries)
            or self.strategy.wants_demonstration(learner.converged, s.demo_queries, self.options)
        )
        choices: list[Choice] = []
        # Done (sure enough of every action's criteria): nothing is chosen, so no tie is drawn.
        if not wants_demo and not learner.done:
            choices = self.strategy.choose(learner.candidates(self.scene), self.rng)
        stopped = not wants_demo and not choices
        found = len(s.trace.contradictions) > s.contradictions_at_demo  # since the last demonstration query
        if stopped and self.policy.wants_check(s.checks, found):
            wants_demo, stopped = True, False
            self._set(checks=s.checks + 1)
        self._emit(ev.IterationStarted(s.iteration, V, pairing, wants_demo, stopped, learner.bound_bits(),
                                       learner.confidence()))
        if wants_demo:
            self._set(contradictions_at_demo=len(s.trace.contradictions), demo_queries=s.demo_queries + 1)
            self._emit(ev.DemonstrationAsked(s.iteration, V, pairing.confidence))
            return self._demonstrate(requested=True)
        if stopped:
            return _Stop()
        return self._execute(choices, pairing.confidence)

    # -- demonstrations --------------------------------------------------------------------------
    def _initial_demonstration(self) -> Quit | None:
        """One demonstration before active learning; taken back (a rejected contradiction), it is
        given again."""
        while True:
            before = self.state
            flow = self._demonstrate(requested=False)
            if not isinstance(flow, Undo):
                return flow if isinstance(flow, Quit) else None
            self.state = before
            self._emit(ev.Undone(self.state.iteration, self.teacher.kind))

    def _demonstrate(self, requested: bool) -> Flow:
        s = self.state
        self._emit(ev.DemonstrationStarted(s.iteration, s.learner.total_size, requested))
        t = time.perf_counter()
        self.table.reset()
        shown = self.teacher.demonstrate(self.table, s.demos_given)
        self.physics_s += time.perf_counter() - t
        if isinstance(shown, Quit):
            return shown
        if len(shown.placements) != len(self.task.actions):
            raise AltlError(
                f"a demonstration has {len(shown.placements)} steps, the task has {len(self.task.actions)}"
            )
        self.table = shown.table
        self._set(demos_given=s.demos_given + 1)
        self._emit(ev.DemonstrationGiven(s.iteration, s.demos_given + 1, requested, shown.placements, shown.snapshots))
        for i, p in enumerate(shown.placements):
            update = self._observe(i, Evidence("demonstration", True, obj=p.obj))
            if not isinstance(update, Update):
                return update
            learner, _ = self.learner.observe_location(i, p.settled, "demonstration")
            self._set(learner=learner)
            self._emit_update(update)
            if self.options.solvable_scenes and not self.learner.knows_scene(i):  # hard evidence, once
                update = self._observe(i, Evidence.usable_scene(self.scene))
                if not isinstance(update, Update):
                    return update
                if update.size_after != update.size_before:
                    self._emit_update(update)
        return None

    # -- executions ------------------------------------------------------------------------------
    def _execute(self, choices: list[Choice], confidence: float) -> Flow:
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
            if prob >= self.options.update_threshold:
                before = self.learner.spaces[i].size
                update = self._observe(i, Evidence("execution", True, obj=obj))
                if not isinstance(update, Update):
                    return update
                if update.size_after != before:
                    self._emit_update(update)
        return None

    def _ask(self, choice: Choice, point: tuple[float, float], deviation: float, confidence: float) -> Flow:
        c = choice.candidate
        obj = self.by_id.get(c.object_id) if c.object_id is not None else None
        if obj is None:
            obj, _ = self.learner.best_object(c.action, self.scene)
        key, belief = asked_key(choice, obj), yes_probability(self.learner, choice, obj)
        asked = criteria_question(self.task, self.learner, choice, obj, self.state.iteration, confidence,
                                  again=again_reason(self.state.asked, key))
        self._emit(asked)
        answer = self._answer(asked.question)
        if not isinstance(answer, bool):
            return answer
        self._set(asked=remember(self.state.asked, key, answer, belief))
        if isinstance(asked.question, FeatureQuestion):
            evidence = Evidence("feature", answer, attribute=asked.question.attribute)
        else:
            evidence = Evidence("label", answer, obj=obj)
        update = self._observe(c.action, evidence)
        if not isinstance(update, Update):
            return update
        self._emit_update(update)

        if self._skips_location(c.action, asked.question, answer):
            # A rejected object never teaches where the action's object goes: the robot puts its best
            # object at its current idea of the place, and asks nothing about it.
            best, _ = self.learner.best_object(c.action, self.scene)
            self._place(best, tuple(self.learner.locations[c.action].mean))
            return None
        placement = self._place(obj, point)
        if self._answered_here(c.action, placement.settled):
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

    def _skips_location(self, action: int, question: Question, answer: bool) -> bool:
        """``informative`` location questions: none about an object just rejected for the action."""
        return self.options.location_questions == "informative" and question.kind == "label" and not answer

    def _answered_here(self, action: int, settled: tuple[float, float]) -> bool:
        """Whether a location question about this settled point (within 0.01 cm) was answered before."""
        if self.options.location_questions != "informative":
            return False
        return any(a == action and abs(x - settled[0]) < SAME_POINT_CM and abs(z - settled[1]) < SAME_POINT_CM
                   for a, x, z in self.state.located)

    def _place(self, obj: SceneObject, point: tuple[float, ...]) -> Any:
        t = time.perf_counter()
        placement = self.table.place(obj, (point[0], point[1]))
        self.physics_s += time.perf_counter() - t
        self._emit(ev.ObjectPlaced(self.state.iteration, placement, TableSnapshot.of(self.table)))
        return placement

    # -- answers, updates, contradictions ------------------------------------------------------------
    def _answer(self, question: Question, settled: tuple[float, float] | None = None) -> bool | Undo | Quit:
        repeated, seconds = bool(self._again), None
        if repeated:
            value = self._again.pop(0).answer  # given before the answer an undo took back: given again
        else:
            answer = self.teacher.answer(question)
            if isinstance(answer, (Undo, Quit)):
                return answer
            value, seconds = answer.value, answer.seconds
        self._given(question.kind, value, question.text)
        self._emit(ev.AnswerGiven(self.state.iteration, question.kind, question.action, value,
                                  self.teacher.kind, settled, repeated, seconds))
        return value

    def _given(self, kind: str, value: bool, question: str) -> None:
        self._set(answers=self.state.answers + 1, given=(*self.state.given, Given(kind, value, question)))

    def _observe(self, action: int, evidence: Evidence) -> Update | Undo | Quit:
        try:
            learner, update = self.learner.observe(action, evidence)
            self._set(learner=learner)
            return update
        except ContradictionError as e:
            message = str(e)
        self._emit(ev.ContradictionFound(self.state.iteration, action, message))
        repeated, seconds = bool(self._again), None
        if repeated:
            kept = self._again.pop(0).answer
        else:
            keep = self.teacher.confirm_contradiction(message)
            if isinstance(keep, (Undo, Quit)):
                return keep
            kept, seconds = isinstance(keep, Yes), keep.seconds
        self._given("contradiction", kept, message)  # so that taking it back undoes this iteration only
        self._emit(ev.AnswerGiven(self.state.iteration, "contradiction", action, kept, self.teacher.kind,
                                  None, repeated, seconds))
        if not kept:
            # Taking the new evidence back: the answer that caused it goes too (a demonstration is
            # simply shown again).
            self._take_back = 2 if evidence.cause in ("label", "feature") else 1
            return Undo()
        resolved = self.policy.resolve(self.learner, action, evidence, message)
        self._set(learner=resolved.learner)
        self._emit_update(resolved.update, contradiction=resolved.note)
        size = resolved.update.size_after
        return Update(action, evidence.cause, size, size)

    def _emit_update(self, update: Update, contradiction: str | None = None) -> None:
        self._emit(ev.model_updated(self.state.iteration, update, self.learner, contradiction))

    # -- undo ------------------------------------------------------------------------------------
    def _undo(self) -> None:
        """Take back the last answer: go back to the start of its iteration and give that iteration's
        earlier answers again (option ``undo: iteration``, altl 0.1's rule: take back the whole
        iteration)."""
        drop, self._take_back = self._take_back, 1
        saved, given = undo_target(self._saved, self.state)
        if saved.rng is not None:
            self.rng.bit_generator.state = saved.rng
        took_back = None
        if given:
            last = given[-drop] if len(given) >= drop else given[0]
            if last.kind == "contradiction":  # the evidence taken back was a demonstration
                took_back = "the demonstration that conflicted with what was shown before; it is asked again"
            else:
                took_back = f"{'yes' if last.answer else 'no'!r} to {last.question}"
        if self.options.undo == "last-answer":
            self._again = list(given[:-drop]) if len(given) > drop else []
        self.state = replace(saved, answers=0, rng=None, given=())
        self._emit(ev.Undone(self.state.iteration + 1, self.teacher.kind, took_back))
