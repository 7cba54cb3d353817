"""Synthetic room geometry: solid parts, room types, closed rooms, footprints, materials."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
import yaml

from labelprop.classes import ClassSet
from labelprop.datasets.synthetic.camera_path import GLANCE_UP_DEG, HandheldTrajectory
from labelprop.datasets.synthetic.layout import BOXES_CLASS_NAMES, RAW_CLASS_NAMES
from labelprop.datasets.synthetic.meshes import Blob, Box, Cuboid, Cylinder, Pose
from labelprop.datasets.synthetic.render import render_sequence
from labelprop.datasets.synthetic.rooms import ROOM_TYPES, room_type_of
from labelprop.datasets.synthetic.scene import build_scene
from labelprop.datasets.synthetic.settings import SyntheticSettings
from labelprop.datasets.synthetic.textures import PATTERNS, TEXTURE_SIZE, Material, known_material_kinds

NEW_ROOM_TYPES = ("bedroom", "living_room", "office")
NEW_CLASS_NAMES = set(RAW_CLASS_NAMES) - set(BOXES_CLASS_NAMES)
BOXES_SHA256 = {
    0: "de5d6ff396c906ab42b7d906da43215db599b44b3bd4d765438c4609e5460d25",
    1: "2a86c590ef98e0cc27c94da4d6d3116721976d99991ee3083bbe6fbfa4321585",
    2: "8dd8d389af704be2a6e36b1c0b1380f0da97d237e8d8f42729f8c10cb0965c51",
}
"""Digests of the boxes rooms as built by the code before room types existed."""
HANGINGS = {"wall", "floor", "ceiling", "door", "window", "blinds", "picture"}
"""Classes that are not furniture standing in a footprint."""
STRETCHED = Material("plain", (0.5, 0.5, 0.5), tile_m=None)
CLASS_SETS = Path(__file__).resolve().parents[1] / "config" / "classes"


def room_digest(scene) -> str:
    """SHA-256 over the mesh, its attributes, textures and the layout's values."""
    h = hashlib.sha256()
    for a in (
        scene.vertices,
        scene.triangles,
        scene.triangle_instance,
        scene.triangle_normals,
        scene.triangle_texture,
        scene.triangle_uv,
        scene.textures,
    ):
        h.update(a.tobytes())
    layout = scene.layout
    h.update(
        repr(
            [
                layout.size,
                layout.camera_zone,
                layout.focus,
                layout.light,
                [i.class_name for i in layout.instances],
                layout.materials,
            ]
        ).encode()
    )
    return h.hexdigest()


@pytest.fixture(scope="module")
def rooms():
    return {name: build_scene(0, SyntheticSettings(room_types=[name])) for name in NEW_ROOM_TYPES}


def all_faces(part, material=STRETCHED):
    return list(part.faces(material))


def solid_examples():
    return [
        Box((0.2, 0.1, 0.0), (0.9, 0.4, 0.3), 0),
        Cuboid((0.6, 0.3, 0.4), Pose(1.0, 2.0, 0.5, 0.7), 0),
        Cylinder((0.3, 0.2), 0.5, 10, Pose(1.0, 1.0, 0.2, 0.4), 0, taper=0.7),
        Blob((0.3, 0.25, 0.2), Pose(0.5, 0.5, 1.0, 1.1), 0, tuple(np.linspace(0.85, 1.15, Blob.vertex_count()))),
    ]


# -- solid parts ---------------------------------------------------------------------------


def test_a_yawed_box_has_the_turned_corners():
    box = Box((0.0, 0.0, 0.0), (2.0, 1.0, 0.5), 0).placed(Pose(1.0, 2.0, 0.0, np.pi / 2))
    corners = np.concatenate([f.corners.reshape(-1, 3) for f in all_faces(box)])
    # local x in [0, 2] runs along world y from 2; local y in [0, 1] along world -x from 1
    expected = {(x, y, z) for x in (0.0, 1.0) for y in (2.0, 4.0) for z in (0.0, 0.5)}
    assert {tuple(np.round(c, 9) + 0.0) for c in corners} == expected
    lo, hi = box.bounds()
    np.testing.assert_allclose(lo, [0, 2, 0], atol=1e-12)
    np.testing.assert_allclose(hi, [1, 4, 0.5], atol=1e-12)


@pytest.mark.parametrize("part", solid_examples(), ids=lambda p: type(p).__name__)
def test_normals_are_outward_unit_and_normal_to_their_faces(part):
    lo, hi = part.bounds()
    centre = part.pose.apply([0.0, 0.0, 0.0]) if isinstance(part, Blob) else (lo + hi) / 2
    for faces in all_faces(part):
        np.testing.assert_allclose(np.linalg.norm(faces.normals, axis=1), 1.0, atol=1e-9)
        edges = faces.corners - faces.corners[:, :1]
        assert np.abs(np.einsum("nkj,nj->nk", edges, faces.normals)).max() < 1e-9
        outward = np.einsum("nj,nj->n", faces.corners.mean(axis=1) - centre, faces.normals)
        assert (outward > 0).all()
        # counter-clockwise seen from outside: the fan's first triangle agrees with the normal
        first = np.cross(faces.corners[:, 1] - faces.corners[:, 0], faces.corners[:, 2] - faces.corners[:, 0])
        assert (np.einsum("nj,nj->n", first, faces.normals) > 0).all()


@pytest.mark.parametrize("yaw", [0.0, 0.5, 2.0, -1.2])
def test_texel_map_of_a_turned_face_spans_the_tile_once(yaw):
    cuboid = Cuboid((0.8, 0.5, 0.6), Pose(1.5, 1.0, 0.1, yaw), 0)
    tile_corners = {(0, 0), (TEXTURE_SIZE, 0), (TEXTURE_SIZE, TEXTURE_SIZE), (0, TEXTURE_SIZE)}
    for faces in all_faces(cuboid):
        for corners, texel_map in zip(faces.corners, faces.texel_maps):
            uv = texel_map @ np.concatenate([corners, np.ones((4, 1))], axis=1).T
            assert {tuple(int(round(x)) for x in c) for c in uv.T} == tile_corners
            np.testing.assert_allclose(uv, np.round(uv), atol=1e-9)


def test_a_turned_part_keeps_its_texture():
    """A point of a turned box has the texel of the same point of the unturned box."""
    tiled = Material("wood", (0.5, 0.4, 0.3), tile_m=0.7)
    plain = Cuboid((0.8, 0.5, 0.6), Pose(0.0, 0.0, 0.0, 0.0), 0)
    turned = Cuboid((0.8, 0.5, 0.6), Pose(2.0, -1.0, 0.3, 0.9), 0)
    rng = np.random.default_rng(0)
    fa, fb = plain.faces(tiled)[0], turned.faces(tiled)[0]
    for i in range(6):
        w = rng.dirichlet(np.ones(4))
        pa, pb = w @ fa.corners[i], w @ fb.corners[i]
        np.testing.assert_allclose(fa.texel_maps[i] @ [*pa, 1], fb.texel_maps[i] @ [*pb, 1], atol=1e-9)


def test_cylinder_side_normals_are_radial_and_caps_vertical():
    axis = np.array([1.0, 2.0])
    cylinder = Cylinder((0.3, 0.3), 0.5, 12, Pose(*axis, 0.2, 0.4), 0)
    sides, caps = all_faces(cylinder)
    assert sides.corners.shape == (12, 4, 3) and caps.corners.shape == (2, 12, 3)
    radial = sides.corners.mean(axis=1)[:, :2] - axis
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    np.testing.assert_allclose(sides.normals[:, :2], radial, atol=1e-9)
    np.testing.assert_allclose(sides.normals[:, 2], 0.0, atol=1e-9)
    np.testing.assert_allclose(caps.normals, [[0, 0, 1], [0, 0, -1]], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(sides.corners[..., :2] - axis, axis=-1), 0.3, atol=1e-9)


# -- room types ----------------------------------------------------------------------------


@pytest.mark.parametrize("seed", sorted(BOXES_SHA256))
def test_boxes_rooms_are_unchanged_byte_for_byte(seed):
    scene = build_scene(seed, SyntheticSettings())
    assert scene.layout.room_type == "boxes"
    assert room_digest(scene) == BOXES_SHA256[seed]


def test_unknown_room_type_is_refused_by_name():
    with pytest.raises(ValueError, match="castle") as error:
        build_scene(0, SyntheticSettings(room_types=["bedroom", "castle"]))
    for known in ROOM_TYPES:
        assert known in str(error.value)


def test_room_type_is_a_function_of_the_seed():
    names = list(NEW_ROOM_TYPES)
    picks = [room_type_of(seed, names) for seed in range(40)]
    assert picks == [room_type_of(seed, names) for seed in range(40)]
    assert set(picks) == set(names)
    assert {room_type_of(seed, ["office"]) for seed in range(5)} == {"office"}


def test_new_rooms_record_their_type_and_rebuild_identically(rooms):
    for name, scene in rooms.items():
        assert scene.layout.room_type == name
    again = build_scene(0, SyntheticSettings(room_types=["office"]))
    assert room_digest(again) == room_digest(rooms["office"])


def test_new_rooms_are_cluttered_and_hold_every_new_class(rooms):
    classes = set()
    for scene in rooms.values():
        names = list(scene.instance_classes.values())
        assert len(names) >= 40 and len(scene.triangles) > 2000
        assert sum(not isinstance(p, Box) for inst in scene.layout.instances for p in inst.parts) > 50
        classes |= set(names)
    assert classes <= set(RAW_CLASS_NAMES)
    assert NEW_CLASS_NAMES <= classes


def test_every_raw_name_belongs_to_both_class_sets():
    for name in ("paper1", "nyu12"):
        class_set = ClassSet.from_dict(yaml.safe_load((CLASS_SETS / f"{name}.yaml").read_text()))
        for raw in RAW_CLASS_NAMES:
            class_set.id_of(raw)


# -- closed rooms --------------------------------------------------------------------------


@pytest.mark.parametrize("name", NEW_ROOM_TYPES)
def test_every_ray_from_the_camera_zone_hits_the_room(rooms, name):
    scene = rooms[name]
    rng = np.random.default_rng(1)
    xmin, ymin, xmax, ymax = scene.camera_zone
    n = 40_000
    origins = np.stack([rng.uniform(xmin, xmax, n), rng.uniform(ymin, ymax, n), rng.uniform(1.2, 1.7, n)], 1)
    directions = rng.standard_normal((n, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    hits = scene.cast_rays(np.concatenate([origins, directions], 1).astype(np.float32))
    assert np.isfinite(hits["t_hit"]).all()


@pytest.mark.parametrize("name", NEW_ROOM_TYPES)
def test_new_rooms_render(rooms, name):
    scene = rooms[name]
    settings = SyntheticSettings(width=40, height=30, frame_step=2.5)
    seen = set()
    for frame in render_sequence(scene, 12, 0, settings):
        seen |= set(np.unique(frame.instances))
    assert len(seen) >= 10


def test_door_leaf_swings_into_a_hallway_behind_the_wall(rooms):
    for scene in rooms.values():
        doors = [i for i, name in scene.instance_classes.items() if name == "door"]
        assert len(doors) == 1
        corners = scene.vertices[scene.triangles[scene.triangle_instance == doors[0]]].reshape(-1, 3)
        lo, hi = corners.min(0), corners.max(0)
        lx, ly, _ = scene.room_size
        assert lo[0] < -0.1 or lo[1] < -0.1 or hi[0] > lx + 0.1 or hi[1] > ly + 0.1
        # the hallway adds a second floor and ceiling beyond the room
        assert sorted(scene.instance_classes.values()).count("floor") == 2


# -- footprints ----------------------------------------------------------------------------


def inside_convex(points: np.ndarray, polygon: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Points (n, 2) within `margin` of the inside of a counter-clockwise convex polygon."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.stack([edges[:, 1], -edges[:, 0]], 1) / np.linalg.norm(edges, axis=1, keepdims=True)
    offsets = (points[:, None, :] - polygon[None]) @ np.eye(2)
    return (np.einsum("npj,pj->np", offsets, normals) <= margin).all(axis=1)


@pytest.mark.parametrize("name", NEW_ROOM_TYPES)
def test_furniture_footprints_do_not_overlap(rooms, name):
    scene = rooms[name]
    lx, ly, _ = scene.room_size
    step = 0.02
    x, y = np.meshgrid(np.arange(step / 2, lx, step), np.arange(step / 2, ly, step))
    grid = np.stack([x.ravel(), y.ravel()], 1)
    cover = sum(inside_convex(grid, polygon).astype(int) for polygon in scene.layout.footprints)
    assert len(scene.layout.footprints) >= 12
    assert (cover > 1).sum() * step**2 < 2e-3
    edges = [np.abs(np.roll(p, -1, axis=0) - p) for p in scene.layout.footprints]
    assert any((e.min(axis=1) > 1e-6).any() for e in edges), "some furniture stands at an angle"


@pytest.mark.parametrize("name", NEW_ROOM_TYPES)
def test_furniture_stays_within_its_footprints(rooms, name):
    """Every vertex of a piece of furniture lies over a footprint (handles may stick out)."""
    scene = rooms[name]
    furniture = [i for i, c in scene.instance_classes.items() if c not in HANGINGS]
    corners = scene.vertices[scene.triangles[np.isin(scene.triangle_instance, furniture)]].reshape(-1, 3)
    points = np.unique(corners[:, :2].astype(np.float64), axis=0)
    over = np.zeros(len(points), bool)
    for polygon in scene.layout.footprints:
        over |= inside_convex(points, polygon, margin=0.025)
    assert over.all()


# -- materials and texels ------------------------------------------------------------------


def test_material_kinds_are_known_and_the_new_ones_are_used(rooms):
    assert known_material_kinds() == set(PATTERNS)
    assert {"glass", "metal", "screen", "window"} <= known_material_kinds()
    used = {m.kind for scene in rooms.values() for m in scene.layout.materials}
    assert used <= known_material_kinds()
    assert {"glass", "metal", "screen", "window", "leaves"} <= used
    for scene in rooms.values():
        kinds = np.array([m.kind for m in scene.layout.materials])[scene.triangle_texture]
        assert len(kinds) == len(scene.triangles)


@pytest.mark.parametrize("name", NEW_ROOM_TYPES)
def test_texels_are_non_negative_on_every_triangle(rooms, name):
    scene = rooms[name]
    corners = scene.vertices[scene.triangles].astype(np.float64)
    homogeneous = np.concatenate([corners, np.ones(corners.shape[:2] + (1,))], axis=-1)
    texels = np.einsum("fij,fkj->fki", scene.triangle_uv.astype(np.float64), homogeneous)
    assert texels.min() > -0.5
    normals = scene.triangle_normals
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
    first = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    area = np.linalg.norm(first, axis=1)
    assert (np.einsum("fj,fj->f", first[area > 1e-10], normals[area > 1e-10]) > 0).all()


# -- trajectory ----------------------------------------------------------------------------


def test_the_camera_glances_at_the_ceiling_now_and_then():
    pitches, glancing = [], []
    for seed in range(6):
        trajectory = HandheldTrajectory((1.0, 1.0, 2.0, 2.0), (3.0, 3.0), np.random.default_rng(seed))
        times = np.arange(0.0, 300.0, 0.5)
        pitches.append(np.degrees([trajectory.angles(t)[1] for t in times]))
        glancing.append([trajectory.glancing(t) for t in times])
    pitches, glancing = np.array(pitches), np.array(glancing)
    assert (glancing == 0).mean() > 0.6
    assert (pitches > 10).any(axis=1).sum() >= 4
    assert np.abs(np.diff(pitches, axis=1)).max() < 15  # degrees in half a second


def test_without_glances_the_path_is_the_same_elsewhere():
    with_glances = HandheldTrajectory((1.0, 1.0, 2.0, 2.0), (3.0, 3.0), np.random.default_rng(1))
    without = HandheldTrajectory((1.0, 1.0, 2.0, 2.0), (3.0, 3.0), np.random.default_rng(1), glance_up_deg=0.0)
    for t in np.arange(0.0, 120.0, 0.7):
        np.testing.assert_allclose(with_glances.position(t), without.position(t))
        yaw, pitch, roll = with_glances.angles(t)
        assert without.angles(t) == pytest.approx(
            (yaw, pitch - np.radians(GLANCE_UP_DEG) * with_glances.glancing(t), roll)
        )
