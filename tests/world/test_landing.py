"""Predicted landings: flat on one flat face, or no prediction at all; the physics agrees."""

from __future__ import annotations

import pytest

from altl.core.domain import Domain, Tile
from altl.world.landing import SINK_PER_CONTACT_CM, flat_landing
from altl.world.table import Table

SURFACE = 21.0
SMALL, LARGE = Tile(8.0, 3.0), Tile(12.0, 4.0)


@pytest.fixture(scope="module")
def domain() -> Domain:
    return Domain(name="blocks", attributes=(("size", ("small", "large")),), tile_by="size",
                  tiles={"small": SMALL, "large": LARGE}, surface_cm=SURFACE)


def test_empty_table_predicts_the_table_top(domain):
    assert flat_landing(Table(domain, ()), SMALL, 3.0) == SURFACE + 1.5


@pytest.mark.parametrize("x", [-5.0, -1.0, 0.0, 2.5, 5.4])
def test_a_tile_centred_over_the_top_face_settles_where_predicted(domain, x):
    table = Table(domain, ())
    table.place(domain.parse_object("large"), (0.0, SURFACE))
    predicted = flat_landing(table, SMALL, x)
    assert predicted is not None
    settled = table.place(domain.parse_object("small"), (x, SURFACE)).settled
    assert predicted - 2 * SINK_PER_CONTACT_CM <= settled[1] <= predicted
    assert settled[0] == pytest.approx(x, abs=0.05)


@pytest.mark.parametrize("x", [5.7, 7.0, 9.0, -6.5])
def test_no_prediction_for_a_centre_near_or_beyond_the_faces_end(domain, x):
    table = Table(domain, ())
    table.place(domain.parse_object("large"), (0.0, SURFACE))
    assert flat_landing(table, SMALL, x) is None


def test_no_prediction_over_a_tilted_tile(domain):
    table = Table(domain, ())
    table.place(domain.parse_object("large"), (0.0, SURFACE))
    table.place(domain.parse_object("small"), (9.0, SURFACE))  # tips off and leans beside the stack
    assert flat_landing(table, SMALL, 10.0) is None
