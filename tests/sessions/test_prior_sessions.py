"""Whole sessions with the sparse prior and the usable-scene promise, and every run's min_answers."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from altl.cli.app import app
from altl.core.domain import Criteria
from altl.evaluation.runner import TrialSpec, build_config, run_trial
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.teachers import OracleTeacher

TASKS = Path(__file__).resolve().parents[2] / "tasks"
SPARSE_SCENE = (("criteria_prior", "sparse"), ("solvable_scenes", True))


def session(name: str, trial: int, overrides=(), scene: str | None = "random", listen=None):
    spec = TrialSpec(str(TASKS / f"{name}.yaml"), scene=scene, trial=trial, overrides=overrides)
    task_path = Path(spec.task_path)
    from altl.files.taskfile import load_task

    task = load_task(task_path)
    config, rngs = build_config(spec, task)
    return Session(config, OracleTeacher(task, config.options, rngs.teacher), rngs, listen).run()


def fewest_by_brute_force(cards, demos, truth, scene, promise: bool) -> int:
    """Written here, apart from altl: every conjunction that accepts the demonstrations (and, with
    the promise, some scene object), then the smallest set of label/feature queries whose truthful
    answers leave only ``truth``."""
    hyps = []
    for choice in itertools.product(*[range(-1, k) for k in cards]):
        h = Criteria(tuple((a, v) for a, v in enumerate(choice) if v >= 0))
        if h.terms and all(h.accepts(d) for d in demos) and (not promise or any(h.accepts(o) for o in scene)):
            hyps.append(h)
    queries = [(True, o) for o in scene] + [(False, a) for a in range(len(cards))]

    def said(h, q):
        return h.accepts(q[1]) if q[0] else h.constrains(q[1])

    for n in range(len(queries) + 1):
        for subset in itertools.combinations(queries, n):
            if all(h == truth or any(said(h, q) != said(truth, q) for q in subset) for h in hyps):
                return n
    raise AssertionError("unreachable: the feature queries isolate any truth")


def check_min_answers(name: str, trials: int, overrides=()) -> list[int]:
    found = []
    for trial in range(trials):
        result = session(name, trial, overrides)
        run = run_json(result)
        task = result.config.task
        cards = tuple(len(v) for _, v in task.domain.attributes)
        expected = 0
        for i, action in enumerate(task.actions):
            demos = [e.obj for e in result.learner.evidence[i] if e.cause == "demonstration"]
            expected += fewest_by_brute_force(cards, demos, action.criteria, result.config.scene,
                                              promise=result.config.options.solvable_scenes)
        assert run["min_answers"] == expected
        assert run["min_answers"] <= run["queries"]["label"] + run["queries"]["feature"]
        assert run["correct"]
        found.append(run["min_answers"])
    return found


def test_coffee_min_answers_equal_an_independent_count_and_never_exceed_the_answers():
    found = check_min_answers("coffee", 40)
    assert 3.7 <= float(np.mean(found)) <= 4.6  # about 4.17 over many random scenes


def test_min_answers_count_the_usable_scene_when_the_learner_knows_it():
    check_min_answers("sandwich", 12, SPARSE_SCENE)


def test_efficiency_is_reported_only_for_runs_that_converged():
    run = run_trial(TrialSpec(str(TASKS / "coffee.yaml"), scene="random", overrides=(("max_iterations", 2),)))
    assert not run["converged"] and run["efficiency"] is None and run["bound_bits"] > 0
    done = run_trial(TrialSpec(str(TASKS / "coffee.yaml"), scene="random"))
    answers = done["queries"]["label"] + done["queries"]["feature"]
    assert done["converged"] and done["efficiency"] == done["bound_bits"] / answers
    assert done["answers_over_min"] == answers / done["min_answers"]


def test_bound_bits_leave_out_a_demonstration_after_the_last_answer():
    # ``verify`` asks for a checking demonstration after the questions: it told the answers nothing.
    events = []
    spec = TrialSpec(str(TASKS / "sandwich.yaml"), scene="paper", recovery="verify", trial=1)
    from altl.files.taskfile import load_task

    task = load_task(Path(spec.task_path))
    config, rngs = build_config(spec, task)
    result = Session(config, OracleTeacher(task, config.options, rngs.teacher), rngs, events.append).run()
    demos = [[e.obj for e in ev if e.cause == "demonstration"] for ev in result.learner.evidence]
    assert [len(d) for d in demos] == [3, 3, 3, 3]
    assert all(ev[-1].cause == "demonstration" for ev in result.learner.evidence)  # the check came last
    cards = tuple(len(v) for _, v in task.domain.attributes)
    left = []
    for d in demos:
        hyps = [c for c in itertools.product(*[range(-1, k) for k in cards]) if any(v >= 0 for v in c)]
        left.append(sum(all(v < 0 or o.codes[a] == v for a, v in enumerate(c) for o in d[:2]) for c in hyps))
    run = run_json(result)
    assert run["bound_bits"] == float(np.sum(np.log2(left)))
    at_first_question = next(e.bound_bits for e in events if type(e).__name__ == "IterationStarted"
                             and not e.demonstration)
    assert at_first_question == 4 * np.log2(3)  # Table II's |V| = 12 after two demonstrations: 3 each
    assert run["bound_bits"] == at_first_question  # not 2 * log2(3), what the check would have left


def test_a_usable_scene_update_is_recorded_and_replays(tmp_path):
    events = []
    result = session("sandwich", 3, SPARSE_SCENE, listen=events.append)
    scene_updates = [e for e in events if type(e).__name__ == "ModelUpdated" and e.cause == "scene"]
    assert scene_updates and all(u.size_after < u.size_before for u in scene_updates)
    assert run_json(result)["correct"] and run_json(result)["solvable_scenes"] is True
    run = run_trial(TrialSpec(str(TASKS / "sandwich.yaml"), scene="random", trial=3, overrides=SPARSE_SCENE,
                              record_dir=str(tmp_path)))
    replayed = CliRunner().invoke(app, ["replay", run["session_file"]])
    assert replayed.exit_code == 0, replayed.output


def test_a_table_that_breaks_the_promise_is_a_contradiction_and_the_learner_recovers():
    # The coffee's cup needs a square and its first demonstration is a small yellow square; on a
    # table of large objects without a yellow one or a square no hypothesis of the cup accepts
    # anything (a task file may not name such a scene, but a teacher may lay one out).
    from dataclasses import replace

    from altl.files.taskfile import load_task

    spec = TrialSpec(str(TASKS / "coffee.yaml"), scene="paper", overrides=(("solvable_scenes", True),))
    task = load_task(Path(spec.task_path))
    config, rngs = build_config(spec, task)
    scene = tuple(task.domain.parse_object(t, id=n + 1)
                  for n, t in enumerate(["large blue triangle", "large green circle", "large red rectangle"]))
    result = Session(replace(config, scene=scene), OracleTeacher(task, config.options, rngs.teacher), rngs).run()
    assert [c for c in result.contradictions if "promise that some object on the table can be used" in c]
    assert not result.learner.knows_scene(1)  # rebuilt without the promise
    assert result.learner.knows_scene(0) and result.learner.knows_scene(2)
    assert result.correct


def test_teach_says_when_the_scene_is_promised_usable(tmp_path):
    result = CliRunner().invoke(app, ["teach", "--set", "solvable_scenes=true", "--out", str(tmp_path / "s.mcap")],
                                input="q\n", env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "solvable_scenes is on" in result.output
    plain = CliRunner().invoke(app, ["teach", "--out", str(tmp_path / "t.mcap")], input="q\n")
    assert "solvable_scenes" not in plain.output
