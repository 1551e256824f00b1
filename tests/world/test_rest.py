"""The rest rules: the windowed rule settles where altl 0.1's every-step rule does, within the slop."""

from __future__ import annotations

import pytest

from altl.core.domain import Domain, Tile
from altl.errors import InputError
from altl.world.rest import CALM_STEPS
from altl.world.table import Table

SURFACE = 21.0


@pytest.fixture(scope="module")
def domain() -> Domain:
    return Domain(
        name="blocks",
        attributes=(("size", ("small", "large")), ("color", ("red", "blue"))),
        tile_by="size",
        tiles={"small": Tile(8.0, 3.0), "large": Tile(12.0, 4.0)},
        surface_cm=SURFACE,
    )


MOVES = [("large red", (0.0, SURFACE)), ("small blue", (1.5, 30.0)), ("small red", (-2.0, SURFACE)),
         ("small blue", (9.0, SURFACE)), ("large blue", (0.5, 40.0))]


def play(domain: Domain, rule: str) -> Table:
    table = Table(domain, (), rest_rule=rule)  # type: ignore[arg-type]
    for text, target in MOVES:
        table.place(domain.parse_object(text), target)
    return table


def test_windowed_rule_settles_within_a_hundredth_of_a_cm_of_the_every_step_rule(domain):
    fast, old = play(domain, "windowed"), play(domain, "every-step")
    for a, b in zip(fast.tiles(), old.tiles(), strict=True):
        assert (a.x, a.z) == pytest.approx((b.x, b.z), abs=0.01)
        assert a.angle_rad == pytest.approx(b.angle_rad, abs=1e-3)


def test_windowed_rule_stops_only_at_whole_windows(domain):
    for p in play(domain, "windowed").placements:
        assert p.steps % CALM_STEPS == 0
        assert p.steps >= CALM_STEPS


def test_each_rule_repeats_bit_for_bit_and_the_rules_differ(domain):
    assert play(domain, "windowed").tiles() == play(domain, "windowed").tiles()
    assert play(domain, "windowed").tiles() != play(domain, "every-step").tiles()


def test_copy_and_take_back_keep_the_rule(domain):
    table = play(domain, "every-step")
    assert table.copy().tiles() == table.tiles()
    assert table.copy().rest_rule == "every-step"


def test_take_back_last_leaves_the_table_as_if_never_placed(domain):
    table = play(domain, "windowed")
    shorter = Table(domain, ())
    for text, target in MOVES[:-1]:
        shorter.place(domain.parse_object(text), target)
    table.take_back_last()
    assert table.tiles() == shorter.tiles()
    assert table.placements == shorter.placements
    # and its future is the shorter table's, bit for bit
    obj = domain.parse_object("small red")
    assert table.place(obj, (0.3, SURFACE)) == shorter.place(obj, (0.3, SURFACE))


def test_unknown_rule_is_an_input_error(domain):
    with pytest.raises(InputError, match="rest rule"):
        Table(domain, (), rest_rule="sleepy")  # type: ignore[arg-type]
