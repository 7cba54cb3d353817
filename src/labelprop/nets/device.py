"""Device choice and determinism: GPU when asked or available, bit-reproducible on CPU."""

from __future__ import annotations

import contextlib
import os
import random
from typing import Mapping

import numpy as np
import torch

from labelprop.config.segnet import ComputeConfig
from labelprop.config.structured import structured


def job_compute(compute: Mapping, num_threads: int | None = None) -> ComputeConfig:
    """segnet.compute as a job runs it: the rule's thread count, where given, replaces
    compute.num_threads (Snakemake may scale a job's threads down to the cores it has)."""
    threads = {} if num_threads is None else {"num_threads": int(num_threads)}
    return structured(ComputeConfig, {**compute, **threads}, "segnet.compute")


def select_device(name: str = "auto") -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ValueError(f"segnet.compute.device={name} but no CUDA GPU is available; use device=auto or cpu")
    return torch.device(name)


@contextlib.contextmanager
def deterministic(seed: int, num_threads: int, device: torch.device):
    """Fixed seeds and deterministic kernels within the block; torch's global thread count and
    determinism settings are restored afterwards, so callers in the same process are unaffected."""
    threads, flag = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    warn = torch.is_deterministic_algorithms_warn_only_enabled()
    fill = torch.utils.deterministic.fill_uninitialized_memory
    try:
        make_deterministic(seed, num_threads, device)
        yield
    finally:
        torch.set_num_threads(threads)
        torch.use_deterministic_algorithms(flag, warn_only=warn)
        torch.utils.deterministic.fill_uninitialized_memory = fill


def make_deterministic(seed: int, num_threads: int, device: torch.device) -> None:
    """Fixed seeds and deterministic kernels (CUDA only warns where an op has none)."""
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
    if num_threads > 0:
        torch.set_num_threads(num_threads)
    torch.use_deterministic_algorithms(True, warn_only=device.type == "cuda")
    # Deterministic mode also fills every new tensor with NaN, about 5 % of a CPU training step;
    # no kernel here reads memory it has not written (two runs give byte-identical weights).
    torch.utils.deterministic.fill_uninitialized_memory = False
    if device.type == "cuda":
        # cuBLAS picks its reduction order per workspace unless given a fixed one (read when its
        # first handle is made, so it is set before any CUDA work of the job)
        os.environ.setdefault("CUBLAS_WORKSPACE_CONFIG", ":4096:8")
        torch.cuda.manual_seed_all(seed)
        torch.backends.cudnn.benchmark = False
