"""The bundled tasks, and which task file a command-line TASK (a path or a bundled name) means."""

from __future__ import annotations

import re
from pathlib import Path

from altl.errors import InputError


def is_path(path: Path, kind: str) -> bool:
    """Whether ``path`` is a ``file``, a ``dir``, or (``any``) anything at all."""
    # Path.is_file raises on some OS errors (a name too long); to a user that is "not there".
    try:
        return {"file": path.is_file, "dir": path.is_dir, "any": path.exists}[kind]()
    except (OSError, ValueError):
        return False


def bundled_tasks_dir() -> Path:
    """The bundled ``tasks/`` folder: the repository's in a source checkout, else ``altl/_tasks``."""
    package = Path(__file__).resolve().parent.parent  # altl/
    checkout = package.parent / "tasks"
    if (checkout / "domains").is_dir():
        return checkout
    return package / "_tasks"


def bundled_task_paths() -> list[Path]:
    """The bundled task files (``*.yaml`` beside ``domains/``), sorted by name."""
    folder = bundled_tasks_dir()
    return sorted(p for p in folder.glob("*.yaml") if p.is_file()) if folder.is_dir() else []


def resolve_task(name_or_path: str | None) -> Path:
    """The task file meant by a command-line TASK: None → the bundled sandwich, a path, or a bundled name."""
    folder = bundled_tasks_dir()
    if name_or_path is None:
        return folder / "sandwich.yaml"
    if not name_or_path:
        raise InputError("no task given: name a task file or a bundled task", field="task")
    path = Path(name_or_path)
    if is_path(path, "any") and not is_path(path, "dir"):
        return path  # a FIFO or a device too: reading it says what it is
    if is_path(path, "dir"):
        raise InputError("is a folder, not a task file", where=name_or_path)
    stem = name_or_path.removesuffix(".yaml")
    if re.fullmatch(r"[\w.-]+", stem) and is_path(folder / f"{stem}.yaml", "file"):
        return folder / f"{stem}.yaml"
    names = ", ".join(p.stem for p in bundled_task_paths()) or "none"
    raise InputError(f"no such task file, and no bundled task of that name (bundled: {names})",
                     where=name_or_path)
