"""What floating-point rounding must not decide under an assumed teacher error (ε > 0).

With ε > 0 nothing is deleted, so a posterior grows ever surer without ever being sure. Two of its
readings then end in rounding: the information of an answer it is all but sure of, ``H(p̃) − H(ε)``,
is two nearly equal entropies (about 1e-16 bits of rounding long before it is 0), and the probability
``p(o)`` that an object meets the criteria is 1 by rounding while hypotheses of weight below 1e-16
reject it. ``soft_rounding: guarded`` (the default) keeps both from deciding; ``unguarded`` is the
rule before it, which recorded sessions without the option replay with. With ε = 0 neither applies.
"""

from __future__ import annotations

from altl.core.domain import SceneObject
from altl.core.options import Options
from altl.learning.queries import NO_INFORMATION
from altl.learning.version_space import VersionSpace


def guarded(options: Options) -> bool:
    """Whether ``options`` assume teacher error and keep rounding from deciding."""
    return options.teacher_error > 0 and options.soft_rounding == "guarded"


def gain_floor(options: Options) -> float:
    """The gain a candidate query must exceed to be offered: ``NO_INFORMATION`` when guarded, else 0."""
    return NO_INFORMATION if guarded(options) else 0.0


def learns_from_execution(space: VersionSpace, options: Options, obj: SceneObject, prob: float) -> bool:
    """Whether an executed, not queried, action's object ``obj`` updates its criteria: its probability
    ``prob`` reaches ``update_threshold``.

    Guarded, that is counted from the hypotheses that reject ``obj``: their weight is at most
    ``1 − update_threshold``. At the default 1.0 that is when none rejects it, so ``V_i`` never changes.
    """
    threshold = options.update_threshold
    if not guarded(options) or not space.has_positive:
        return prob >= threshold
    rejects = ~space.accepts(obj)
    return not rejects.any() or (threshold < 1 and float(space.weights()[rejects].sum()) <= 1 - threshold)
