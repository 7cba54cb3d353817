"""Paper 1's tables on real frames annotated on keyframes only, as SUN3D ships them: a SUN3D-format
sequence written from the 7-Scenes redkitchen frames (tests/sun3d_kitchen.py), run through
Snakemake. There is no dense ground truth, so Table II has the keyframes protocol alone, says
why, and scores the superpixel oracle on the annotated evaluation frames."""

from __future__ import annotations

import json
import time

import numpy as np
import pandas as pd
import pytest

from conftest import run_snakemake
from labelprop.classes import load_class_set
from labelprop.evaluation.table2 import METHOD_ROLES
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.oracle import superpixel_oracle
from labelprop.split import read_split
from sun3d_kitchen import write_sun3d_kitchen

pytestmark = pytest.mark.workflow

# 22 frames, every 6th of the first 127 (4.2 s of camera motion), every 3rd annotated: 8 keyframes,
# of which ceil(0.75 x 8) = 6 propagate and 2 evaluate
FRAMES, STRIDE, KEYFRAME_EVERY = 22, 6, 3
OVERRIDES = [
    "dataset=sun3d",
    "experiment=sun3d",
    "experiment.propagation_sequences=[{name:kitchen,role:test}]",
    "poses.table=false",  # estimated trajectories are not what this run checks
]
# Table II and the outputs of `all` beside it that read ground truth where a store has it; the rest
# of `all` (calibration, the frames figure, report pages) is left out to keep the run short
TARGETS = [
    "results/tables/propagation_table2.csv",
    "results/tables/propagation_table2_errors.csv",
    "results/tables/propagation_table2_reading.md",
    "results/tables/propagation_table1.csv",
    "results/figures/propagation/kitchen.png",
    "results/figures/propagation_fig5.png",
    "results/viewer/kitchen/index.html",
]


@pytest.fixture(scope="module")
def kitchen_run(redkitchen, tmp_path_factory):
    """(results folder, seconds the run took) of TARGETS on the SUN3D-format kitchen sequence."""
    workdir = tmp_path_factory.mktemp("sun3d_kitchen")
    write_sun3d_kitchen(redkitchen, workdir / "root" / "kitchen", FRAMES, STRIDE, KEYFRAME_EVERY)
    overrides = [*OVERRIDES, f"dataset.root={workdir / 'root'}"]
    start = time.monotonic()
    done = run_snakemake(workdir, *TARGETS, "--config", f"overrides={json.dumps(overrides)}", timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-4000:]
    return workdir / "results", time.monotonic() - start


def test_table2_has_every_row_on_the_keyframes_protocol_and_says_why_there_is_no_dense_one(kitchen_run):
    results, _ = kitchen_run
    store = FrameStore(results / "data" / "sun3d" / "kitchen")
    assert not store.meta.has_gt and len(store.keyframes) == 8
    split = read_split(results / "sun3d" / "kitchen" / "split" / "0.75.json")
    assert len(split["propagate"]) == 6 and len(split["evaluate"]) == 2
    table = pd.read_csv(results / "tables" / "propagation_table2.csv")
    assert set(table.protocol) == {"keyframes"}
    assert list(dict.fromkeys(table.method)) == list(METHOD_ROLES)
    rows = table[table.sequence == "kitchen"].set_index("method")
    assert (rows.frames == 2).all() and (rows.pixels > 0).all()
    assert rows.loc["superpixel_oracle", "global"] > rows.loc["copy_previous_keyframe", "global"]
    notes = (results / "tables" / "propagation_table2.md").read_text()
    assert "No dense protocol: no sequence has dense ground truth" in notes
    assert "No dense protocol" in (results / "tables" / "propagation_table2_reading.md").read_text()


def test_the_oracle_takes_its_classes_from_the_annotations_of_the_evaluation_frames(kitchen_run):
    results, _ = kitchen_run
    store = FrameStore(results / "data" / "sun3d" / "kitchen")
    split = read_split(results / "sun3d" / "kitchen" / "split" / "0.75.json")
    oracle = PropagatedLabels(results / "sun3d" / "kitchen" / "propagated" / "superpixel_oracle" / "sp_planes")
    assert oracle.frames == split["evaluate"]
    assert oracle.manifest["reference"].startswith("annotations")
    superpixels = read_superpixels(results / "sun3d" / "kitchen" / "superpixels" / "planes", store.size)
    for frame_id in split["evaluate"]:
        expected = superpixel_oracle(superpixels[frame_id], store.label(frame_id), len(load_class_set("paper1")))
        assert np.array_equal(oracle.labels(frame_id), expected)


def test_the_error_breakdown_table1_figures_and_review_page_come_out(kitchen_run):
    results, seconds = kitchen_run
    errors = (results / "tables" / "propagation_table2_errors.md").read_text()
    assert "(keyframes protocol," in errors and "No dense ground truth" in errors
    assert set(pd.read_csv(results / "tables" / "propagation_table2_errors.csv").method) == {
        "projection_paper",
        "projection",
        "projection_refined",
        "projection_every_keyframe",
    }
    table1 = pd.read_csv(results / "tables" / "propagation_table1.csv").set_index("sequence")
    assert tuple(table1.loc["kitchen", ["frames", "kf_all", "kf_prop", "kf_eval"]]) == (FRAMES, 8, 6, 2)
    for figure in ("propagation/kitchen", "propagation_fig5"):
        assert (results / "figures" / f"{figure}.png").stat().st_size > 1000, figure
    page = (results / "viewer" / "kitchen" / "index.html").read_text()
    data = json.loads(page.split('<script id="data" type="application/json">')[1].split("</script>")[0])
    split = read_split(results / "sun3d" / "kitchen" / "split" / "0.75.json")
    assert len(data["frames"]) == FRAMES
    scored = [f["id"] for f in data["frames"] if f["accuracy"] is not None]
    assert scored == split["evaluate"]  # the held-out keyframes, against their annotations
    print(f"Table II, Table I, figures and review page of {FRAMES} real frames: {seconds:.0f} s")
