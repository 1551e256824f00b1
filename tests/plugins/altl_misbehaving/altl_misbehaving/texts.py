"""Teachers whose words are not one line of text: an exception that cannot be put in words, and quits
and a ``teacher_id`` that hold control characters or are huge.

``str-raises``: raises, in ``answer()``, an exception whose ``__str__`` raises; ``repr-raises``: one
whose ``__str__`` and ``__repr__`` both raise; ``huge-error``: a ``ValueError`` of 5 million
characters; ``escapes-error``: one of three lines holding a NUL and an escape sequence;
``quits-escapes``: quits with a reason like it; ``quits-huge``: quits with a reason of 5 million
characters; ``id-escapes``: a ``teacher_id`` holding an escape sequence.
"""

from __future__ import annotations

from altl.teachers import OracleTeacher, Quit


class _StrRaises(Exception):
    def __str__(self):
        raise RuntimeError("str boom")


class _ReprRaises(_StrRaises):
    def __repr__(self):
        raise RuntimeError("repr boom")


class StrRaises(OracleTeacher):
    def answer(self, question):
        raise _StrRaises()


class ReprRaises(OracleTeacher):
    def answer(self, question):
        raise _ReprRaises()


class HugeError(OracleTeacher):
    def answer(self, question):
        raise ValueError("x" * 5_000_000)


class EscapesError(OracleTeacher):
    def answer(self, question):
        raise ValueError("line1\nline2\x00\x1b[31m")


class QuitsEscapes(OracleTeacher):
    def answer(self, question):
        return Quit("line1\nline2\x00\x1b[31m")


class QuitsHuge(OracleTeacher):
    def answer(self, question):
        return Quit("x" * 5_000_000)


class IdEscapes(OracleTeacher):
    teacher_id = "P\x1b[31m07"
