"""The command line's log view: bare messages on stderr, once, and the logger restored after."""

from __future__ import annotations

import logging

import pytest

from prosthesis_grasp._logging import log_to_stderr


def test_log_to_stderr_shows_bare_messages_once_and_restores_the_logger(
    capsys: pytest.CaptureFixture[str],
) -> None:
    root_handler = logging.StreamHandler()  # what a dependency's basicConfig() leaves on root
    logging.getLogger().addHandler(root_handler)
    package = logging.getLogger("prosthesis_grasp")
    try:
        with log_to_stderr(logging.INFO):
            logging.getLogger("prosthesis_grasp.demo").info("seen %d of %d", 3, 4)
            logging.getLogger("prosthesis_grasp.demo").debug("not shown")
        captured = capsys.readouterr()
        assert captured.out == ""
        assert captured.err == "seen 3 of 4\n"
        assert package.level == logging.NOTSET and package.propagate and not package.handlers
    finally:
        logging.getLogger().removeHandler(root_handler)
