"""Real files in the datasets' own encodings (skipped when the shared samples are absent),
the command-line converter, the download rule's offline failure, and a 7-Scenes pipeline run."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from labelprop.datasets import nyu, sun3d, tum
from labelprop.datasets.__main__ import main
from labelprop.datasets.download import DownloadError, fetch_nyu_labeled, fetch_sun3d
from labelprop.figures.common import read_figure
from labelprop.io import FrameStore, read_uint16

ROOT = Path(__file__).resolve().parents[1]


def metric_range(mm):
    valid = mm[mm > 0] / 1000.0
    return valid.min(), valid.max()


def test_real_tum_depth(format_samples):
    lo, hi = metric_range(tum.read_depth(format_samples / "TUM_depth.png", (640, 480), tum.COUNTS_PER_METRE))
    assert 1.3 < lo < 1.6 and 9.0 < hi < 9.5


def test_real_sun3d_depth(format_samples):
    raw = read_uint16(format_samples / "SUN_depth.png")
    lo, hi = metric_range(sun3d.decode_depth(raw))
    assert 1.0 < lo < 1.2 and 9.7 < hi < 10.0
    assert metric_range(raw)[1] > 30  # undecoded bits give nonsense ranges


def test_real_nyu_depth(format_samples):
    metres = nyu.raw_to_metres(nyu.read_raw_depth(format_samples / "NYU_depth.pgm"))
    valid = metres[metres > 0]
    assert 1.3 < valid.min() < 1.5 and 6.5 < valid.max() < 6.9
    registered = nyu.register_depth(metres)
    assert (registered > 0).mean() > 0.6 and 6.5 < registered.max() < 6.9


def test_real_sevenscenes_cli(redkitchen, tmp_path):
    assert (
        main(
            [
                "sevenscenes",
                str(redkitchen),
                str(tmp_path / "store"),
                "--sequence",
                "redkitchen",
                "--limit",
                "3",
                "--stride",
                "10",
                "--quiet",
            ]
        )
        == 0
    )
    store = FrameStore(tmp_path / "store")
    assert store.frame_ids == ["000000", "000010", "000020"] and store.keyframes == []
    store.validate()
    poses = store.poses_gt()
    step = np.linalg.norm(poses["000010"][:3, 3] - poses["000000"][:3, 3])
    assert 0.002 < step < 0.4  # metres over 10 frames (7.4 mm per frame on average): not millimetres
    assert 0.05 < (store.depth_mm("000000") == 0).mean() < 0.3


def test_cli_reports_bad_input(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["tum", str(tmp_path / "empty"), str(tmp_path / "store"), "--quiet"]) == 2
    assert "rgb.txt" in capsys.readouterr().err


def test_download_fails_clearly_offline(tmp_path):
    with pytest.raises(DownloadError, match=r"cannot download http://127\.0\.0\.1:9/.*offline"):
        fetch_sun3d("http://127.0.0.1:9/", "hotel_umd__maryland_hotel3", tmp_path / "seq", timeout=2, progress=False)
    assert not (tmp_path / "seq").exists()
    with pytest.raises(DownloadError, match="nyu_depth_v2_labeled.mat"):
        fetch_nyu_labeled("http://127.0.0.1:9", tmp_path / "labeled.mat", timeout=2)
    assert not (tmp_path / "labeled.mat").exists()


def test_sevenscenes_through_the_workflow(redkitchen, tmp_path):
    """ingest + poses_gt + frame figure on 30 real frames, through Snakemake."""
    (tmp_path / "root").mkdir()
    (tmp_path / "root" / "redkitchen").symlink_to(redkitchen)
    results = tmp_path / "results"
    overrides = [
        "dataset=sevenscenes",
        "experiment=sevenscenes",
        f"dataset.root={tmp_path / 'root'}",
        f"results={results}",
    ]
    targets = [f"{results}/sevenscenes/redkitchen/poses/gt.txt", f"{results}/figures/frames/redkitchen.png"]
    command = [
        sys.executable,
        "-m",
        "snakemake",
        "-j2",
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(tmp_path),
        *targets,
        "--config",
        f"overrides={overrides!r}".replace("'", '"'),
    ]
    done = subprocess.run(
        command, cwd=ROOT, capture_output=True, text=True, timeout=600, env={**os.environ, "OMP_NUM_THREADS": "1"}
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    store = FrameStore(results / "data" / "sevenscenes" / "redkitchen")
    assert len(store.frame_ids) == 30 and store.keyframes == []
    lines = [line for line in Path(targets[0]).read_text().splitlines() if not line.startswith("#")]
    assert len(lines) == 30
    image, panels = read_figure(targets[1])  # the frames figure shows the real colour and depth
    titles = {p.col: p.title for p in panels if p.row == 0}
    shown = [p for p in panels if any(word in titles[p.col] for word in ("colour", "depth"))]
    assert len(shown) >= 2 and all(len(np.unique(p.crop(image, 3).reshape(-1, 3), axis=0)) > 1 for p in shown), titles
