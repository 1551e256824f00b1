"""Replaying a recorded session: rebuild the learner, feed it the record, compare the messages.

The learner is rebuilt from ``/altl/session`` alone (the task definition is inlined there), the
recorded demonstrations are placed again on a fresh table and the recorded answers are given in
order, by a teacher of the recorded kind. The rerun's events, in the form the recorder writes them,
must equal the recorded demonstration, query, answer, update and iteration messages one for one;
the first difference is a ``ReplayDivergence``. A session that a signal stopped (Ctrl-C) or an error
ended ends where its record does, and says so: ``stopped_by`` is ``signal: <which>`` or ``error: <it>``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from altl.core.rngs import make_rngs
from altl.core.text import one_line
from altl.core.validation import brief as cut
from altl.core.version import written_by_newer
from altl.errors import ReplayDivergence
from altl.files.messages import to_json, without_none
from altl.files.sessionfile import SessionRecord, read_session
from altl.sessions.events import Event
from altl.sessions.from_record import config_from_record, teacher_from_record
from altl.sessions.loop import Session
from altl.sessions.runjson import run_json
from altl.sessions.runs import SessionResult
from altl.sessions.wire import EventRecorder

# The topics compared: what the learner and the teacher did. The session message is the input of
# the replay, and the table snapshots are physics output already compared through the demonstrations'
# settled points and the answers' settled points. A topic added here later is compared only in the
# files that can have it (see ``compared_topics``).
COMPARED = ("/altl/demonstration", "/altl/query", "/altl/answer", "/altl/update", "/altl/iteration")
# The compared topics every altl version wrote: compared in every file, whatever its schemas say.
IN_EVERY_VERSION = frozenset({"/altl/demonstration", "/altl/query", "/altl/answer", "/altl/update",
                              "/altl/iteration"})
Stream = list[tuple[str, dict[str, Any]]]
# Fields a rerun cannot reproduce: how long the person took to answer was measured by their clock.
UNCOMPARED = {"/altl/answer": frozenset({"seconds"})}


@dataclass
class ReplayReport:
    """What a replay found."""

    record: SessionRecord
    result: SessionResult
    compared: int
    divergence: str | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.divergence is None


def compared_topics(record: SessionRecord) -> frozenset[str]:
    """The topics of ``COMPARED`` that ``record`` can have: those every version wrote, and a later one
    only when the file declares it (it has the topic's channel, with its schema) or holds its messages.
    A file made before a topic existed lacks it; comparing the streams message by message would then
    put every message after the first of that topic out of step."""
    present = {topic for topic, _ in record.messages}
    return frozenset(t for t in COMPARED if t in IN_EVERY_VERSION or t in record.fields or t in present)


class _Collector:
    """The rerun's event stream, as the recorder would write it (the ``topics`` compared only)."""

    def __init__(self, topics: frozenset[str]) -> None:
        self.stream: Stream = []
        self._topics = topics
        self._wire = EventRecorder(lambda topic, message: None, tables=False)

    def __call__(self, event: Event) -> None:
        for topic, message in self._wire.messages(event):
            if topic in self._topics:
                self.stream.append((topic, to_json(message)))


def _as_recorded(record: SessionRecord, topic: str, message: dict[str, Any]) -> dict[str, Any]:
    """``message`` as the record means it. A field left out and a field written as null (older files)
    are both ``None``, and so is a field its topic's schema declares that the message lacks: that
    version knew the field and had no value for it. A field the schema does not declare came later."""
    return {**dict.fromkeys(record.fields.get(topic, ())), **without_none(message)}


def _compared_fields(topic: str, payload: dict[str, Any]) -> dict[str, Any]:
    skip = UNCOMPARED.get(topic, frozenset())
    return {k: v for k, v in payload.items() if k not in skip}


def _describe(topic: str, payload: dict[str, Any] | None, first: list[str] | None = None) -> str:
    """``payload`` briefly: the fields ``first`` (where it differs), then those that say what it is."""
    if payload is None:
        return "nothing"
    keys = ("iteration", "kind", "action", "label", "object", "feature", "value", "answer", "size_before",
            "size_after", "V", "info_gain", "n_best")
    brief = {k: payload.get(k) for k in [*(first or []), *(k for k in keys if k in payload and k not in (first or []))]}
    if "object" in brief and isinstance(brief["object"], dict):
        brief["object"] = brief["object"].get("text")
    # a recorded value can be anything (a 5,000-character label): the line stays readable
    shown = ", ".join(f"{k!r}: {_short(v)}" for k, v in brief.items())
    return f"{topic} {{{shown}}}"


def _short(value: object, limit: int = 40) -> str:
    return cut(repr(value), limit)


def replay(path: str | Path) -> ReplayReport:
    """Replay the session file at ``path`` and compare; truncated files replay what was written."""
    record = read_session(path)
    config, task = config_from_record(record)
    teacher = teacher_from_record(record, task)
    topics = compared_topics(record)
    collect = _Collector(topics)
    produced = collect.stream
    recorded = [(t, _compared_fields(t, _as_recorded(record, t, m))) for t, m in record.messages if t in topics]
    try:
        result = Session(config, teacher, make_rngs(config.seed, config.trial), collect).run()
        if teacher.ran_out and record.stopped:  # the record ends there because a signal or an error stopped it
            result.stopped_by = f"{record.stopped_by}: {record.stopped}"
    except ReplayDivergence as e:
        # The learner asked something the record does not answer: the first differing message
        # (usually an update just before) says more than the mismatch itself.
        first = _first_difference(recorded, produced, partial=True)
        raise ReplayDivergence(f"{record.path}: {_with_damage(record, first or one_line(str(e), 600))}") from None
    report = ReplayReport(record, result, compared=0)
    if not record.complete:
        report.notes.append(record.end_note)
    newer = written_by_newer(record.session.get("altl_version"))
    if newer:  # a field it added is not compared (see _same): the match is of what this version knows
        report.notes.append(f"the file was {newer}: only what this version knows of is compared; upgrade altl "
                            "to replay it in full")
    report.divergence = _first_difference(recorded, produced)
    if report.divergence:  # the messages that matched before it count as compared
        report.compared = next((k for k, (topic, payload) in enumerate(recorded)
                                if k >= len(produced) or not _same(topic, payload, produced[k])), len(recorded))
        return report
    report.compared = len(recorded)
    lost = {topic: n for topic, n in (record.lost or {}).items() if topic in topics}
    if lost or record.lost is None:  # damage cost messages the replay compares, or may have
        what = (f"lost {', '.join(f'{n} {topic}' for topic, n in sorted(lost.items()))} message(s) to damage" if lost
                else "is damaged, and what it lost cannot be counted")
        report.divergence = f"the file {what}, so the replay cannot be checked against the whole record"
        return report
    extra = produced[len(recorded):]
    # A session ends where its record ends: the replay may ask one more question (the one left
    # unanswered), but it must not go on answering.
    if record.complete and any(t == "/altl/answer" for t, _ in extra):
        report.divergence = f"the replay went on past the record: {_describe(*extra[0])}"
    return report


def _first_difference(recorded: Stream, produced: Stream, partial: bool = False) -> str | None:
    """The first recorded message the replay did not reproduce (``partial``: the replay stopped
    early, so running out of replayed messages is not itself a difference)."""
    for k, (topic, payload) in enumerate(recorded):
        mine = produced[k] if k < len(produced) else None
        if mine is None and partial:
            return None
        if mine is None or not _same(topic, payload, mine):
            if mine is None or mine[0] != topic:
                return (f"message {k + 1} differs: recorded {_describe(topic, payload)}, "
                        f"replayed {_describe(*mine) if mine else 'nothing'}")
            fields = [f for f in payload if not _field_same(f, payload[f], mine[1].get(f))]
            where, ours, theirs = _where(payload[fields[0]], mine[1].get(fields[0]), fields[0])
            if where != fields[0]:  # inside a field: the part that differs, which the message's summary would cut
                more = f" (and {', '.join(fields[1:])})" if fields[1:] else ""
                return (f"message {k + 1} ({topic}) differs in {where}{more}: recorded {_short(ours, 80)}, replayed "
                        f"{_short(theirs, 80)}, in recorded {_describe(topic, payload)}")
            return (f"message {k + 1} ({topic}) differs in {', '.join(fields)}: recorded "
                    f"{_describe(topic, payload, fields)}, replayed {_describe(topic, mine[1], fields)}")
    return None


def _where(recorded: Any, replayed: Any, path: str) -> tuple[str, Any, Any]:
    """The first place inside ``recorded`` and ``replayed`` (at ``path``) where they differ, and both values
    there: ``steps[0].settled``. A list of plain values (a point) is shown whole."""
    if isinstance(recorded, dict) and isinstance(replayed, dict):
        for key in [*recorded, *(k for k in replayed if k not in recorded)]:
            if recorded.get(key) != replayed.get(key):
                return _where(recorded.get(key), replayed.get(key), f"{path}.{key}")
    nested = any(isinstance(v, dict | list) for v in [*(recorded or []), *(replayed or [])]) \
        if isinstance(recorded, list) and isinstance(replayed, list) else False
    if nested and len(recorded) == len(replayed):
        for i, (ours, theirs) in enumerate(zip(recorded, replayed, strict=True)):
            if ours != theirs:
                return _where(ours, theirs, f"{path}[{i}]")
    return path, recorded, replayed


# How a question is put in words, and the line said before one asked again, are not what the
# learner did: not compared (which question came, and whether it came again, is).
WORDING = ("text", "again")
# Words of which only whether there are any is compared: an update's contradiction (that the update
# met one is what the learner did; how its message counts the earlier evidence is wording, and files
# recorded before executions were counted apart from answers say "12 earlier answers" for 3 and 9).
SAID = ("contradiction",)


def _field_same(key: str, recorded: Any, replayed: Any) -> bool:
    if key in WORDING:
        return True
    if key in SAID:
        return (recorded is None) == (replayed is None)
    return bool(recorded == replayed)


def _same(topic: str, payload: dict[str, Any], produced: tuple[str, dict[str, Any]]) -> bool:
    """Whether the replay produced the recorded message. A field the record does not have came in
    a later altl version (e.g. the posterior of an update): a file made before it has nothing to
    compare it with (a field it has as ``None`` is compared: see ``_as_recorded``)."""
    return produced[0] == topic and all(_field_same(k, v, produced[1].get(k)) for k, v in payload.items())


def recorded_run(report: ReplayReport) -> dict[str, Any]:
    """The replayed session as a run (the run JSON of ``evaluate --json``), with what its file records in
    place of what the replay measured: who taught (``teacher``, ``teacher_id``) and ``seconds``, the
    session's own time from its first message to its last (``SessionRecord.seconds``). The file does not
    record the time spent in pymunk: ``physics_seconds`` is ``None``. ``task_file`` is the name of the
    task file the session was made from, as the file records it (the name without its folder; the task
    itself is inlined in the file), ``None`` for a file that records none."""
    session = report.record.session
    task = session.get("task")
    source = task.get("source") if isinstance(task, dict) else None
    run = run_json(report.result, source if isinstance(source, str) else None)
    run.update(teacher=session.get("teacher"), teacher_id=session.get("teacher_id"),
               seconds=report.record.seconds, physics_seconds=None)
    return run


def check(report: ReplayReport) -> None:
    """Raise ``ReplayDivergence`` when the replay differed from the record."""
    if report.divergence:
        raise ReplayDivergence(f"{report.record.path}: {_with_damage(report.record, report.divergence)}")


def _with_damage(record: SessionRecord, divergence: str) -> str:
    """``divergence``, and its likely cause: on a damaged file the damage (unless it names it already),
    on a file a later altl wrote that version."""
    if record.damaged and "damage" not in divergence:
        divergence = f"{divergence} (the file is damaged: {cut(record.end_note, 400)})"
    newer = written_by_newer(record.session.get("altl_version"))
    return f"{divergence} (the file was {newer}: upgrade altl to replay it)" if newer else divergence
