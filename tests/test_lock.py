"""The lock file (constraints.txt) is what `make` installs, and it satisfies pyproject's floors.

Two fresh machines get the same stack only if the environment the tests run in is the one the
lock describes; these tests fail when a dependency is added to pyproject.toml without
`make lock`, or when the lock drifts from what is installed.
"""

from __future__ import annotations

import importlib.metadata
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]


def _lock() -> dict[str, Version]:
    pins: dict[str, Version] = {}
    for number, raw in enumerate((ROOT / "constraints.txt").read_text().splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        name, sep, version = line.partition("==")
        assert sep, f"constraints.txt:{number}: {line!r} is not an exact pin name==version"
        pins[canonicalize_name(name)] = Version(version)
    return pins


def _public(version: str) -> Version:
    # torch's CPU wheel carries the local label "+cpu"; the lock pins the public version.
    return Version(Version(version).public)


def _requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    return [
        Requirement(r) for r in [*project["dependencies"], *project["optional-dependencies"]["dev"]]
    ]


def test_lock_pins_are_exact_and_unique() -> None:
    lines = [
        line.strip()
        for line in (ROOT / "constraints.txt").read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    names = [canonicalize_name(line.partition("==")[0]) for line in lines]
    assert len(names) == len(set(names)), "constraints.txt pins a package twice"
    assert len(names) == len(_lock())


def test_installed_environment_is_the_lock() -> None:
    pins = _lock()
    installed = {
        canonicalize_name(dist.metadata["Name"]): _public(dist.version)
        for dist in importlib.metadata.distributions()
        if canonicalize_name(dist.metadata["Name"]) != "prosthesis-grasp"
    }
    unpinned = sorted(set(installed) - set(pins))
    missing = sorted(set(pins) - set(installed))
    wrong = sorted(
        f"{name} installed {installed[name]}, locked {pins[name]}"
        for name in set(pins) & set(installed)
        if installed[name] != pins[name]
    )
    assert not unpinned, f"installed but not in constraints.txt (run `make lock`): {unpinned}"
    assert not missing, f"in constraints.txt but not installed (run `make install`): {missing}"
    assert not wrong, f"installed versions differ from constraints.txt: {wrong}"


def test_lock_satisfies_pyproject_floors() -> None:
    pins = _lock()
    for requirement in _requirements():
        name = canonicalize_name(requirement.name)
        assert name in pins, f"{requirement} is in pyproject.toml but not in constraints.txt"
        assert requirement.specifier.contains(pins[name], prereleases=True), (
            f"constraints.txt pins {name}=={pins[name]}, outside pyproject's {requirement}"
        )
