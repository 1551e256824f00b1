"""The strategies' shared contract, through whole sessions on the pymunk table with the oracle
teacher: every strategy is deterministic for a seed, never asks a zero-gain query, and (but passive)
converges; per-action needs no more executions than paper; passive only asks for demonstrations.

Physics makes these slow: each session is kept small (random scenes of one object per action; the
passive strategy capped at a few demonstrations).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from altl.evaluation.runner import TrialSpec, run_trial
from altl.learning.queries import binary_entropy
from altl.learning.strategies import STRATEGIES
from altl.sessions.loop import Session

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


def of(messages, topic):
    return [m for t, m in messages if t == topic]


# -- the strategy contract -------------------------------------------------------------------------
def test_every_strategy_is_covered_by_the_contract():
    assert set(STRATEGIES) == {"paper", "per-action", "label-only", "feature-only", "random", "passive"}


@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_strategy_is_deterministic_for_a_seed(strategy):
    s = spec("coffee", scene="random", seed=21, trial=3, strategy=strategy)
    assert without_timing(run_trial(s)) == without_timing(run_trial(s))


@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_strategy_never_asks_a_zero_gain_query(strategy, sandwich, coffee, run_session):
    asked = 0
    for task, name in ((sandwich, "sandwich"), (coffee, "coffee")):
        for seed in (0, 1):
            result, msgs = run_session(spec(name, scene="random", seed=seed, strategy=strategy), task, GainChecker)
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
