"""Task and domain files: YAML → validated ``Domain`` and ``Task``, every error as ``file:line:column``.

Nothing but ``InputError`` leaves ``load_*``. (Which file a command-line TASK means is in ``bundled``;
its names are re-exported here.)
"""

from __future__ import annotations

import errno
import os
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from pydantic import ValidationError

from altl.core.domain import Domain, Task
from altl.core.validation import Problem, fail, problem, shown
from altl.errors import InputError
from altl.files.bundled import bundled_task_paths, bundled_tasks_dir, resolve_task
from altl.files.schema import DomainDoc, TaskDoc, build_domain, build_task
from altl.files.yamlnodes import YamlDoc, read_yaml

__all__ = ["bundled_task_paths", "bundled_tasks_dir", "load_any", "load_domain", "load_task", "read_by",
           "resolve_task"]

_T = TypeVar("_T")
_KIND = {"actions": "task", "attributes": "domain"}


def load_domain(path: str | Path) -> Domain:
    """Read and validate a domain file (attributes, tiles, table, colours, phrase order)."""
    return _domain(read_yaml(Path(path)))


def load_task(path: str | Path) -> Task:
    """Read and validate a task file and the domain file it names (relative to the task file)."""
    return _task(read_yaml(Path(path)))


def read_by(path: str | Path) -> list[Path]:
    """The files ``load_task(path)`` reads: the task file and the domain file it names (which no output
    of a command that reads the task may write over)."""
    doc = read_yaml(Path(path))
    domain = doc.data.get("domain") if isinstance(doc.data, dict) else None
    return [Path(path), *([doc.path.parent / domain] if isinstance(domain, str) else [])]


def load_any(path: str | Path) -> Domain | Task:
    """Read a task file (it has ``actions``) or a domain file (it has ``attributes``), for ``validate``."""
    doc = read_yaml(Path(path))
    keys = _top(doc, None)
    if "actions" in keys:
        return _task(doc)
    if "attributes" in keys:
        return _domain(doc)
    raise doc.locate(Problem((), "neither a task file (no 'actions' key) nor a domain file (no 'attributes' key)"))


def _top(doc: YamlDoc, wanted: str | None) -> dict[str, object]:
    """The top-level mapping of ``doc``, which should have the key ``wanted`` (``actions`` or ``attributes``)."""
    if not isinstance(doc.data, dict):
        raise doc.locate(Problem((), f"expected a mapping at the top level, got {shown(doc.data)}"))
    other = "attributes" if wanted == "actions" else "actions"
    if wanted and wanted not in doc.data and other in doc.data:
        raise doc.locate(Problem((wanted,), f"this is a {_KIND[other]} file, not a {_KIND[wanted]} file (it has no "
                                 f"{wanted!r})"))
    return doc.data


def _missing(path: Path) -> str | None:
    """Why there is no domain file at ``path`` to read, in words; ``None`` when there is something."""
    try:
        os.stat(path)
    except ValueError:  # a NUL byte in the name
        return f"domain file not found: {path}"
    except OSError as e:
        if e.errno == errno.ELOOP:
            return f"the domain file is a loop of symbolic links: {path}"
        if e.errno not in (errno.ENOENT, errno.ENOTDIR):
            return f"cannot read the domain file {path}: {e.strerror}"
        if os.path.islink(path):
            return f"domain file not found: {path} is a link to {os.readlink(path)}, which does not exist"
        return f"domain file not found: {path}"
    return None


def _located(doc: YamlDoc, build: Callable[[], _T]) -> _T:
    try:
        return build()
    except ValidationError as e:
        raise doc.locate(problem(e.errors()[0])) from None


def _domain(doc: YamlDoc) -> Domain:
    _top(doc, "attributes")
    return _located(doc, lambda: build_domain(DomainDoc.model_validate(doc.data)))


def _task(doc: YamlDoc) -> Task:
    _top(doc, "actions")

    def build() -> Task:
        task = TaskDoc.model_validate(doc.data)
        domain_path = doc.path.parent / task.domain
        missing = _missing(domain_path)
        if missing:
            raise fail(("domain",), missing)
        try:
            domain = load_domain(domain_path)
        except InputError as e:
            if e.where != str(domain_path):  # a problem inside the domain file: at its own line
                raise
            raise fail(("domain",), f"{domain_path}: {e.message}") from None  # a folder, a FIFO: at the task's line
        try:
            source = doc.path.resolve()
        except (OSError, RuntimeError):
            source = doc.path.absolute()
        return build_task(task, domain, source)

    return _located(doc, build)
