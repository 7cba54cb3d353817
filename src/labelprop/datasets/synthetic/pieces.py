"""Furniture of shaped parts: legs, columns, shades, cushions and foliage that are not boxes.

Same local frame as furniture.py: x along the piece's back, y away from it, z up, a piece
of width w and depth d occupying [0, w] x [0, d]. Parts are solids (meshes.py) or
(lo, hi, material) boxes; the room builder moves them into the room at any yaw. Parts of
one instance may overlap (a plant's blobs); different instances only touch.
"""

from __future__ import annotations

import numpy as np

from labelprop.datasets.synthetic import furniture
from labelprop.datasets.synthetic.furniture import LocalObject, Workshop
from labelprop.datasets.synthetic.meshes import Blob, Cuboid, Cylinder, Pose

ROUND = 20
"""Sides of a round part seen from close by (table tops, lamp shades)."""
THIN = 8
"""Sides of a thin round part (legs, poles)."""


def column(
    x: float,
    y: float,
    z0: float,
    radius: float,
    height: float,
    material: int,
    sides: int = THIN,
    taper: float = 1.0,
    ry: float | None = None,
) -> Cylinder:
    """An upright round part standing at (x, y, z0)."""
    return Cylinder((radius, radius if ry is None else ry), height, sides, Pose(x, y, z0), material, taper)


def blob(
    ws: Workshop, x: float, y: float, z: float, radii, material: int, lumpiness: float = 0.15, yaw: float | None = None
) -> Blob:
    """A lumpy ellipsoid centred at (x, y, z), turned by `yaw` (random if None)."""
    bumps = ws.rng.uniform(1 - lumpiness, 1 + lumpiness, Blob.vertex_count())
    yaw = ws.uniform(0, 2 * np.pi) if yaw is None else yaw
    return Blob(tuple(float(r) for r in radii), Pose(x, y, z, yaw), material, tuple(float(b) for b in bumps))


def metal(ws: Workshop) -> int:
    return ws.pooled("metal", "metal", tile_m=0.3)


def dining_chair(ws: Workshop, w: float, seat: float) -> LocalObject:
    """Round legs, a seat, two back posts and a back rest along y = 0."""
    m = ws.material(ws.choice(["wood", "fabric"]), ws.choice(["wood", "fabric"]), tile_m=0.5)
    leg_m = metal(ws) if ws.chance(0.5) else m
    r = 0.018
    legs = [
        column(x, y, 0.0, r, seat - 0.05, leg_m) for x in (r + 0.01, w - r - 0.01) for y in (r + 0.01, w - r - 0.01)
    ]
    back_top = seat + ws.uniform(0.35, 0.5)
    back_z0 = seat + ws.uniform(0.12, 0.2)
    posts = [((x, 0.0, seat), (x + 0.035, 0.035, back_top), m) for x in (0.0, w - 0.035)]
    rest = ((0.035, 0.0, back_z0), (w - 0.035, 0.03, back_top - 0.02), m)
    return [("chair", [((0.0, 0.0, seat - 0.05), (w, w, seat), m), *posts, rest, *legs])]


def office_chair(ws: Workshop, w: float, seat: float) -> LocalObject:
    """A five-spoked base on casters, a gas column, a padded seat and back on a metal post."""
    m, base_m = ws.material("fabric", "fabric", tile_m=0.4), metal(ws)
    c = w / 2
    spokes = [
        turned_box(
            c + np.cos(a) * (c - 0.04) / 2, c + np.sin(a) * (c - 0.04) / 2, 0.04, c - 0.04, 0.045, 0.035, a, base_m
        )
        for a in 2 * np.pi * np.arange(5) / 5 + ws.uniform(0, 1)
    ]
    casters = [
        column(c + np.cos(a) * (c - 0.05), c + np.sin(a) * (c - 0.05), 0.0, 0.025, 0.04, base_m, sides=6)
        for a in [float(np.arctan2(s.pose.y - c, s.pose.x - c)) for s in spokes]
    ]
    col = column(c, c, 0.075, 0.025, seat - 0.155, base_m)
    cushion = column(c, c, seat - 0.08, w / 2 - 0.01, 0.08, m, sides=ROUND, ry=w / 2 - 0.03)
    back_top = seat + ws.uniform(0.4, 0.55)
    post = ((c - 0.02, 0.0, seat), (c + 0.02, 0.03, seat + 0.15), base_m)
    back = ((0.04, 0.0, seat + 0.15), (w - 0.04, 0.07, back_top), m)
    return [("chair", [*spokes, *casters, col, cushion, post, back])]


def turned_box(x, y, z0, length, width, height, yaw, material) -> Cuboid:
    """A box of `length` along direction `yaw`, centred at (x, y), standing on z0."""
    return Cuboid(
        (float(length), float(width), float(height)), Pose(float(x), float(y), float(z0), float(yaw)), material
    )


def round_table(ws: Workshop, diameter: float, h: float) -> LocalObject:
    """A round top (often glass) on a column and a round foot, with a vase or books on it."""
    glass = ws.chance(0.5)
    top_m = ws.pooled("glass", "glass", tile_m=0.6) if glass else ws.material("wood", "wood", tile_m=0.8)
    stand_m = metal(ws)
    r, c = diameter / 2, diameter / 2
    parts = [
        column(c, c, h - 0.03, r, 0.03, top_m, sides=ROUND + 4),
        column(c, c, 0.03, 0.04, h - 0.06, stand_m),
        column(c, c, 0.0, min(0.3, r * 0.6), 0.03, stand_m, sides=ROUND),
    ]
    objects: LocalObject = [("table", parts)]
    if ws.chance(0.6):
        objects += vase(ws, c + ws.uniform(-0.15, 0.15) * r, c + ws.uniform(-0.15, 0.15) * r, h)
    else:
        objects += furniture.small_object(ws, c - 0.15, c - 0.15, h, 0.3, 0.3)
    return objects


def glass_table(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A glass top on four metal legs, with objects on it."""
    top_m, leg_m = ws.pooled("glass", "glass", tile_m=0.6), metal(ws)
    legs = [column(x, y, 0.0, 0.02, h - 0.015, leg_m) for x in (0.05, w - 0.05) for y in (0.05, d - 0.05)]
    objects: LocalObject = [("table", [((0.0, 0.0, h - 0.015), (w, d, h), top_m), *legs])]
    objects += furniture.small_object(ws, 0.1, 0.1, h, min(0.4, w - 0.2), d - 0.2)
    if w > 0.8 and ws.chance(0.6):
        objects += plant(ws, w - 0.2, d / 2, h, 0.12, 0.4)
    return objects


def vase(ws: Workshop, x: float, y: float, z0: float) -> LocalObject:
    """A round vase or cup standing at (x, y, z0)."""
    r, h = ws.uniform(0.03, 0.07), ws.uniform(0.08, 0.3)
    m = ws.pooled(*ws.choice([("plain", "paint"), ("stripes", "fabric"), ("glass", "glass")]), tile_m=0.2)
    return [("vase", [column(x, y, z0, r, h, m, sides=12, taper=ws.uniform(0.6, 1.3))])]


def sofa(ws: Workshop, w: float, d: float, class_name: str = "sofa") -> LocalObject:
    """A frame with a back along y = 0 and two arms; seat and back cushions, throw pillows."""
    m = ws.material("fabric", "fabric", tile_m=0.5)
    cushion_m = ws.material(ws.choice(["fabric", "stripes"]), "fabric", tile_m=0.4)
    seat, arm_w, back_d = ws.uniform(0.38, 0.45), ws.uniform(0.12, 0.2), ws.uniform(0.18, 0.25)
    back_top, arm_top = seat + ws.uniform(0.35, 0.5), seat + ws.uniform(0.12, 0.22)
    frame = [
        ((0.0, 0.0, 0.0), (w, d, seat - 0.12), m),
        ((0.0, 0.0, seat - 0.12), (w, back_d, back_top), m),
        ((0.0, back_d, seat - 0.12), (arm_w, d, arm_top), m),
        ((w - arm_w, back_d, seat - 0.12), (w, d, arm_top), m),
    ]
    objects: LocalObject = [(class_name, frame)]
    n = max(1, int(round((w - 2 * arm_w) / 0.65)))
    slot = (w - 2 * arm_w) / n
    for i in range(n):
        x0 = arm_w + i * slot
        objects.append(
            ("cushion", [((x0 + 0.005, back_d, seat - 0.12), (x0 + slot - 0.005, d - 0.01, seat), cushion_m)])
        )
        if class_name == "sofa" and ws.chance(0.6):
            pillow_m = ws.pooled(ws.choice(["fabric", "checker", "stripes"]), "fabric", tile_m=0.25)
            size = ws.uniform(0.16, 0.22)
            px = x0 + ws.uniform(0.25, 0.75) * slot
            pillow = blob(ws, px, back_d + 0.09, seat + size * 0.9, (size, 0.07, size * 0.85), pillow_m, 0.08, yaw=0.0)
            objects.append(("cushion", [pillow]))
    return objects


def bed(ws: Workshop, w: float, length: float) -> LocalObject:
    """A bed on round legs: frame, mattress, a blanket, a headboard at y = 0, and soft
    pillows at the head."""
    wood_m, sheet_m = ws.material("wood", "wood", tile_m=0.8), ws.material("fabric", "fabric", tile_m=0.5)
    blanket_m = ws.material(ws.choice(["fabric", "stripes", "checker"]), "fabric", tile_m=0.6)
    leg_top = ws.uniform(0.08, 0.15)
    frame_top = leg_top + ws.uniform(0.12, 0.2)
    mattress_top = frame_top + ws.uniform(0.15, 0.25)
    legs = [column(x, y, 0.0, 0.03, leg_top, wood_m) for x in (0.06, w - 0.06) for y in (0.1, length - 0.06)]
    parts = [
        ((0.0, 0.05, leg_top), (w, length, frame_top), wood_m),
        ((0.02, 0.07, frame_top), (w - 0.02, length - 0.02, mattress_top), sheet_m),
        ((0.0, 0.0, 0.0), (w, 0.05, frame_top + ws.uniform(0.5, 0.8)), wood_m),
        ((0.01, ws.uniform(0.7, 1.0), mattress_top), (w - 0.01, length - 0.01, mattress_top + 0.04), blanket_m),
        *legs,
    ]
    objects: LocalObject = [("bed", parts)]
    n_pillows = 2 if w > 1.2 else 1
    slot = (w - 0.04) / n_pillows
    for i in range(n_pillows):
        half_w = min(0.32, slot / 2 - 0.05)
        pillow_m = ws.pooled("fabric", "fabric", tile_m=0.4)
        pillow = blob(
            ws, 0.02 + (i + 0.5) * slot, 0.3, mattress_top + 0.07, (half_w, 0.2, 0.08), pillow_m, 0.06, yaw=0.0
        )
        objects.append(("pillow", [pillow]))
    return objects


def floor_lamp(ws: Workshop, w: float) -> LocalObject:
    """A round metal foot, a pole and a fabric shade, in a w x w footprint."""
    stand_m, shade_m = metal(ws), ws.material("fabric", "fabric", tile_m=0.3)
    c, height = w / 2, ws.uniform(1.4, 1.75)
    shade_h = ws.uniform(0.25, 0.35)
    return [
        (
            "lamp",
            [
                column(c, c, 0.0, w / 2 - 0.01, 0.025, stand_m, sides=ROUND),
                column(c, c, 0.025, 0.014, height - shade_h * 0.5, stand_m),
                column(
                    c,
                    c,
                    height - shade_h * 0.5,
                    w / 2 - 0.02,
                    shade_h,
                    shade_m,
                    sides=ROUND,
                    taper=ws.uniform(0.55, 0.8),
                ),
            ],
        )
    ]


def desk_lamp(ws: Workshop, x: float, y: float, z0: float, yaw: float | None = None) -> LocalObject:
    """A small lamp standing at (x, y, z0): foot, stem, an arm towards `yaw` (random if
    None) and a conical shade."""
    m, shade_m = metal(ws), ws.pooled(ws.choice(["metal", "plain"]), "paint", tile_m=0.2)
    stem = ws.uniform(0.25, 0.4)
    arm = ws.uniform(0.1, 0.18)
    yaw = ws.uniform(0, 2 * np.pi) if yaw is None else yaw
    tip_x, tip_y = x + arm * np.cos(yaw), y + arm * np.sin(yaw)
    return [
        (
            "lamp",
            [
                column(x, y, z0, 0.07, 0.02, m, sides=12),
                column(x, y, z0 + 0.02, 0.01, stem, m),
                turned_box(
                    x + arm / 2 * np.cos(yaw),
                    y + arm / 2 * np.sin(yaw),
                    z0 + 0.02 + stem - 0.02,
                    arm + 0.02,
                    0.02,
                    0.02,
                    yaw,
                    m,
                ),
                column(float(tip_x), float(tip_y), z0 + stem - 0.12, 0.08, 0.12, shade_m, sides=12, taper=0.35),
            ],
        )
    ]


def plant(ws: Workshop, x: float, y: float, z0: float, reach: float, height: float) -> LocalObject:
    """A flower pot at (x, y, z0), wider at the rim, with foliage of a few lumpy blobs on
    stems; all of it within `reach` of the pot's axis and `height` above z0."""
    pot_m = ws.pooled(*ws.choice([("plain", "paint"), ("cardboard", "wood")]), tile_m=0.3)
    leaf_m = ws.pooled("leaves", "foliage", tile_m=0.25)
    lumpiness = 0.25
    taper = ws.uniform(1.15, 1.35)
    pot_r = reach * ws.uniform(0.4, 0.55) / taper
    pot_h = min(0.35 * height, pot_r * ws.uniform(1.4, 2.2))
    parts = [column(x, y, z0, pot_r, pot_h, pot_m, sides=14, taper=taper)]
    top = z0 + pot_h
    for _ in range(int(ws.rng.integers(3, 6))):
        r = reach * ws.uniform(0.35, 0.6)
        rz = min(r * ws.uniform(0.6, 1.0), (height - pot_h) / 2 / (1 + lumpiness))
        a, spread = ws.uniform(0, 2 * np.pi), ws.uniform(0, reach - (1 + lumpiness) * r)
        bx, by = x + spread * np.cos(a), y + spread * np.sin(a)
        low, high = top + rz, z0 + height - (1 + lumpiness) * rz
        bz = ws.uniform(low, high) if high > low else (top + z0 + height) / 2
        parts.append(blob(ws, bx, by, bz, (r, r * ws.uniform(0.7, 1.0), rz), leaf_m, lumpiness))
        parts.append(column((x + bx) / 2, (y + by) / 2, top - 0.01, 0.008, bz - top, leaf_m, sides=5))
    return [("plant", parts)]


def floor_plant(ws: Workshop, w: float) -> LocalObject:
    """A big plant in a w x w footprint."""
    return plant(ws, w / 2, w / 2, 0.0, w / 2, ws.uniform(0.7, 1.4))


def monitor(ws: Workshop, x: float, y: float, z0: float, width: float) -> LocalObject:
    """A flat screen on a metal foot and neck, its back towards y = 0."""
    m, screen_m = metal(ws), ws.material("screen", "screen", tile_m=None, color2=(0.05, 0.05, 0.06))
    height = width * ws.uniform(0.55, 0.65)
    lift = ws.uniform(0.08, 0.15)
    return [
        (
            "monitor",
            [
                ((x - 0.1, y - 0.08, z0), (x + 0.1, y + 0.08, z0 + 0.015), m),
                ((x - 0.025, y - 0.06, z0 + 0.015), (x + 0.025, y - 0.03, z0 + lift + 0.05), m),
                ((x - width / 2, y - 0.03, z0 + lift), (x + width / 2, y, z0 + lift + height), screen_m),
            ],
        )
    ]


def desk(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A desk on side panels or metal legs with one or two monitors at the back, a keyboard,
    and a lamp, books or a plant."""
    top_m = ws.material(ws.choice(["wood", "plain"]), ws.choice(["wood", "paint"]), tile_m=0.8)
    if ws.chance(0.5):
        support = [((0.0, 0.0, 0.0), (0.03, d, h - 0.03), top_m), ((w - 0.03, 0.0, 0.0), (w, d, h - 0.03), top_m)]
    else:
        leg_m = metal(ws)
        support = [column(x, y, 0.0, 0.022, h - 0.03, leg_m) for x in (0.05, w - 0.05) for y in (0.05, d - 0.05)]
    objects: LocalObject = [("table", [((0.0, 0.0, h - 0.03), (w, d, h), top_m), *support])]
    n_screens = 2 if w > 1.3 and ws.chance(0.5) else 1
    screen_w = ws.uniform(0.45, 0.6)
    for i in range(n_screens):
        cx = w / 2 + (i - (n_screens - 1) / 2) * (screen_w + 0.04)
        objects += monitor(ws, cx, 0.2, h, screen_w)
    key_m = ws.pooled("plain", "paint", tile_m=1.0)
    objects.append(("box", [((w / 2 - 0.22, 0.32, h), (w / 2 + 0.22, 0.47, h + 0.025), key_m)]))
    side = (w - n_screens * (screen_w + 0.04)) / 2
    if side < 0.28:
        return objects
    extra = ws.choice(["lamp", "books", "plant"])
    x = ws.choice([0.0, w - side])
    if extra == "lamp":
        objects += desk_lamp(ws, x + 0.1, d - 0.15, h, yaw=ws.uniform(-0.3, 0.3) + (np.pi if x else 0.0))
    elif extra == "books":
        objects += furniture.small_object(ws, x + 0.03, 0.05, h, side - 0.06, d - 0.1)
    else:
        objects += plant(ws, x + side / 2, d / 2, h, min(0.12, side / 2 - 0.02), 0.35)
    return objects


def open_shelf(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A shelf unit of metal posts and boards, every level crowded with small objects:
    standing books, boxes, vases and an occasional small plant."""
    board_m = ws.material(ws.choice(["wood", "plain"]), ws.choice(["wood", "paint"]), tile_m=0.6)
    post_m = metal(ws)
    post = 0.025
    n_levels = int(np.clip(round(h / 0.4), 3, 5))
    level_h = (h - 0.1) / n_levels
    frame = [((x, y, 0.0), (x + post, y + post, h), post_m) for x in (0.0, w - post) for y in (0.0, d - post)]
    boards = [((post, 0.0, 0.08 + k * level_h), (w - post, d, 0.1 + k * level_h), board_m) for k in range(n_levels + 1)]
    objects: LocalObject = [("shelf", frame + boards)]
    covers = [ws.pooled("book", "fabric", tile_m=None, size=8) for _ in range(4)]
    for k in range(n_levels):
        z0, room = 0.1 + k * level_h, level_h - 0.04
        x, end = post + 0.01, w - post - 0.01
        while x < end - 0.06:
            items, width = _shelf_item(
                ws, ws.choice(["books", "books", "box", "vase", "plant"]), x, z0, room, d, covers
            )
            if x + width > end:
                break
            objects += items
            x += width + ws.uniform(0.02, 0.08)
    return objects


def _shelf_item(ws: Workshop, kind: str, x: float, z0: float, room: float, d: float, covers: list[int]):
    """Objects of one kind standing on a shelf board from x on, and the width they take."""
    if kind == "books" or (kind == "plant" and room < 0.25) or (kind == "vase" and room < 0.12):
        items, at = [], x
        for _ in range(int(ws.rng.integers(3, 9))):
            bw = ws.uniform(0.02, 0.05)
            bh, bd = min(room, ws.uniform(0.15, 0.28)), min(d - 0.04, ws.uniform(0.14, 0.22))
            items.append(("book", [((at, 0.02, z0), (at + bw, 0.02 + bd, z0 + bh), ws.choice(covers))]))
            at += bw + 0.003
        return items, at - x
    if kind == "box":
        bw, bh = ws.uniform(0.08, 0.2), min(room, ws.uniform(0.06, 0.2))
        m = ws.pooled(ws.choice(["cardboard", "checker", "plain"]), "wood", tile_m=None)
        return [("box", [((x, 0.03, z0), (x + bw, d - 0.03, z0 + bh), m)])], bw
    if kind == "vase":
        r = min(0.05, d / 2 - 0.02)
        m = ws.pooled(*ws.choice([("plain", "paint"), ("glass", "glass"), ("metal", "metal")]), tile_m=0.2)
        return [("vase", [column(x + r, d / 2, z0, r, min(room, ws.uniform(0.08, 0.2)), m, sides=10)])], 2 * r
    reach = min(0.1, d / 2 - 0.01)
    return plant(ws, x + reach, d / 2, z0, reach, room), 2 * reach


def glazed_cabinet(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A cabinet with glass doors over shelves of objects, and metal handles."""
    m, glass_m, handle_m = ws.material("wood", "wood", tile_m=0.8), ws.pooled("glass", "glass", tile_m=0.6), metal(ws)
    board = 0.02
    n_levels = int(np.clip(round(h / 0.4), 2, 4))
    level_h = (h - 2 * board) / n_levels
    carcass = [
        ((0.0, 0.0, 0.0), (w, board, h), m),
        ((0.0, board, 0.0), (board, d, h), m),
        ((w - board, board, 0.0), (w, d, h), m),
        ((board, board, 0.0), (w - board, d, board), m),
        ((board, board, h - board), (w - board, d, h), m),
    ]
    shelves = [
        ((board, board, board + k * level_h), (w - board, d - 0.03, 2 * board + k * level_h), m)
        for k in range(1, n_levels)
    ]
    doors = [
        ((x0, d - 0.01, board), (x1, d, h - board), glass_m)
        for x0, x1 in ((board, w / 2 - 0.002), (w / 2 + 0.002, w - board))
    ]
    handles = [
        ((x, d, h * 0.5), (x + 0.015, d + 0.02, h * 0.5 + 0.12), handle_m) for x in (w / 2 - 0.04, w / 2 + 0.025)
    ]
    objects: LocalObject = [("cabinet", carcass + shelves + doors + handles)]
    for k in range(n_levels):
        z0 = board + k * level_h + (board if k else 0.0)
        for x in np.arange(board + 0.05, w - board - 0.12, 0.16):
            if not ws.chance(0.7):
                continue
            if ws.chance(0.5):
                objects += vase(ws, float(x) + 0.05, d / 2, z0)
            else:
                top = z0 + min(level_h - board - 0.03, 0.12)
                box_m = ws.pooled("cardboard", "wood", tile_m=None)
                objects.append(("box", [((float(x), 0.05, z0), (float(x) + 0.1, d - 0.06, top), box_m)]))
    return objects


def counter(ws: Workshop, w: float, d: float) -> LocalObject:
    """A kitchen counter: base cupboards with metal handles under an overhanging top, and a
    few things standing on it."""
    base_m = ws.material(ws.choice(["plain", "wood"]), ws.choice(["paint", "wood"]), tile_m=0.8)
    top_m = ws.material(ws.choice(["checker", "plain", "wood"]), ws.choice(["paint", "wood"]), tile_m=0.5)
    handle_m = metal(ws)
    h = ws.uniform(0.86, 0.92)
    n_doors = max(1, int(w / 0.5))
    handles = [
        (
            (w * (i + 0.5) / n_doors - 0.06, d - 0.03, h - 0.15),
            (w * (i + 0.5) / n_doors + 0.06, d - 0.01, h - 0.13),
            handle_m,
        )
        for i in range(n_doors)
    ]
    objects: LocalObject = [
        (
            "counter",
            [((0.0, 0.0, 0.0), (w, d - 0.03, h - 0.04), base_m), ((0.0, 0.0, h - 0.04), (w, d, h), top_m), *handles],
        )
    ]
    objects += vase(ws, 0.15, d / 2, h)
    objects += furniture.small_object(ws, 0.35, 0.05, h, min(0.3, w - 0.5), d - 0.15)
    if w > 1.0:
        objects += plant(ws, w - 0.15, d / 2, h, 0.12, 0.45)
    return objects


def nightstand(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A small cabinet with a lamp on it."""
    m, handle_m = ws.material("wood", "wood", tile_m=0.6), metal(ws)
    objects: LocalObject = [
        (
            "cabinet",
            [
                ((0.0, 0.0, 0.0), (w, d, h), m),
                ((w / 2 - 0.05, d, h * 0.7), (w / 2 + 0.05, d + 0.02, h * 0.7 + 0.02), handle_m),
            ],
        )
    ]
    return objects + desk_lamp(ws, w / 2, d / 2, h)
