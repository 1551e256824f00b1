"""What ``altl validate`` checks beyond loading: where a task's canonical stack really settles."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from altl.core.domain import Domain, SceneObject, Task


@dataclass(frozen=True)
class SettledAction:
    """One action of the canonical stack: the object used and where it settled vs. expected."""

    label: str
    object_text: str
    expected: tuple[float, float]
    std: tuple[float, float]
    settled: tuple[float, float]

    @property
    def distance(self) -> float:
        """Mahalanobis distance of the expectation mean from the settled point."""
        dx = (self.settled[0] - self.expected[0]) / self.std[0]
        dz = (self.settled[1] - self.expected[1]) / self.std[1]
        return (dx * dx + dz * dz) ** 0.5


@dataclass
class CheckReport:
    path: Path
    kind: str  # task | domain
    name: str
    facts: list[str] = field(default_factory=list)
    stack: list[SettledAction] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def canonical_objects(task: Task) -> list[SceneObject]:
    """The task's first demonstration, or per action the first object (in value order) meeting
    its criteria."""
    if task.demonstrations:
        return [step.obj for step in task.demonstrations[0]]
    d = task.domain
    return [
        d.make_object({a: a_values[0] for a, a_values in d.attributes} | action.criteria.as_mapping(d))
        for action in task.actions
    ]


def settle_task(task: Task) -> list[SettledAction]:
    """Place the canonical stack at each action's expected x and report where it settles."""
    from altl.world.table import Table

    table = Table(task.domain, ())
    out = []
    for action, obj in zip(task.actions, canonical_objects(task), strict=True):
        e = action.expectation
        p = table.place(obj, e.mean)
        out.append(SettledAction(action.label, task.domain.describe(obj), e.mean, e.std, p.settled))
    return out


def _domain_facts(domain: Domain) -> list[str]:
    attrs = ", ".join(f"{a} ({len(v)})" for a, v in domain.attributes)
    return [f"attributes: {attrs}", f"hypotheses per action: {domain.hypothesis_count()}"]


def check_loaded(path: Path, loaded: Domain | Task) -> CheckReport:
    """The report on a loaded task or domain file; for a task, settle its canonical stack."""
    if isinstance(loaded, Domain):
        return CheckReport(Path(path), "domain", loaded.name, _domain_facts(loaded))
    task = loaded
    report = CheckReport(Path(path), "task", task.name, _domain_facts(task.domain))
    report.facts.append(f"actions: {task.n_actions}; demonstrations: {len(task.demonstrations)}; "
                        f"scenes: {', '.join(task.scenes) or 'none (random)'}")
    report.stack = settle_task(task)
    for s in report.stack:
        if s.distance > 1.0:
            report.warnings.append(
                f"{s.label}: expectation mean ({s.expected[0]:g}, {s.expected[1]:g}) is "
                f"{s.distance:.1f} std from where the canonical stack settles "
                f"({s.settled[0]:.2f}, {s.settled[1]:.2f})"
            )
    return report
