"""Teachers whose ``demonstrate()`` returns a ``Demonstration`` of the right length with something wrong
inside it: each demonstrates as the oracle, then replaces one field of every placement (or snapshot).

``codes-out-of-range``: objects with value codes the domain has not; ``codes-too-few``: objects with
one code for a domain of three attributes; ``settled-nan``: placements that settled at ``(nan, inf)``;
``not-an-object``: a string where the object goes; ``settled-text``: a string where the point goes;
``snapshot-text``: strings where the table snapshots go.
"""

from __future__ import annotations

from dataclasses import replace

from altl.core.domain import SceneObject
from altl.teachers import OracleTeacher
from altl.teachers.protocol import Demonstration


class _Replacing(OracleTeacher):
    fields: dict = {}

    def demonstrate(self, table, index):
        shown = super().demonstrate(table, index)
        if not isinstance(shown, Demonstration):
            return shown
        return replace(shown, placements=tuple(replace(p, **self.fields) for p in shown.placements))


class CodesOutOfRange(_Replacing):
    fields = {"obj": SceneObject(codes=(99, 99, 99), id=1)}


class CodesTooFew(_Replacing):
    fields = {"obj": SceneObject(codes=(0,), id=1)}


class SettledNan(_Replacing):
    fields = {"settled": (float("nan"), float("inf"))}


class NotAnObject(_Replacing):
    fields = {"obj": "bread"}


class SettledText(_Replacing):
    fields = {"settled": "here"}


class SnapshotText(OracleTeacher):
    def demonstrate(self, table, index):
        shown = super().demonstrate(table, index)
        if not isinstance(shown, Demonstration):
            return shown
        return replace(shown, snapshots=tuple("snapshot" for _ in shown.snapshots))
