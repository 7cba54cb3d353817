"""Fetch public sequences by name (SUN3D over HTTP folder listings, NYU's labelled file).

Downloads go to a temporary folder renamed into place when complete, so an interrupted
download never looks like a sequence. Offline or unreachable servers fail at once with one
message naming the URL (short timeout), instead of hanging a workflow.
"""

from __future__ import annotations

import re
import shutil
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

from tqdm import tqdm

from labelprop.io import atomic_directory, atomic_path

SUN3D_PARTS = ("image/", "depth/", "extrinsics/", "annotation/")
NYU_LABELED = "nyu_depth_v2_labeled.mat"


class DownloadError(RuntimeError):
    """A server could not be reached or did not have what was asked for."""


def _open(url: str, timeout: float):
    try:
        return urllib.request.urlopen(url, timeout=timeout)
    except (urllib.error.URLError, OSError, ValueError) as exc:
        reason = getattr(exc, "reason", exc)
        raise DownloadError(
            f"cannot download {url}: {reason}. Are you offline? Download the data by hand into dataset.root "
            f"(see docs/data.md, Real datasets), or set dataset.download_url"
        ) from exc


def fetch_file(url: str, dest: Path, timeout: float) -> None:
    with _open(url, timeout) as response, atomic_path(dest) as tmp:
        with open(tmp, "wb") as out:
            shutil.copyfileobj(response, out)


def list_folder(url: str, timeout: float) -> list[str]:
    """File names linked from an HTTP folder listing (Apache-style index pages)."""
    with _open(url, timeout) as response:
        page = response.read().decode("utf-8", "replace")
    names = [urllib.parse.unquote(h) for h in re.findall(r'href="([^"?#]+)"', page)]
    return [n for n in names if not n.startswith(("/", "..", "http")) and not n.endswith("/")]


def sun3d_path(name: str) -> str:
    """Experiment name 'place__scan' -> SUN3D path 'place/scan/'."""
    return name.replace("__", "/").strip("/") + "/"


def fetch_sun3d(base_url: str, name: str, dest: str | Path, timeout: float = 20.0, progress: bool = True) -> None:
    """Mirror one SUN3D sequence (intrinsics, images, depth, extrinsics, annotation) into `dest`."""
    base = base_url.rstrip("/") + "/" + sun3d_path(name)
    with atomic_directory(Path(dest)) as tmp:
        fetch_file(base + "intrinsics.txt", tmp / "intrinsics.txt", timeout)
        for part in SUN3D_PARTS:
            try:
                files = list_folder(base + part, timeout)
            except DownloadError:
                if part in ("image/", "depth/"):
                    raise
                continue  # extrinsics and annotations are optional
            for file in tqdm(files, desc=f"{name} {part}", disable=not progress):
                fetch_file(base + part + file, tmp / part / file, timeout)


def fetch_nyu_labeled(base_url: str, dest: str | Path, timeout: float = 20.0) -> None:
    """The labelled NYU Depth v2 file (2.8 GB)."""
    fetch_file(base_url.rstrip("/") + "/" + NYU_LABELED, Path(dest), timeout)
