"""Solid parts a room is built from, and their faces: planar polygons with an outward normal
and a planar texel map each. A part's `faces()` is a list of `FaceSet`s, one per polygon
size (a prism's quads and its caps).

Every part is closed, so a ray can only enter it through a face. A part other than the
axis-aligned `Box` is defined in its own local frame (z up, standing on z = 0 or centred on
the origin) and carries a `Pose`: a turn about the vertical axis then a shift. Its faces are
built locally and moved into the room once; the texel map of a moved face is the local map
composed with the inverse pose, so textures stay glued to the part however it is turned.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from labelprop.datasets.synthetic.textures import TEXTURE_SIZE, Material

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class FaceSet:
    """n planar convex polygons of k corners each, counter-clockwise seen from outside.

    corners (n, k, 3), normals (n, 3) outward unit, texel_maps (n, 2, 4): texel (u, v) of a
    point p on polygon i is texel_maps[i] @ [px, py, pz, 1].
    """

    corners: np.ndarray
    normals: np.ndarray
    texel_maps: np.ndarray

    def moved(self, pose: "Pose") -> "FaceSet":
        """The same faces after the rigid motion `pose` (local -> world)."""
        m = pose.matrix()
        rotation = m[:3, :3]
        corners = self.corners @ rotation.T + m[:3, 3]
        return FaceSet(corners, self.normals @ rotation.T, self.texel_maps @ np.linalg.inv(m))


@dataclass(frozen=True)
class Pose:
    """Local -> world: turn by `yaw` radians about z, then shift by (x, y, z)."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw: float = 0.0

    def matrix(self) -> np.ndarray:
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        m = np.eye(4)
        m[:2, :2] = [[c, -s], [s, c]]
        m[:3, 3] = (self.x, self.y, self.z)
        return m

    def apply(self, points) -> np.ndarray:
        """World coordinates of local points (..., 3)."""
        m = self.matrix()
        return np.asarray(points, float) @ m[:3, :3].T + m[:3, 3]

    def then(self, outer: "Pose") -> "Pose":
        """This motion followed by `outer` (a part's pose inside a piece placed in a room)."""
        x, y, z = outer.apply((self.x, self.y, self.z))
        return Pose(float(x), float(y), float(z), self.yaw + outer.yaw)


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in world coordinates with the index of its material."""

    lo: Vec3
    hi: Vec3
    material: int

    def faces(self, material: Material) -> list[FaceSet]:
        """The 6 faces: -x, +x, -y, +y, -z, +z.

        Texture u runs along a horizontal edge of side faces and v down them, so pictures and
        windows stand upright; on top and bottom faces u follows the longer edge (wood grain).
        """
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        extent = hi - lo
        corners, normals, maps = [], [], []
        for axis in range(3):
            for side, point in ((-1, lo), (1, hi)):
                if axis < 2:
                    u_axis, v_axis, v_down = 1 - axis, 2, True
                else:
                    u_axis = 0 if extent[0] >= extent[1] else 1
                    v_axis, v_down = 1 - u_axis, False
                face = _face_corners(lo, hi, axis, point[axis], u_axis, v_axis)
                if np.cross(face[1] - face[0], face[2] - face[0])[axis] * side < 0:
                    face = face[::-1]
                normal = np.zeros(3)
                normal[axis] = side
                corners.append(face)
                normals.append(normal)
                maps.append(_box_texel_map(lo, hi, u_axis, v_axis, v_down, material))
        return [FaceSet(np.stack(corners), np.stack(normals), np.stack(maps))]

    def placed(self, pose: Pose) -> "Cuboid":
        """This box, read in a piece's local frame, put into the room by `pose`."""
        lo, hi = np.asarray(self.lo, float), np.asarray(self.hi, float)
        centre = Pose(float(lo[0] + hi[0]) / 2, float(lo[1] + hi[1]) / 2, float(lo[2]))
        return Cuboid(tuple(float(e) for e in hi - lo), centre.then(pose), self.material)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.lo, float), np.asarray(self.hi, float)


@dataclass(frozen=True)
class Cuboid:
    """A box of `size` (sx, sy, sz) standing on local z = 0, centred on the local z axis."""

    size: Vec3
    pose: Pose
    material: int

    def local_box(self) -> Box:
        sx, sy, sz = self.size
        return Box((-sx / 2, -sy / 2, 0.0), (sx / 2, sy / 2, sz), self.material)

    def faces(self, material: Material) -> list[FaceSet]:
        return [f.moved(self.pose) for f in self.local_box().faces(material)]

    def placed(self, pose: Pose) -> "Cuboid":
        return replace(self, pose=self.pose.then(pose))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = self.local_box().bounds()
        return _bounds_of(self.pose.apply(_box_corners(lo, hi)))

    def corners_2d(self) -> np.ndarray:
        """(4, 2) floor corners of the footprint, counter-clockwise."""
        sx, sy, _ = self.size
        local = np.array([[-sx, -sy, 0], [sx, -sy, 0], [sx, sy, 0], [-sx, sy, 0]]) / 2
        return self.pose.apply(local)[:, :2]


@dataclass(frozen=True)
class Cylinder:
    """A prism with `sides` faces around an elliptic cross-section of radii (rx, ry), standing
    on local z = 0 and `height` tall; the top's radii are `taper` times the bottom's (a lamp
    shade, a flower pot). Many sides make it round."""

    radii: tuple[float, float]
    height: float
    sides: int
    pose: Pose
    material: int
    taper: float = 1.0

    def rings(self) -> tuple[np.ndarray, np.ndarray]:
        """(sides, 3) bottom and top corner rings, counter-clockwise seen from above."""
        angle = 2 * np.pi * (np.arange(self.sides) + 0.5) / self.sides
        ring = np.stack([self.radii[0] * np.cos(angle), self.radii[1] * np.sin(angle), np.zeros(self.sides)], 1)
        top = ring * [self.taper, self.taper, 0.0] + [0.0, 0.0, self.height]
        return ring, top

    def faces(self, material: Material) -> list[FaceSet]:
        bottom, top = self.rings()
        nxt = np.roll(np.arange(self.sides), -1)
        side_corners = np.stack([bottom, bottom[nxt], top[nxt], top], axis=1)
        side_normals = _unit(np.cross(side_corners[:, 1] - side_corners[:, 0], side_corners[:, 3] - side_corners[:, 0]))
        # u runs round the perimeter, continuing from one side to the next; v runs down
        along = _unit(bottom[nxt] - bottom)
        chord = np.linalg.norm(bottom[nxt] - bottom, axis=1)
        start = np.concatenate([[0.0], np.cumsum(chord)[:-1]])
        down = -np.cross(side_normals, along)
        slant = np.linalg.norm(top - bottom, axis=1).max()
        side_maps = np.stack(
            [
                planar_map(origin_u - s * a, a, origin_v, d, chord.sum(), slant, material)
                for origin_u, s, a, origin_v, d in zip(bottom, start, along, top, down)
            ]
        )
        cap_top = _cap(top, 1.0, material)
        cap_bottom = _cap(bottom[::-1], -1.0, material)
        sides = FaceSet(side_corners, side_normals, side_maps)
        return [_nonnegative(sides).moved(self.pose), concatenate_faces([cap_top, cap_bottom]).moved(self.pose)]

    def placed(self, pose: Pose) -> "Cylinder":
        return replace(self, pose=self.pose.then(pose))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        bottom, top = self.rings()
        return _bounds_of(self.pose.apply(np.concatenate([bottom, top])))


@dataclass(frozen=True)
class Blob:
    """A lumpy ellipsoid (foliage, a cushion's bulge): a low-polygon sphere of `radii` about
    its local origin, every vertex pushed out or in by its factor in `bumps`."""

    radii: Vec3
    pose: Pose
    material: int
    bumps: tuple[float, ...]
    """One radial factor per vertex, `Blob.vertex_count()` of them (1 = no bump)."""

    SEGMENTS = 8
    RINGS = 5

    @classmethod
    def vertex_count(cls) -> int:
        return 2 + cls.SEGMENTS * (cls.RINGS - 1)

    def vertices(self) -> np.ndarray:
        s, r = self.SEGMENTS, self.RINGS
        polar = np.pi * np.arange(1, r) / r
        azimuth = 2 * np.pi * np.arange(s) / s
        p, a = np.meshgrid(polar, azimuth, indexing="ij")
        unit = np.stack([np.sin(p) * np.cos(a), np.sin(p) * np.sin(a), np.cos(p)], -1).reshape(-1, 3)
        unit = np.concatenate([[[0.0, 0.0, 1.0]], unit, [[0.0, 0.0, -1.0]]])
        return unit * np.asarray(self.radii) * np.asarray(self.bumps)[:, None]

    def triangles(self) -> np.ndarray:
        """(F, 3) vertex indices, counter-clockwise seen from outside."""
        s, r = self.SEGMENTS, self.RINGS
        ring = lambda k, j: 1 + k * s + j % s  # noqa: E731
        tris = [(0, ring(0, j), ring(0, j + 1)) for j in range(s)]
        for k in range(r - 2):
            for j in range(s):
                tris += [
                    (ring(k, j), ring(k + 1, j), ring(k + 1, j + 1)),
                    (ring(k, j), ring(k + 1, j + 1), ring(k, j + 1)),
                ]
        south = self.vertex_count() - 1
        tris += [(ring(r - 2, j), south, ring(r - 2, j + 1)) for j in range(s)]
        return np.asarray(tris)

    def faces(self, material: Material) -> list[FaceSet]:
        corners = self.vertices()[self.triangles()]
        normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        inward = (normals * corners.mean(axis=1)).sum(-1) < 0  # a strong bump can fold a face
        corners[inward] = corners[inward, ::-1]
        normals[inward] *= -1
        normals = _unit(normals)
        maps = _triangle_maps(corners, normals, material)
        return [_nonnegative(FaceSet(corners, normals, maps)).moved(self.pose)]

    def placed(self, pose: Pose) -> "Blob":
        return replace(self, pose=self.pose.then(pose))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return _bounds_of(self.pose.apply(self.vertices()))


Part = Box | Cuboid | Cylinder | Blob


def concatenate_faces(sets: list[FaceSet]) -> FaceSet:
    """Face sets of the same corner count as one."""
    return FaceSet(*(np.concatenate([getattr(f, name) for f in sets]) for name in ("corners", "normals", "texel_maps")))


def planar_map(origin, u_dir, v_origin, v_dir, extent_u: float, extent_v: float, material: Material) -> np.ndarray:
    """Texel map rows of a face: u grows along unit `u_dir` from `origin`, v along unit
    `v_dir` from `v_origin`; a stretched material (tile_m None) spans the extents once."""
    if material.tile_m is None:
        scale_u, scale_v = TEXTURE_SIZE / max(extent_u, 1e-6), TEXTURE_SIZE / max(extent_v, 1e-6)
    else:
        scale_u = scale_v = TEXTURE_SIZE / material.tile_m
    rows = np.zeros((2, 4))
    rows[0, :3], rows[0, 3] = scale_u * np.asarray(u_dir), -scale_u * float(np.dot(u_dir, origin))
    rows[1, :3], rows[1, 3] = scale_v * np.asarray(v_dir), -scale_v * float(np.dot(v_dir, v_origin))
    return rows


def _cap(ring: np.ndarray, side: float, material: Material) -> FaceSet:
    """A horizontal polygon closing a prism, u along local x and v along y from its corner."""
    normal = np.array([0.0, 0.0, side])
    origin = ring.min(axis=0)
    extent = np.ptp(ring, axis=0)
    rows = planar_map(origin, (1.0, 0.0, 0.0), origin, (0.0, 1.0, 0.0), extent[0], extent[1], material)
    return FaceSet(ring[None], normal[None], rows[None])


def _triangle_maps(corners: np.ndarray, normals: np.ndarray, material: Material) -> np.ndarray:
    """(n, 2, 4) planar texel maps of n triangles: u horizontal in each one's plane, v down
    its slope, both starting at the triangle."""
    u_dir = np.cross([0.0, 0.0, 1.0], normals)
    flat = np.linalg.norm(u_dir, axis=1) < 1e-6
    u_dir[flat] = (1.0, 0.0, 0.0)
    u_dir = _unit(u_dir)
    v_dir = -np.cross(normals, u_dir)
    u, v = np.einsum("nkj,nj->nk", corners, u_dir), np.einsum("nkj,nj->nk", corners, v_dir)
    if material.tile_m is None:
        scale_u = TEXTURE_SIZE / np.maximum(np.ptp(u, axis=1), 1e-6)
        scale_v = TEXTURE_SIZE / np.maximum(np.ptp(v, axis=1), 1e-6)
    else:
        scale_u = scale_v = np.full(len(corners), TEXTURE_SIZE / material.tile_m)
    maps = np.zeros((len(corners), 2, 4))
    maps[:, 0, :3], maps[:, 0, 3] = scale_u[:, None] * u_dir, -scale_u * u.min(axis=1)
    maps[:, 1, :3], maps[:, 1, 3] = scale_v[:, None] * v_dir, -scale_v * v.min(axis=1)
    return maps


def _nonnegative(faces: FaceSet) -> FaceSet:
    """Shift each face's texels by whole tiles so they are >= 0 over the face (the renderer
    wraps texels by truncation, which is a floor only for non-negative values)."""
    homogeneous = np.concatenate([faces.corners, np.ones(faces.corners.shape[:2] + (1,))], axis=-1)
    texels = np.einsum("nij,nkj->nki", faces.texel_maps, homogeneous)
    shift = np.ceil(np.maximum(-texels.min(axis=1), 0.0) / TEXTURE_SIZE) * TEXTURE_SIZE
    maps = faces.texel_maps.copy()
    maps[:, :, 3] += shift
    return FaceSet(faces.corners, faces.normals, maps)


def _face_corners(lo, hi, axis, level, u_axis, v_axis) -> np.ndarray:
    corners = np.zeros((4, 3))
    corners[:, axis] = level
    for i, (a, b) in enumerate(((0, 0), (1, 0), (1, 1), (0, 1))):
        corners[i, u_axis] = (lo, hi)[a][u_axis]
        corners[i, v_axis] = (lo, hi)[b][v_axis]
    return corners


def _box_texel_map(lo, hi, u_axis, v_axis, v_down, material: Material) -> np.ndarray:
    """Rows mapping [x, y, z, 1] to texel u and v on one face of an axis-aligned box."""
    extent = np.maximum(hi - lo, 1e-6)
    if material.tile_m is None:
        scale_u, scale_v = TEXTURE_SIZE / extent[u_axis], TEXTURE_SIZE / extent[v_axis]
    else:
        scale_u = scale_v = TEXTURE_SIZE / material.tile_m
    rows = np.zeros((2, 4))
    rows[0, u_axis], rows[0, 3] = scale_u, -lo[u_axis] * scale_u
    if v_down:
        rows[1, v_axis], rows[1, 3] = -scale_v, hi[v_axis] * scale_v
    else:
        rows[1, v_axis], rows[1, 3] = scale_v, -lo[v_axis] * scale_v
    return rows


def _box_corners(lo, hi) -> np.ndarray:
    return np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])


def _bounds_of(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return points.min(axis=0), points.max(axis=0)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)
