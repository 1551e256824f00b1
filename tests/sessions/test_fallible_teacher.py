"""Sessions with a learner that assumes its teacher errs: stop rule, confidence, asking again, records."""

from __future__ import annotations

import math

import pytest

from altl.core.options import Options, task_options
from altl.core.rngs import make_rngs
from altl.files.recording import recorded_session
from altl.files.sessionfile import read_session
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.sessions.runs import SessionConfig
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, OracleTeacher
from altl.teachers.protocol import No, Yes
from altl.world.scenes import scene_objects


class OneSlip:
    """The oracle, except that its ``n``-th label or feature answer is the wrong one."""

    def __init__(self, oracle: OracleTeacher, n: int) -> None:
        self.oracle, self.n, self.count = oracle, n, 0
        self.kind = "oracle"

    def answer(self, question):
        reply = self.oracle.answer(question)
        if question.kind in ("label", "feature"):
            self.count += 1
            if self.count == self.n:
                return No() if isinstance(reply, Yes) else Yes()
        return reply

    def demonstrate(self, table, index):
        return self.oracle.demonstrate(table, index)

    def confirm_contradiction(self, message):
        return Yes()


def _session(task, eps: float, seed: int, teacher_of=None, scene: str = "random", listen=None, **options):
    opts = task_options(task, {"teacher_error": eps, **options})
    rngs = make_rngs(seed)
    name, objects = scene_objects(task, scene, rngs.scene, opts.scene_objects)
    config = SessionConfig(task, name, objects, opts, seed=seed, recovery="none")
    teacher = OracleTeacher(task, opts, rngs.teacher)
    if teacher_of is not None:
        teacher = teacher_of(teacher, rngs)
    return Session(config, teacher, rngs, listen).run()


@pytest.mark.parametrize("n", [1, 2, 3])
def test_one_wrong_answer_is_outweighed_when_the_learner_assumes_errors(sandwich, n):
    slipped = _session(sandwich, 0.1, seed=11, teacher_of=lambda t, r: OneSlip(t, n))
    assert slipped.correct and slipped.stopped_by == "confident"
    assert slipped.confidence >= Options().stop_confidence
    trusting = _session(sandwich, 0.0, seed=11, teacher_of=lambda t, r: OneSlip(t, n))
    assert trusting.stopped_by == "converged" and not trusting.correct  # the paper's learner is fooled


def test_every_question_asked_again_was_asked_before(coffee):
    agains = 0
    for seed in range(8):
        result = _session(coffee, 0.2, seed=seed, teacher_of=lambda t, r: NoisyTeacher(t, 0.2, r.teacher))
        codes = {o.id: o.codes for o in result.config.scene}  # a label question is about the object's values
        asked: list[tuple] = []
        for row in result.trace:
            if row.query is None or row.query["kind"] == "demo":
                continue
            key = (row.action, row.query["kind"], codes.get(row.query["object"]), row.query["feature"])
            if row.again is not None:
                agains += 1
                assert key in asked and row.again.startswith("I am asking this again")
            asked.append(key)
    assert agains > 0  # at 20 % wrong answers some question always comes back


def test_the_trace_carries_the_task_confidence_and_it_ends_at_the_result(coffee):
    result = _session(coffee, 0.1, seed=3)
    confidences = [row.task_confidence for row in result.trace]
    assert all(c is not None and 0.0 <= c <= 1.0 for c in confidences)
    assert confidences[-1] == pytest.approx(result.confidence)  # the final row is where it stopped
    assert result.trace[-1].query is None and result.confidence >= Options().stop_confidence
    run = run_json(result)
    assert run["teacher_error"] == 0.1 and run["confidence"] == result.confidence
    assert all(entry["probability"] is not None for entry in run["learned"])
    assert math.prod(entry["probability"] for entry in run["learned"]) == pytest.approx(run["confidence"])


def test_a_truthful_teacher_with_assumed_errors_is_always_right(coffee, sandwich):
    for task in (coffee, sandwich):
        for seed in range(6):
            result = _session(task, 0.1, seed=seed)
            assert result.correct and result.stopped_by == "confident", (task.name, seed)


def test_update_messages_list_posterior_probabilities_most_probable_first(tmp_path, coffee):
    path = tmp_path / "s.mcap"
    with recorded_session(path) as emit:
        _session(coffee, 0.1, seed=5, teacher_of=lambda t, r: NoisyTeacher(t, 0.1, r.teacher),
                 listen=EventRecorder(emit))
    updates = read_session(path).by_topic("/altl/update")
    assert updates
    for u in updates:
        p = u["probabilities"]
        assert len(p) == len(u["hypotheses"]) and p == sorted(p, reverse=True)
        assert sum(p) <= 1.0 + 1e-9
        assert u["cut"] == (u["size_after"] > len(p))
        if not u["cut"] and p:
            assert sum(p) == pytest.approx(1.0)
    iterations = read_session(path).by_topic("/altl/iteration")
    assert all(0.0 <= it["task_confidence"] <= 1.0 for it in iterations)


def test_with_the_paper_learner_update_probabilities_are_one_over_the_size(tmp_path, sandwich):
    path = tmp_path / "p.mcap"
    with recorded_session(path) as emit:
        _session(sandwich, 0.0, seed=2370, scene="paper", listen=EventRecorder(emit))
    for u in read_session(path).by_topic("/altl/update"):
        if u["hypotheses"]:
            assert u["probabilities"] == [1 / u["size_after"]] * u["size_after"]


WIDE_DOMAIN = """\
name: toys
attributes:
  color: [red, yellow, blue, green]
  size: [small, large]
  shape: [circle, triangle, rectangle, square]
  material: [wood, metal, plastic]
  pattern: [plain, striped, dotted]
tiles: {by: size, small: {width: 6.0, thickness: 2.0}, large: {width: 10.0, thickness: 3.0}}
table: {surface: 21.0}
"""
WIDE_TASK = """\
name: toy-tower
domain: toys.yaml
actions:
  - {label: base, criteria: {size: large, material: wood}, expectations: {mean: [0.0, 22.5], std: [5.0, 2.0]}}
  - {label: middle, criteria: {pattern: striped}, expectations: {mean: [0.0, 25.0], std: [5.0, 2.0]}}
  - {label: top, criteria: {color: red, shape: circle}, expectations: {mean: [0.0, 27.0], std: [5.0, 2.0]}}
"""


def test_a_task_with_five_attributes_survives_wrong_answers_too(tmp_path):
    from altl.files.taskfile import load_task

    (tmp_path / "toys.yaml").write_text(WIDE_DOMAIN)
    (tmp_path / "tower.yaml").write_text(WIDE_TASK)
    task = load_task(tmp_path / "tower.yaml")
    for seed in range(2):
        slipped = _session(task, 0.1, seed=seed, teacher_of=lambda t, r: OneSlip(t, 2))
        assert slipped.correct and slipped.stopped_by == "confident", seed
        noisy = _session(task, 0.1, seed=seed, teacher_of=lambda t, r: NoisyTeacher(t, 0.1, r.teacher))
        assert noisy.stopped_by == "confident" and noisy.confidence >= Options().stop_confidence
