"""A room shell with openings: walls split around a door and windows, glass panes closing the
windows, and a short hallway behind the door, so the room stays closed to every ray.

Wall pieces are axis-aligned boxes in a wall's frame: s along the wall, y into the room
(the wall occupies y in [-WALL_THICKNESS, 0]), z up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.datasets.synthetic.layout import WALL_THICKNESS, Frame2D, Instance, RoomBuilder
from labelprop.datasets.synthetic.meshes import Box

DOOR_MARGIN = 0.5
"""Closest a door comes to a wall's end, so the hallway behind it clears the corner."""
HALLWAY_SIDE = 0.3
"""Hallway width beyond each side of the door."""
DOOR_KEEP_CLEAR = 0.9
"""Depth of floor in front of a door kept free of furniture."""


@dataclass(frozen=True)
class Opening:
    """A hole [s0, s1] x [z0, z1] through a wall."""

    s0: float
    s1: float
    z0: float
    z1: float


def wall_pieces(length: float, height: float, openings: list[Opening], extend: float) -> list[tuple]:
    """(lo, hi) boxes of a wall in its frame, covering everything but the openings; the wall
    runs from -extend to length + extend so walls close the room's corners."""
    t = WALL_THICKNESS
    pieces, s = [], -extend
    for o in sorted(openings, key=lambda o: o.s0):
        pieces.append(((s, -t, 0.0), (o.s0, 0.0, height)))
        if o.z0 > 0:
            pieces.append(((o.s0, -t, 0.0), (o.s1, 0.0, o.z0)))
        pieces.append(((o.s0, -t, o.z1), (o.s1, 0.0, height)))
        s = o.s1
    pieces.append(((s, -t, 0.0), (length + extend, 0.0, height)))
    return pieces


def place_shell_with_openings(b: RoomBuilder) -> None:
    """Floor, ceiling, four walls with a door and one to three windows, window panes (some
    behind blinds) and the hallway behind the door."""
    lx, ly, h = b.size
    t = WALL_THICKNESS
    ws = b.workshop
    wall_m = ws.material("plain", "wall", tile_m=3.0)
    floor_kind = ws.choice(["planks", "checker", "fabric"])
    floor_m = ws.material(floor_kind, "fabric" if floor_kind == "fabric" else "wood", tile_m=1.6)
    ceiling_m = ws.material("plain", "wall", tile_m=3.0)
    world = Frame2D((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    b.add(
        world,
        [
            ("floor", [((-t, -t, -t), (lx + t, ly + t, 0.0), floor_m)]),
            ("ceiling", [((-t, -t, h), (lx + t, ly + t, h + t), ceiling_m)]),
        ],
    )
    openings: list[list[Opening]] = [[] for _ in b.walls]
    door_wall = int(b.rng.integers(4))
    door = _place_door(b, door_wall, wall_m, floor_m, ceiling_m)
    openings[door_wall].append(door)
    n_windows = int(b.rng.integers(1, 4))
    for _ in range(4 * n_windows):
        i = int(b.rng.integers(4))
        window = _place_window(b, i)
        if window is not None:
            openings[i].append(window)
            n_windows -= 1
            if n_windows == 0:
                break
    for i, wall in enumerate(b.walls):
        extend = t if i % 2 == 0 else 0.0
        boxes = [wall.frame.box(lo, hi, wall_m) for lo, hi in wall_pieces(wall.length, h, openings[i], extend)]
        b.instances.append(Instance("wall", boxes))


def _place_door(b: RoomBuilder, i: int, wall_m: int, floor_m: int, ceiling_m: int) -> Opening:
    """A door opening in wall i, an open door leaf swung into a hallway behind it, a casing
    on the room side; the floor in front of it is kept clear."""
    ws = b.workshop
    wall = b.walls[i]
    _, _, h = b.size
    t = WALL_THICKNESS
    width, height = ws.uniform(0.8, 0.95), min(ws.uniform(2.0, 2.15), h - 0.3)
    s0 = ws.uniform(DOOR_MARGIN, wall.length - DOOR_MARGIN - width)
    s1 = s0 + width
    wall.spans.append((s0 - 0.1, s1 + 0.1, 0.0, h))
    b.footprints.append(wall.frame.rect(s0 - 0.1, 0.0, s1 + 0.1, DOOR_KEEP_CLEAR))
    frame = wall.frame
    depth = ws.uniform(1.2, 1.8)
    a, c = s0 - HALLWAY_SIDE, s1 + HALLWAY_SIDE
    back = -t - depth
    hall_wall_m = ws.material("plain", "wall", tile_m=3.0)
    b.add(
        frame,
        [
            (
                "wall",
                [
                    ((a - t, back - t, 0.0), (a, -t, h), hall_wall_m),
                    ((c, back - t, 0.0), (c + t, -t, h), hall_wall_m),
                    ((a, back - t, 0.0), (c, back, h), hall_wall_m),
                ],
            ),
            ("floor", [((a - t, back - t, -t), (c + t, -t, 0.0), floor_m)]),
            ("ceiling", [((a - t, back - t, h), (c + t, -t, h + t), ceiling_m)]),
        ],
    )
    leaf_m = ws.material(ws.choice(["wood", "plain"]), ws.choice(["wood", "paint"]), tile_m=1.0)
    handle_m = ws.material("metal", "metal", tile_m=0.3)
    swing = np.radians(ws.uniform(55.0, 100.0))
    leaf_w = width - 0.04
    hinge = frame.pose(s0 + 0.03, -t - 0.025, yaw=-swing)
    casing_m = ws.material("plain", "paint", tile_m=1.0)
    casing = [
        ((s0 - 0.07, 0.0, 0.0), (s0, 0.015, height + 0.07)),
        ((s1, 0.0, 0.0), (s1 + 0.07, 0.015, height + 0.07)),
        ((s0, 0.0, height), (s1, 0.015, height + 0.07)),
    ]
    b.add(frame, [("door", [(lo, hi, casing_m) for lo, hi in casing])])
    b.instances[-1].parts += [
        Box((0.0, -0.02, 0.01), (leaf_w, 0.02, height - 0.01), leaf_m).placed(hinge),
        Box((leaf_w - 0.12, 0.02, 1.0), (leaf_w - 0.04, 0.04, 1.03), handle_m).placed(hinge),
        Box((leaf_w - 0.12, -0.04, 1.0), (leaf_w - 0.04, -0.02, 1.03), handle_m).placed(hinge),
    ]
    return Opening(s0, s1, 0.0, height)


def _place_window(b: RoomBuilder, i: int) -> Opening | None:
    """A window opening in wall i on a free span, closed by a pane in the middle of the wall,
    often with blinds in front; None if the wall has no room left."""
    ws = b.workshop
    wall = b.walls[i]
    _, _, room_h = b.size
    t = WALL_THICKNESS
    w, h, sill = ws.uniform(0.8, 1.6), ws.uniform(1.0, min(1.4, room_h - 1.2)), ws.uniform(0.8, 1.0)
    if wall.length < w + 0.8:
        return None
    s0 = ws.uniform(0.4, wall.length - w - 0.4)
    if not wall.free(s0, s0 + w, sill, sill + h):
        return None
    wall.spans.append((s0, s0 + w, sill, sill + h))
    sky = tuple(b.rng.uniform([0.7, 0.8, 0.85], [0.85, 0.92, 1.0]))
    pane_m = ws.material("window", "paint", tile_m=None, color2=sky)
    b.add(wall.frame, [("window", [((s0, -t / 2 - 0.01, sill), (s0 + w, -t / 2 + 0.01, sill + h), pane_m)])])
    if ws.chance(0.6):
        slats_m = ws.material("stripes", "paint", tile_m=0.3)
        drop = h * ws.uniform(0.25, 1.0)
        b.add(
            wall.frame,
            [("blinds", [((s0 - 0.03, 0.065, sill + h - drop), (s0 + w + 0.03, 0.08, sill + h + 0.05), slats_m)])],
        )
    return Opening(s0, s0 + w, sill, sill + h)
