"""A failed `labelprop ingest` leaves the working folder as it found it, and its error names the
user's own file.

Ingest writes the project's files (the experiment, results/sources/NAME links, the annotation
folder, a class set file) before it reads a frame, since the reader finds the recording through
them; a recording that turns out broken must not leave a half-made project that later commands
take for a real one. And the reader sees the recording only through those links, so a path under
results/sources/NAME is turned back into the path the user gave.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

from labelprop.cli.project import Project
from labelprop.datasets.ingest import ANNOTATIONS
from labelprop.errors import InputError
from labelprop.io.atomic import atomic_write_text


class Rollback:
    """What the project's files were before a command; track a path before creating it."""

    def __init__(self, project: Project):
        self.project = project
        self.files: dict[Path, str | None] = {}
        self.new_dirs: list[Path] = []
        self.links = _links(project.source_link)
        self.track_file(project.experiment_file)
        self.track_folder(project.annotations)
        self.track_folder(project.source_link)

    def track_file(self, path: Path) -> None:
        """Remember the file's text (or that there is none) and which of its folders are new."""
        if path not in self.files:
            self.files[path] = path.read_text() if path.is_file() else None
        self.track_folder(path.parent)

    def track_folder(self, folder: Path) -> None:
        """Remember which of `folder` and its parents, up to the working folder, do not exist yet."""
        while (folder == self.project.workdir or self.project.workdir in folder.parents) and not (
            folder.exists() or folder.is_symlink()
        ):
            if folder not in self.new_dirs:
                self.new_dirs.append(folder)
            folder = folder.parent

    def restore(self) -> None:
        for path, text in self.files.items():
            if text is not None:
                atomic_write_text(path, text)
            elif path.is_file() or path.is_symlink():
                path.unlink()
        _relink(self.project.source_link, self.links)
        for folder in sorted(self.new_dirs, key=lambda p: len(p.parts), reverse=True):
            if folder.is_dir() and not folder.is_symlink() and not any(folder.iterdir()):
                folder.rmdir()


def _links(folder: Path) -> dict[str, str] | str | None:
    """The links of results/sources/NAME: {entry: target}, one target when it is a single link
    (as older versions made it), None when there is none."""
    if folder.is_symlink():
        return os.readlink(folder)
    if not folder.is_dir():
        return None
    return {p.name: os.readlink(p) for p in folder.iterdir() if p.is_symlink()}


def _relink(folder: Path, links: dict[str, str] | str | None) -> None:
    if folder.is_symlink():
        folder.unlink()
    elif folder.is_dir():
        for entry in folder.iterdir():
            if entry.is_symlink():
                entry.unlink()
    if isinstance(links, str):
        if folder.is_dir():
            folder.rmdir()
        folder.symlink_to(links)
    elif links:
        folder.mkdir(parents=True, exist_ok=True)
        for name, target in links.items():
            (folder / name).symlink_to(target)


def _renames(project: Project, source: Path) -> list[tuple[Path, Path]]:
    """(path under results/sources/NAME, the user's path it stands for), the most specific first:
    annotations/ is the annotation folder, the rest the recording `source` (a recording that is
    one file is linked under its own name)."""
    link = project.source_link
    renames = [(link / ANNOTATIONS, project.annotations)]
    if source.is_file():
        renames.append((link / source.resolve().name, source))
    return [*renames, (link, source if source.is_dir() else source.parent)]


def users_path(path: Path, project: Project, source: Path) -> Path:
    for inner, outer in _renames(project, source):
        if path == inner or inner in path.parents:
            return outer / path.relative_to(inner)
    return path


def users_error(error: InputError, project: Project, source: Path) -> InputError:
    problem = error.problem
    for inner, outer in _renames(project, source):
        problem = problem.replace(str(inner), str(outer))
    return InputError(None if error.path is None else users_path(error.path, project, source), problem)


@contextmanager
def rolled_back_on_failure(project: Project, source: Path):
    """Yields a Rollback; any exception restores what it tracked and, for an InputError,
    re-raises it naming the user's paths."""
    rollback = Rollback(project)
    try:
        yield rollback
    except BaseException as error:
        rollback.restore()
        if isinstance(error, InputError):
            raise users_error(error, project, source) from error
        raise
