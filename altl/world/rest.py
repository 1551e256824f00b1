"""When a stack has come to rest: the rules that stop stepping the physics after a placement.

Rest is judged on how far each body actually moved, not on ``body.velocity``: pymunk pushes
overlapping bodies apart with a separate bias velocity that ``body.velocity`` never shows, so a stack
still sinking into its collision slop would look calm too early (and so would pymunk's own sleeping,
which reads the same velocity).

Two rules, both deterministic (the same placements always take the same steps):

* ``windowed`` (the default): every ``CALM_STEPS`` steps, every body must have moved less than
  ``CALM_SPEED_CM_S`` and turned less than ``CALM_SPIN_RAD_S`` on average over the window. The poses are
  read once a window, so the check costs a tenth of ``every-step``'s; a placement takes 0–9 steps more
  than with ``every-step`` (it can only stop at a whole window).
* ``every-step`` (altl 0.1's rule, kept so that its sessions replay bit for bit): after every step,
  every body must have moved less than that in the step, for ``CALM_STEPS`` steps in a row.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Literal

import pymunk

try:  # pymunk's own C bindings: ``Body.position`` builds a Vec2d for every read, and this runs for every
    from pymunk._chipmunk import lib  # body once a window of every placement (the same floats either way)
except ImportError:  # a pymunk laid out otherwise: the public reads
    lib = None

RestRule = Literal["windowed", "every-step"]

CALM_SPEED_CM_S = 0.1
"""A body is calm when it moved less than this (per second) ..."""

CALM_SPIN_RAD_S = 0.01
"""... and turned less than this (per second)."""

CALM_STEPS = 10
"""The window, in steps, over which everything must be calm to be at rest."""

MAX_STEPS = 4000
"""Hard cap on the steps of one placement (≈17 s of simulated time at 240 Hz), a whole number of
windows; a placement that reaches it is returned as it is, with ``steps == MAX_STEPS``."""

Settle = Callable[[pymunk.Space, Sequence[pymunk.Body], float], int]


def _poses(bodies: Sequence[pymunk.Body]) -> list[tuple[float, float, float]]:
    if lib is None:
        return [(b.position.x, b.position.y, b.angle) for b in bodies]
    out = []
    for b in bodies:
        body = b._body
        p = lib.cpBodyGetPosition(body)
        out.append((p.x, p.y, lib.cpBodyGetAngle(body)))
    return out


def _calm(before: Sequence[tuple[float, float, float]], after: Sequence[tuple[float, float, float]],
          max_move: float, max_turn: float) -> bool:
    for (x0, z0, a0), (x1, z1, a1) in zip(before, after, strict=True):
        if not (math.hypot(x1 - x0, z1 - z0) < max_move and abs(a1 - a0) < max_turn):
            return False
    return True


def settle_windowed(space: pymunk.Space, bodies: Sequence[pymunk.Body], dt_s: float) -> int:
    """Step ``space`` by ``dt_s`` until ``bodies`` were calm over a whole window; return the steps taken."""
    max_move = CALM_SPEED_CM_S * dt_s * CALM_STEPS
    max_turn = CALM_SPIN_RAD_S * dt_s * CALM_STEPS
    step = space.step
    before = _poses(bodies)
    for window in range(1, MAX_STEPS // CALM_STEPS + 1):
        for _ in range(CALM_STEPS):
            step(dt_s)
        after = _poses(bodies)
        if _calm(before, after, max_move, max_turn):
            return window * CALM_STEPS
        before = after
    return MAX_STEPS


def settle_every_step(space: pymunk.Space, bodies: Sequence[pymunk.Body], dt_s: float) -> int:
    """Step ``space`` by ``dt_s`` until ``bodies`` were calm for ``CALM_STEPS`` steps in a row; return
    the steps taken."""
    max_move = CALM_SPEED_CM_S * dt_s
    max_turn = CALM_SPIN_RAD_S * dt_s
    before = _poses(bodies)
    calm = 0
    for step in range(1, MAX_STEPS + 1):
        space.step(dt_s)
        after = _poses(bodies)
        calm = calm + 1 if _calm(before, after, max_move, max_turn) else 0
        if calm >= CALM_STEPS:
            return step
        before = after
    return MAX_STEPS


RULES: dict[str, Settle] = {"windowed": settle_windowed, "every-step": settle_every_step}
"""Each rest rule by its name (the ``rest_rule`` option)."""
