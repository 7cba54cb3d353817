"""Room types: which furniture a room holds, by what kind of room it is.

`boxes` is the original world of axis-aligned boxes (see layout.py), kept byte for byte.
The other types are cluttered rooms of shaped parts at any yaw, with a door and windows
cut into the walls. A sequence's room type is picked from its seed among the configured
names, on a random stream of its own, so the layout's draws do not depend on the choice.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from labelprop.datasets.synthetic import furniture, pieces
from labelprop.datasets.synthetic import layout as boxes
from labelprop.datasets.synthetic.furniture import Workshop
from labelprop.datasets.synthetic.layout import Frame2D, RoomBuilder, RoomLayout, centred, polygon_of
from labelprop.datasets.synthetic.meshes import Pose
from labelprop.datasets.synthetic.walls import place_shell_with_openings

MAIN_TRIES = 20
"""Tries at placing a room's main piece together with a camera zone."""


def _main_piece(b: RoomBuilder, draw) -> tuple[Frame2D, float, float]:
    """Place the largest piece against a wall, then the camera zone in the floor left:
    `draw()` gives (width, depth, height, build) afresh each try. Its frame and size."""
    for _ in range(MAIN_TRIES):
        w, d, h, build = draw()
        mark = b.mark()
        frame = b.against_wall(w, d, h, build, shaped=True)
        if frame is not None and b.reserve_camera_zone():
            return frame, w, d
        b.undo_to(mark)
    raise RuntimeError("could not fit the main piece and a camera zone in the room")


def _chair_facing(b: RoomBuilder, piece: Pose, x: float, y: float, office: bool) -> bool:
    """A chair whose centre is at (x, y) in a piece's frame, its back away from the piece's
    back (a chair pulled up to a desk or table from its front)."""
    ws = b.workshop
    side, seat = ws.uniform(0.44, 0.56) if office else ws.uniform(0.42, 0.48), ws.uniform(0.44, 0.5)
    pose = centred(x, y, side, side, np.pi + ws.uniform(-0.4, 0.4)).then(piece)
    build = (lambda: pieces.office_chair(ws, side, seat)) if office else (lambda: pieces.dining_chair(ws, side, seat))
    return b.place_at(pose, side, side, seat + 0.55, build)


def _dining_group(b: RoomBuilder) -> None:
    """A round or rectangular table standing free at any yaw with chairs around it."""
    ws = b.workshop
    if ws.chance(0.5):
        diameter, h = ws.uniform(0.7, 1.1), ws.uniform(0.72, 0.76)
        table = b.free_standing(diameter, diameter, h, lambda: pieces.round_table(ws, diameter, h))
        w = d = diameter
    else:
        w, d, h = ws.uniform(0.9, 1.5), ws.uniform(0.7, 0.9), ws.uniform(0.72, 0.76)
        build = (lambda: pieces.glass_table(ws, w, d, h)) if ws.chance(0.4) else (lambda: furniture.table(ws, w, d, h))
        table = b.free_standing(w, d, h, build)
    if table is None:
        return
    for k in range(int(b.rng.integers(2, 5))):
        # sides in turn: the front (-y), right (+x), back (+y) and left (-x) of the table
        angle = np.pi / 2 * k + ws.uniform(-0.2, 0.2)
        reach = (w if k % 2 else d) / 2 + ws.uniform(0.1, 0.25) + 0.25
        x, y = w / 2 + reach * np.sin(angle), d / 2 - reach * np.cos(angle)
        side, seat = ws.uniform(0.42, 0.48), ws.uniform(0.44, 0.48)
        pose = centred(x, y, side, side, angle).then(table)
        b.place_at(pose, side, side, seat + 0.55, lambda side=side, seat=seat: pieces.dining_chair(ws, side, seat))


def _scatter(b: RoomBuilder, count: int, choices: dict) -> None:
    """`count` pieces drawn from `choices` (name -> placing function), each placed where it
    fits (or dropped)."""
    names = list(choices)
    for _ in range(count):
        choices[b.workshop.choice(names)](b)


def _plant(b: RoomBuilder) -> None:
    ws = b.workshop
    w = ws.uniform(0.4, 0.65)
    build = lambda: pieces.floor_plant(ws, w)  # noqa: E731
    if ws.chance(0.5):
        b.against_wall(w, w, 1.2, build, shaped=True)
    else:
        b.free_standing(w, w, 1.2, build)


def _floor_lamp(b: RoomBuilder) -> None:
    ws = b.workshop
    w = ws.uniform(0.3, 0.4)
    b.against_wall(w, w, 1.8, lambda: pieces.floor_lamp(ws, w), shaped=True)


def _shelf(b: RoomBuilder) -> None:
    ws = b.workshop
    w, d, h = ws.uniform(0.7, 1.2), ws.uniform(0.3, 0.4), ws.uniform(1.2, 1.9)
    b.against_wall(w, d, h, lambda: pieces.open_shelf(ws, w, d, h), shaped=True)


def _bookshelf(b: RoomBuilder) -> None:
    ws = b.workshop
    w, d, h = ws.uniform(0.6, 1.0), ws.uniform(0.28, 0.36), ws.uniform(1.4, 2.0)
    b.against_wall(w, d, h, lambda: furniture.bookshelf(ws, w, d, h), shaped=True)


def _glazed_cabinet(b: RoomBuilder) -> None:
    ws = b.workshop
    w, d, h = ws.uniform(0.7, 1.1), ws.uniform(0.35, 0.45), ws.uniform(0.9, 1.8)
    b.against_wall(w, d, h, lambda: pieces.glazed_cabinet(ws, w, d, h), shaped=True)


def _cabinet(b: RoomBuilder, tv: bool = False) -> None:
    ws = b.workshop
    w, d, h = ws.uniform(0.6, 1.2), ws.uniform(0.4, 0.55), ws.uniform(0.5, 0.9)
    b.against_wall(w, d, h + (0.8 if tv else 0.3), lambda: furniture.cabinet(ws, w, d, h, tv), shaped=True)


def _armchair(b: RoomBuilder) -> None:
    ws = b.workshop
    w, d = ws.uniform(0.7, 0.9), ws.uniform(0.7, 0.85)
    b.free_standing(w, d, 0.9, lambda: pieces.sofa(ws, w, d, class_name="chair"))


def _boxes(b: RoomBuilder) -> None:
    ws = b.workshop
    w, d, h = ws.uniform(0.25, 0.5), ws.uniform(0.25, 0.45), ws.uniform(0.2, 0.45)
    b.free_standing(w, d, h, lambda: furniture.floor_box(ws, w, d, h))


def _desk_with_chair(b: RoomBuilder, against_wall: bool) -> tuple[Pose, float, float] | None:
    """A desk with an office chair in front of it; against a wall or standing free."""
    ws = b.workshop
    w, d, h = ws.uniform(1.0, 1.6), ws.uniform(0.6, 0.8), ws.uniform(0.72, 0.76)
    build = lambda: pieces.desk(ws, w, d, h)  # noqa: E731
    if against_wall:
        frame = b.against_wall(w, d, h + 0.6, build, shaped=True)
        pose = None if frame is None else frame.pose()
    else:
        pose = b.free_standing(w, d, h + 0.6, build)
    if pose is not None:
        _chair_facing(b, pose, w / 2 + ws.uniform(-0.2, 0.2), d + 0.35, office=True)
        return pose, w, d
    return None


def _finish(b: RoomBuilder, focus: tuple[float, float], room_type: str) -> RoomLayout:
    """Pictures, the camera zone grown into the floor left, and the light."""
    boxes.place_pictures(b)
    b.grow_camera_zone()
    lx, ly, h = b.size
    light = (float(b.rng.uniform(0.3, 0.7) * lx), float(b.rng.uniform(0.3, 0.7) * ly), h - 0.4)
    return RoomLayout(
        b.size,
        b.instances,
        b.workshop.materials,
        b.camera_zone,
        focus,
        light,
        room_type,
        [polygon_of(f) for f in b.footprints],
    )


def _centre(frame: Frame2D, w: float, d: float) -> tuple[float, float]:
    x, y = frame.point(w / 2, d / 2)
    return float(x), float(y)


def make_bedroom(rng: np.random.Generator) -> RoomLayout:
    """A bed with pillows between nightstands with lamps; wardrobe, desk and office chair,
    shelves, plants, a lamp, an armchair at an angle, boxes."""
    b = RoomBuilder(rng)
    place_shell_with_openings(b)
    ws: Workshop = b.workshop

    def draw_bed():
        w, length = ws.uniform(1.2, 1.8), ws.uniform(1.9, 2.1)
        return w, length, 1.1, lambda: pieces.bed(ws, w, length)

    bed, w, length = _main_piece(b, draw_bed)
    for x in (-0.5, w + 0.05):
        ns_w, ns_d, ns_h = ws.uniform(0.4, 0.45), ws.uniform(0.35, 0.42), ws.uniform(0.45, 0.6)
        b.place_at(
            bed.pose(x, 0.0),
            ns_w,
            ns_d,
            ns_h + 0.45,
            lambda ns_w=ns_w, ns_d=ns_d, ns_h=ns_h: pieces.nightstand(ws, ns_w, ns_d, ns_h),
        )
    w_w, w_d, w_h = ws.uniform(0.8, 1.4), ws.uniform(0.5, 0.6), ws.uniform(1.7, 2.1)
    b.against_wall(w_w, w_d, w_h, lambda: furniture.cabinet(ws, w_w, w_d, w_h, False), shaped=True)
    _desk_with_chair(b, against_wall=True)
    _scatter(
        b,
        int(rng.integers(4, 8)),
        {
            "plant": _plant,
            "lamp": _floor_lamp,
            "shelf": _shelf,
            "bookshelf": _bookshelf,
            "armchair": _armchair,
            "boxes": _boxes,
        },
    )
    _plant(b)
    _shelf(b)
    return _finish(b, _centre(bed, w, length), "bedroom")


def make_living_room(rng: np.random.Generator) -> RoomLayout:
    """A sofa with cushions facing a coffee table, a television on a cabinet, armchairs at
    angles, a dining table with chairs, shelves, a glazed cabinet, lamps and plants."""
    b = RoomBuilder(rng)
    place_shell_with_openings(b)
    ws: Workshop = b.workshop

    def draw_sofa():
        w, d = ws.uniform(1.6, 2.4), ws.uniform(0.8, 0.95)
        return w, d, 0.95, lambda: pieces.sofa(ws, w, d)

    sofa, w, d = _main_piece(b, draw_sofa)
    tw, td, th = ws.uniform(0.7, 1.1), ws.uniform(0.45, 0.65), ws.uniform(0.38, 0.45)
    coffee = (
        (lambda: pieces.glass_table(ws, tw, td, th)) if ws.chance(0.5) else (lambda: furniture.table(ws, tw, td, th))
    )
    b.place_at(centred(w / 2, d + 0.4 + td / 2, tw, td, ws.uniform(-0.3, 0.3)).then(sofa.pose()), tw, td, th, coffee)
    _cabinet(b, tv=True)
    _dining_group(b)
    _scatter(
        b,
        int(rng.integers(4, 8)),
        {
            "plant": _plant,
            "lamp": _floor_lamp,
            "shelf": _shelf,
            "glazed": _glazed_cabinet,
            "armchair": _armchair,
            "boxes": _boxes,
        },
    )
    _armchair(b)
    _plant(b)
    return _finish(b, _centre(sofa, w, d), "living_room")


def make_office(rng: np.random.Generator) -> RoomLayout:
    """Desks with monitors and office chairs, one standing free at an angle; shelves full of
    objects, a glazed cabinet, a counter, plants, lamps and boxes."""
    b = RoomBuilder(rng)
    place_shell_with_openings(b)
    ws: Workshop = b.workshop

    def draw_desk():
        w, d, h = ws.uniform(1.2, 1.8), ws.uniform(0.65, 0.8), ws.uniform(0.72, 0.76)
        return w, d, h + 0.6, lambda: pieces.desk(ws, w, d, h)

    desk, w, d = _main_piece(b, draw_desk)
    _chair_facing(b, desk.pose(), w / 2 + ws.uniform(-0.2, 0.2), d + 0.35, office=True)
    _desk_with_chair(b, against_wall=False)
    cw, cd = ws.uniform(1.0, 1.8), ws.uniform(0.55, 0.65)
    b.against_wall(cw, cd, 1.3, lambda: pieces.counter(ws, cw, cd), shaped=True)
    _shelf(b)
    _glazed_cabinet(b)
    _scatter(
        b,
        int(rng.integers(4, 8)),
        {
            "plant": _plant,
            "lamp": _floor_lamp,
            "shelf": _shelf,
            "bookshelf": _bookshelf,
            "desk": lambda b: _desk_with_chair(b, against_wall=True),
            "boxes": _boxes,
        },
    )
    _plant(b)
    return _finish(b, _centre(desk, w, d), "office")


ROOM_TYPES: dict[str, Callable[[np.random.Generator], RoomLayout]] = {
    "boxes": boxes.make_layout,
    "bedroom": make_bedroom,
    "living_room": make_living_room,
    "office": make_office,
}
"""Room type name -> function drawing a furnished room of that type from a generator."""


def known_room_types() -> tuple[str, ...]:
    """Names of every room type (settings naming room types are checked against them)."""
    return tuple(ROOM_TYPES)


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
