"""The review page (labelprop.viewer): built from a store with ground truth and a propagation
run, then opened in headless Chromium (skipped when it is not installed, as test_report does):
the page loads, moving the slider changes the frame, and the screenshot is not blank."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from PIL import Image

from conftest import smoke_config
from labelprop.classes import ClassSet
from labelprop.io.propagated import PropagatedLabels, write_run
from labelprop.viewer.page import build_page
from test_report import chromium, headless


@pytest.fixture(scope="module")
def page(synthetic_store, tmp_path_factory):
    """A run that is right on the top half of every frame and says so in its confidence."""
    store = synthetic_store
    classes = ClassSet.from_dict(smoke_config()["classes"]["propagation"])
    targets = [f for f in store.frame_ids if f not in store.keyframes]
    rows = np.arange(store.size[1])[:, None] < store.size[1] // 2

    def label_of(frame_id):
        truth = store.gt(frame_id)
        labels = np.where(rows, truth, (truth + 1) % len(classes)).astype(np.uint8)
        return labels, np.where(rows, 0.9, 0.2).repeat(store.size[0], axis=1).astype(np.float32), {}

    out = tmp_path_factory.mktemp("viewer")
    write_run(out / "run", {"method": "projection"}, classes.palette, targets, label_of, progress=False)
    return build_page(store, PropagatedLabels(out / "run", store.size), classes, out / "viewer", progress=False), store


def embedded(path):
    return json.loads(
        re.search(r'<script id="data" type="application/json">(.*?)</script>', path.read_text(), re.S)
        .group(1)
        .replace("<\\/", "</")
    )


def test_page_embeds_every_frame_with_its_layers_and_accuracy(page):
    path, store = page
    data = embedded(path)
    assert [f["id"] for f in data["frames"]] == store.frame_ids
    keyframes = [f["id"] for f in data["frames"] if f["keyframe"]]
    assert keyframes == store.keyframes
    propagated = [f for f in data["frames"] if not f["keyframe"]]
    assert all(f["labels"].startswith("data:image/png;base64,") and f["confidence"] and f["truth"] for f in propagated)
    assert all(0.0 <= f["accuracy"] < 1.0 for f in propagated)  # the bottom half is wrong
    assert [c["name"] for c in data["classes"]][:2] == ["unknown", "bed"]
    assert "src=" not in path.read_text().split('<script id="data"')[0]  # nothing loaded from elsewhere


def test_page_in_headless_chromium(page, tmp_path):
    path, store = page
    if chromium() is None:
        pytest.skip("chromium not installed: the page was built but not opened (apt-get install chromium)")
    dom = headless("--dump-dom", path.as_uri() + "#selftest", profile=tmp_path / "dom")
    assert dom.returncode == 0, dom.stderr[-2000:]
    body = re.search(r"<body[^>]*>", dom.stdout).group(0)
    assert 'data-selftest="frame-changed"' in body, body
    assert f'data-frame="{store.frame_ids[-1]}"' in body
    shot = tmp_path / "page.png"
    result = headless(
        f"--screenshot={shot}", "--window-size=1200,900", path.as_uri() + "#frame=3", profile=tmp_path / "shot"
    )
    assert result.returncode == 0, result.stderr[-2000:]
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    assert pixels.std() > 20 and len(np.unique(pixels.reshape(-1, 3)[::50], axis=0)) > 50


def decoded(uri: str) -> np.ndarray:
    import base64
    import io

    return np.asarray(Image.open(io.BytesIO(base64.b64decode(uri.split(",", 1)[1]))))


def test_a_calibrated_page_shows_the_confidence_through_the_map_and_says_so(page, tmp_path):
    """The run says 0.9 on the right half and 0.2 on the wrong one; a calibration that maps
    every level to its accuracy shows 1.0 and 0.0 instead, keyframes' annotations stay certain."""
    path, store = page
    level_high, level_low = round(0.9 * 255), round(0.2 * 255)
    fitted = calibration_of_levels()
    assert fitted.map[level_high] == 1.0 and fitted.map[level_low] == 0.0
    classes = ClassSet.from_dict(smoke_config()["classes"]["propagation"])
    run = PropagatedLabels(path.parent.parent / "run", store.size)
    calibrated = build_page(store, run, classes, tmp_path / "viewer", progress=False, calibration=fitted)
    frames = {f["id"]: f for f in embedded(calibrated)["frames"]}
    before = {f["id"]: f for f in embedded(path)["frames"]}
    propagated = next(f for f in store.frame_ids if f not in store.keyframes)
    top, bottom = 0, store.size[1] - 1
    labels = decoded(frames[propagated]["labels"])
    shown, raw = decoded(frames[propagated]["confidence"]), decoded(before[propagated]["confidence"])
    assert raw[top, 0] == level_high and shown[top, 0] == 255
    assert shown[bottom, 0] == 0 and labels.shape[:2] == shown.shape  # wrong, or unlabelled: 0 either way
    keyframe = store.keyframes[0]
    assert frames[keyframe]["confidence"] == before[keyframe]["confidence"]
    text = calibrated.read_text()
    assert embedded(calibrated)["calibration"]["ece_calibrated"] == fitted.ece_calibrated
    assert "Calibration error on keyframes the fit did not see" in text and 'id="scale"' in text
    assert "Raw confidence (the vote share of the chosen class)" in path.read_text()  # the uncalibrated page


def calibration_of_levels():
    """A calibration that maps the run's 0.9 to 1.0 and its 0.2 to 0.0 (the page fixture's run)."""
    from labelprop.calibration.sequence_fit import fit_sequence
    from test_calibration import counts_of

    level_high, level_low = round(0.9 * 255), round(0.2 * 255)
    return fit_sequence(
        {
            "a": counts_of({level_high: (0, 50), level_low: (50, 0)}),
            "b": counts_of({level_high: (0, 40), level_low: (40, 0)}),
        },
        "projection",
        "v",
    )


def test_the_frame_cache_gives_the_same_page_and_reencodes_only_what_changed(page, tmp_path, monkeypatch):
    """Built through the cache, the page is byte for byte the one built without it, calibrated or
    not; a rebuild encodes no frame, a new calibration none either (it is applied per pixel to the
    kept raw confidence), and a changed label file re-encodes that frame alone."""
    import shutil

    import labelprop.viewer.page as page_module

    path, store = page
    classes = ClassSet.from_dict(smoke_config()["classes"]["propagation"])
    run_dir = tmp_path / "run"
    shutil.copytree(path.parent.parent / "run", run_dir)
    read = []
    counting = page_module.frame_layers

    def frame_layers(store, propagated, frame_id, unseen):
        read.append(frame_id)
        return counting(store, propagated, frame_id, unseen)

    monkeypatch.setattr(page_module, "frame_layers", frame_layers)

    def built(name, calibration=None, cache=True):
        run = PropagatedLabels(run_dir, store.size)
        out = build_page(
            store,
            run,
            classes,
            tmp_path / name,
            progress=False,
            calibration=calibration,
            cache_dir=tmp_path / "cache" if cache else None,
        )
        return out.read_bytes()

    first = built("a")
    assert sorted(read) == sorted(store.frame_ids) and first == built("plain", cache=False)
    read.clear()
    assert built("b") == first and read == []
    fitted = calibration_of_levels()
    assert built("c", fitted) == built("plain_c", fitted, cache=False)
    read.clear()
    read.clear()
    assert built("d", fitted) == built("plain_d", fitted, cache=False)
    assert sorted(read) == sorted(store.frame_ids)  # the uncached build's, the cached one read none
    read.clear()
    changed = next(f for f in store.frame_ids if f not in store.keyframes)
    labels = PropagatedLabels(run_dir, store.size)
    Image.open(labels.path("labels", changed)).transpose(Image.Transpose.FLIP_TOP_BOTTOM).save(
        labels.path("labels", changed)
    )
    assert built("f", fitted) == built("plain_f", fitted, cache=False)
    assert read.count(changed) == 2 and len(read) == 1 + len(store.frame_ids)
