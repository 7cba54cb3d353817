"""Send a stage's output (logging, warnings, progress bars) to its log file."""

from __future__ import annotations

import contextlib
import logging
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def log_to(path: str | Path | None) -> Iterator[logging.Logger]:
    """Within the block, stderr and the `labelprop` logger write to `path` (and errors re-raise)."""
    logger = logging.getLogger("labelprop")
    logger.setLevel(logging.INFO)
    if path is None:
        yield logger
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as stream, contextlib.redirect_stderr(stream):
        handler = logging.StreamHandler(stream)
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        logger.addHandler(handler)
        try:
            yield logger
        except Exception:
            logger.exception("stage failed")
            raise
        finally:
            logger.removeHandler(handler)
