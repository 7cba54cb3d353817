"""LabelMe round trip: label map -> JSON -> label map, import as keyframes, bad files."""

from __future__ import annotations

import base64
import json
import shutil

import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.errors import InputError
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels, write_run
from labelprop.labelme.__main__ import main as cli
from labelprop.labelme.exchange import export_propagated, import_keyframes
from labelprop.labelme.read import labelme_document, read_labelme
from labelprop.labelme.trace import trace_shapes

CLASSES = ClassSet.from_dict(compose_config(["experiment=smoke"])["classes"]["propagation"])


def synthetic_frame(width=160, height=120) -> np.ndarray:
    """Wall, floor, a chair with a hole showing the wall, a picture with an unlabelled hole, a speck."""
    labels = np.full((height, width), CLASSES.id_of("wall"), np.uint8)
    yy, xx = np.mgrid[:height, :width]
    labels[yy > 0.65 * height + 0.1 * (xx - width / 2)] = CLASSES.id_of("floor")
    chair = ((xx - 50) ** 2 / 22**2 + (yy - 70) ** 2 / 30**2) < 1
    labels[chair] = CLASSES.id_of("chair")
    labels[((xx - 50) ** 2 + (yy - 70) ** 2) < 8**2] = CLASSES.id_of("wall")
    labels[15:55, 95:145] = CLASSES.id_of("picture")
    labels[28:42, 110:130] = 0
    labels[100:102, 150:152] = CLASSES.id_of("bed")  # 4-pixel speck: dropped
    return labels


def write_json(path, shapes, width=160, height=120, image="color/000001.png"):
    path.write_text(json.dumps(labelme_document(shapes, image, width, height)))
    return path


def test_round_trip_agrees_on_99_percent(tmp_path):
    labels = synthetic_frame()
    shapes = trace_shapes(labels, CLASSES.names)
    path = write_json(tmp_path / "f.json", shapes)
    frame_id, back = read_labelme(path, CLASSES, (160, 120))
    assert frame_id == "000001"
    assert (back == labels).mean() >= 0.99
    speck = labels == CLASSES.id_of("bed")
    assert not np.any(back == CLASSES.id_of("bed")) and speck.sum() == 4
    assert np.all(back[33:37, 115:125] == 0), "the unlabelled hole in the picture survives"
    assert np.all(back[68:72, 48:52] == CLASSES.id_of("wall")), "the hole in the chair shows the wall"
    assert [s["shape_type"] for s in shapes] == ["polygon"] * len(shapes)


def test_without_simplification_the_round_trip_is_exact():
    labels = synthetic_frame()
    labels[100:102, 150:152] = CLASSES.id_of("wall")
    shapes = trace_shapes(labels, CLASSES.names, min_area_px=1, tolerance_px=0)
    from labelprop.labelme.polygons import Polygon, class_ids, rasterise

    polygons = [Polygon(s["label"], np.array(s["points"])) for s in shapes]
    back = rasterise(polygons, class_ids([p.name for p in polygons], CLASSES), 160, 120)
    assert np.array_equal(back, labels)


def test_simplification_reduces_vertices():
    labels = synthetic_frame()
    dense = sum(len(s["points"]) for s in trace_shapes(labels, CLASSES.names, tolerance_px=0))
    sparse = sum(len(s["points"]) for s in trace_shapes(labels, CLASSES.names, tolerance_px=0.5))
    assert sparse < dense / 3


def test_rectangles_and_paint_order(tmp_path):
    shapes = [
        {"label": "wall", "points": [[0, 0], [159, 119]], "shape_type": "rectangle"},
        {"label": "Chair:2", "points": [[10, 10], [40, 10], [40, 40], [10, 40]], "shape_type": "polygon"},
    ]
    _, labels = read_labelme(write_json(tmp_path / "r.json", shapes), CLASSES)
    assert labels[0, 0] == CLASSES.id_of("wall") and labels[25, 25] == CLASSES.id_of("chair")


@pytest.mark.parametrize(
    "document, message",
    [
        ("{not json", "not a LabelMe JSON"),
        (json.dumps({"imageWidth": 160}), "no 'shapes'"),
        (json.dumps({"shapes": []}), "imageWidth"),
        (
            json.dumps(
                labelme_document(
                    [{"label": "wall", "points": [[0, 0], [5, 5]], "shape_type": "circle"}], "a.png", 160, 120
                )
            ),
            "circle",
        ),
        (
            json.dumps(labelme_document([{"label": "", "points": [[0, 0], [5, 0], [5, 5]]}], "a.png", 160, 120)),
            "no label",
        ),
        (
            json.dumps(labelme_document([{"label": "wall", "points": [[0, 0], [500, 0], [5, 5]]}], "a.png", 160, 120)),
            "outside",
        ),
        (json.dumps(labelme_document([], "a.png", 320, 240)), "320x240"),
    ],
)
def test_bad_files_name_the_problem(tmp_path, document, message):
    path = tmp_path / "bad.json"
    path.write_text(document)
    with pytest.raises(InputError, match=message) as info:
        read_labelme(path, CLASSES, (160, 120))
    assert str(path) in str(info.value)


def test_unknown_names_error_policy(tmp_path):
    path = write_json(tmp_path / "u.json", [{"label": "spaceship", "points": [[0, 0], [5, 0], [5, 5]]}])
    with pytest.raises(InputError, match="spaceship"):
        read_labelme(path, CLASSES, unknown_names="error")
    _, labels = read_labelme(path, CLASSES, unknown_names="warn")
    assert labels.max() == 0


def test_export_then_import_as_keyframes(synthetic_store, tmp_path):
    store_dir = tmp_path / "store"
    shutil.copytree(synthetic_store.root, store_dir)
    store = FrameStore(store_dir)
    out = tmp_path / "labelme"
    ids = export_propagated(store, None, CLASSES, out, progress=False)
    assert ids == store.keyframes
    document = json.loads((out / f"{ids[0]}.json").read_text())
    assert (out / document["imagePath"]).resolve() == store.color_path(ids[0]).resolve()
    # an annotator "corrects" a non-keyframe: its gt traced as LabelMe, fed back as a keyframe
    frame = next(f for f in store.frame_ids if f not in store.keyframes)
    gt = store.gt(frame)
    corrected = write_json(
        tmp_path / f"{frame}.json", trace_shapes(gt, CLASSES.names), *store.size, image=f"../color/{frame}.png"
    )
    assert cli(["import", str(store_dir), str(corrected)]) == 0
    store = FrameStore(store_dir)
    assert frame in store.keyframes and store.keyframes == [f for f in store.frame_ids if f in store.keyframes]
    assert (store.label(frame) == gt).mean() >= 0.99


def test_import_rejects_foreign_frames_and_leaves_the_store_alone(synthetic_store, tmp_path):
    store_dir = tmp_path / "store"
    shutil.copytree(synthetic_store.root, store_dir)
    before = (store_dir / "sequence.json").read_text()
    good = write_json(tmp_path / "a.json", [], *synthetic_store.size, image=f"{synthetic_store.frame_ids[1]}.png")
    foreign = write_json(tmp_path / "b.json", [], *synthetic_store.size, image="elsewhere/999999.png")
    with pytest.raises(InputError, match="999999"):
        import_keyframes(store_dir, [good, foreign], CLASSES)
    assert (store_dir / "sequence.json").read_text() == before
    assert cli(["import", str(store_dir), str(foreign)]) == 2


def propagated_gt(store: FrameStore, out) -> PropagatedLabels:
    """A propagation output that labels every non-keyframe with its ground truth."""
    frames = [f for f in store.frame_ids if f not in store.keyframes]
    write_run(out, {}, CLASSES.palette, frames, lambda f: (store.gt(f), np.ones(store.gt(f).shape), {}), False)
    return PropagatedLabels(out, store.size)


def test_export_import_export_gives_the_same_files(synthetic_store, tmp_path):
    """The files open in LabelMe from the annotation folder they are meant for (imagePath) and from
    anywhere else (imageData); imported as annotations and exported again they come back unchanged."""
    store_dir = tmp_path / "store"
    shutil.copytree(synthetic_store.root, store_dir)
    store = FrameStore(store_dir)
    propagated = propagated_gt(store, tmp_path / "run")
    annotations = tmp_path / "results" / "annotations" / store.name
    first = tmp_path / "results" / "export" / store.name / "labelme"
    ids = export_propagated(store, propagated, CLASSES, first, progress=False, annotation_folder=annotations)
    assert ids == store.frame_ids
    for frame_id in ids:
        document = json.loads((first / f"{frame_id}.json").read_text())
        assert (annotations / document["imagePath"]).resolve() == store.color_path(frame_id).resolve()
        assert base64.b64decode(document["imageData"]) == store.color_path(frame_id).read_bytes()
    annotations.mkdir(parents=True)
    for path in first.glob("*.json"):
        shutil.copy(path, annotations)
    import_keyframes(store_dir, sorted(annotations.glob("*.json")), CLASSES)
    store = FrameStore(store_dir)
    assert store.keyframes == store.frame_ids  # every frame now takes its labels from its LabelMe file
    second = tmp_path / "again"
    export_propagated(store, propagated, CLASSES, second, progress=False, annotation_folder=annotations)
    assert sorted(p.name for p in second.iterdir()) == sorted(p.name for p in first.iterdir())
    for path in first.iterdir():
        assert (second / path.name).read_bytes() == path.read_bytes(), path.name
    # a file edited after its import no longer paints the keyframe: the keyframe is traced instead
    edited = annotations / f"{ids[0]}.json"
    document = json.loads(edited.read_text())
    document["shapes"] = document["shapes"][1:]
    edited.write_text(json.dumps(document))
    export_propagated(store, propagated, CLASSES, second, progress=False, annotation_folder=annotations)
    shapes = json.loads((second / f"{ids[0]}.json").read_text())["shapes"]
    assert shapes == trace_shapes(store.label(ids[0]), CLASSES.names) != document["shapes"]
