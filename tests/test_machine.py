"""The summary page records the machine a run's numbers came from (labelprop.reporting.machine)."""

from __future__ import annotations

import platform

from labelprop.reporting.machine import cpu_model, machine_description, machine_markdown
from labelprop.reporting.summary import summary_markdown


def test_cpu_model_is_read_from_cpuinfo(tmp_path):
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\nflags\t: fpu\n")
    assert cpu_model(info) == "AMD EPYC 7B13"
    assert cpu_model(tmp_path / "absent") == (platform.processor() or platform.machine() or "unknown")


def test_this_machine_is_described_with_its_numeric_builds():
    machine = machine_description(environ={"OPENBLAS_CORETYPE": "Haswell", "HOME": "/root"})
    assert machine["libraries"]["numpy"]
    assert machine["code_path_settings"] == {"OPENBLAS_CORETYPE": "Haswell"}
    if platform.machine() in ("x86_64", "AMD64"):
        assert "SSE2" in machine["simd"]  # numpy's x86-64 baseline
    assert any("blas" in build.lower() for build in machine["blas"])


def test_the_summary_page_carries_the_machine_lines():
    machine = {
        "cpu": "Test CPU",
        "architecture": "x86_64",
        "simd": ["SSE2", "AVX2"],
        "blas": ["openblas 0.3.31 (Haswell kernels)"],
        "libraries": {"numpy": "2.4.6", "torch": "2.13.0"},
        "code_path_settings": {},
    }
    lines = machine_markdown(machine)
    assert lines == [
        "- machine: Test CPU (x86_64); numpy's SIMD: SSE2, AVX2",
        "- numeric builds: openblas 0.3.31 (Haswell kernels); code-path settings: none",
        "- libraries: numpy 2.4.6, torch 2.13.0",
    ]
    git = {"commit": "abc", "dirty": False, "changed": 0}
    page = summary_markdown([], "smoke", [], {}, None, git, ["s1"], machine)
    assert all(line in page.splitlines() for line in lines)
    assert "- machine:" not in summary_markdown([], "smoke", [], {}, None, git, ["s1"])
