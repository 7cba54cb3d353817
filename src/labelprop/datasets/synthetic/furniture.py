"""Procedural furniture built from boxes, each piece in its own local frame (see pieces.py
for pieces of shaped parts).

Local frame: x runs along the wall the piece backs onto, y away from that wall into the
room, z up; a piece of width w and depth d occupies [0, w] x [0, d]. Parts of one piece
touch along faces and never overlap. Dimensions and looks are drawn from a `Workshop`.
"""

from __future__ import annotations

import numpy as np

from labelprop.datasets.synthetic.textures import Material

LocalBox = tuple[tuple[float, float, float], tuple[float, float, float], int]
"""A box in a piece's local frame: (lo corner, hi corner, material index)."""
LocalObject = list[tuple[str, list[LocalBox]]]
"""The instances of one piece (e.g. a bed and its pillows): raw class name and boxes each."""

PALETTE = {
    "wall": [(0.88, 0.86, 0.80), (0.80, 0.84, 0.86), (0.90, 0.82, 0.70), (0.78, 0.82, 0.74), (0.92, 0.90, 0.88)],
    "wood": [(0.55, 0.36, 0.20), (0.70, 0.52, 0.32), (0.40, 0.26, 0.16), (0.80, 0.66, 0.46), (0.30, 0.22, 0.18)],
    "fabric": [
        (0.72, 0.20, 0.18),
        (0.20, 0.34, 0.60),
        (0.82, 0.78, 0.66),
        (0.36, 0.52, 0.34),
        (0.55, 0.45, 0.65),
        (0.90, 0.90, 0.92),
        (0.85, 0.62, 0.30),
    ],
    "paint": [(0.92, 0.92, 0.90), (0.25, 0.25, 0.28), (0.60, 0.62, 0.66), (0.75, 0.25, 0.20), (0.30, 0.45, 0.55)],
    "metal": [(0.75, 0.76, 0.78), (0.55, 0.56, 0.58), (0.30, 0.30, 0.32), (0.72, 0.62, 0.42)],
    "glass": [(0.80, 0.88, 0.86), (0.70, 0.78, 0.80), (0.85, 0.86, 0.84)],
    "screen": [(0.10, 0.10, 0.12), (0.16, 0.17, 0.20), (0.08, 0.10, 0.14)],
    "foliage": [(0.22, 0.42, 0.16), (0.30, 0.50, 0.22), (0.16, 0.34, 0.20), (0.40, 0.52, 0.20)],
}
"""Base colours by family; every material gets its own variant of one."""


class Workshop:
    """The random source of a room's furniture and the materials it has handed out."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.materials: list[Material] = []
        self.pools: dict[tuple, list[int]] = {}

    def uniform(self, low: float, high: float) -> float:
        return float(self.rng.uniform(low, high))

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def choice(self, options: list):
        return options[int(self.rng.integers(len(options)))]

    def material(self, kind: str, palette: str, tile_m: float | None = 1.0, color2=None) -> int:
        """A new material of a texture kind in a colour from a palette family; its index."""
        color = self.jitter(self.choice(PALETTE[palette]))
        second = color2 if color2 is not None else self.jitter(self.choice(PALETTE["paint"]))
        self.materials.append(Material(kind, color, tuple(second), tile_m))
        return len(self.materials) - 1

    def pooled(self, kind: str, palette: str, tile_m: float | None = 1.0, size: int = 3) -> int:
        """A material for small, numerous things: new for the first `size` requests of a
        look, then one of those again. Every material costs a texture tile to build."""
        pool = self.pools.setdefault((kind, palette, tile_m), [])
        if len(pool) < size:
            pool.append(self.material(kind, palette, tile_m))
            return pool[-1]
        return self.choice(pool)

    def jitter(self, color) -> tuple[float, float, float]:
        """A per-instance variant of a palette colour."""
        c = np.clip(np.asarray(color) * self.rng.uniform(0.85, 1.1) + self.rng.normal(0, 0.03, 3), 0.02, 1.0)
        return tuple(float(x) for x in c)


def legs(x0: float, y0: float, x1: float, y1: float, top: float, side: float, material: int) -> list[LocalBox]:
    """Four square legs of the given side in the corners of [x0, x1] x [y0, y1]."""
    return [((x, y, 0.0), (x + side, y + side, top), material) for x in (x0, x1 - side) for y in (y0, y1 - side)]


def bed(ws: Workshop, w: float, length: float) -> LocalObject:
    """Bed frame, mattress, blanket and headboard (at y = 0), with pillows at the head."""
    wood_m = ws.material("wood", "wood", tile_m=0.8)
    sheet_m = ws.material("fabric", "fabric", tile_m=0.5)
    blanket_m = ws.material(ws.choice(["fabric", "stripes"]), "fabric", tile_m=0.6)
    frame_top = ws.uniform(0.25, 0.35)
    mattress_top = frame_top + ws.uniform(0.15, 0.25)
    blanket_top = mattress_top + 0.03
    boxes = [
        ((0.0, 0.0, 0.0), (w, length, frame_top), wood_m),
        ((0.02, 0.06, frame_top), (w - 0.02, length - 0.02, mattress_top), sheet_m),
        ((0.01, 0.9, mattress_top), (w - 0.01, length - 0.01, blanket_top), blanket_m),
        ((0.0, 0.0, frame_top), (w, 0.05, frame_top + ws.uniform(0.5, 0.8)), wood_m),
    ]
    parts: LocalObject = [("bed", boxes)]
    n_pillows = 2 if w > 1.2 else 1
    slot = (w - 0.04) / n_pillows
    pillow_w = min(0.65, slot - 0.1)
    for i in range(n_pillows):
        x0 = 0.02 + i * slot + (slot - pillow_w) / 2
        y1, z1 = 0.12 + ws.uniform(0.3, 0.4), mattress_top + ws.uniform(0.1, 0.18)
        parts.append(
            ("pillow", [((x0, 0.12, mattress_top), (x0 + pillow_w, y1, z1), ws.material("fabric", "fabric", 0.4))])
        )
    if ws.chance(0.5):
        parts += small_object(ws, ws.uniform(0.1, w - 0.4), 1.2, blanket_top, 0.3, 0.4)
    return parts


def small_object(ws: Workshop, x0: float, y0: float, z0: float, max_w: float, max_d: float) -> LocalObject:
    """A box or a small stack of books lying at height z0 within [x0, x0+max_w] x [y0, y0+max_d]."""
    if ws.chance(0.5):
        w, d, h = ws.uniform(0.15, max_w), ws.uniform(0.12, max_d), ws.uniform(0.08, 0.3)
        m = ws.material(ws.choice(["cardboard", "checker", "stripes"]), "wood", tile_m=None if ws.chance(0.7) else 0.3)
        return [("box", [((x0, y0, z0), (x0 + w, y0 + d, z0 + h), m)])]
    parts: LocalObject = []
    z = z0
    for _ in range(int(ws.rng.integers(1, 4))):
        w, d, h = min(max_w, ws.uniform(0.15, 0.24)), min(max_d, ws.uniform(0.2, 0.3)), ws.uniform(0.02, 0.05)
        x = x0 + ws.uniform(0, max_w - w)
        parts.append(("book", [((x, y0, z), (x + w, y0 + d, z + h), ws.material("book", "fabric", tile_m=None))]))
        z += h
    return parts


def table(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """Table top on four legs, with a few books or boxes on it."""
    m = ws.material("wood", "wood", tile_m=0.8)
    parts: LocalObject = [
        ("table", [((0.0, 0.0, h - 0.04), (w, d, h), m)] + legs(0.03, 0.03, w - 0.03, d - 0.03, h - 0.04, 0.05, m))
    ]
    n = int(ws.rng.integers(1, 4))
    slot = w / n
    for i in range(n):
        if ws.chance(0.8):
            parts += small_object(ws, i * slot + 0.03, 0.05, h, slot - 0.06, d - 0.1)
    return parts


def chair(ws: Workshop, w: float, seat: float) -> LocalObject:
    """Four legs, a w x w seat at height `seat` and a back rest along y = 0."""
    wooden = ws.chance(0.6)
    m = ws.material("wood" if wooden else "fabric", "wood" if wooden else "fabric", tile_m=0.5)
    back_top = seat + ws.uniform(0.35, 0.5)
    seat_and_back = [((0.0, 0.0, seat - 0.05), (w, w, seat), m), ((0.0, 0.0, seat), (w, 0.05, back_top), m)]
    return [("chair", seat_and_back + legs(0.0, 0.0, w, w, seat - 0.05, 0.04, m))]


def cabinet(ws: Workshop, w: float, d: float, h: float, with_tv: bool) -> LocalObject:
    """A cabinet with two handles; on top either a television on a stand or a small object."""
    m = ws.material(ws.choice(["wood", "plain"]), ws.choice(["wood", "paint"]), tile_m=0.8)
    handle_m = ws.material("plain", "paint", tile_m=1.0)
    handles = [
        ((x, d, h * 0.75), (x + 0.1, d + 0.02, h * 0.75 + 0.02), handle_m) for x in (w * 0.25 - 0.05, w * 0.75 - 0.05)
    ]
    parts: LocalObject = [("cabinet", [((0.0, 0.0, 0.0), (w, d, h), m)] + handles)]
    if not with_tv:
        return parts + small_object(ws, 0.05, 0.05, h, w - 0.1, d - 0.1)
    tv_w = min(w - 0.05, ws.uniform(0.6, 1.1))
    x0 = (w - tv_w) / 2
    screen_m = ws.material("screen", "paint", tile_m=None, color2=(0.05, 0.05, 0.06))
    stand = ((w / 2 - 0.12, 0.08, h), (w / 2 + 0.12, 0.28, h + 0.06), ws.material("plain", "paint", tile_m=1.0))
    panel = ((x0, 0.14, h + 0.06), (x0 + tv_w, 0.2, h + 0.06 + 0.58 * tv_w), screen_m)
    return parts + [("tv", [stand, panel])]


def bookshelf(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """Back, sides, bottom, shelves and top; every shelf filled with standing books."""
    m = ws.material("wood", "wood", tile_m=0.8)
    board, plinth = 0.02, 0.05
    n_levels = int(np.clip(round(h / 0.38), 3, 5))
    level_h = (h - plinth - board) / n_levels
    shelves = [
        ((board, board, plinth + k * level_h), (w - board, d, plinth + k * level_h + board), m)
        for k in range(1, n_levels + 1)
    ]
    frame = [
        ((0.0, 0.0, 0.0), (w, board, h), m),
        ((0.0, board, 0.0), (board, d, h), m),
        ((w - board, board, 0.0), (w, d, h), m),
        ((board, board, 0.0), (w - board, d, plinth), m),
    ]
    parts: LocalObject = [("bookshelf", frame + shelves)]
    covers = [ws.material("book", "fabric", tile_m=None) for _ in range(5)]
    for k in range(n_levels):
        z0 = plinth + k * level_h + (board if k else 0.0)
        x = board + ws.uniform(0.0, 0.08)
        while True:
            book_w = ws.uniform(0.03, 0.07)
            if x + book_w > w - board - 0.01:
                break
            book_h = min(level_h - board - 0.02, ws.uniform(0.16, 0.3))
            book_d = min(d - board - 0.02, ws.uniform(0.15, 0.24))
            lo, hi = (x, board + 0.01, z0), (x + book_w, board + 0.01 + book_d, z0 + book_h)
            parts.append(("book", [(lo, hi, ws.choice(covers))]))
            x += book_w + (ws.uniform(0.1, 0.3) if ws.chance(0.15) else 0.002)
    return parts


def floor_box(ws: Workshop, w: float, d: float, h: float) -> LocalObject:
    """A cardboard box standing on the floor."""
    return [("box", [((0.0, 0.0, 0.0), (w, d, h), ws.material("cardboard", "wood", tile_m=None))])]
