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


@pytest.mark.parametrize("width", [0.4, 1.0, 1.5])
def test_a_narrow_face_still_has_a_middle_where_a_tile_is_predicted_to_stay_and_does(width):
    # the half-centimetre margin alone left a face 1 cm wide or narrower no point at all
    narrow = Tile(width, 1.0)
    domain = Domain(name="narrow", attributes=(("size", ("s",)),), tile_by="size", tiles={"s": narrow},
                    surface_cm=SURFACE)
    table = Table(domain, ())
    table.place(domain.parse_object("s"), (0.0, SURFACE))
    x = width / 8  # inside the middle half of the face
    predicted = flat_landing(table, narrow, x)
    assert predicted is not None and flat_landing(table, narrow, width * 0.4) is None
    settled = table.place(domain.parse_object("s"), (x, SURFACE)).settled
    assert predicted - 2 * SINK_PER_CONTACT_CM <= settled[1] <= predicted
