"""The golden sampler's inputs (``tests/data/make_sampler_golden.py``) as a module, for the tests
that reuse them (``from _sampler_golden import golden``: pytest puts ``tests/`` on the path)."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

__all__ = ["golden"]


def _load() -> ModuleType:
    path = Path(__file__).parent / "data" / "make_sampler_golden.py"
    spec = importlib.util.spec_from_file_location("golden", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


golden = _load()
