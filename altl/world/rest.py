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
import threading
from collections.abc import Callable, Sequence
from typing import Literal

import pymunk

from altl.core.stops import check_stopped

try:  # pymunk's C layer: one call reads every body's pose (``Body.position`` builds a Vec2d per read), and
    # this runs once a window of every placement; the floats are the same either way
    from pymunk import batch
    from pymunk._chipmunk import ffi, lib
except ImportError:  # a pymunk laid out otherwise: the public reads
    batch = None  # type: ignore[assignment]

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

Settle = Callable[[pymunk.Space, Sequence[pymunk.Body], float], tuple[int, list[float]]]
"""A rest rule: steps the space until the bodies are at rest; returns the steps taken and the bodies'
poses at the end, ``(angle, x, z)`` of each body in turn (flat, in the bodies' order)."""


Poses = Callable[[], list[float]]  # reads (angle, x, z) of every body, flat, in the same order each time


def _public_poses(bodies: Sequence[pymunk.Body]) -> list[float]:
    out: list[float] = []
    for b in bodies:
        p = b.position
        out += (b.angle, p.x, p.y)
    return out


class _Batch(threading.local):
    """pymunk's batch buffers, one set per thread (sessions may run in threads), reused by every read."""

    def __init__(self) -> None:
        self.buffer = batch.Buffer()
        self.data = ffi.new("pmBatchedData *")
        self.data.fields, self.data.floatArray, self.data.intArray = (
            _FIELDS.value, self.buffer._float_arr, self.buffer._int_arr)


if batch is not None:
    _FIELDS = batch.BodyFields.ANGLE | batch.BodyFields.POSITION
    _layout = batch.get_body_layout(_FIELDS)
    if (_layout.float_stride, _layout[batch.BodyFields.ANGLE], _layout[batch.BodyFields.POSITION]) == (
            3, (0, 1), (1, 2)):  # (angle, x, z) per body, as ``_calm`` reads them
        _BATCH: _Batch | None = _Batch()
        _VISIT = ffi.addressof(lib, "pmSpaceBodyGetIteratorFuncBatched")
    else:
        _BATCH = None
else:
    _BATCH = None


def _reader(space: pymunk.Space, bodies: Sequence[pymunk.Body]) -> Poses:
    """What reads the poses of ``bodies`` in ``space``: pymunk's batch read of the whole space when
    ``bodies`` are all of its bodies, else one body at a time."""
    if _BATCH is None or len(space.bodies) != len(bodies):
        return lambda: _public_poses(bodies)
    batched = _BATCH
    array, data, each, handle = batched.buffer._float_arr, batched.data, lib.cpSpaceEachBody, space._space
    n = 3 * len(bodies)  # the dynamic bodies come first; the static ones after them never move

    def read() -> list[float]:
        array.num = 0
        each(handle, _VISIT, data)
        return ffi.unpack(array.arr, n)

    return read


def _calm(before: list[float], after: list[float], max_move: float, max_turn: float) -> bool:
    # The newest body first: it is the one still moving, so a restless window is told at once.
    for k in range(len(after) - 3, -1, -3):
        if not (math.hypot(after[k + 1] - before[k + 1], after[k + 2] - before[k + 2]) < max_move
                and abs(after[k] - before[k]) < max_turn):
            return False
    return True


def settle_windowed(space: pymunk.Space, bodies: Sequence[pymunk.Body], dt_s: float) -> tuple[int, list[float]]:
    """Step ``space`` by ``dt_s`` until ``bodies`` were calm over a whole window; return the steps taken
    and the final poses (see ``Settle``)."""
    check_stopped()  # a Ctrl-C that a pymunk finalizer dropped is raised here
    max_move = CALM_SPEED_CM_S * dt_s * CALM_STEPS
    max_turn = CALM_SPIN_RAD_S * dt_s * CALM_STEPS
    step, poses = space.step, _reader(space, bodies)
    before = poses()
    for window in range(1, MAX_STEPS // CALM_STEPS + 1):
        for _ in range(CALM_STEPS):
            step(dt_s)
        after = poses()
        if _calm(before, after, max_move, max_turn):
            return window * CALM_STEPS, after
        before = after
    return MAX_STEPS, before  # (the last window's poses: ``before = after`` ran)


def settle_every_step(space: pymunk.Space, bodies: Sequence[pymunk.Body], dt_s: float) -> tuple[int, list[float]]:
    """Step ``space`` by ``dt_s`` until ``bodies`` were calm for ``CALM_STEPS`` steps in a row; return
    the steps taken and the final poses (see ``Settle``)."""
    check_stopped()
    max_move = CALM_SPEED_CM_S * dt_s
    max_turn = CALM_SPIN_RAD_S * dt_s
    poses = _reader(space, bodies)
    before = poses()
    calm = 0
    for step in range(1, MAX_STEPS + 1):
        space.step(dt_s)
        after = poses()
        calm = calm + 1 if _calm(before, after, max_move, max_turn) else 0
        if calm >= CALM_STEPS:
            return step, after
        before = after
    return MAX_STEPS, before  # (the last window's poses: ``before = after`` ran)


RULES: dict[str, Settle] = {"windowed": settle_windowed, "every-step": settle_every_step}
"""Each rest rule by its name (the ``rest_rule`` option)."""
