"""A finished session as a run: the JSON object ``altl evaluate --json`` and ``altl replay --json`` write.

It holds the session's config, what was learned, Table II (``trace``), the counters, what the
criteria answers had to tell (``bound_bits``: Σ log2 |V_i| over the hypotheses the demonstrations
known to those answers leave), the fewest truthful answers that could have isolated the true criteria
from there with the run's scene and features (``min_answers``) and how well the location models match the ground truth.
"""

from __future__ import annotations

import math
from typing import Any

from altl.learning.min_answers import min_answers
from altl.sessions.quality import location_quality
from altl.sessions.runs import SessionConfig, SessionResult, TraceEntry


def _learned(result: SessionResult) -> list[dict[str, Any]]:
    task = result.config.task
    out = []
    for i, action in enumerate(task.actions):
        crit = result.learner.learned_criteria(i)
        probability = result.learner.map_probabilities()[i]
        loc = result.learner.locations[i]
        out.append(
            {
                "label": action.label,
                "criteria": crit.as_mapping(task.domain) if crit is not None else None,
                "probability": probability if crit is not None else None,
                "remaining": result.learner.spaces[i].size,
                "mean": loc.mean.tolist() if loc.n else None,
                "cov": loc.cov.tolist(),
                "n": loc.n,
            }
        )
    return out


def _truth(c: SessionConfig, t: TraceEntry) -> bool | None:
    """The answer the task file gives to ``t``'s criteria question (what the simulated teacher answers
    before any noise): whether its object meets the action's criteria, whether its attribute is one of
    them; ``None`` for a demonstration query and the stop, and for a feature question about a value the
    task file's criteria give the attribute another of (``Does the shape (circle) matter?`` of a
    rectangle, after a contradicting demonstration was kept): "yes" and "no" both read against the file."""
    if t.query is None or t.action is None or t.query["kind"] not in ("label", "feature"):
        return None
    criteria = c.task.actions[t.action].criteria
    if t.query["kind"] == "feature":
        wanted = criteria.as_mapping(c.task.domain).get(t.query["feature"])
        return None if wanted is not None and wanted != t.query["value"] else wanted is not None
    return criteria.accepts(next(o for o in c.scene if o.id == t.query["object"]))


def _located(c: SessionConfig, t: TraceEntry) -> dict[str, Any] | None:
    """``t``'s location question, with the task file's answer to it (``truth``): whether the object
    settled inside the action's accepted region (``accept_radius`` of its expectation)."""
    settled = t.location.get("settled") if t.location is not None else None
    if t.location is None or not settled or t.action is None:
        return t.location
    return {**t.location, "truth": c.task.actions[t.action].expectation.accepts(settled, c.options.accept_radius)}


def run_json(result: SessionResult, task_path: str | None = None) -> dict[str, Any]:
    """The run object of a finished session (``task_path``: the task file it was loaded from)."""
    c = result.config
    trace = [
        {
            "iteration": t.iteration,
            "V": t.V,
            "action": t.action,
            "label": t.label,
            "query": t.query,
            "answer": t.answer,
            "truth": _truth(c, t),
            "info_gain": t.info_gain,
            "n_best": t.n_best,
            "confidence": t.confidence,
            "location": _located(c, t),
            "execution": t.execution,
            "V_after": t.V_after,
            "task_confidence": t.task_confidence,
            "again": t.again,
        }
        for t in result.trace
    ]
    criteria_answers = result.queries["label"] + result.queries["feature"]
    bound = result.bound_bits
    fewest = min_answers(result.learner, [a.criteria for a in c.task.actions], c.scene)
    return {
        "task": c.task.name,
        "task_file": task_path,
        "strategy": c.strategy,
        "noise": c.noise,
        "teacher_error": c.options.teacher_error,
        "criteria_prior": c.options.criteria_prior,
        "solvable_scenes": c.options.solvable_scenes,
        "recovery": c.recovery,
        "scene": c.scene_name,
        "scene_objects": [
            {"id": o.id, **c.task.domain.object_values(o)} for o in c.scene
        ],
        "seed": c.seed,
        "trial": c.trial,
        "demos": result.demos,
        "converged": result.converged,
        "correct": result.correct,
        "confidence": result.confidence,
        "stopped_by": result.stopped_by,
        "queries": dict(result.queries),
        "executions": result.executions,
        "version_space": result.version_space,
        "trace": trace,
        "learned": _learned(result),
        "bound_bits": None if math.isnan(bound) else bound,
        # Bits per answer means something only where the answers told everything: converged runs.
        "efficiency": (bound / criteria_answers) if result.converged and criteria_answers and not math.isnan(bound)
        else None,
        "min_answers": fewest,
        "answers_over_min": criteria_answers / fewest if fewest else None,
        "contradictions": result.contradictions,
        "location_quality": location_quality(result),
        "seconds": result.seconds,
        "physics_seconds": result.physics_seconds,
        "teacher": result.teacher,
        "teacher_id": result.teacher_id,
    }


