"""Shared fixtures: the bundled tasks, loaded through the real task-file loader; files rewritten as
older versions wrote them; one simulated session with every message it emits."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import pytest
from mcap.writer import Writer

from altl.evaluation.runner import TrialSpec, build_config
from altl.files.sessionfile import read_session
from altl.files.taskfile import load_task
from altl.sessions.loop import Session
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, OracleTeacher

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def edited_sandwich(folder: Path, old: str, new: str, name: str = "task.yaml") -> Path:
    """The bundled sandwich with ``old`` written as ``new``, beside a copy of its domains, in ``folder``."""
    import shutil

    shutil.copytree(TASKS / "domains", folder / "domains")
    text = (TASKS / "sandwich.yaml").read_text()
    assert old in text
    path = folder / name
    path.write_text(text.replace(old, new))
    return path

# A test run started in the background of a shell (`.ci/run &`, nohup) inherits SIGINT ignored, and
# so would every altl it starts: the tests that press Ctrl-C would find it ignored, as a shell's
# background job rightly does. Caught here, SIGINT is reset to its default in each child at exec.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

# altl reads LINES and COLUMNS as a terminal's size, and a runner may export them (pytest-xdist's
# workers have LINES=24): the tests say what size they mean, so each runs the same wherever it runs.
for _size in ("LINES", "COLUMNS"):
    os.environ.pop(_size, None)


@pytest.fixture(scope="session")
def sandwich():
    return load_task(TASKS / "sandwich.yaml")


@pytest.fixture(scope="session")
def coffee():
    return load_task(TASKS / "coffee.yaml")


def _without_option(src: Path, dst: Path, name: str) -> None:
    """Copy a session file through mcap's writer, its /altl/session options lacking ``name``: a file
    an altl from before the option would have written."""
    record = read_session(src)
    with dst.open("wb") as f:
        w = Writer(f)
        w.start()
        channels: dict[str, int] = {}
        for t, (topic, msg) in enumerate(record.messages):
            if topic not in channels:
                channels[topic] = w.register_channel(topic, "json", w.register_schema(topic, "jsonschema", b"{}"))
            if topic == "/altl/session":
                msg = dict(msg, options={k: v for k, v in msg["options"].items() if k != name})
            w.add_message(channels[topic], log_time=t + 1, data=json.dumps(msg).encode(), publish_time=t + 1)
        w.finish()


@pytest.fixture
def without_option():
    """``without_option(src, dst, name)``: ``src`` rewritten to ``dst`` as if recorded before option ``name``."""
    return _without_option


def _run_session(s: TrialSpec, task, wrap=None):
    """One trial as ``run_trial`` runs it, but keeping every emitted message; ``wrap(strategy, session)``,
    if given, stands in for the session's strategy (to check what it chooses)."""
    config, rngs = build_config(s, task)
    teacher = OracleTeacher(task, config.options, rngs.teacher)
    if s.noise > 0:
        teacher = NoisyTeacher(teacher, s.noise, rngs.teacher)
    messages: list[tuple[str, object]] = []
    session = Session(config, teacher, rngs, EventRecorder(lambda topic, msg: messages.append((topic, msg))))
    if wrap is not None:
        session.strategy = wrap(session.strategy, session)
    return session.run(), messages


@pytest.fixture(scope="session")
def run_session():
    """``run_session(spec, task, wrap=None)``: ``(result, messages)`` of one simulated session."""
    return _run_session
