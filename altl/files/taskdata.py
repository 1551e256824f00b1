"""A task (with its domain inlined) as JSON data and back, for session files: the ``SessionTaskDoc`` model.

The shape is the YAML task format's, with the domain file's content in place of its path, so a session
file is self-contained: it replays without the task files it came from.
"""

from __future__ import annotations

from typing import Annotated, Any, cast

from pydantic import AfterValidator, BeforeValidator, GetPydanticSchema, ValidationError

from altl.core.domain import Domain, Task
from altl.core.validation import field_name, problem
from altl.errors import SessionFileError
from altl.files.schema import DomainDoc, StepDoc, TaskBody, build_domain, build_task


def _flat_step(value: object) -> object:
    """Sessions recorded by altl 0.1 wrote a step as ``{object: {attribute: value}, at: [x, z]}``."""
    if isinstance(value, dict) and isinstance(value.get("object"), dict):
        return {**value["object"], **{k: v for k, v in value.items() if k != "object"}}
    return value


class SessionTaskDoc(TaskBody):
    """A task as a session file records it: the domain inlined (read as a ``Domain``), and the task file's name."""

    domain: Annotated[DomainDoc, AfterValidator(build_domain)]
    demonstrations: list[list[Annotated[StepDoc, BeforeValidator(_flat_step)]]] = []
    source: str | None = None


# The JSON Schema of ``/altl/session``'s ``task``: a plain dict at run time, this model's shape in the file.
SessionTaskSchema = GetPydanticSchema(lambda _type, handler: handler(SessionTaskDoc))


def task_to_dict(task: Task) -> dict[str, Any]:
    """``task`` as the JSON data of ``/altl/session``'s ``task``, in the shape ``SessionTaskDoc`` reads."""
    d = task.domain
    domain = {"name": d.name, "attributes": {a: list(values) for a, values in d.attributes},
              "tiles": {"by": d.tile_by, **{v: {"width": t.width_cm, "thickness": t.thickness_cm}
                                            for v, t in d.tiles.items()}},
              "table": {"surface": d.surface_cm}, "colors": dict(d.colors), "phrase": list(d.phrase)}
    return {"name": task.name, "domain": domain,
            "actions": [{"label": a.label, "criteria": a.criteria.as_mapping(d), "expectations": {
                "mean": list(a.expectation.mean), "std": list(a.expectation.std)}} for a in task.actions],
            "demonstrations": [[{**d.object_values(s.obj), "at": list(s.at) if s.at else None} for s in demo]
                               for demo in task.demonstrations],
            "scenes": {name: [{"id": o.id, **d.object_values(o)} for o in objs] for name, objs in task.scenes.items()},
            "options": dict(task.options), "source": task.source.name if task.source else None}


def task_from_dict(data: object) -> Task:
    """Rebuild a task recorded by ``task_to_dict``; ``SessionFileError`` if it is malformed."""
    try:
        doc = SessionTaskDoc.model_validate(data)
        return build_task(doc, cast(Domain, doc.domain))  # the validator made it a Domain
    except ValidationError as e:
        found = problem(e.errors()[0])
        raise SessionFileError(f"the recorded task definition is malformed: {field_name(found.loc) or 'task'}: "
                               f"{found.message}") from None
