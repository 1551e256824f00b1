"""A recorded session's config and teacher, rebuilt from its file for a replay: the ``/altl/session``
message gives the task (inlined), scene, options, strategy and seed, and the recorded answers and
demonstrations make a teacher that gives them again in order."""

from __future__ import annotations

from typing import Any

from altl.core.domain import SceneObject, Task
from altl.core.limits import MAX_DEMOS, MAX_SEED
from altl.core.options import recorded_options
from altl.core.text import one_line
from altl.core.validation import brief as cut
from altl.core.version import written_by_newer
from altl.errors import AltlError, SessionFileError
from altl.files.sessionfile import SessionRecord
from altl.files.taskdata import task_from_dict
from altl.learning.recovery import RECOVERY_RULES
from altl.learning.strategies import strategy_names
from altl.sessions.runs import SessionConfig
from altl.teachers import RecordedDemo, ReplayTeacher


def _short(value: object, limit: int = 40) -> str:
    return cut(repr(value), limit)


def _object(task: Task, msg: dict[str, Any]) -> SceneObject:
    return task.domain.make_object(msg["values"], id=msg.get("id"))


def _in_range(s: dict[str, Any], name: str, low: int, high: int) -> None:
    whole = name != "noise"  # the recorder writes the others as JSON integers: 1.0, true and "1" are none
    if isinstance(s[name], bool) or not isinstance(s[name], int if whole else (int, float)):
        raise ValueError(f"{name}: expected {'a whole number' if whole else 'a number'}, got {_short(s[name])}")
    if not low <= s[name] <= high:
        raise ValueError(f"{name}: {_short(s[name])} is outside [{low}, {high}]")


def config_from_record(record: SessionRecord) -> tuple[SessionConfig, Task]:
    """The session's config, rebuilt from its ``/altl/session`` message (whose field types the reader
    has checked); ``SessionFileError`` naming the file and the field when a value cannot be used, and
    saying so when a later altl wrote the file (what it records may be what this version cannot know)."""
    try:
        return _config(record)
    except (AltlError, KeyError, TypeError, ValueError, OverflowError) as e:
        detail = f"{e.args[0]}: required key is missing" if isinstance(e, KeyError) else cut(str(e), 300)
        newer = written_by_newer(record.session.get("altl_version"))
        if newer:
            raise SessionFileError(f"{record.path}: the file was {newer}, which cannot replay it ({detail}); "
                                   "upgrade altl to replay it") from None
        if isinstance(e, SessionFileError):
            raise SessionFileError(f"{record.path}: {detail}") from None
        raise SessionFileError(f"{record.path}: the /altl/session message is malformed: {detail}") from None


def _config(record: SessionRecord) -> tuple[SessionConfig, Task]:
    s = record.session
    for name, high in (("seed", MAX_SEED), ("trial", MAX_SEED), ("demos", MAX_DEMOS), ("noise", 1)):
        _in_range(s, name, 0, high)
    if s["strategy"] not in strategy_names():  # plug-ins too
        raise SessionFileError(f"the session was made with the strategy {s['strategy'][:40]!r}, which is not "
                               f"installed here (known: {', '.join(strategy_names())}); install the plug-in "
                               "that provides it to replay this file")
    if s["recovery"] not in RECOVERY_RULES:
        raise ValueError(f"recovery: unknown recovery {s['recovery'][:40]!r} (known: {', '.join(RECOVERY_RULES)})")
    task = task_from_dict(s["task"])
    scene = tuple(_object(task, o) for o in s["scene"])
    options = recorded_options(s["options"])
    config = SessionConfig(
        task=task, scene_name=s["scene_name"], scene=scene, options=options, strategy=s["strategy"],
        seed=int(s["seed"]), trial=int(s["trial"]), demos=int(s["demos"]), noise=float(s["noise"]),
        recovery=s["recovery"],
    )
    return config, task


def teacher_from_record(record: SessionRecord, task: Task) -> ReplayTeacher:
    """A teacher that gives the recorded answers and demonstrations, as the recorded teacher."""
    # Answers the loop gave again itself (after an undo) are not the teacher's: the rerun gives them too.
    recorded = [a for a in record.by_topic("/altl/answer") if not a.get("repeated")]
    answers = [(a["kind"], bool(a["answer"])) for a in recorded]
    quit_reason = str(recorded[-1].get("reason") or "") if recorded and recorded[-1]["kind"] == "quit" else ""
    demos = []
    for k, d in enumerate(record.by_topic("/altl/demonstration"), start=1):
        try:
            if len(d["steps"]) != len(task.actions):
                raise ValueError(f"it has {len(d['steps'])} steps, the task has {len(task.actions)} actions")
            steps = tuple((_object(task, st["object"]), _point(st["commanded"])) for st in d["steps"])
        except (AltlError, KeyError, TypeError, ValueError) as e:
            raise SessionFileError(f"{record.path}: /altl/demonstration {k} is malformed: {one_line(str(e))}") \
                from None
        demos.append(RecordedDemo(steps))
    return ReplayTeacher(answers, demos, kind=str(record.session.get("teacher", "replay")), quit_reason=quit_reason)


def _point(values: list[float]) -> tuple[float, float]:
    """A recorded ``[x, z]`` in cm, finite."""
    if len(values) != 2 or not all(abs(v) < 1e6 for v in values):
        raise ValueError(f"commanded: expected two finite numbers [x, z] in cm, got {values!r}"[:200])
    return float(values[0]), float(values[1])
