"""One exception type for bad input, so every stage reports problems the same way."""

from __future__ import annotations

from pathlib import Path


class InputError(ValueError):
    """Bad input data: names the offending file and says what is wrong and how to fix it."""

    def __init__(self, path: str | Path | None, problem: str):
        self.path = None if path is None else Path(path)
        self.problem = problem
        where = f"{self.path}: " if self.path is not None else ""
        super().__init__(f"{where}{problem}")
