"""The README's Python code runs as written: each ```python block, verbatim, in a fresh
interpreter (its own process, so no block leans on another's imports or on the test session)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
#: A fenced block opened by ```python on its own line, up to the closing fence.
_BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.MULTILINE | re.DOTALL)


def python_blocks(text: str) -> list[str]:
    """The code of every ```python block of a markdown text, in order."""
    return [match.group(1) for match in _BLOCK.finditer(text)]


BLOCKS = python_blocks(README.read_text(encoding="utf-8"))


def test_the_readme_has_python_blocks() -> None:
    # The API example with a scripted baseline, and the same with the shipped policy.
    assert len(BLOCKS) >= 2
    assert any("load_policy()" in block and "policy.make_env(" in block for block in BLOCKS)
    assert python_blocks("text\n```python\nx = 1\n```\n```\nnot python\n```\n") == ["x = 1\n"]


@pytest.mark.parametrize("index", range(len(BLOCKS)), ids=lambda i: f"block{i}")
def test_readme_python_block_runs(index: int, tmp_path: Path) -> None:
    env = {**os.environ, "MUJOCO_GL": "egl", "PYOPENGL_PLATFORM": "egl"}
    result = subprocess.run(
        [sys.executable, "-c", BLOCKS[index]],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, (
        f"README block {index} failed:\n{BLOCKS[index]}\n--- stderr ---\n{result.stderr}"
    )
    # Each block ends by printing the episode's outcome.
    assert result.stdout.strip(), result.stderr
