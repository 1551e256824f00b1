"""The pymunk table: stacks settle at their thicknesses, overhanging tiles tip, runs repeat bit for bit."""

from __future__ import annotations

import copy
import math

import pytest

from altl.core.domain import Domain, SceneObject, Tile
from altl.errors import InputError
from altl.world.stacks import settle_stack
from altl.world.table import Table, TileState

SURFACE = 21.0
SMALL = Tile(8.0, 3.0)
LARGE = Tile(12.0, 4.0)

# Every contact may overlap by up to collision_slop (1 % of the thinnest tile, 0.03 cm), and the rest
# test stops while pymunk is still pushing out the last ≈0.01 cm of overlap; 0.06 cm per contact
# below a tile's centre bounds both with room to spare (measured: 0.042 cm for the first contact,
# 0.03 cm for each one above it).
SINK_PER_CONTACT = 0.06


@pytest.fixture(scope="module")
def domain() -> Domain:
    return Domain(
        name="blocks",
        attributes=(
            ("color", ("red", "yellow", "blue", "green")),
            ("size", ("small", "large")),
            ("shape", ("circle", "triangle", "rectangle", "square")),
        ),
        tile_by="size",
        tiles={"small": SMALL, "large": LARGE},
        surface_cm=SURFACE,
    )


@pytest.fixture(scope="module")
def small(domain: Domain) -> SceneObject:
    return domain.parse_object("small yellow triangle")


@pytest.fixture(scope="module")
def large(domain: Domain) -> SceneObject:
    return domain.parse_object("large blue rectangle")


def lowest_point(tile: TileState) -> float:
    """z of the lowest corner of a (possibly tilted) tile."""
    c, s = abs(math.cos(tile.angle_rad)), abs(math.sin(tile.angle_rad))
    return tile.z - (s * tile.width_cm + c * tile.thickness_cm) / 2


def test_centred_stack_settles_at_stacked_thicknesses(domain, small, large):
    table = Table(domain, ())
    expected = [23.0, 26.5, 29.5, 32.5]
    for contacts, (obj, z) in enumerate(zip([large, small, small, small], expected, strict=True), start=1):
        placed = table.place(obj, (0.0, SURFACE))
        x_settled, z_settled = placed.settled
        assert z - contacts * SINK_PER_CONTACT <= z_settled <= z
        assert abs(x_settled) < 0.01
        assert abs(placed.angle_rad) < 1e-3
        assert 0 < placed.steps < 200


def test_small_tile_far_off_the_edge_tips_off_the_stack(domain, small, large):
    table = Table(domain, ())
    base = table.place(large, (0.0, SURFACE))
    table.place(small, (9.0, SURFACE))  # its centre 3 cm beyond the large tile's edge
    bottom, fallen = table.tiles()
    assert fallen.z < SURFACE + LARGE.thickness_cm  # below the large tile's top: not on the stack
    assert lowest_point(fallen) == pytest.approx(SURFACE, abs=0.1)  # it reaches down to the table
    assert abs(fallen.angle_rad) > 0.2  # it leans (or lies) beside the stack, it does not sit on it
    assert (bottom.x, bottom.z) == pytest.approx(base.settled, abs=0.05)


def test_small_tile_with_a_modest_offset_stays_on_the_stack(domain, small, large):
    table = Table(domain, ())
    table.place(large, (0.0, SURFACE))
    placed = table.place(small, (2.0, SURFACE))
    assert placed.settled[0] == pytest.approx(2.0, abs=0.01)
    assert 26.5 - 2 * SINK_PER_CONTACT <= placed.settled[1] <= 26.5
    assert abs(placed.angle_rad) < 1e-3


def test_a_point_commanded_high_above_the_stack_still_lands_on_it(domain, small, large):
    # The release is capped at max_drop_cm above the support, so the fall cannot tunnel through it.
    table = Table(domain, ())
    table.place(large, (0.0, SURFACE))
    placed = table.place(small, (0.0, 1e4))
    assert placed.commanded == (0.0, 1e4)
    assert 26.5 - 2 * SINK_PER_CONTACT <= placed.settled[1] <= 26.5


def run_sequence(domain: Domain, small: SceneObject, large: SceneObject) -> list:
    table = Table(domain, ())
    moves = [(large, (0.3, SURFACE)), (small, (-1.7, 30.0)), (small, (5.5, SURFACE)), (small, (1.1, 0.0))]
    return [table.place(obj, target) for obj, target in moves] + table.tiles()


def test_same_calls_give_bit_identical_results(domain, small, large):
    assert run_sequence(domain, small, large) == run_sequence(domain, small, large)


def test_reset_empties_the_table_and_starts_afresh(domain, small, large):
    table = Table(domain, ())
    table.place(large, (0.0, SURFACE))
    table.place(small, (8.0, SURFACE))
    table.reset()
    assert table.tiles() == []
    assert table.placements == ()
    # After a reset the physics is that of a new table, bit for bit.
    assert table.place(small, (1.0, SURFACE)) == Table(domain, ()).place(small, (1.0, SURFACE))


def test_copy_is_independent_and_faithful(domain, small, large):
    table = Table(domain, ())
    table.place(large, (0.0, SURFACE))
    table.place(small, (1.5, SURFACE))
    before = table.tiles()
    what_if = table.copy()
    assert what_if.tiles() == before
    tried = what_if.place(small, (-2.0, SURFACE))
    assert len(what_if.tiles()) == 3
    assert table.tiles() == before
    assert len(table.placements) == 2
    # The copy's future is the original's: the same placement settles at the same point.
    assert table.place(small, (-2.0, SURFACE)) == tried
    assert copy.deepcopy(table).tiles() == table.tiles()


def test_parked_objects_are_drawn_only(domain, small, large):
    texts = ["large red square", "small green circle", "small blue rectangle", "large yellow triangle"]
    scene = [domain.parse_object(text, id=i) for i, text in enumerate(texts)]
    table = Table(domain, scene, assembly_x_cm=0.0)
    parked = list(table.parked)
    assert [obj for obj, _, _ in parked] == scene
    edges = []
    for obj, x, z in parked:
        tile = domain.tile(obj)
        assert z == SURFACE + tile.thickness_cm / 2
        edges.append((x - tile.width_cm / 2, x + tile.width_cm / 2))
    assert edges[0][0] >= 30.0
    assert all(right < next_left for (_, right), (next_left, _) in zip(edges[:-1], edges[1:], strict=True))

    placed = [table.place(obj, (0.0, SURFACE)) for obj in (scene[0], scene[1], scene[1])]
    assert table.parked == parked  # nothing parked moved or was used up
    assert [t.obj for t in table.tiles()] == [scene[0], scene[1], scene[1]]
    # Parked objects take no part in the physics: the same placements on an empty table match.
    empty = Table(domain, ())
    assert [empty.place(p.obj, p.commanded).settled for p in placed] == [p.settled for p in placed]


def test_settle_stack_reports_each_settled_centre(domain, small, large):
    points = settle_stack(domain, [large, small, small])
    table = Table(domain, ())
    assert points == [table.place(obj, (0.0, SURFACE)).settled for obj in (large, small, small)]
    assert [round(z) for _, z in points] == [23, 26, 29]


@pytest.mark.parametrize("target", [(float("nan"), SURFACE), (0.0, float("inf")), (498.0, SURFACE)])
def test_a_target_off_the_table_is_an_input_error(domain, small, target):
    with pytest.raises(InputError):
        Table(domain, ()).place(small, target)


def test_a_long_scene_parks_on_both_sides_and_a_huge_one_is_refused(domain, large):
    table = Table(domain, [large] * 40)  # 40 × 14 cm: more than the right side holds
    xs = [x for _, x, _ in table.parked]
    assert min(xs) < -30.0 < 30.0 < max(xs)
    assert all(table.extent_cm[0] <= x <= table.extent_cm[1] for x in xs)
    with pytest.raises(InputError, match="does not fit"):
        Table(domain, [large] * 100)


@pytest.mark.parametrize("rule", ["windowed", "every-step"])
def test_tiles_and_placements_are_the_bodies_poses_bit_for_bit(domain, small, large, rule):
    # The table reports the poses its rest rule read last; they must be pymunk's own, tilted tiles too.
    table = Table(domain, (), rest_rule=rule)
    for obj, target in [(large, (0.0, SURFACE)), (small, (-3.0, 40.0)), (small, (8.0, SURFACE))]:  # the last leans
        placement = table.place(obj, target)
        body = table._placed[-1].body
        assert placement.settled == (body.position.x, body.position.y)
        assert placement.angle_rad == body.angle
    assert [(t.x, t.z, t.angle_rad) for t in table.tiles()] == [
        (p.body.position.x, p.body.position.y, p.body.angle) for p in table._placed]
    assert any(abs(t.angle_rad) > 1e-3 for t in table.tiles())  # a tilted tile is among them


def test_the_corners_kept_per_tile_size_are_the_shapes_own(domain, small, large):
    table = Table(domain, ())
    table.place(large, (0.0, SURFACE))
    table.place(small, (8.0, SURFACE))  # leans: its body frame is turned, its corners are not
    for p in table._placed:
        assert p.corners == tuple(p.shape.get_vertices())
