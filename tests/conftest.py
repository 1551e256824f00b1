"""Shared fixtures: the bundled tasks, loaded through the real task-file loader."""

from __future__ import annotations

from pathlib import Path

import pytest

from altl.files.taskfile import load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


@pytest.fixture(scope="session")
def sandwich():
    return load_task(TASKS / "sandwich.yaml")


@pytest.fixture(scope="session")
def coffee():
    return load_task(TASKS / "coffee.yaml")
