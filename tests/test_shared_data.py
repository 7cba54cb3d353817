"""The lookup of the real sample data that real-data tests and benchmarks share: the
environment variable wins over ../shared/data, and a missing folder skips with a reason that
says where it was looked for and how to point at it."""

from __future__ import annotations

import pytest

from conftest import shared_data_dir
from labelprop.shared_data import ENV_VAR, REDKITCHEN, SharedDataMissing, find_shared_data, shared_data_root


def make_data(folder):
    (folder / "7scenes-redkitchen" / "data").mkdir(parents=True)
    (folder / "format-samples").mkdir()
    return folder


def test_the_environment_variable_wins_over_the_project_default(tmp_path):
    project = tmp_path / "checkout"
    project.mkdir()
    default = make_data(tmp_path / "shared" / "data")
    chosen = make_data(tmp_path / "elsewhere")
    assert shared_data_root({}, project) == default
    assert find_shared_data(*REDKITCHEN, environ={}, project_root=project) == default / "7scenes-redkitchen" / "data"
    assert (
        find_shared_data(*REDKITCHEN, environ={ENV_VAR: str(chosen)}, project_root=project)
        == chosen / "7scenes-redkitchen" / "data"
    )


def test_a_set_variable_pointing_nowhere_is_reported_not_replaced(tmp_path):
    make_data(tmp_path / "shared" / "data")
    (tmp_path / "checkout").mkdir()
    with pytest.raises(SharedDataMissing, match=f"{ENV_VAR}={tmp_path / 'nowhere'}"):
        find_shared_data(*REDKITCHEN, environ={ENV_VAR: str(tmp_path / "nowhere")}, project_root=tmp_path / "checkout")


def test_missing_data_names_where_it_looked(tmp_path):
    with pytest.raises(SharedDataMissing) as info:
        find_shared_data("format-samples", environ={}, project_root=tmp_path / "checkout")
    message = str(info.value)
    assert "format-samples not found under" in message and str(tmp_path / "shared" / "data") in message
    assert f"{ENV_VAR} is not set" in message and "7scenes-redkitchen/" in message


def test_tests_skip_with_the_reason_when_the_data_is_absent(tmp_path, monkeypatch):
    monkeypatch.setenv(ENV_VAR, str(tmp_path / "nowhere"))
    with pytest.raises(pytest.skip.Exception, match=f"7scenes-redkitchen/data not found under {ENV_VAR}="):
        shared_data_dir(*REDKITCHEN)
    make_data(tmp_path / "nowhere")
    assert shared_data_dir(*REDKITCHEN) == tmp_path / "nowhere" / "7scenes-redkitchen" / "data"
