"""The loop of one session: demonstrations, then iterations of query → execute → update, to the stop.

The session owns the clock-free logic only; it reports every event to an ``emit(topic, message)``
callback (the recorder, a collector, or nothing) and returns a ``SessionResult``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from altl.core.domain import SceneObject, Task
from altl.core.rngs import Rngs
from altl.core.version import __version__
from altl.errors import AltlError, ContradictionError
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
from altl.learning.learner import Evidence, Learner, Update
from altl.learning.strategies import Choice, get_strategy
from altl.sessions.runs import SessionConfig, SessionResult, TraceEntry
from altl.teachers import Question, SessionEnded, Teacher, UndoRequested
from altl.teachers.wording import explain_criteria, explain_location, question_text

Emit = Callable[[str, Any], None]

MAX_VERIFY_DEMOS = 3  # verification demonstrations a ``verify`` session may ask for


def _ignore(topic: str, message: Any) -> None:
    return None


def object_msg(task: Task, obj: SceneObject) -> ObjectMsg:
    return ObjectMsg(obj.id, task.domain.object_values(obj), task.domain.describe(obj))


class Session:
    """Runs one session of ``config`` with ``teacher``; see ``run``."""

    def __init__(
        self,
        config: SessionConfig,
        teacher: Teacher,
        rngs: Rngs,
        emit: Emit | None = None,
    ) -> None:
        from altl.world.table import Table  # physics only where a session runs

        self.config = config
        self.task = config.task
        self.options = config.options
        self.teacher = teacher
        self.rng = rngs.learner
        self.emit: Emit = emit or _ignore
        self.recording = emit is not None  # table snapshots are built only when someone listens
        self.strategy = get_strategy(config.strategy)
        self.table = Table(self.task.domain, config.scene)
        self.scene = list(config.scene)
        self.by_id = {o.id: o for o in self.scene}
        self.learner = Learner.start(self.task, self.options)
        self.trace: list[TraceEntry] = []
        self.version_space: list[int] = []
        self.queries = {"demo": 0, "label": 0, "feature": 0, "location": 0}
        self.executions = 0
        self.demos_given = 0
        self.demo_queries = 0
        self.iteration = 0
        self.contradictions: list[str] = []
        self.physics_s = 0.0
        self._snapshots: list[dict[str, Any]] = []
        self._answers_this_iteration = 0
        self.bound_bits: float | None = None
        self.verify_demos = 0
        self._contradictions_at_demo = 0

    # -- the loop --------------------------------------------------------------------------------
    def run(self) -> SessionResult:
        """Demonstrations, then iterations until no query is worth asking (or the teacher stops)."""
        t0 = time.perf_counter()
        self.emit("/altl/session", self._session_msg())
        stopped_by = "converged"
        try:
            for _ in range(self.config.demos):
                self._initial_demonstration()
            while True:
                if self.iteration >= self.options.max_iterations:
                    stopped_by = "max-iterations"
                    break
                try:
                    if not self._iterate():
                        stopped_by = "converged" if self.learner.converged else "no-query"
                        break
                except UndoRequested:
                    self._undo()
        except SessionEnded as e:
            stopped_by = f"teacher: {e}" if str(e) else "teacher"
        return SessionResult(
            config=self.config,
            learner=self.learner,
            trace=self.trace,
            version_space=self.version_space,
            queries={**self.queries, "total": sum(self.queries.values())},
            executions=self.executions,
            bound_bits=self.bound_bits if self.bound_bits is not None else float("nan"),
            stopped_by=stopped_by,
            contradictions=self.contradictions,
            seconds=time.perf_counter() - t0,
            physics_seconds=self.physics_s,
        )

    def _iterate(self) -> bool:
        """One iteration; ``False`` when the learner stops."""
        self.iteration += 1
        self._snapshot()
        pairing = self.learner.pairing(self.scene)
        V = self.learner.total_size
        self.version_space.append(V)
        wants_demo = self.learner.needs_demonstration or (
            pairing.confidence < self.options.confidence_threshold
            and self.demo_queries < self.options.max_demo_queries
        )
        passive = not self.strategy.asks
        if (passive and not wants_demo and not self.learner.converged
                and self.demo_queries < self.options.passive_max_demos):
            wants_demo = True
        choices: list[Choice] = []
        if not wants_demo and self.strategy.asks:
            choices = self.strategy.choose(self.learner.candidates(self.scene), self.rng)
        stopped = not wants_demo and not choices
        if stopped and self._wants_verification():
            wants_demo, stopped = True, False
            self.verify_demos += 1
        self.emit(
            "/altl/iteration",
            IterationMsg(self.iteration, V, list(pairing.object_ids), pairing.confidence, stopped),
        )
        if wants_demo:
            self._contradictions_at_demo = len(self.contradictions)
            self.demo_queries += 1
            self.queries["demo"] += 1
            self.emit(
                "/altl/query",
                QueryMsg(self.iteration, "demo", None, None, confidence=pairing.confidence,
                         text="Please show me the whole task."),
            )
            self.trace.append(
                TraceEntry(self.iteration, V, None, None, _query_dict("demo"), True, None, None,
                           pairing.confidence)
            )
            self._demonstrate(requested=True)
            return True
        if self.bound_bits is None:
            # Σ log2 |V_i| when the first criteria question is about to be asked (after any
            # demonstration queries): what the answers still have to tell.
            self.bound_bits = self.learner.bound_bits()
        if stopped:
            self.trace.append(TraceEntry(self.iteration, V, None, None, None, None, None, None,
                                         pairing.confidence))
            return False
        self._execute(choices, V, pairing.confidence)
        return True

    def _wants_verification(self) -> bool:
        """``verify`` recovery: before stopping, ask for a demonstration to check what was learned;
        stop once one raises no contradiction (at most ``MAX_VERIFY_DEMOS``)."""
        if self.config.recovery != "verify" or self.verify_demos >= MAX_VERIFY_DEMOS:
            return False
        if self.verify_demos == 0:
            return True
        return len(self.contradictions) > self._contradictions_at_demo  # the last check found something

    # -- demonstrations --------------------------------------------------------------------------
    def _initial_demonstration(self) -> None:
        """One demonstration before active learning; taken back (a rejected contradiction), it is
        given again."""
        while True:
            learner, given = self.learner, self.demos_given
            self.version_space.append(self.learner.total_size)
            try:
                self._demonstrate(requested=False)
                return
            except UndoRequested:
                self.learner, self.demos_given = learner, given
                self.version_space.pop()
                self.emit("/altl/answer", AnswerMsg(self.iteration, "undo", None, True, self.teacher.kind))

    def _demonstrate(self, requested: bool) -> None:
        t = time.perf_counter()
        self.table.reset()
        self.table, placements = self.teacher.demonstrate(self.table, self.demos_given)
        self.physics_s += time.perf_counter() - t
        if len(placements) != len(self.task.actions):
            raise AltlError(
                f"a demonstration has {len(placements)} steps, the task has {len(self.task.actions)}"
            )
        self.demos_given += 1
        steps = [
            DemoStepMsg(i, a.label, object_msg(self.task, p.obj), list(p.commanded), list(p.settled))
            for i, (a, p) in enumerate(zip(self.task.actions, placements, strict=True))
        ]
        self.emit("/altl/demonstration", DemonstrationMsg(self.iteration, self.demos_given, requested, steps))
        if self.recording:
            # One snapshot per placement, as in executions: the physics is deterministic, so placing
            # the demonstration again on an empty table passes through the same states.
            from altl.world.table import Table

            again = Table(self.task.domain, self.config.scene)
            for p in placements:
                again.place(p.obj, p.commanded)
                self.emit("/altl/table", table_message(self.task.domain, again, self.iteration))
        for i, p in enumerate(placements):
            update = self._observe(i, Evidence("demonstration", True, obj=p.obj))
            self.learner, _ = self.learner.observe_location(i, p.settled, "demonstration")
            self._emit_update(update)

    # -- executions ------------------------------------------------------------------------------
    def _execute(self, choices: list[Choice], V: int, confidence: float) -> None:
        queried = {c.candidate.action: c for c in choices}
        points = {
            a: self.learner.locations[a].query_point(self.rng, self.options.distance_threshold)
            for a in sorted(queried)
        }
        t = time.perf_counter()
        self.table.reset()
        self.physics_s += time.perf_counter() - t
        self.executions += 1
        for i in range(len(self.task.actions)):
            if i in queried:
                self._ask(queried[i], points[i], V, confidence)
                continue
            obj, prob = self.learner.best_object(i, self.scene)
            self._place(obj, tuple(self.learner.locations[i].mean))
            if prob >= self.options.update_threshold:
                before = self.learner.spaces[i].size
                update = self._observe(i, Evidence("execution", True, obj=obj))
                if update.size_after != before:
                    self._emit_update(update)

    def _ask(self, choice: Choice, query_point: tuple, V: int, confidence: float) -> None:
        c = choice.candidate
        i = c.action
        obj = self.by_id.get(c.object_id) if c.object_id is not None else None
        if obj is None:
            obj, _ = self.learner.best_object(i, self.scene)
        point, deviation = query_point
        text = question_text(self.task, c.kind, i, obj, c.attribute, c.value)
        feature = value = None
        if c.kind == "feature":
            feature, values = self.task.domain.attributes[c.attribute]
            value = values[c.value]
        label = self.task.actions[i].label
        asked_obj = object_msg(self.task, obj) if c.kind == "label" or c.object_id is not None else None
        self.emit(
            "/altl/query",
            QueryMsg(self.iteration, c.kind, i, label, asked_obj, feature, value, info_gain=c.gain,
                     n_best=choice.n_best, confidence=confidence, text=text),
        )
        question = Question(c.kind, i, text, obj=obj, attribute=c.attribute, value=c.value,
                            explain=explain_criteria(self.task, self.learner.spaces[i], c.kind, i, obj, c.attribute))
        answer = self._answer(question, c.kind)
        if c.kind == "label":
            update = self._observe(i, Evidence("label", answer, obj=obj))
        else:
            update = self._observe(i, Evidence("feature", answer, attribute=c.attribute))
        self._emit_update(update)

        placement = self._place(obj, tuple(float(v) for v in point))
        loc_text = question_text(self.task, "location", i, point=placement.settled)
        self.emit(
            "/altl/query",
            QueryMsg(self.iteration, "location", i, label, object_msg(self.task, obj),
                     point=[float(v) for v in point], deviation=float(deviation), text=loc_text),
        )
        explain = explain_location(label, obj, placement.settled, deviation)
        loc_answer = self._answer(
            Question("location", i, loc_text, obj=obj, placement=placement, explain=explain),
            "location", placement.settled,
        )
        if loc_answer:
            self.learner, update = self.learner.observe_location(i, placement.settled, "location")
            self._emit_update(update)
        self.trace.append(
            TraceEntry(
                self.iteration, V, i, label,
                _query_dict(c.kind, obj.id if asked_obj else None, feature, value),
                answer, c.gain, choice.n_best, confidence,
                location={"point": [float(v) for v in point], "settled": list(placement.settled),
                          "answer": loc_answer, "deviation": float(deviation)},
                execution=self.executions,
                V_after=self.learner.total_size,
            )
        )

    def _place(self, obj: SceneObject, point: tuple[float, float]):
        t = time.perf_counter()
        placement = self.table.place(obj, point)
        self.physics_s += time.perf_counter() - t
        if self.recording:
            self.emit("/altl/table", table_message(self.task.domain, self.table, self.iteration))
        return placement

    # -- answers, updates, contradictions ------------------------------------------------------------
    def _answer(self, question: Question, kind: str, settled=None) -> bool:
        answer = bool(self.teacher.answer(question))
        self._answers_this_iteration += 1
        self.queries[kind] += 1
        self.emit(
            "/altl/answer",
            AnswerMsg(self.iteration, kind, question.action, answer, self.teacher.kind,
                      list(settled) if settled is not None else None),
        )
        return answer

    def _observe(self, action: int, evidence: Evidence) -> Update:
        try:
            self.learner, update = self.learner.observe(action, evidence)
            return update
        except ContradictionError as e:
            message = str(e)
        self.contradictions.append(message)
        keep = bool(self.teacher.confirm_contradiction(message))
        self._answers_this_iteration += 1  # so that taking it back undoes this iteration only
        self.emit("/altl/answer", AnswerMsg(self.iteration, "contradiction", action, keep, self.teacher.kind))
        if not keep:
            raise UndoRequested(message)
        if self.config.recovery == "none":
            size = self.learner.spaces[action].size
            self._emit_update(Update(action, evidence.cause, size, size), contradiction=message)
            return Update(action, evidence.cause, size, size)
        self.learner, update, dropped = self.learner.recover(action, evidence)
        note = f"{message}; rebuilt, dropping {len(dropped)} earlier answer(s)"
        self._emit_update(update, contradiction=note)
        return Update(action, evidence.cause, update.size_after, update.size_after)

    def _emit_update(self, update: Update, contradiction: str | None = None) -> None:
        i = update.action
        loc = self.learner.locations[i]
        space = self.learner.spaces[i]
        hyps = [h.as_mapping(self.task.domain) for h in space.hypotheses(limit=64)]
        self.emit(
            "/altl/update",
            UpdateMsg(
                self.iteration, i, update.cause, update.size_before, update.size_after, hyps,
                LocationStateMsg(
                    loc.mean.tolist() if loc.n else None, loc.cov.tolist(), loc.n
                ),
                contradiction,
            ),
        )

    # -- undo ------------------------------------------------------------------------------------
    def _snapshot(self) -> None:
        self._snapshots.append(
            {
                "learner": self.learner,
                "rng": self.rng.bit_generator.state,
                "trace": len(self.trace),
                "version_space": len(self.version_space),
                "queries": dict(self.queries),
                "executions": self.executions,
                "iteration": self.iteration - 1,
                "demo_queries": self.demo_queries,
                "demos_given": self.demos_given,
                "verify_demos": self.verify_demos,
                "answers": self._answers_this_iteration,
            }
        )
        self._answers_this_iteration = 0

    def _undo(self) -> None:
        """Go back to the start of the iteration holding the last answer, and ask again."""
        snap = self._snapshots.pop()
        if self._answers_this_iteration == 0 and self._snapshots and snap["answers"] > 0:
            snap = self._snapshots.pop()
        self.learner = snap["learner"]
        self.rng.bit_generator.state = snap["rng"]
        del self.trace[snap["trace"] :]
        del self.version_space[snap["version_space"] :]
        self.queries = snap["queries"]
        self.executions = snap["executions"]
        self.iteration = snap["iteration"]
        self.demo_queries = snap["demo_queries"]
        self.demos_given = snap["demos_given"]
        self.verify_demos = snap["verify_demos"]
        self._answers_this_iteration = 0
        self.emit("/altl/answer", AnswerMsg(self.iteration + 1, "undo", None, True, self.teacher.kind))

    # -- records ---------------------------------------------------------------------------------
    def _session_msg(self) -> SessionMsg:
        from altl.files.taskdata import task_to_dict

        c = self.config
        return SessionMsg(
            altl_version=__version__,
            task=task_to_dict(c.task),
            scene_name=c.scene_name,
            scene=[object_msg(c.task, o) for o in c.scene],
            options=c.options.to_dict(),
            strategy=c.strategy,
            seed=c.seed,
            trial=c.trial,
            teacher=self.teacher.kind,
            noise=c.noise,
            demos=c.demos,
            recovery=c.recovery,
        )


def _query_dict(kind: str, obj: int | None = None, feature: str | None = None, value: str | None = None):
    return {"kind": kind, "object": obj, "feature": feature, "value": value}
