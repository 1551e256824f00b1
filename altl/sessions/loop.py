"""The loop of one session: demonstrations, then iterations of query → execute → update, to the stop.

The loop decides and reports: every step is an event (``altl.sessions.events``) sent to the
listeners (the recorder, a collector, or nobody) and folded into the session's ``Trace``, which
becomes the ``SessionResult``. Everything an undo takes back is one frozen ``LoopState``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from altl.core.evolve import evolve
from altl.core.plugins import shown as shown_value
from altl.core.rngs import Rngs
from altl.core.stops import check_stopped
from altl.errors import AltlError, PluginError
from altl.learning.learner import Evidence, Learner, Update
from altl.learning.recovery import get_policy
from altl.learning.strategies import Choice, get_strategy
from altl.sessions import events as ev
from altl.sessions.executing import Executing
from altl.sessions.runs import SessionConfig, SessionResult
from altl.sessions.state import Given, LoopState
from altl.teachers import Demonstration, Quit, Teacher, Undo, teacher_id_of
from altl.teachers.demo_check import problem as demo_problem
from altl.teachers.protocol import kind_of

Listener = Callable[[ev.Event], None]


@dataclass(frozen=True)
class _Stop:
    """The learner has nothing worth asking: the session stops."""


Flow = Undo | Quit | _Stop | None  # what ends an iteration early (None: it went to its end)


class Session(Executing):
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
        self.policy = get_policy(config.recovery, config.options.demo_conflict)
        self.table = Table(self.task.domain, config.scene, rest_rule=self.options.rest_rule)
        self.scene = list(config.scene)
        self.by_id = {o.id: o for o in self.scene}
        self.state = LoopState(Learner.start(self.task, self.options))
        self._saved: list[LoopState] = []  # the state at the end of each iteration before this one
        self._again: list[Given] = []  # answers to give again after an undo, before asking the teacher
        self._take_back = 1  # how many of the iteration's last answers the next undo takes back
        self.undos = 0  # taken back in the session so far; at max_undos it stops (an undo does not undo this)
        self.physics_s = 0.0

    @property
    def iteration(self) -> int:
        return self.state.iteration

    def _set(self, **changes: Any) -> None:
        self.state = evolve(self.state, **changes)

    def _emit(self, event: ev.Event) -> None:
        trace = self.state.trace
        folded = trace.fold(event)
        if folded is not trace:  # most events leave the trace as it is: then the state is kept too
            self._set(trace=folded)
        for listen in self.listeners:
            listen(event)

    # -- the loop --------------------------------------------------------------------------------
    def run(self) -> SessionResult:
        """Demonstrations, then iterations until no query is worth asking (or the teacher stops).

        Raises:
            PluginError: a plug-in teacher or strategy misbehaved; it says in which task and trial.
        """
        t0 = time.perf_counter()
        self._emit(ev.SessionStarted(self.config, kind_of(self.teacher), teacher_id_of(self.teacher)))
        try:
            stopped_by = self._run()
        except PluginError as e:
            raise e.within(f"{self.task.name}, trial {self.config.trial}") from e.__cause__
        self._emit(ev.SessionStopped(self.state.iteration, stopped_by))
        return self.state.trace.result(self.config, self.learner, stopped_by, time.perf_counter() - t0,
                                       self.physics_s, self.teacher.kind, teacher_id_of(self.teacher))

    def _run(self) -> str:
        for _ in range(self.config.demos):
            stopped_by = self._initial_demonstration()
            if stopped_by is not None:
                return stopped_by
        while self.state.iteration < self.options.max_iterations:
            check_stopped()  # a stop Python dropped in a finalizer (see altl.core.stops)
            flow = self._iterate()
            if isinstance(flow, Quit):
                return self._quit(flow)
            if isinstance(flow, Undo) and self._take_undo():
                return "max-undos"
            if isinstance(flow, _Stop):
                return self._why_stopped()
        return "max-iterations"

    def _quit(self, quit_: Quit) -> str:
        if quit_.said:
            self._emit(ev.TeacherQuit(self.state.iteration, self.teacher.kind, quit_.reason))
        return f"teacher: {quit_.reason}" if quit_.reason else "teacher"

    def _why_stopped(self) -> str:
        learner = self.learner
        if learner.converged:
            return "converged"  # one hypothesis per action: what the paper's learner stops at
        if learner.done:
            return "confident"
        return "no-query" if self.strategy.asks else "demo-budget"  # passive: passive_max_demos were given

    def _iterate(self) -> Flow:
        """One iteration, to its end or to what ended it."""
        self._saved.append(evolve(self.state, rng=self.rng.bit_generator.state))
        self._set(iteration=self.state.iteration + 1, answers=0, given=())
        s, learner = self.state, self.state.learner
        pairing = learner.pairing(self.scene)  # what decides the iteration first; its events after IterationStarted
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
    def _initial_demonstration(self) -> str | None:
        """One demonstration before active learning; taken back (a rejected contradiction), it is
        given again. What stopped the session, if anything did."""
        while True:
            before = self.state
            flow = self._demonstrate(requested=False)
            if isinstance(flow, Quit):
                return self._quit(flow)
            if not isinstance(flow, Undo):
                return None
            self.state = before
            self._emit(ev.Undone(self.state.iteration, self.teacher.kind))
            if self._undos_used_up():
                return "max-undos"

    def _demonstrate(self, requested: bool) -> Flow:
        s = self.state
        self._emit(ev.DemonstrationStarted(s.iteration, s.learner.total_size, requested))
        t = time.perf_counter()
        self.table.reset()
        shown = self.teacher.demonstrate(self.table, s.demos_given)
        self.physics_s += time.perf_counter() - t
        if isinstance(shown, Quit):
            return self._checked("demonstrate()", shown)
        if not isinstance(shown, Demonstration):  # any teacher's: a program's own is called as it is
            raise PluginError(f"teacher {self.teacher.kind!r} returned {shown_value(shown)} from demonstrate(), not "
                              "a Demonstration or Quit")
        wrong = demo_problem(shown, self.task.domain, len(self.task.actions))  # a NaN point, an object unknown
        if wrong is not None:
            raise PluginError(f"teacher {self.teacher.kind!r} returned a Demonstration from demonstrate() that "
                              f"cannot be used: {wrong}")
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
