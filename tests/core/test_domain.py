"""Objects written in words: every attribute's value once, in any order, values shared by attributes included."""

from __future__ import annotations

import pytest

from altl.core.domain import Domain, Tile
from altl.errors import InputError

# colour and shade share "red"; "dark" is only a shade, "blue" only a colour
SHARED = Domain("shared", (("colour", ("red", "blue")), ("shade", ("red", "dark"))), "colour",
                {"red": Tile(8, 3), "blue": Tile(8, 3)}, 21.0, {}, ())


@pytest.mark.parametrize(("text", "values"), [
    ("red dark", {"colour": "red", "shade": "dark"}),
    ("dark red", {"colour": "red", "shade": "dark"}),
    ("blue red", {"colour": "blue", "shade": "red"}),
    ("red red", {"colour": "red", "shade": "red"}),
])
def test_a_shared_value_is_read_as_the_attribute_the_other_words_leave(text, values):
    assert SHARED.object_values(SHARED.parse_object(text)) == values


@pytest.mark.parametrize(("text", "message"), [
    ("red", "'red' is ambiguous: a value of colour and shade"),
    ("dark dark", "shade given twice (dark, dark)"),
    ("blue dark red", "shade given twice (dark, red)"),
    ("red red red", "'red' given 3 times, but only colour and shade can take it"),
    ("green dark", "'green' is not a value of any attribute"),
])
def test_words_that_fit_no_object_or_several_say_why(text, message):
    with pytest.raises(InputError) as caught:
        SHARED.parse_object(text)
    assert caught.value.message == message


def test_two_attributes_with_the_same_values_leave_two_words_ambiguous():
    twins = Domain("twins", (("colour", ("red", "blue")), ("shade", ("red", "blue"))), "colour",
                   {"red": Tile(8, 3), "blue": Tile(8, 3)}, 21.0, {}, ())
    with pytest.raises(InputError, match="'red' is ambiguous: a value of colour and shade"):
        twins.parse_object("red blue")  # colour red and shade blue, or the other way round
    assert twins.object_values(twins.parse_object("blue blue")) == {"colour": "blue", "shade": "blue"}
