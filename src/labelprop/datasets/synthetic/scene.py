"""A synthetic scene: the room's triangle mesh, ready to ray cast, with per-triangle attributes.

Everything a pixel needs besides the ray hit (instance id, texture, texture coordinates) is
stored per triangle once per scene, so rendering a frame is one ray cast plus gathers.
"""

from __future__ import annotations

import numpy as np
import open3d as o3d

from labelprop.datasets.synthetic.layout import Box, RoomLayout, make_layout
from labelprop.datasets.synthetic.settings import SyntheticSettings
from labelprop.datasets.synthetic.textures import TEXTURE_SIZE, Material, make_texture


class SyntheticScene:
    """A furnished room as one ray-casting mesh.

    instance_classes: instance id (>= 1) -> raw class name (see RAW_CLASS_NAMES).
    vertices (V, 3) float32, triangles (F, 3) uint32: the mesh, world metres, z up.
    triangle_instance (F,) uint16: instance id of every triangle.
    triangle_normals (F, 3) float32: outward unit normals.
    triangle_texture (F,) int32: index into `textures` (K, T, T, 3) uint8 albedo tiles.
    triangle_uv (F, 2, 4) float32: texel coordinates (u, v) of a point p on the triangle are
        triangle_uv[f] @ [px, py, pz, 1].
    """

    def __init__(self, layout: RoomLayout, textures: np.ndarray, threads: int = 1) -> None:
        self.layout = layout
        self.instance_classes = {i + 1: inst.class_name for i, inst in enumerate(layout.instances)}
        self.textures = textures
        self.threads = threads
        mesh = _triangulate(layout)
        (self.vertices, self.triangles, self.triangle_instance, self.triangle_normals,
         self.triangle_texture, self.triangle_uv) = mesh
        self._raycaster = o3d.t.geometry.RaycastingScene(nthreads=threads)
        self._raycaster.add_triangles(o3d.core.Tensor(self.vertices), o3d.core.Tensor(self.triangles))

    @property
    def room_size(self) -> tuple[float, float, float]:
        """(Lx, Ly, H): the room spans [0, Lx] x [0, Ly] x [0, H] metres."""
        return self.layout.size

    @property
    def camera_zone(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax): floor area kept clear of furniture for the camera."""
        return self.layout.camera_zone

    @property
    def focus(self) -> tuple[float, float]:
        """Floor point (x, y) the camera mostly looks towards (the bed)."""
        return self.layout.focus

    def cast_rays(self, rays: np.ndarray) -> dict[str, np.ndarray]:
        """Open3D ray cast of (..., 6) float32 rays [origin, direction] -> numpy arrays."""
        hits = self._raycaster.cast_rays(o3d.core.Tensor.from_numpy(rays), nthreads=self.threads)
        return {key: value.numpy() for key, value in hits.items()}

    def instance_at(self, points: np.ndarray) -> np.ndarray:
        """Instance id (N,) uint16 of the surface closest to each of the (N, 3) world points."""
        query = np.ascontiguousarray(np.asarray(points, dtype=np.float32).reshape(-1, 3))
        closest = self._raycaster.compute_closest_points(o3d.core.Tensor(query), nthreads=self.threads)
        return self.triangle_instance[closest["primitive_ids"].numpy()]


def build_scene(seed: int, settings: SyntheticSettings) -> SyntheticScene:
    """The room drawn from `seed`: the same seed gives the same room, byte for byte."""
    layout_seed, texture_seed = np.random.SeedSequence([seed, 0]).spawn(2)
    layout = make_layout(np.random.Generator(np.random.PCG64(layout_seed)))
    texture_rng = np.random.Generator(np.random.PCG64(texture_seed))
    textures = np.stack([make_texture(m, texture_rng) for m in layout.materials])
    return SyntheticScene(layout, textures, threads=settings.threads)


def _triangulate(layout: RoomLayout):
    """All boxes as one triangle soup, 12 triangles a box, with per-triangle attributes."""
    vertices, triangles, instance, normals, texture, uv = [], [], [], [], [], []
    for instance_id, inst in enumerate(layout.instances, start=1):
        for box in inst.boxes:
            for corners, normal, face_uv in _box_faces(box, layout.materials[box.material]):
                base = 4 * len(vertices)
                vertices.append(corners)
                triangles += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
                instance += [instance_id, instance_id]
                normals += [normal, normal]
                texture += [box.material, box.material]
                uv += [face_uv, face_uv]
    return (
        np.concatenate(vertices).astype(np.float32),
        np.asarray(triangles, dtype=np.uint32),
        np.asarray(instance, dtype=np.uint16),
        np.asarray(normals, dtype=np.float32),
        np.asarray(texture, dtype=np.int32),
        np.asarray(uv, dtype=np.float32),
    )


def _box_faces(box: Box, material: Material):
    """(4 corners counter-clockwise seen from outside, outward normal, texel map) for each of
    the 6 faces.

    Texture u runs along a horizontal edge of side faces and v down them, so pictures and
    windows stand upright; on top and bottom faces u follows the longer edge (wood grain).
    """
    lo, hi = np.asarray(box.lo, float), np.asarray(box.hi, float)
    extent = hi - lo
    for axis in range(3):
        for side, point in ((-1, lo), (1, hi)):
            if axis < 2:
                u_axis, v_axis, v_down = 1 - axis, 2, True
            else:
                u_axis = 0 if extent[0] >= extent[1] else 1
                v_axis, v_down = 1 - u_axis, False
            corners = _face_corners(lo, hi, axis, point[axis], u_axis, v_axis)
            if np.cross(corners[1] - corners[0], corners[2] - corners[0])[axis] * side < 0:
                corners = corners[::-1]
            normal = np.zeros(3)
            normal[axis] = side
            yield corners, normal, _texel_map(lo, hi, u_axis, v_axis, v_down, material)


def _face_corners(lo, hi, axis, level, u_axis, v_axis) -> np.ndarray:
    corners = np.zeros((4, 3))
    corners[:, axis] = level
    for i, (a, b) in enumerate(((0, 0), (1, 0), (1, 1), (0, 1))):
        corners[i, u_axis] = (lo, hi)[a][u_axis]
        corners[i, v_axis] = (lo, hi)[b][v_axis]
    return corners


def _texel_map(lo, hi, u_axis, v_axis, v_down, material: Material) -> np.ndarray:
    """Rows mapping [x, y, z, 1] to texel u and v on one face."""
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
