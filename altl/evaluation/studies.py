"""Recorded sessions as runs: a folder of ``altl teach`` files turned into what ``evaluate`` gives.

Each session file is replayed (the learner rebuilt from the record, every answer given again), so
its run has exactly the fields of a simulated run, plus who taught (``teacher``, ``teacher_id``),
the file, and whether it was complete. A cut-off file gives the run of what was written before it
was cut off.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from altl.core.version import written_by_newer
from altl.evaluation.tables import AnswerKey, answer_times
from altl.sessions.replay import check, recorded_run, replay


@dataclass(frozen=True)
class SessionRun:
    """One recorded session read back.

    Attributes:
        run: the run JSON (as ``altl evaluate --json`` writes one) with ``teacher``, ``teacher_id``,
            ``session_file`` and ``complete`` added, and ``seconds`` the session's own time as recorded
            (``physics_seconds`` ``None``: the file does not record it).
        times: the response time in seconds of each answer that stands, by (iteration, kind,
            action); empty for sessions recorded without a clock (simulated teachers, older files).
        note: how the file ends, in words (``the file is complete: …`` or why it is cut off).
        newer: ``written by altl X, newer than this altl (Y)`` when a later altl wrote the file (what it
            added is not compared, nor in the run), else ``None``.
    """

    run: dict[str, Any]
    times: dict[AnswerKey, float]
    note: str
    newer: str | None = None
    started: float = 0.0  # when the session was recorded: its first message's log time (seconds since the epoch)

    @property
    def complete(self) -> bool:
        return bool(self.run["complete"])


def read_session_run(path: str | Path) -> SessionRun:
    """Replay the session file at ``path`` and return it as a run.

    Raises:
        SessionFileError: the file cannot be read as a session.
        ReplayDivergence: the replay did not reproduce the record (a different altl version, or a
            plug-in strategy that is not installed or has changed).
    """
    report = replay(path)
    check(report)
    record = report.record
    run = recorded_run(report)
    run["session_file"] = str(path)
    run["complete"] = record.complete
    return SessionRun(run, answer_times(record.by_topic("/altl/answer")), record.end_note,
                      written_by_newer(record.session.get("altl_version")), record.started)
