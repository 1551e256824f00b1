"""Whole sessions on the pymunk table with the oracle teacher, and the strategies' shared contract.

Physics makes these the slow tests: each session is kept small (random scenes of one object per
action; the passive strategy capped at a few demonstrations).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from altl.evaluation.runner import TrialSpec, build_config, run_trial
from altl.learning.queries import binary_entropy
from altl.learning.strategies import STRATEGIES
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, OracleTeacher

TASKS = Path(__file__).resolve().parents[2] / "tasks"
TIMING = ("seconds", "physics_seconds")
CONVERGING = ("paper", "per-action", "feature-only", "random")
PASSIVE_CAP = (("max_iterations", 4),)  # passive never converges on a conjunction: keep it short


def spec(name: str, **kw) -> TrialSpec:
    if kw.get("strategy") == "passive":
        kw.setdefault("overrides", PASSIVE_CAP)
    return TrialSpec(str(TASKS / f"{name}.yaml"), **kw)


def without_timing(run: dict) -> dict:
    return {k: v for k, v in run.items() if k not in TIMING}


class GainChecker:
    """Wraps a strategy: every query it chooses must split the current version space."""

    def __init__(self, inner, session: Session):
        self.inner, self.session = inner, session
        self.name, self.asks = inner.name, inner.asks
        self.wants_demonstration = inner.wants_demonstration

    def choose(self, candidates, rng):
        choices = self.inner.choose(candidates, rng)
        learner = self.session.learner
        for choice in choices:
            c = choice.candidate
            assert c in candidates
            space = learner.spaces[c.action]
            if c.kind == "label":
                share = space.positive_votes([self.session.by_id[c.object_id]])[0] / space.size
            else:
                share = space.feature_counts()[c.attribute] / space.size
            assert 0 < share < 1, f"{self.name} chose a zero-gain {c.kind} query"
            assert c.gain == pytest.approx(float(binary_entropy(share)), abs=1e-12)
            assert choice.n_best >= 1
        return choices


def run_session(s: TrialSpec, task, check_gains: bool = False):
    """One trial as ``run_trial`` runs it, but keeping every emitted message."""
    config, rngs = build_config(s, task)
    teacher = OracleTeacher(task, config.options, rngs.teacher)
    if s.noise > 0:
        teacher = NoisyTeacher(teacher, s.noise, rngs.teacher)
    messages: list[tuple[str, object]] = []
    session = Session(config, teacher, rngs, EventRecorder(lambda topic, msg: messages.append((topic, msg))))
    if check_gains:
        session.strategy = GainChecker(session.strategy, session)
    return session.run(), messages


def of(messages, topic):
    return [m for t, m in messages if t == topic]


# -- determinism -----------------------------------------------------------------------------------
def test_same_seed_and_trial_give_identical_runs():
    s = spec("sandwich", scene="random", seed=11, trial=2)
    assert without_timing(run_trial(s)) == without_timing(run_trial(s))


def test_same_seed_and_trial_emit_identical_messages(sandwich):
    s = spec("sandwich", scene="random", seed=4, trial=1)
    _, first = run_session(s, sandwich)
    _, second = run_session(s, sandwich)
    assert len(first) > 20
    assert first == second


def test_different_trials_differ(sandwich):
    runs = [run_session(spec("sandwich", seed=6, trial=t), sandwich) for t in (0, 1)]
    commanded = [
        [step.commanded for d in of(msgs, "/altl/demonstration") for step in d.steps] for _, msgs in runs
    ]
    assert commanded[0] != commanded[1]  # the oracle draws its release points per trial
    random_runs = [run_trial(spec("sandwich", scene="random", seed=6, trial=t)) for t in (0, 1)]
    assert random_runs[0]["scene_objects"] != random_runs[1]["scene_objects"]


# -- the oracle ------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["sandwich", "coffee"])
def test_oracle_demonstrations_settle_within_accept_radius(name, request):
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


# -- the strategy contract -------------------------------------------------------------------------
def test_every_strategy_is_covered_by_the_contract():
    assert set(STRATEGIES) == {"paper", "per-action", "label-only", "feature-only", "random", "passive"}


@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_strategy_is_deterministic_for_a_seed(strategy):
    s = spec("coffee", scene="random", seed=21, trial=3, strategy=strategy)
    assert without_timing(run_trial(s)) == without_timing(run_trial(s))


@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_strategy_never_asks_a_zero_gain_query(strategy, sandwich, coffee):
    asked = 0
    for task, name in ((sandwich, "sandwich"), (coffee, "coffee")):
        for seed in (0, 1):
            result, msgs = run_session(spec(name, scene="random", seed=seed, strategy=strategy), task, True)
            criteria = [q for q in of(msgs, "/altl/query") if q.kind in ("label", "feature")]
            assert all(q.info_gain > 0 for q in criteria)
            assert len(criteria) == result.queries["label"] + result.queries["feature"]
            asked += len(criteria)
    if strategy == "passive":
        assert asked == 0
    else:
        assert asked > 0


@pytest.mark.parametrize("strategy", CONVERGING)
def test_strategy_converges_on_random_scenes_with_a_truthful_oracle(strategy):
    for name in ("sandwich", "coffee"):
        for seed in (0, 1, 2):
            run = run_trial(spec(name, scene="random", seed=seed, strategy=strategy))
            assert run["converged"] and run["correct"], (name, seed, run["stopped_by"])


def test_per_action_needs_no_more_executions_than_paper():
    for name in ("sandwich", "coffee"):
        for seed in range(3):
            paper = run_trial(spec(name, scene="random", seed=seed, strategy="paper"))
            per_action = run_trial(spec(name, scene="random", seed=seed, strategy="per-action"))
            assert per_action["converged"] and per_action["correct"]
            assert per_action["executions"] <= paper["executions"], (name, seed)


def test_passive_strategy_only_asks_for_demonstrations():
    run = run_trial(spec("coffee", scene="random", seed=2, strategy="passive"))
    assert run["queries"]["label"] == run["queries"]["feature"] == run["queries"]["location"] == 0
    assert run["queries"]["demo"] >= 1
    assert run["executions"] == 0


# -- noise -----------------------------------------------------------------------------------------
def test_noisy_teacher_never_crashes_and_contradictions_are_recorded(sandwich, coffee):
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
