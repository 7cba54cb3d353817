"""The library calls the workflow is built from: Table II's runs and rows, the command-line check
and the jobs' environment, on plain dicts as the Snakefile and common.smk hand them over."""

from __future__ import annotations

import pytest

from labelprop.config.command_line import check_command_line_config, command_line_overrides, planned_keyframes
from labelprop.config.compose import ConfigError
from labelprop.job_environment import THREAD_VARIABLES, set_job_environment
from labelprop.memory import MALLOC_TUNABLES
from labelprop.propagation.table2_runs import OURS, default_runs

CFG = {
    "poses": {"method": "gt"},
    "superpixels": {"method": "planes"},
    "crf": {"potts": 2.5},
    "projection": {"occlusion": "depth"},
    "optical_flow": {"flow": "dis"},
}


def test_table2_rows_in_reading_order_with_each_methods_variant():
    runs, rows = default_runs(CFG)
    assert OURS == "projection_refined"  # the best non-oracle row of Table II: what every consumer reads
    assert runs == {
        OURS: "poses_gt-sp_planes-potts2.5-occ_depth",
        "optical_flow": "flow_dis-sp_planes-potts2.5",
    }
    assert rows == {
        "copy_previous_keyframe": "annotations",
        "copy_nearest_keyframe": "annotations",
        "projection_votes": "poses_gt-sp_none-potts0-occ_depth",
        "optical_flow": runs["optical_flow"],
        "projection_paper": "poses_gt-sp_planes-potts2.5-occ_none",
        "projection": runs[OURS],
        "projection_refined": runs[OURS],
        "projection_every_keyframe": runs[OURS],
        "superpixel_oracle": "sp_planes",
    }
    assert list(rows) == list(default_runs({**CFG, "crf": {"potts": 5.0}}).rows)
    assert default_runs({**CFG, "crf": {"potts": 5.0}}).runs[OURS].endswith("potts5-occ_depth")


def test_only_hydra_overrides_pass_the_command_line():
    check_command_line_config({})
    check_command_line_config({"overrides": ["experiment=smoke"]})
    assert command_line_overrides({"overrides": "experiment=smoke"}) == ["experiment=smoke"]
    assert command_line_overrides({}) == []
    with pytest.raises(ConfigError) as raised:
        check_command_line_config({"overrides": ["experiment=smoke"], "seed": 3})
    assert str(raised.value) == (
        "unknown --config key 'seed'; pass Hydra overrides as "
        """--config 'overrides=["experiment=smoke","seed=3"]' (the --config key this workflow reads, beside """
        "the planned_keyframes of `labelprop run -n`)"
    )
    check_command_line_config({"overrides": [], "planned_keyframes": ["000010"]})
    assert planned_keyframes({"planned_keyframes": ["000010", 40]}) == ["000010", "40"]
    assert planned_keyframes({"overrides": []}) is None
    with pytest.raises(ConfigError, match="planned_keyframes must be a list of frame ids"):
        planned_keyframes({"planned_keyframes": "000010"})
    with pytest.raises(ConfigError, match=r"--config overrides must be a list of Hydra overrides .* found 3"):
        check_command_line_config({"overrides": 3})


def test_every_job_gets_labelprop_threads_of_each_library_and_the_malloc_tunables():
    environ = {"LABELPROP_THREADS": " 2 ", "OMP_NUM_THREADS": "16", "GLIBC_TUNABLES": "glibc.malloc.arena_max=2"}
    assert set_job_environment(environ) == "2"
    assert all(environ[name] == "2" for name in THREAD_VARIABLES)  # the shell's 16 is replaced
    assert environ["GLIBC_TUNABLES"] == f"glibc.malloc.arena_max=2:{MALLOC_TUNABLES}"
    environ = {}
    assert set_job_environment(environ) == "" and all(environ[name] == "1" for name in THREAD_VARIABLES)
    with pytest.raises(ValueError, match="LABELPROP_THREADS must be a positive whole number of threads, found '0'"):
        set_job_environment({"LABELPROP_THREADS": "0"})
