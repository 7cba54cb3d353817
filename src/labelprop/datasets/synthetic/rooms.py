"""Room types: which furniture a room holds, by what kind of room it is.

`boxes` is the original world of axis-aligned boxes (see layout.py), kept byte for byte.
The other types are cluttered rooms of shaped parts at any yaw, with a door and windows
cut into the walls. A sequence's room type is picked from its seed among the configured
names, on a random stream of its own, so the layout's draws do not depend on the choice.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from labelprop.datasets.synthetic import layout as boxes
from labelprop.datasets.synthetic.layout import RoomLayout

ROOM_TYPES: dict[str, Callable[[np.random.Generator], RoomLayout]] = {
    "boxes": boxes.make_layout,
}
"""Room type name -> function drawing a furnished room of that type from a generator."""


def check_room_types(names) -> None:
    """ValueError naming any unknown room type, listing the known ones."""
    unknown = [name for name in names if name not in ROOM_TYPES]
    if unknown:
        raise ValueError(
            f"unknown room type(s) {', '.join(map(repr, unknown))}; known room types: {', '.join(ROOM_TYPES)}"
        )


def room_type_of(seed: int, names) -> str:
    """The room type of the sequence drawn from `seed`: one of `names`, chosen by the seed."""
    names = list(names)
    check_room_types(names)
    if len(names) == 1:
        return names[0]
    return names[int(np.random.default_rng(np.random.SeedSequence([seed, 3])).integers(len(names)))]


def make_layout(rng: np.random.Generator, room_type: str = "boxes") -> RoomLayout:
    """A furnished room of `room_type` drawn from `rng`."""
    check_room_types([room_type])
    return ROOM_TYPES[room_type](rng)
