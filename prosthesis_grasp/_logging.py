"""The command line's view of the library's log: bare messages on stderr, above progress bars.

Library modules log through ``logging.getLogger(__name__)`` and never configure logging; a
command that wants its progress shown wraps its work in :func:`log_to_stderr`. The package
logger then writes through its own handler and stops propagating for the duration, so a
handler that a dependency put on the root logger (importing dm_control lets absl call
``logging.basicConfig()``) does not print every line a second time as ``INFO:name:message``.
"""

from __future__ import annotations

import contextlib
import logging
import sys
from collections.abc import Iterator
from typing import TextIO

__all__ = ["PACKAGE_LOGGER", "log_to_stderr"]

#: The logger every module of the package logs under.
PACKAGE_LOGGER = "prosthesis_grasp"


class _CurrentStderr(logging.StreamHandler[TextIO]):
    """A stream handler that writes to whatever ``sys.stderr`` is when a record is emitted
    (a test's captured stream, or a progress bar's redirection)."""

    def __init__(self) -> None:
        super().__init__(sys.stderr)

    @property
    def stream(self) -> TextIO:  # the base class stores a fixed stream; this one follows sys
        return sys.stderr

    @stream.setter
    def stream(self, value: TextIO) -> None:
        del value


@contextlib.contextmanager
def log_to_stderr(level: int = logging.INFO) -> Iterator[None]:
    """Show the package's log records at ``level`` and above on stderr as bare messages,
    written above any tqdm progress bar, until the block ends; then restore the logger."""
    from tqdm.contrib.logging import logging_redirect_tqdm

    package = logging.getLogger(PACKAGE_LOGGER)
    handler = _CurrentStderr()
    handler.setFormatter(logging.Formatter("%(message)s"))
    saved_level, saved_propagate = package.level, package.propagate
    package.addHandler(handler)
    package.setLevel(level)
    package.propagate = False
    try:
        with logging_redirect_tqdm(loggers=[package]):
            yield
    finally:
        package.removeHandler(handler)
        package.setLevel(saved_level)
        package.propagate = saved_propagate
