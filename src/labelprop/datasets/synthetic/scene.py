"""A synthetic scene: the room's triangle mesh, ready to ray cast, with per-triangle attributes.

Everything a pixel needs besides the ray hit (instance id, texture, texture coordinates) is
stored per triangle once per scene, so rendering a frame is one ray cast plus gathers.
"""

from __future__ import annotations

import numpy as np
import open3d as o3d

from labelprop.datasets.synthetic.layout import RoomLayout
from labelprop.datasets.synthetic.meshes import FaceSet
from labelprop.datasets.synthetic.rooms import make_layout, room_type_of
from labelprop.datasets.synthetic.settings import SyntheticSettings
from labelprop.datasets.synthetic.textures import make_texture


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
        (
            self.vertices,
            self.triangles,
            self.triangle_instance,
            self.triangle_normals,
            self.triangle_texture,
            self.triangle_uv,
        ) = mesh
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
    """The room drawn from `seed`: the same seed gives the same room, byte for byte. Its type
    is one of `settings.room_types`, picked by the seed too."""
    room_type = room_type_of(seed, settings.room_types)
    layout_seed, texture_seed = np.random.SeedSequence([seed, 0]).spawn(2)
    layout = make_layout(np.random.Generator(np.random.PCG64(layout_seed)), room_type)
    texture_rng = np.random.Generator(np.random.PCG64(texture_seed))
    textures = np.stack([make_texture(m, texture_rng) for m in layout.materials])
    return SyntheticScene(layout, textures, threads=settings.threads)


def _triangulate(layout: RoomLayout):
    """All parts' faces as one triangle soup with per-triangle attributes."""
    pieces = []
    n_vertices = 0
    for instance_id, inst in enumerate(layout.instances, start=1):
        for part in inst.parts:
            for faces in part.faces(layout.materials[part.material]):
                pieces.append(_fan(faces, n_vertices, instance_id, part.material))
                n_vertices += faces.corners.shape[0] * faces.corners.shape[1]
    vertices, triangles, instance, normals, texture, uv = zip(*pieces)
    return (
        np.concatenate(vertices).astype(np.float32),
        np.concatenate(triangles).astype(np.uint32),
        np.concatenate(instance).astype(np.uint16),
        np.concatenate(normals).astype(np.float32),
        np.concatenate(texture).astype(np.int32),
        np.concatenate(uv).astype(np.float32),
    )


def _fan(faces: FaceSet, first_vertex: int, instance_id: int, material: int):
    """Vertices, triangles and per-triangle attributes of a face set: a polygon of k corners
    becomes the fan of k - 2 triangles from its first corner."""
    n, k = faces.corners.shape[:2]
    fan = np.stack([np.zeros(k - 2, int), np.arange(1, k - 1), np.arange(2, k)], axis=1)
    triangles = (first_vertex + k * np.arange(n)[:, None, None] + fan[None]).reshape(-1, 3)
    per_triangle = np.repeat(np.arange(n), k - 2)
    return (
        faces.corners.reshape(-1, 3),
        triangles,
        np.full(len(triangles), instance_id),
        faces.normals[per_triangle],
        np.full(len(triangles), material),
        faces.texel_maps[per_triangle],
    )
