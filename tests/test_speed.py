"""The speed table: stages, methods and seconds per frame from a run's benchmark files."""

import json
import os

import pandas as pd
import pytest

from labelprop.errors import InputError
from labelprop.studies.speed import Job, busy_seconds, speed_table, split_name, write_speed_table

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def bench(results, stage, name, seconds, rss, end):
    path = results / "benchmarks" / stage / f"{name}.tsv"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + f"{seconds}\t0:00:01\t{rss}\t1\t1\t1\t0\t0\t50\t{seconds}\n")
    os.utime(path, (end, end))


def store(results, name, n_frames):
    folder = results / "data" / "synthetic" / name
    folder.mkdir(parents=True)
    (folder / "sequence.json").write_text(
        json.dumps({"name": name, "frame_ids": [f"{i:06d}" for i in range(n_frames)]})
    )


@pytest.fixture
def run(tmp_path):
    store(tmp_path, "hotel", 100)
    store(tmp_path, "hotel-umd", 40)
    manifest = tmp_path / "synthetic" / "hotel-umd" / "propagated" / "projection" / "sp_planes-potts2.5"
    manifest.mkdir(parents=True)
    (manifest / "manifest.json").write_text(json.dumps({"frames": {f"{i}": {} for i in range(8)}}))
    bench(tmp_path, "superpixels", "hotel-planes", 20.0, 300, 1000)
    bench(tmp_path, "superpixels", "hotel-umd-planes", 10.0, 500, 1010)
    bench(tmp_path, "propagation", "hotel-umd-projection-sp_planes-potts2.5", 4.0, 250, 1020)
    bench(tmp_path, "segnet", "train-gt-seed0", 60.0, 700, 1100)
    return tmp_path


def test_names_split_at_the_longest_sequence():
    assert split_name("hotel-umd-planes", ["hotel", "hotel-umd"]) == ("hotel-umd", "planes")
    assert split_name("train-gt-seed0", ["hotel"]) == (None, "train-gt-seed0")


def test_seconds_per_frame_divide_by_the_frames_each_job_handled(run):
    table = speed_table(run).set_index(["stage", "method"])
    planes = table.loc[("superpixels", "planes")]
    assert planes["jobs"] == 2 and planes["frames"] == 140 and planes["seconds"] == 30.0
    assert planes["seconds_per_frame"] == pytest.approx(30 / 140)
    assert planes["peak_rss_mb"] == 500 and planes["max_seconds"] == 20.0
    projection = table.loc[("propagation", "projection")]
    assert projection["frames"] == 8 and projection["seconds_per_frame"] == pytest.approx(0.5)  # labelled frames only
    train = table.loc[("segnet", "train")]
    assert pd.isna(train["frames"]) and pd.isna(train["seconds_per_frame"])
    assert list(table["seconds"]) == sorted(table["seconds"], reverse=True)  # largest cost first


def test_wall_time_counts_side_by_side_jobs_once_and_not_the_wait_before_a_rerun(run):
    assert busy_seconds(run) == pytest.approx(20 + 10 + 4 + 60)  # one after the other, gaps left out

    def job(start, end):
        return Job("s", "j", end - start, 0.0, end)

    assert busy_seconds(None, [job(0, 10), job(5, 12), job(11, 13), job(100, 101)]) == pytest.approx(14)
    assert busy_seconds(None, [job(0, 10), job(2, 3)]) == pytest.approx(10) and busy_seconds(None, []) == 0


def test_written_table_and_a_broken_benchmark_file(run):
    md = write_speed_table(run)
    text = md.read_text()
    assert "94 s of jobs in all, 1.6 min of wall time with a job running" in text
    assert [line.split("|")[1].strip() for line in text.splitlines() if line.startswith("| ")][1:] == [
        "segnet",
        "superpixels",
        "propagation",
    ]
    assert pd.read_csv(md.with_suffix(".csv"))["jobs"].sum() == 4
    line = (run / "benchmarks" / "speed_summary.md").read_text()
    assert "4 jobs, 94 s of job time" in line and "1.6 min of wall time with a job running" in line
    assert "the largest costs: segnet train 60 s, superpixels planes 30 s, propagation projection 4 s" in line
    (run / "benchmarks" / "poses").mkdir()
    (run / "benchmarks" / "poses" / "bad.tsv").write_text("not a table")
    with pytest.raises(InputError, match="bad.tsv"):
        speed_table(run)
