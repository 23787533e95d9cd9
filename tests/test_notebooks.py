"""Tests of the notebooks: each runs top to bottom in a fresh kernel without a cell error.

``make test`` runs ``pytest`` over ``tests/`` only, so the notebooks are executed here with
nbclient (``pytest --nbmake notebooks`` does the same job by hand). Each notebook runs in its own
kernel whose working directory is a temporary folder; the test also checks the notebook is stored
with its outputs cleared, that every code cell follows a markdown cell, that it shows its figures
inline (at least one; the quick start and training notebooks every plot they draw), that it
printed what it must (an episode's outcome; the shipped policy's evaluation or a plain statement
that none is shipped), and that running it wrote nothing into the repository's data folders.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import nbclient
import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = REPO / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))

#: Longest a single cell may run (s); a whole notebook takes well under a minute here.
CELL_TIMEOUT_S = 300

#: Folders of the repository a notebook could write into by mistake: the library's default output
#: places (the shipped catalog, the trajectory sets) and the notebooks themselves. ``models/`` is
#: left out: only ``prosthesis-grasp hands export`` writes there, which no notebook calls, and
#: another process regenerating it would make this check fail for nothing.
WATCHED = ("prosthesis_grasp/objects/shipped", "trajectories", "notebooks")


def _snapshot() -> dict[str, tuple[int, int]]:
    """Every file under the watched folders: (size, mtime in ns) by path."""
    files: dict[str, tuple[int, int]] = {}
    for folder in WATCHED:
        for path in (REPO / folder).rglob("*"):
            if not path.is_file():
                continue
            stat = path.stat()
            files[str(path.relative_to(REPO))] = (stat.st_size, stat.st_mtime_ns)
    return files


def _first_error(notebook: nbformat.NotebookNode) -> str:
    """The first error output of an executed notebook, or an empty string."""
    for index, cell in enumerate(notebook.cells):
        for output in cell.get("outputs", []):
            if output.get("output_type") == "error":
                trace = re.sub(r"\x1b\[[0-9;]*m", "", "\n".join(output.get("traceback", [])))
                return f"cell {index}: {output.get('ename')}: {output.get('evalue')}\n{trace}"
    return ""


def _stream_text(notebook: nbformat.NotebookNode) -> str:
    """Everything an executed notebook printed (stdout and stderr streams)."""
    return "".join(
        output.get("text", "")
        for cell in notebook.cells
        for output in cell.get("outputs", [])
        if output.get("output_type") == "stream"
    )


def _shipped_policy_present() -> bool:
    return (REPO / "prosthesis_grasp" / "policies" / "shipped" / "model.zip").is_file()


#: What each notebook must print, whatever else it shows: the quick start an episode's outcome;
#: the training notebook a finished smoke run, and either the shipped policy's evaluation or a
#: plain statement that none is shipped (never a silent substitute).
EXPECTED_OUTPUT = {
    "00_quick_start": lambda: [
        r"\d+ steps \(\d+\.\d+ s\): outcome '\w+'",
        r"\d+ observed, \d+ imagined, \d+ padding rows",
        r"outcome taxonomy: success",
    ],
    "07_training_and_evaluation": lambda: [
        r"trained \d+ steps in",
        r"shipped policy: .*model\.zip" if _shipped_policy_present() else r"NO SHIPPED POLICY",
        r"removed .* \| exists: False",
    ],
}


#: Fewest inline figures a notebook must show (every plot it draws; a backend switched away from
#: inline would drop some silently). Others: at least one.
MIN_FIGURES = {"00_quick_start": 5, "07_training_and_evaluation": 3}


def test_the_notebooks_exist() -> None:
    names = [p.name for p in NOTEBOOKS]
    for expected in (
        "00_quick_start.ipynb",
        "01_hand_model.ipynb",
        "02_trajectories.ipynb",
        "03_objects.ipynb",
        "04_point_clouds.ipynb",
        "05_emg.ipynb",
        "06_hardware_in_the_loop.ipynb",
        "07_training_and_evaluation.ipynb",
    ):
        assert expected in names, f"{expected} missing from {NOTEBOOK_DIR}; found {names}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_is_stored_clean_and_documented(path: Path) -> None:
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    assert notebook.cells[0].cell_type == "markdown", f"{path.name} must open with a title cell"
    previous = None
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name} cell {index} is stored with outputs"
            assert cell.execution_count is None, f"{path.name} cell {index} has an exec count"
            assert previous == "markdown", (
                f"{path.name} cell {index}: a code cell must follow a markdown cell saying what "
                f"it shows; it follows a {previous} cell"
            )
            assert cell.source.strip(), f"{path.name} cell {index} is empty"
        previous = cell.cell_type
    # MuJoCo reads MUJOCO_GL when it is imported (the library imports it): the first code cell
    # sets it before importing anything but ``os``.
    first_code = next(c for c in notebook.cells if c.cell_type == "code").source
    head, found, _ = first_code.partition('os.environ.setdefault("MUJOCO_GL"')
    assert found, f"{path.name} must set MUJOCO_GL in its first code cell"
    imports = [line for line in head.splitlines() if line.startswith(("import ", "from "))]
    assert imports == ["import os"], f"{path.name} imports {imports} before setting MUJOCO_GL"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_top_to_bottom(path: Path, tmp_path: Path) -> None:
    notebook = nbformat.read(path, as_version=4)
    before = _snapshot()
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    # The CoACD cache and the user catalog of imports go to the test's temporary folder.
    env["PROSTHESIS_GRASP_CACHE_DIR"] = str(tmp_path / "cache")
    env["PROSTHESIS_GRASP_DATA_DIR"] = str(tmp_path / "data")
    env["MPLCONFIGDIR"] = str(tmp_path / "mpl")
    client = nbclient.NotebookClient(
        notebook,
        timeout=CELL_TIMEOUT_S,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}},
        allow_errors=False,
    )
    try:
        client.execute(env=env, cwd=str(tmp_path))
    except nbclient.exceptions.CellExecutionError as exc:
        pytest.fail(f"{path.name} failed: {_first_error(notebook) or exc}")
    assert _first_error(notebook) == ""
    figures = sum(
        "image/png" in output.get("data", {})
        for cell in notebook.cells
        for output in cell.get("outputs", [])
    )
    wanted = MIN_FIGURES.get(path.stem, 1)
    assert figures >= wanted, f"{path.name} showed {figures} figures inline; expected {wanted}"
    printed = _stream_text(notebook)
    for pattern in EXPECTED_OUTPUT.get(path.stem, lambda: [])():
        assert re.search(pattern, printed), f"{path.name} did not print {pattern!r}"
    after = _snapshot()
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    assert not changed, f"{path.name} wrote into the repository: {changed}"
