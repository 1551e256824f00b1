"""A person who errs once, at the real ``altl teach`` in a subprocess: prompts read, answers typed.

The driver answers every question from the task's ground truth, except one chosen criteria answer
among the first four, which it gets wrong on purpose. With ``--teacher-error 0.1`` the robot must
still learn the right sandwich; the session must replay.
"""

from __future__ import annotations

import os
import re
import select
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from altl.cli import app
from altl.core.options import Options
from altl.files.taskfile import load_task, resolve_task
from altl.sessions.replay import replay

ROOT = Path(__file__).resolve().parents[2]
YES_NO = re.compile(r"(?P<q>[^\n]*?) \[y/n/\?/u/q\] $")
LABEL = re.compile(r"Can I use object \d+ \((?P<obj>[^)]*)\) for (?P<action>.+)\?")
FEATURE = re.compile(r"Does the (?P<attr>\w+) \((?P<value>[^)]*)\) matter for (?P<action>.+)\?")
POINT = re.compile(r"x = (?P<x>-?[\d.]+) cm, z = (?P<z>-?[\d.]+) cm")


class Truth:
    """The ground truth of a task, as a person who knows it would answer the printed questions."""

    def __init__(self, task_name: str) -> None:
        self.task = load_task(resolve_task(task_name))
        self.by_label = {a.label: a for a in self.task.actions}

    def answer(self, question: str) -> bool:
        d = self.task.domain
        if m := LABEL.search(question):
            obj = d.parse_object(m["obj"])
            return self.by_label[m["action"]].criteria.accepts(obj)
        if m := FEATURE.search(question):
            attribute = d.names.index(m["attr"])
            return self.by_label[m["action"]].criteria.constrains(attribute)
        if m := POINT.search(question):
            # The point is that of one of the actions; a person judges it against that action's
            # place. The question names no action in this version: accept what lies near some mean.
            point = np.array([float(m["x"]), float(m["z"])])
            return any(a.expectation.mahalanobis(point) <= 2.0 for a in self.task.actions)
        raise AssertionError(f"a question the driver cannot read: {question!r}")


def drive(args: list[str], truth: Truth, wrong_at: int, timeout: float = 120.0) -> tuple[str, list[str]]:
    """Run ``altl teach ARGS`` and answer its prompts; the criteria answer number ``wrong_at`` (from 1)
    is the wrong one. Returns the whole output and the criteria questions asked, in order."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "COLUMNS": "200"}
    proc = subprocess.Popen([sys.executable, "-m", "altl", "teach", *args], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
    assert proc.stdin is not None and proc.stdout is not None
    buffer, seen, criteria = "", 0, []
    deadline = time.monotonic() + timeout
    while proc.poll() is None and time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 0.5)
        if ready:
            chunk = os.read(proc.stdout.fileno(), 65536).decode(errors="replace")
            if not chunk:
                break
            buffer += chunk
        pending = buffer[seen:]
        if pending.endswith("]: ") or pending.endswith(": ") and "/" in pending.splitlines()[-1]:
            line = ""  # a demonstration step: take the offered object
        elif m := YES_NO.search(pending):
            question = m["q"]
            if question.startswith("Keep "):
                line = "y"
            else:
                says = truth.answer(question)
                if LABEL.search(question) or FEATURE.search(question):
                    criteria.append(question)
                    if len(criteria) == wrong_at:
                        says = not says
                line = "y" if says else "n"
        else:
            continue
        proc.stdin.write((line + "\n").encode())
        proc.stdin.flush()
        seen = len(buffer)
    proc.stdin.close()
    rest = proc.stdout.read().decode(errors="replace")
    proc.wait(timeout=30)
    assert proc.returncode == 0, (buffer + rest)[-3000:]
    return buffer + rest, criteria


@pytest.mark.parametrize("wrong_at", [1, 2, 3, 4])
def test_one_wrong_answer_among_the_first_four_still_teaches_the_right_sandwich(tmp_path, wrong_at):
    out = tmp_path / f"wrong-{wrong_at}.mcap"
    truth = Truth("sandwich")
    text, criteria = drive(["sandwich", "--teacher-error", "0.1", "--out", str(out)], truth, wrong_at)
    assert len(criteria) > wrong_at
    result = replay(out).result  # the recorded session, rebuilt by the replay
    assert result.correct, text[-2000:]
    assert result.stopped_by == "confident" and result.confidence >= Options().stop_confidence
    assert "sure which objects every action takes" in text
    replayed = CliRunner().invoke(app, ["replay", str(out)])
    assert replayed.exit_code == 0, replayed.output
    assert "replay matches the record" in replayed.stderr


def test_the_paper_learner_learns_the_wrong_sandwich_from_one_wrong_answer(tmp_path):
    # The same slip with the default (trusting) learner: the truth is gone and it says it converged.
    out = tmp_path / "trusting.mcap"
    drive(["sandwich", "--out", str(out)], Truth("sandwich"), wrong_at=1)
    result = replay(out).result
    assert result.converged and not result.correct


@pytest.mark.parametrize(("value", "says"), [("0.1,0.2", "teach takes one error rate"),
                                             ("abc", "'abc' is not a number"),
                                             ("0.5", "not a probability in [0, 0.5)")])
def test_a_bad_teacher_error_is_one_line_before_anything_is_asked(tmp_path, value, says):
    result = CliRunner().invoke(app, ["teach", "sandwich", "--teacher-error", value, "--out", str(tmp_path / "s.mcap")],
                                input="")
    assert result.exit_code == 2
    [line] = result.stderr.strip().splitlines()
    assert line.startswith("altl: error: --teacher-error: ") and says in line
    assert not (tmp_path / "s.mcap").exists()
