"""Summaries of many runs: one row per (task, strategy, noise, recovery), and the ``--json`` document."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from altl.core.version import __version__

ANSWER_KINDS = ("demo", "label", "feature", "location", "total")


def _stats(values: Iterable[float | None]) -> dict[str, float | None]:
    """Mean, sample sd (n − 1: ``None`` for one value, where it is undefined) and max of the values
    given (``None`` left out); all three ``None`` when none is given."""
    v = np.array([x for x in values if x is not None], dtype=float)
    if v.size == 0:
        return {"mean": None, "sd": None, "max": None}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else None, "max": float(v.max())}


def channel_capacity(eps: float) -> float:
    """Bits one yes/no answer can carry when it is wrong with probability ``eps``: 1 − H₂(ε)."""
    if eps <= 0 or eps >= 1:
        return 1.0
    return float(1 + eps * np.log2(eps) + (1 - eps) * np.log2(1 - eps))


def claimed(run: dict[str, Any]) -> bool:
    """The run ended saying it knows the criteria (one hypothesis each, or sure enough)."""
    return run["stopped_by"] in ("converged", "confident")


def stopped(run: dict[str, Any]) -> bool:
    """The session was ended from outside the learner: by the teacher (who quit, or, simulated, could not
    demonstrate the task) or, for a recorded session, by a signal or an error. Such a run did not run
    its course."""
    return run["stopped_by"].startswith(("teacher", "signal", "error"))


def _rate(runs: Sequence[dict[str, Any]], count: int) -> float | None:
    return count / len(runs) if runs else None


def summarize(runs: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (task, strategy, noise, assumed teacher error, recovery): rates, answers by
    kind, executions, the learner's confidence, the bounds (``min_answers``, and each run's criteria
    answers over it as ``answers_over_min``), time.

    ``runs`` counts every run of the row and ``stopped`` those ended from outside the learner
    (``stopped``); every rate and statistic is over the others, the runs that finished: a run the
    teacher ended before its questions says nothing of how the learner asks, and its zero answers
    would pull the means down. Where every run stopped, the rates are ``None``.
    """
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in runs:
        key = (r["task"], r["strategy"], r["noise"], r.get("teacher_error", 0.0), r["recovery"])
        groups.setdefault(key, []).append(r)
    out = []
    for (task, strategy, noise, eps, recovery), every in groups.items():
        capacity = channel_capacity(noise)
        rs = [r for r in every if not stopped(r)]
        quality = [r["location_quality"] for r in rs if r.get("location_quality")]
        out.append(
            {
                "task": task,
                "strategy": strategy,
                "teacher": ", ".join(sorted({str(r.get("teacher", "oracle")) for r in every})),  # the simulated one
                "noise": noise,
                "teacher_error": eps,
                "recovery": recovery,
                "runs": len(every),
                "stopped": len(every) - len(rs),
                "converged": _rate(rs, sum(r["converged"] for r in rs)),
                "correct": _rate(rs, sum(r["correct"] for r in rs)),
                "wrong": _rate(rs, sum(claimed(r) and not r["correct"] for r in rs)),
                "confidence": _stats(r.get("confidence") for r in rs),
                "answers": {k: _stats(r["queries"][k] for r in rs) for k in ANSWER_KINDS},
                "criteria_answers": _stats(r["queries"]["label"] + r["queries"]["feature"] for r in rs),
                "executions": _stats(r["executions"] for r in rs),
                "bound_bits": _stats(r["bound_bits"] for r in rs),
                # The bits over what one noisy answer can carry: a bound on the mean answers only over
                # truths drawn uniformly from V, not for the fixed truth of these runs. At noise 0.5 an
                # answer carries nothing: no number of them is enough.
                "noisy_bound": _stats(None if r["bound_bits"] is None or capacity == 0 else r["bound_bits"] / capacity
                                      for r in rs),
                "efficiency": _stats(r["efficiency"] for r in rs),
                "min_answers": _stats(r.get("min_answers") for r in rs),
                "answers_over_min": _stats(r.get("answers_over_min") for r in rs),
                "contradictions": _stats(len(r["contradictions"]) for r in rs),
                "hellinger": _stats(q["hellinger"] for q in quality),
                "placement_accept": _stats(q["accepted_share"] for q in quality),
                "seconds": _stats(r["seconds"] for r in rs),
            }
        )
    return out


def report(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The ``--json`` document: ``{"altl_version", "runs", "summary"}``."""
    return {"altl_version": __version__, "runs": list(runs), "summary": summarize(runs)}
