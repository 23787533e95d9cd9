"""The package works when installed from a wheel, away from the repository.

The test copies the sources into a temporary folder, builds a wheel there with the project's
setuptools (no build isolation: nothing is downloaded), installs it without dependencies into a
fresh virtual environment, and gives that environment the project venv's third-party packages
through a ``.pth`` line naming the project venv's ``site-packages``. A ``.pth`` line only adds the
folder to ``sys.path``; the ``.pth`` files inside it (the editable install's import hook) are not
run, so ``prosthesis_grasp`` can only come from the wheel. A subprocess started outside the
repository then makes the env, resets it, steps once, loads the shipped policy and predicts.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from prosthesis_grasp.training.provenance import checkout_root, git_info

REPO = Path(__file__).resolve().parents[1]

#: What the installed package must hold besides modules (package data read at run time).
SHIPPED_DATA = (
    "prosthesis_grasp/objects/shipped/catalog.yaml",
    "prosthesis_grasp/objects/shipped/assets/mug_00/visual.obj",
    "prosthesis_grasp/objects/shipped/assets/mug_00/collision.npz",
    "prosthesis_grasp/policies/shipped/model.zip",
    "prosthesis_grasp/policies/shipped/vecnormalize.pkl",
    "prosthesis_grasp/policies/shipped/config.yaml",
    "prosthesis_grasp/policies/shipped/contract.json",
    "prosthesis_grasp/training/configs/mia_grasp.yaml",
    "prosthesis_grasp/hardware/mia_can.dbc",
    "prosthesis_grasp/py.typed",
)

#: Run by the installed package, from a folder outside the repository.
SCRIPT = """
import json, sys
import numpy as np
import prosthesis_grasp
from prosthesis_grasp import make_env
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.policies.loading import load_policy
from prosthesis_grasp.training.provenance import git_info

env = make_env("mia_grasp")
obs, info = env.reset(seed=0)
obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
env.close()
policy = load_policy()
penv = policy.make_env()
pobs, _ = penv.reset(seed=0)
action, _ = policy.predict(pobs, deterministic=True)
penv.close()
print(json.dumps({
    "file": prosthesis_grasp.__file__,
    "catalog": str(Catalog.load().get("mug_00").visual_mesh),
    "objects": len(Catalog.load()),
    "reward": float(reward),
    "action": np.asarray(action).tolist(),
    "policy": str(policy.source),
    "git": git_info(),
}))
"""


def _copy_sources(target: Path) -> None:
    """The files a wheel is built from (no build output lands in the repository)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".catalog.lock")
    shutil.copytree(REPO / "prosthesis_grasp", target / "prosthesis_grasp", ignore=ignore)
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(REPO / name, target / name)


@pytest.mark.slow
def test_wheel_installs_and_runs_outside_the_repository(tmp_path: Path) -> None:
    source = tmp_path / "src"
    _copy_sources(source)
    wheels = tmp_path / "wheels"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "--quiet",
            "--wheel-dir",
            str(wheels),
            str(source),
        ],
        check=True,
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    (wheel,) = wheels.glob("prosthesis_grasp-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
    missing = [n for n in SHIPPED_DATA if n not in names]
    assert not missing, f"the wheel lacks package data {missing}"
    assets = [n for n in names if n.startswith("prosthesis_grasp/objects/shipped/assets/")]
    assert len(assets) == 2 * 108  # visual.obj and collision.npz of each shipped object

    venv = tmp_path / "venv"
    subprocess.run(
        [sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, cwd=tmp_path
    )
    python = venv / "bin" / "python"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "--no-deps",
            "--no-index",
            "--quiet",
            str(wheel),
        ],
        check=True,
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    site = Path(
        subprocess.run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.strip()
    )
    # The project venv's third-party packages, after the wheel's own site-packages.
    (site / "zz_project_packages.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")

    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl", PYTHONNOUSERSITE="1")
    done = subprocess.run(
        [str(python), "-c", SCRIPT],
        capture_output=True,
        text=True,
        cwd=work,
        env=env,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    installed = site / "prosthesis_grasp"
    assert Path(result["file"]).is_relative_to(installed), result["file"]
    assert not Path(result["file"]).is_relative_to(REPO)
    assert Path(result["catalog"]).is_relative_to(installed / "objects" / "shipped")
    assert Path(result["policy"]).is_relative_to(installed / "policies" / "shipped")
    assert result["objects"] == 108
    assert len(result["action"]) > 0
    assert all(-1.0 <= a <= 1.0 for a in result["action"])
    assert result["git"] == {
        "commit": None,
        "dirty": None,
        "reason": f"not a git checkout: prosthesis_grasp is installed at {installed}",
    }


def test_provenance_outside_a_checkout_records_no_commit(tmp_path: Path) -> None:
    # A package folder in site-packages, itself inside some other git repository: that
    # repository is not the package's and is not read.
    outer = tmp_path / "project"
    package = outer / ".venv" / "lib" / "site-packages" / "prosthesis_grasp"
    package.mkdir(parents=True)
    subprocess.run(["git", "init", "-q", str(outer)], check=True)
    assert checkout_root(package) is None
    assert git_info(None)["commit"] is None
    # A folder that looks like a checkout but is not a git repository of its own.
    fake = tmp_path / "fake"
    (fake / "prosthesis_grasp").mkdir(parents=True)
    (fake / ".git").mkdir()
    (fake / "pyproject.toml").write_text('[project]\nname = "prosthesis_grasp"\n')
    assert checkout_root(fake / "prosthesis_grasp") == fake
    info = git_info(fake)
    assert info["commit"] is None and info["reason"] == f"{fake} is not a git checkout"
    # The repository this test runs from is one.
    assert checkout_root(REPO / "prosthesis_grasp") == REPO
    assert git_info(REPO)["commit"]
