"""Procedural room layout: which objects a room holds and where.

The room spans [0, Lx] x [0, Ly] x [0, H] in world metres, z up, closed by thick boxes.
A free zone of floor is kept clear for the camera. Placement rejects overlapping footprints
and occupied wall spans, so objects touch at most along faces. This module holds the
builder every room type uses and the `boxes` room type: furniture of axis-aligned boxes
with its back to a wall, windows and pictures just in front of walls. Other room types
are in `rooms.py`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from labelprop.datasets.synthetic import furniture
from labelprop.datasets.synthetic.furniture import LocalObject, Workshop
from labelprop.datasets.synthetic.meshes import Box, Part, Pose
from labelprop.datasets.synthetic.textures import Material

BOXES_CLASS_NAMES = (
    "wall",
    "floor",
    "ceiling",
    "window",
    "blinds",
    "picture",
    "bed",
    "pillow",
    "table",
    "chair",
    "cabinet",
    "bookshelf",
    "box",
    "book",
    "tv",
)
"""Raw class names of the `boxes` room type."""
RAW_CLASS_NAMES = BOXES_CLASS_NAMES + (
    "door",
    "sofa",
    "cushion",
    "lamp",
    "plant",
    "monitor",
    "shelf",
    "counter",
    "vase",
)
"""Raw class name of every object instance; class sets map these names to class ids."""

WALL_THICKNESS = 0.1
CAMERA_ZONE_MIN = 0.8
"""Side of the smallest free square reserved for the camera (metres)."""
CAMERA_ZONE_MAX = 2.4
"""The camera zone grows into free floor up to this side."""
WALL_CLEARANCE = 0.6
"""Closest the camera zone comes to a wall."""
FURNITURE_CLEARANCE = 0.35
"""Closest the camera zone comes to furniture."""
FOOTPRINT_GAP = 0.04
"""Smallest gap between footprints of neighbouring furniture (handles stick out 2 cm)."""
NEAR_WALL = 0.15
"""Furniture this close to a wall keeps hangings off the wall span behind it."""

Rect = tuple[float, float, float, float]
"""Floor rectangle (xmin, ymin, xmax, ymax)."""
Footprint = Rect | np.ndarray
"""An axis-aligned floor rectangle, or the (k, 2) corners of a convex floor polygon."""


@dataclass
class Instance:
    """One object instance: its raw class name and the solid parts it is made of."""

    class_name: str
    parts: list[Part]

    @property
    def boxes(self) -> list[Box]:
        """The axis-aligned boxes among the parts (all of them in the `boxes` room type)."""
        return [p for p in self.parts if isinstance(p, Box)]


@dataclass
class RoomLayout:
    """A furnished room. Instance id i + 1 is `instances[i]`."""

    size: tuple[float, float, float]
    instances: list[Instance]
    materials: list[Material]
    camera_zone: Rect
    focus: tuple[float, float]
    """Floor point the camera mostly looks towards: the middle of the main piece (the bed
    in `boxes` rooms and bedrooms, the sofa, the desk)."""
    light: tuple[float, float, float]
    room_type: str = "boxes"
    """Which room type drew the room (see `rooms.ROOM_TYPES`)."""
    footprints: list[np.ndarray] = field(default_factory=list)
    """(k, 2) floor polygons the furniture was placed in (and floor kept clear at doors)."""


@dataclass(frozen=True)
class Frame2D:
    """Maps local floor coordinates (x along, y inward) into the room. `along` and `inward`
    are axis-aligned unit vectors, so local boxes stay axis-aligned."""

    origin: tuple[float, float]
    along: tuple[float, float]
    inward: tuple[float, float]

    def point(self, x: float, y: float) -> np.ndarray:
        return np.asarray(self.origin) + x * np.asarray(self.along) + y * np.asarray(self.inward)

    def rect(self, x0: float, y0: float, x1: float, y1: float) -> Rect:
        a, b = self.point(x0, y0), self.point(x1, y1)
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    def box(self, lo: tuple[float, float, float], hi: tuple[float, float, float], material: int) -> Box:
        x0, y0, x1, y1 = self.rect(lo[0], lo[1], hi[0], hi[1])
        return Box((x0, y0, float(lo[2])), (x1, y1, float(hi[2])), material)

    def moved_to(self, x: float, y: float) -> "Frame2D":
        """The same axes with the origin at local (x, y)."""
        p = self.point(x, y)
        return Frame2D((float(p[0]), float(p[1])), self.along, self.inward)

    def facing_back(self, x: float, y: float) -> "Frame2D":
        """A frame at local (x, y) whose axes point the other way (a chair at a table)."""
        p = self.point(x, y)
        return Frame2D((float(p[0]), float(p[1])), (-self.along[0], -self.along[1]), (-self.inward[0], -self.inward[1]))

    def pose(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> Pose:
        """The rigid motion of local (x, y) turned by `yaw` in this frame, into the room."""
        p = self.point(x, y)
        return Pose(float(p[0]), float(p[1]), 0.0, float(np.arctan2(self.along[1], self.along[0])) + yaw)


def centred(x: float, y: float, width: float, depth: float, yaw: float) -> Pose:
    """The pose turning a local [0, width] x [0, depth] footprint by `yaw` about its centre and
    putting that centre at (x, y)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return Pose(float(x - (c * width - s * depth) / 2), float(y - (s * width + c * depth) / 2), 0.0, float(yaw))


def rects_overlap(a: Rect, b: Rect, gap: float = 0.0) -> bool:
    """Whether the rectangles come closer than `gap` (or overlap)."""
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


def polygon_of(footprint: Footprint) -> np.ndarray:
    """(k, 2) counter-clockwise corners of a footprint."""
    if isinstance(footprint, np.ndarray):
        return footprint
    x0, y0, x1, y1 = footprint
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


def footprints_overlap(a: Footprint, b: Footprint, gap: float = 0.0) -> bool:
    """Whether two convex footprints may come closer than `gap`. Conservative: polygons are
    apart only if one of their edge normals separates them by `gap` (separating axes)."""
    if not isinstance(a, np.ndarray) and not isinstance(b, np.ndarray):
        return rects_overlap(a, b, gap)
    pa, pb = polygon_of(a), polygon_of(b)
    for poly in (pa, pb):
        edges = np.roll(poly, -1, axis=0) - poly
        axes = np.stack([edges[:, 1], -edges[:, 0]], 1) / np.linalg.norm(edges, axis=1, keepdims=True)
        ra, rb = pa @ axes.T, pb @ axes.T
        if np.any((ra.max(0) + gap <= rb.min(0)) | (rb.max(0) + gap <= ra.min(0))):
            return False
    return True


def bounding_rect(footprint: Footprint) -> Rect:
    corners = polygon_of(footprint)
    lo, hi = corners.min(0), corners.max(0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


@dataclass
class _Wall:
    """The inner face of one wall: a frame whose x runs along it and y into the room."""

    frame: Frame2D
    length: float
    spans: list[tuple[float, float, float, float]] = field(default_factory=list)
    """Occupied (s0, s1, z0, z1) spans: hangings, and furniture standing near the wall."""

    def free(self, s0: float, s1: float, z0: float, z1: float, margin: float = 0.1) -> bool:
        return all(s1 + margin <= a or b + margin <= s0 or z1 <= c or d <= z0 for a, b, c, d in self.spans)


class RoomBuilder:
    """Places objects one by one, keeping track of what is occupied."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.workshop = Workshop(rng)
        self.size = (float(rng.uniform(4.0, 6.0)), float(rng.uniform(4.0, 5.5)), float(rng.uniform(2.5, 3.0)))
        self.instances: list[Instance] = []
        self.footprints: list[Footprint] = []
        self.camera_zone: Rect | None = None
        lx, ly, _ = self.size
        self.walls = [
            _Wall(Frame2D((0.0, 0.0), (1.0, 0.0), (0.0, 1.0)), lx),
            _Wall(Frame2D((lx, 0.0), (0.0, 1.0), (-1.0, 0.0)), ly),
            _Wall(Frame2D((lx, ly), (-1.0, 0.0), (0.0, -1.0)), lx),
            _Wall(Frame2D((0.0, ly), (0.0, -1.0), (1.0, 0.0)), ly),
        ]

    def add(self, frame: Frame2D, parts: LocalObject) -> None:
        """Instances of boxes given in the axis-aligned local frame `frame`."""
        for class_name, boxes in parts:
            self.instances.append(Instance(class_name, [frame.box(lo, hi, m) for lo, hi, m in boxes]))

    def add_posed(self, pose: Pose, parts: LocalObject) -> None:
        """Instances of local parts (solids, or (lo, hi, material) boxes) moved by `pose`."""
        for class_name, local in parts:
            self.instances.append(
                Instance(class_name, [(Box(*p) if isinstance(p, tuple) else p).placed(pose) for p in local])
            )

    def fits(self, rect: Footprint, gap: float = FOOTPRINT_GAP) -> bool:
        lx, ly, _ = self.size
        box = bounding_rect(rect)
        inside = box[0] >= 0 and box[1] >= 0 and box[2] <= lx and box[3] <= ly
        clear = not any(footprints_overlap(rect, f, gap) for f in self.footprints)
        zone_clear = self.camera_zone is None or not footprints_overlap(rect, self.camera_zone, FURNITURE_CLEARANCE)
        return inside and clear and zone_clear

    def occupy(self, rect: Footprint, height: float) -> None:
        """Record a footprint, and its span on every wall it stands close to."""
        self.footprints.append(rect)
        rect = bounding_rect(rect)
        for wall in self.walls:
            if rects_overlap(rect, wall.frame.rect(0, 0, wall.length, NEAR_WALL)):
                origin, along = np.asarray(wall.frame.origin), np.asarray(wall.frame.along)
                s = [float(along @ (np.array(corner) - origin)) for corner in (rect[:2], rect[2:])]
                wall.spans.append((min(s), max(s), 0.0, height))

    def against_wall(
        self, width: float, depth: float, height: float, build, tries: int = 60, shaped: bool = False
    ) -> Frame2D | None:
        """Place a piece with a width x depth footprint with its back to a random wall;
        `build()` returns its instances in local coordinates, as boxes or (`shaped`) as any
        parts. The frame used, or None."""
        for _ in range(tries):
            wall = self.walls[self.rng.integers(4)]
            if wall.length < width + 0.1:
                continue
            s = float(self.rng.uniform(0.05, wall.length - width - 0.05))
            frame = wall.frame.moved_to(s, float(self.rng.uniform(0.02, 0.06)))
            rect = frame.rect(0, 0, width, depth)
            if self.fits(rect):
                self.occupy(rect, height)
                if shaped:
                    self.add_posed(frame.pose(), build())
                else:
                    self.add(frame, build())
                return frame
        return None

    def place_at(self, pose: Pose, width: float, depth: float, height: float, build) -> bool:
        """Place a piece whose local [0, width] x [0, depth] footprint `pose` moves into the
        room, if it fits there; `build()` returns its instances in local coordinates."""
        footprint = pose.apply([[0, 0, 0], [width, 0, 0], [width, depth, 0], [0, depth, 0]])[:, :2]
        if not self.fits(footprint):
            return False
        self.occupy(footprint, height)
        self.add_posed(pose, build())
        return True

    def free_standing(self, width: float, depth: float, height: float, build, tries: int = 40) -> Pose | None:
        """Place a piece anywhere on the floor at any yaw; the pose used, or None."""
        lx, ly, _ = self.size
        for _ in range(tries):
            pose = centred(
                self.rng.uniform(0.3, lx - 0.3),
                self.rng.uniform(0.3, ly - 0.3),
                width,
                depth,
                self.rng.uniform(0, 2 * np.pi),
            )
            if self.place_at(pose, width, depth, height, build):
                return pose
        return None

    def on_wall(self, width: float, z0: float, z1: float, offset: float) -> Frame2D | None:
        """The frame of a free wall span for a hanging (window, picture), `offset` in front
        of the wall surface, or None."""
        for _ in range(40):
            wall = self.walls[self.rng.integers(4)]
            if wall.length < width + 0.6:
                continue
            s = float(self.rng.uniform(0.3, wall.length - width - 0.3))
            if wall.free(s, s + width, z0, z1):
                wall.spans.append((s, s + width, z0, z1))
                return wall.frame.moved_to(s, offset)
        return None

    def reserve_camera_zone(self) -> bool:
        """Reserve a small free square for the camera somewhere in the open floor."""
        lx, ly, _ = self.size
        half = CAMERA_ZONE_MIN / 2
        for _ in range(200):
            cx = self.rng.uniform(WALL_CLEARANCE + half, lx - WALL_CLEARANCE - half)
            cy = self.rng.uniform(WALL_CLEARANCE + half, ly - WALL_CLEARANCE - half)
            zone = (cx - half, cy - half, cx + half, cy + half)
            if not any(footprints_overlap(zone, f, FURNITURE_CLEARANCE) for f in self.footprints):
                self.camera_zone = zone
                return True
        return False

    def grow_camera_zone(self, step: float = 0.05) -> None:
        """Enlarge the camera zone into the floor left free, so the camera can roam."""
        lx, ly, _ = self.size
        zone = list(self.camera_zone)
        grown = True
        while grown:
            grown = False
            for side, sign in ((0, -1), (1, -1), (2, 1), (3, 1)):
                trial = list(zone)
                trial[side] += sign * step
                within = (
                    min(trial[0], trial[1]) >= WALL_CLEARANCE
                    and trial[2] <= lx - WALL_CLEARANCE
                    and trial[3] <= ly - WALL_CLEARANCE
                )
                small = max(trial[2] - trial[0], trial[3] - trial[1]) <= CAMERA_ZONE_MAX
                clear = not any(footprints_overlap(tuple(trial), f, FURNITURE_CLEARANCE) for f in self.footprints)
                if within and small and clear:
                    zone, grown = trial, True
        self.camera_zone = tuple(float(z) for z in zone)

    def undo_to(self, mark: tuple) -> None:
        """Forget everything placed since `mark = self.mark()`."""
        n_instances, n_materials, n_footprints, n_spans = mark
        del self.instances[n_instances:], self.workshop.materials[n_materials:], self.footprints[n_footprints:]
        for wall, n in zip(self.walls, n_spans):
            del wall.spans[n:]

    def mark(self) -> tuple:
        return (
            len(self.instances),
            len(self.workshop.materials),
            len(self.footprints),
            [len(wall.spans) for wall in self.walls],
        )


def place_shell(b: RoomBuilder) -> None:
    """Floor, ceiling and four walls (one instance each): thick boxes that close the room."""
    lx, ly, h = b.size
    t = WALL_THICKNESS
    ws = b.workshop
    world = Frame2D((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    wall_m = ws.material("plain", "wall", tile_m=3.0)
    floor_kind = ws.choice(["planks", "checker", "fabric"])
    floor_m = ws.material(floor_kind, "fabric" if floor_kind == "fabric" else "wood", tile_m=1.6)
    ceiling_m = ws.material("plain", "wall", tile_m=3.0)
    b.add(
        world,
        [
            ("floor", [((-t, -t, -t), (lx + t, ly + t, 0.0), floor_m)]),
            ("ceiling", [((-t, -t, h), (lx + t, ly + t, h + t), ceiling_m)]),
            ("wall", [((-t, -t, 0.0), (lx + t, 0.0, h), wall_m)]),
            ("wall", [((lx, 0.0, 0.0), (lx + t, ly, h), wall_m)]),
            ("wall", [((-t, ly, 0.0), (lx + t, ly + t, h), wall_m)]),
            ("wall", [((-t, 0.0, 0.0), (0.0, ly, h), wall_m)]),
        ],
    )


def place_bed(b: RoomBuilder) -> Rect | None:
    """The bed goes first (the largest piece), then the camera zone in the floor left.
    The bed's footprint, or None if no try fitted both."""
    ws = b.workshop
    for _ in range(20):
        w, length = ws.uniform(1.0, 1.8), ws.uniform(1.9, 2.1)
        mark = b.mark()
        if (
            b.against_wall(w, length, 1.1, lambda w=w, length=length: furniture.bed(ws, w, length))
            and b.reserve_camera_zone()
        ):
            return b.footprints[-1]
        b.undo_to(mark)
    return None


def place_table_and_chairs(b: RoomBuilder) -> None:
    """A table against a wall with one or two chairs on its room side, facing it."""
    ws = b.workshop
    w, d, h = ws.uniform(0.9, 1.5), ws.uniform(0.6, 0.85), ws.uniform(0.72, 0.76)
    table = b.against_wall(w, d, h, lambda: furniture.table(ws, w, d, h))
    if table is None:
        return
    for _ in range(int(b.rng.integers(1, 3))):
        side, seat = ws.uniform(0.42, 0.48), ws.uniform(0.44, 0.48)
        x = ws.uniform(-0.1, w - side + 0.1)
        chair = table.facing_back(x + side, d + ws.uniform(0.05, 0.2) + side)
        rect = chair.rect(0, 0, side, side)
        if b.fits(rect):
            b.occupy(rect, seat + 0.5)
            b.add(chair, furniture.chair(ws, side, seat))


def place_storage(b: RoomBuilder) -> None:
    """One or two cabinets (the first that fits usually carries a tv), a bookshelf, another
    chair and a few boxes, all against walls."""
    ws = b.workshop
    wants_tv = ws.chance(0.8)
    for _ in range(int(b.rng.integers(1, 3))):
        w, d, h = ws.uniform(0.6, 1.2), ws.uniform(0.4, 0.55), ws.uniform(0.5, 0.9)
        tv = wants_tv
        if b.against_wall(
            w, d, h + (0.8 if tv else 0.3), lambda w=w, d=d, h=h, tv=tv: furniture.cabinet(ws, w, d, h, tv)
        ):
            wants_tv = False
    w, d, h = ws.uniform(0.6, 1.0), ws.uniform(0.28, 0.36), ws.uniform(1.4, 2.0)
    b.against_wall(w, d, h, lambda: furniture.bookshelf(ws, w, d, h))
    side, seat = ws.uniform(0.42, 0.48), ws.uniform(0.44, 0.48)
    b.against_wall(side, side, seat + 0.5, lambda: furniture.chair(ws, side, seat))
    for _ in range(int(b.rng.integers(1, 3))):
        w, d, h = ws.uniform(0.25, 0.5), ws.uniform(0.25, 0.45), ws.uniform(0.2, 0.45)
        b.against_wall(w, d, h, lambda w=w, d=d, h=h: furniture.floor_box(ws, w, d, h))


def place_hangings(b: RoomBuilder) -> None:
    """Windows (most behind blinds) and pictures: thin boxes just in front of the walls."""
    place_window_hangings(b)
    place_pictures(b)


def place_window_hangings(b: RoomBuilder) -> None:
    """Windows painted on the walls, most behind blinds."""
    _, _, room_h = b.size
    ws = b.workshop
    for _ in range(int(b.rng.integers(1, 3))):
        w, h, sill = ws.uniform(0.8, 1.6), ws.uniform(1.0, min(1.4, room_h - 1.2)), ws.uniform(0.8, 1.0)
        frame = b.on_wall(w, sill, sill + h, offset=0.005)
        if frame is None:
            continue
        sky = tuple(b.rng.uniform([0.7, 0.8, 0.85], [0.85, 0.92, 1.0]))
        glass_m = ws.material("window", "paint", tile_m=None, color2=sky)
        b.add(frame, [("window", [((0.0, 0.0, sill), (w, 0.04, sill + h), glass_m)])])
        if ws.chance(0.7):
            slats_m = ws.material("stripes", "paint", tile_m=0.3)
            drop = h * ws.uniform(0.25, 1.0)
            b.add(frame, [("blinds", [((-0.03, 0.045, sill + h - drop), (w + 0.03, 0.06, sill + h + 0.05), slats_m)])])


def place_pictures(b: RoomBuilder) -> None:
    """One to three pictures on free wall spans."""
    _, _, room_h = b.size
    ws = b.workshop
    for _ in range(int(b.rng.integers(1, 4))):
        w, h = ws.uniform(0.3, 0.9), ws.uniform(0.3, 0.7)
        z0 = ws.uniform(1.2, min(1.7, room_h - h - 0.2))
        frame = b.on_wall(w, z0, z0 + h, offset=0.005)
        if frame is not None:
            b.add(
                frame,
                [("picture", [((0.0, 0.0, z0), (w, 0.025, z0 + h), ws.material("picture", "wood", tile_m=None))])],
            )


def make_layout(rng: np.random.Generator) -> RoomLayout:
    """A furnished room of the `boxes` type drawn from `rng`."""
    b = RoomBuilder(rng)
    place_shell(b)
    bed = place_bed(b)
    if bed is None:
        raise RuntimeError("could not fit a bed and a camera zone in the room")
    place_table_and_chairs(b)
    place_storage(b)
    place_hangings(b)
    b.grow_camera_zone()
    lx, ly, h = b.size
    light = (float(rng.uniform(0.3, 0.7) * lx), float(rng.uniform(0.3, 0.7) * ly), h - 0.4)
    focus = ((bed[0] + bed[2]) / 2, (bed[1] + bed[3]) / 2)
    return RoomLayout(
        b.size,
        b.instances,
        b.workshop.materials,
        b.camera_zone,
        focus,
        light,
        footprints=[polygon_of(f) for f in b.footprints],
    )
