"""Tidy tables of runs: one row per run and one row per question, with flat columns, as CSV.

``altl evaluate --csv/--queries-csv`` and ``altl export`` write the same columns, so simulated runs
and recorded sessions of people are analysed alike. A value a run does not have (the teacher id
of a simulated run, ``min_answers`` of an older run, the response time of an untimed answer) is an
empty cell, which pandas reads as NaN.

A run is told apart by its ``run`` number (its row in the run table, from 0) and its
``session_file``; the question table carries both, so each question row belongs to one run row even
when two runs share every other key (two sessions of one participant), and ``run`` is never empty.
"""

from __future__ import annotations

import contextlib
import csv
import io
import os
import statistics
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from altl.errors import InputError
from altl.files.replacing import replacing

# The columns that say which run a row belongs to, first in both tables; with ``session_file``
# (next to them in the question table) they tell every run of a table apart.
RUN_KEYS = ("task", "strategy", "teacher", "teacher_id", "criteria_prior", "noise", "teacher_error", "recovery",
            "scene", "seed", "trial", "run")

RUN_COLUMNS = (
    *RUN_KEYS, "demos", "converged", "correct", "stopped_by", "confidence",
    "answers_demo", "answers_label", "answers_feature", "answers_location", "answers_total",
    "executions", "min_answers", "bound_bits", "efficiency", "contradictions",
    "response_seconds_mean", "response_seconds_median", "answers_timed", "seconds", "session_file", "complete",
)

QUERY_COLUMNS = (
    *RUN_KEYS, "session_file", "iteration", "execution", "action", "label", "kind", "object", "feature", "value",
    "gain", "n_best", "answer", "truth", "V_before", "V_after", "deviation", "again", "response_seconds",
)

# A question's response time is found by (iteration, kind, action): an answer taken back (undo)
# and given again keeps the iteration, and the later answer is the one that stands.
AnswerKey = tuple[int, str, int | None]


def _cell(value: Any) -> Any:
    """A CSV cell: ``None`` empty, booleans as ``true``/``false`` (pandas reads them as bool)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return value


def answer_times(answers: Iterable[Mapping[str, Any]]) -> dict[AnswerKey, float]:
    """The response time of each answer that stands, from ``/altl/answer`` messages in file order.

    An undo takes the session back to the start of the iteration it names: every answer of that
    iteration (and of any later one) is taken back. Those of them the loop gives again itself
    (``repeated``: they were given before the answer the undo was for) stand again with the time
    first measured; the others stand only if the teacher answers them anew. Answers without
    ``seconds`` (simulated teachers, files recorded before it existed) are left out.
    """
    times: dict[AnswerKey, float] = {}
    taken: dict[AnswerKey, float] = {}  # what the latest undo took back, for the answers given again
    for a in answers:
        kind, iteration = a.get("kind"), int(a["iteration"])
        if kind == "undo":
            taken = {key: t for key, t in times.items() if key[0] >= iteration}
            times = {key: t for key, t in times.items() if key[0] < iteration}
            continue
        if kind in ("quit", "empty-undo"):
            continue
        key = (iteration, str(kind), a.get("action"))
        if a.get("repeated"):
            if key in taken:
                times[key] = taken.pop(key)
        elif a.get("seconds") is None:
            times.pop(key, None)
        else:
            times[key] = float(a["seconds"])
    return times


def _keys(run: Mapping[str, Any], number: int | None) -> dict[str, Any]:
    """The ``RUN_KEYS`` of ``run``, the ``number``-th run of its table, and its ``session_file``."""
    return {**{k: run.get(k) for k in RUN_KEYS}, "run": number, "session_file": run.get("session_file")}


def run_row(run: Mapping[str, Any], times: Mapping[AnswerKey, float] | None = None,
            number: int | None = None) -> dict[str, Any]:
    """The ``RUN_COLUMNS`` of one run (the run JSON of ``evaluate --json`` or ``replay --json``).

    Args:
        run: the run; ``teacher_id``, ``session_file`` and ``complete`` are read when present.
        times: response times of its answers (``answer_times``); none for a simulated run.
        number: its ``run`` number, the row of the run table it is (empty when not given).
    """
    q = run["queries"]
    # the times of its questions' rows: the question table summed up (a contradiction's keep-or-take-back
    # is not a question there, nor here)
    seconds = [r["response_seconds"] for r in query_rows(run, times) if r["response_seconds"] is not None] \
        if times else []
    row = _keys(run, number)
    row.update(
        demos=run["demos"], converged=run["converged"], correct=run["correct"], stopped_by=run["stopped_by"],
        confidence=run.get("confidence"),
        answers_demo=q["demo"], answers_label=q["label"], answers_feature=q["feature"],
        answers_location=q["location"], answers_total=q["total"], executions=run["executions"],
        min_answers=run.get("min_answers"), bound_bits=run.get("bound_bits"), efficiency=run.get("efficiency"),
        contradictions=len(run.get("contradictions", [])),
        response_seconds_mean=statistics.fmean(seconds) if seconds else None,
        response_seconds_median=statistics.median(seconds) if seconds else None,
        answers_timed=len(seconds), seconds=run.get("seconds"), complete=run.get("complete", True),
    )
    return row


def query_rows(run: Mapping[str, Any], times: Mapping[AnswerKey, float] | None = None,
               number: int | None = None) -> list[dict[str, Any]]:
    """The ``QUERY_COLUMNS`` of every question of ``run`` (the ``number``-th run of the run table), in
    the order asked.

    A criteria question and the location question asked with it ("can it go here?") are two rows
    of the same iteration; the location row's ``V_before`` and ``V_after`` are both ``|V|`` after
    the criteria answer (a location answer does not change the version spaces). The final trace
    entry of a stopped learner is not a question and gives no row.
    """
    times = times or {}
    keys = _keys(run, number)
    rows: list[dict[str, Any]] = []
    for entry in run["trace"]:
        query = entry.get("query")
        if query is None:
            continue
        kind, action, it = query["kind"], entry.get("action"), entry["iteration"]
        rows.append({
            **keys, "iteration": it, "execution": entry.get("execution"), "action": action,
            "label": entry.get("label"), "kind": kind, "object": query.get("object"),
            "feature": query.get("feature"), "value": query.get("value"), "gain": entry.get("info_gain"),
            "n_best": entry.get("n_best"), "answer": entry.get("answer"), "truth": entry.get("truth"),
            "V_before": entry.get("V"),
            "V_after": entry.get("V_after"), "deviation": None, "again": entry.get("again"),
            "response_seconds": times.get((it, kind, None if kind == "demo" else action)),
        })
        where = entry.get("location")
        if where:
            rows.append({
                **keys, "iteration": it, "execution": entry.get("execution"), "action": action,
                "label": entry.get("label"), "kind": "location", "object": query.get("object"),
                "feature": None, "value": None, "gain": None, "n_best": None, "answer": where.get("answer"),
                "truth": where.get("truth"),
                "V_before": entry.get("V_after"), "V_after": entry.get("V_after"),
                "deviation": where.get("deviation"), "again": None,
                "response_seconds": times.get((it, "location", action)),
            })
    return rows


Target = Path | IO[str]  # a file, or a stream such as stdout


def write_csv(path: Target, columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> int:
    """Write ``rows`` under the header ``columns`` to ``path`` (a file, or an open stream); return the
    number of rows."""
    n = 0
    with contextlib.ExitStack() as files:  # a file is written whole or not at all (its earlier content kept)
        # a file name that is not UTF-8 (a session_file) as its escape, "b\\udcffad", as in the run JSON
        f = (files.enter_context(open(files.enter_context(replacing(path)), "w", newline="", encoding="utf-8",
                                      errors="backslashreplace")) if isinstance(path, Path)
             else files.enter_context(_utf8(path)))
        writer = csv.writer(f)
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_cell(row.get(c)) for c in columns])
            n += 1
    return n


@contextlib.contextmanager
def _utf8(stream: IO[str]) -> Iterator[IO[str]]:
    """``stream`` (stdout) written in UTF-8, as a file is, whatever its own encoding: a table is data,
    which a terminal's ASCII would turn to ``?``."""
    buffer = getattr(stream, "buffer", None)
    if buffer is None or str(getattr(stream, "encoding", "")).lower().replace("-", "") == "utf8":
        yield stream
        return
    stream.flush()
    wrapper = io.TextIOWrapper(buffer, encoding="utf-8", errors="backslashreplace", newline="")
    try:
        yield wrapper
    finally:
        wrapper.flush()
        wrapper.detach()  # the stream keeps its buffer


def write_run_tables(runs: Sequence[Mapping[str, Any]], runs_csv: Target | None, queries_csv: Target | None,
                     times: Sequence[Mapping[AnswerKey, float] | None] | None = None) -> None:
    """Write the run table and/or the question table of ``runs`` (``times[k]``: run k's response times);
    run k is ``run`` k in both."""
    per_run = list(times) if times is not None else [None] * len(runs)
    if isinstance(runs_csv, Path) and isinstance(queries_csv, Path) and \
            os.path.realpath(runs_csv) == os.path.realpath(queries_csv):
        raise InputError(f"both tables would be written to {str(runs_csv)!r}, the second over the first; give each "
                         "its own file")
    if runs_csv is not None:
        write_csv(runs_csv, RUN_COLUMNS, (run_row(r, t, k) for k, (r, t) in enumerate(zip(runs, per_run, strict=True))))
    if queries_csv is not None:
        write_csv(queries_csv, QUERY_COLUMNS,
                  (row for k, (r, t) in enumerate(zip(runs, per_run, strict=True)) for row in query_rows(r, t, k)))
