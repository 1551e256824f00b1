"""Shared fixtures: the bundled tasks, loaded through the real task-file loader."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest

from altl.files.taskfile import load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"

# A test run started in the background of a shell (`.ci/run &`, nohup) inherits SIGINT ignored, and
# so would every altl it starts: the tests that press Ctrl-C would find it ignored, as a shell's
# background job rightly does. Caught here, SIGINT is reset to its default in each child at exec.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def sandwich():
    return load_task(TASKS / "sandwich.yaml")


@pytest.fixture(scope="session")
def coffee():
    return load_task(TASKS / "coffee.yaml")
