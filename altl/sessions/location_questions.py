"""Which "can it go here?" questions are worth asking (option ``location_questions``).

``informative``: none about an object just rejected for the action (it would teach the action's
place from an object that does not belong there), and none about a settled point already asked
about for the action (its answer is known). ``always``: altl 0.1's rule, one after every criteria
question.
"""

from __future__ import annotations

from altl.core.options import Options
from altl.teachers import Question

SAME_POINT_CM = 0.01  # settled points closer than this are one point


def skips_location(options: Options, question: Question, answer: bool) -> bool:
    """No location question about an object the teacher just rejected for the action."""
    return options.location_questions == "informative" and question.kind == "label" and not answer


def answered_here(options: Options, located: tuple[tuple[int, float, float], ...], action: int,
                  settled: tuple[float, float]) -> bool:
    """Whether a location question about this settled point was asked for ``action`` before."""
    if options.location_questions != "informative":
        return False
    return any(a == action and abs(x - settled[0]) < SAME_POINT_CM and abs(z - settled[1]) < SAME_POINT_CM
               for a, x, z in located)
