"""Whole sessions on the pymunk table with the oracle teacher: determinism, the oracle's demonstrations,
convergence and noise (the strategies' shared contract is in tests/learning/test_strategies.py).

Physics makes these the slow tests: each session is kept small (random scenes of one object per action).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from altl.evaluation.runner import TrialSpec, run_trial
from altl.sessions.runjson import run_json

TASKS = Path(__file__).resolve().parents[2] / "tasks"
TIMING = ("seconds", "physics_seconds")


def spec(name: str, **kw) -> TrialSpec:
    return TrialSpec(str(TASKS / f"{name}.yaml"), **kw)


def without_timing(run: dict) -> dict:
    return {k: v for k, v in run.items() if k not in TIMING}


def of(messages, topic):
    return [m for t, m in messages if t == topic]


# -- determinism -----------------------------------------------------------------------------------
def test_same_seed_and_trial_give_identical_runs():
    s = spec("sandwich", scene="random", seed=11, trial=2)
    assert without_timing(run_trial(s)) == without_timing(run_trial(s))


def test_same_seed_and_trial_emit_identical_messages(sandwich, run_session):
    s = spec("sandwich", scene="random", seed=4, trial=1)
    _, first = run_session(s, sandwich)
    _, second = run_session(s, sandwich)
    assert len(first) > 20
    assert first == second


def test_different_trials_differ(sandwich, run_session):
    runs = [run_session(spec("sandwich", seed=6, trial=t), sandwich) for t in (0, 1)]
    commanded = [
        [step.commanded for d in of(msgs, "/altl/demonstration") for step in d.steps] for _, msgs in runs
    ]
    assert commanded[0] != commanded[1]  # the oracle draws its release points per trial
    random_runs = [run_trial(spec("sandwich", scene="random", seed=6, trial=t)) for t in (0, 1)]
    assert random_runs[0]["scene_objects"] != random_runs[1]["scene_objects"]


# -- the oracle ------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["sandwich", "coffee"])
def test_oracle_demonstrations_settle_within_accept_radius(name, request, run_session):
    task = request.getfixturevalue(name)
    demos = []
    for seed in range(4):
        # two demos from the task file, then (random scenes) the oracle's own on a demo query
        result, msgs = run_session(spec(name, scene="random", seed=seed, demos=2), task)
        demos += [(seed, d) for d in of(msgs, "/altl/demonstration")]
    radius = result.config.options.accept_radius
    assert len(demos) >= 8
    outside = []
    for seed, d in demos:
        assert len(d.steps) == task.n_actions
        for step in d.steps:
            action = task.actions[step.action]
            assert action.criteria.accepts(task.domain.make_object(step.object.values))
            distance = action.expectation.mahalanobis(step.settled)
            if distance > radius:
                outside.append((seed, d.index, action.label, step.object.text, step.settled, distance))
    assert outside == []


# -- convergence -----------------------------------------------------------------------------------
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10**6), name=st.sampled_from(["sandwich", "coffee"]))
def test_paper_strategy_converges_to_the_truth_on_random_scenes(seed, name):
    run = run_trial(spec(name, scene="random", seed=seed))
    assert run["converged"] and run["correct"], run["stopped_by"]
    assert run["stopped_by"] == "converged"
    assert run["trace"][-1]["query"] is None


# -- noise -----------------------------------------------------------------------------------------
def test_noisy_teacher_never_crashes_and_contradictions_are_recorded(sandwich, coffee, run_session):
    recorded = 0
    for task, name, seeds in ((sandwich, "sandwich", range(4, 20)), (coffee, "coffee", range(10))):
        for seed in seeds:
            result, msgs = run_session(spec(name, scene="random", seed=seed, noise=0.3), task)
            assert result.stopped_by in ("converged", "no-query", "demo-budget", "max-iterations")
            updates = of(msgs, "/altl/update")
            assert all(u.size_after >= 1 for u in updates)
            flagged = [u for u in updates if u.contradiction is not None]
            assert len(flagged) == len(result.contradictions)
            assert len(run_json(result)["contradictions"]) == len(result.contradictions)
            recorded += len(result.contradictions)
    assert recorded > 0


def test_the_run_of_a_session_names_its_own_teacher_and_teacher_id(sandwich):
    # A teacher passed to Session directly, not through the batch runner: its run says who taught
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.evaluation.summary import summarize
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.teachers import OracleTeacher
    from altl.world.scenes import scene_objects

    class Participant(OracleTeacher):
        kind = "participant"
        teacher_id = "P07"

    options, rngs = task_options(sandwich), make_rngs(0)
    name, objects = scene_objects(sandwich, "paper", rngs.scene, options.scene_objects)
    config = SessionConfig(sandwich, name, objects, options, strategy="paper", seed=0)
    run = run_json(Session(config, Participant(sandwich, options, rngs.teacher), rngs).run())
    assert (run["teacher"], run["teacher_id"]) == ("participant", "P07")
    assert summarize([run])[0]["teacher"] == "participant"


@pytest.mark.parametrize("teacher_id", ["", "  ", "P\n07", 7])
def test_a_teacher_id_that_is_not_one_line_of_text_is_refused_before_the_session(sandwich, teacher_id):
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.errors import InputError
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.teachers import OracleTeacher
    from altl.world.scenes import scene_objects

    options, rngs = task_options(sandwich), make_rngs(0)
    name, objects = scene_objects(sandwich, "paper", rngs.scene, options.scene_objects)
    teacher = OracleTeacher(sandwich, options, rngs.teacher)
    teacher.teacher_id = teacher_id  # type: ignore[attr-defined]
    events = []
    session = Session(SessionConfig(sandwich, name, objects, options, strategy="paper", seed=0), teacher, rngs,
                      events.append)
    with pytest.raises(InputError, match="teacher_id is None or a non-empty string without control characters"):
        session.run()
    assert events == []  # nothing recorded of a session that cannot say who taught


def _direct_session(sandwich, teacher_class, path):
    """A session of ``teacher_class`` passed to Session directly, recorded to ``path``; what it raised."""
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.recording import recorded_session
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.sessions.wire import EventRecorder

    options, rngs = task_options(sandwich), make_rngs(0)
    config = SessionConfig(sandwich, "paper", sandwich.scenes["paper"], options, seed=0)
    try:
        with recorded_session(path) as emit:
            Session(config, teacher_class(sandwich, options, rngs.teacher), rngs, EventRecorder(emit)).run()
    except BaseException as e:  # noqa: BLE001 - what the session raised is the test's to look at
        return e
    return None


@pytest.mark.parametrize(("reply", "said"), [
    (lambda a: type(a)(seconds=-3.0), "returned Yes(seconds=-3.0) from answer(): seconds must be None or a finite "
                                      "time of at least 0"),
    (lambda a: "yes", "returned 'yes' from answer(), not Yes/No/Undo/Quit"),
])
def test_a_direct_teachers_bad_reply_is_refused_and_its_session_file_stays_readable(sandwich, tmp_path, reply, said):
    # The reply went into the file unchecked, and no altl tool could read the file back
    from altl.errors import PluginError
    from altl.evaluation.studies import read_session_run
    from altl.teachers import OracleTeacher

    class Careless(OracleTeacher):
        kind = "careless"

        def answer(self, question):
            return reply(super().answer(question))

    raised = _direct_session(sandwich, Careless, tmp_path / "s.mcap")
    assert isinstance(raised, PluginError) and f"teacher 'careless' {said}" in str(raised)
    back = read_session_run(tmp_path / "s.mcap")
    assert back.run["stopped_by"].startswith(f"error: PluginError: teacher 'careless' {said}")


def test_a_direct_teacher_that_exits_is_recorded_as_ended_by_an_error(sandwich, tmp_path):
    from altl.evaluation.studies import read_session_run
    from altl.teachers import OracleTeacher

    class Exiting(OracleTeacher):
        kind = "exiting"

        def answer(self, question):
            raise SystemExit(0)

    assert isinstance(_direct_session(sandwich, Exiting, tmp_path / "s.mcap"), SystemExit)
    assert read_session_run(tmp_path / "s.mcap").run["stopped_by"] == "error: SystemExit: 0"


@pytest.mark.parametrize("kind", [7, "", "a\nb"])
def test_a_teacher_kind_that_is_not_one_line_of_text_is_refused_before_anything_is_recorded(sandwich, tmp_path, kind):
    from altl.errors import InputError
    from altl.teachers import OracleTeacher

    odd = type("Odd", (OracleTeacher,), {"kind": kind})
    raised = _direct_session(sandwich, odd, tmp_path / "s.mcap")
    assert isinstance(raised, InputError) and "a teacher's kind is a non-empty string" in str(raised)
    assert not (tmp_path / "s.mcap").exists()


@pytest.mark.parametrize("noise", [float("nan"), -1.0, 1.5])
def test_noise_outside_zero_to_one_is_refused_by_the_session_and_the_batch(sandwich, noise):
    from altl.errors import InputError
    from altl.sessions.runs import SessionConfig

    with pytest.raises(InputError, match="is not a probability in \\[0, 1\\]"):
        SessionConfig(sandwich, "paper", sandwich.scenes["paper"], _options(sandwich), seed=0, noise=noise)
    with pytest.raises(InputError, match="is not a probability in \\[0, 1\\]"):
        run_trial(spec("sandwich", noise=noise))


def _options(task):
    from altl.core.options import task_options

    return task_options(task)


@pytest.mark.parametrize(("name", "factory"), [(5, object), ("a\nb", object), ("", object), ("mine", 42)])
def test_registering_a_strategy_or_teacher_takes_a_name_of_one_line_and_a_factory(name, factory):
    from altl.errors import InputError
    from altl.learning.strategies import register_strategy
    from altl.teachers.registry import register_teacher

    for register in (register_strategy, register_teacher):
        with pytest.raises(InputError, match="takes a name \\(a non-empty string of one line\\) and a factory"):
            register(name, factory)


@pytest.mark.parametrize(("change", "said"), [
    (lambda demo: None, "returned None from demonstrate(), not a Demonstration or Quit"),
    (lambda demo: type(demo)(demo.table, demo.placements[:1], demo.snapshots[:1]),
     "returned a Demonstration from demonstrate() that cannot be used: "),
])
def test_a_direct_teachers_unusable_demonstration_is_refused(sandwich, tmp_path, change, said):
    from altl.errors import PluginError
    from altl.teachers import OracleTeacher

    class Sloppy(OracleTeacher):
        kind = "sloppy"

        def demonstrate(self, table, index):
            return change(super().demonstrate(table, index))

    raised = _direct_session(sandwich, Sloppy, tmp_path / "s.mcap")
    assert isinstance(raised, PluginError) and f"teacher 'sloppy' {said}" in str(raised), raised
