"""3-D plot (matplotlib) of sampled trajectories on the dome around the object."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import trimesh

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.trajectories.trajectory import Trajectory

__all__ = ["check_image_file", "plot_trajectories"]

#: Most mesh faces drawn (a regular subset of larger meshes is drawn, for speed).
_MAX_FACES = 4000


def check_image_file(path: str | Path) -> Path:
    """Check that ``path`` names an image matplotlib can write there (format from the suffix).

    Raises:
        ConfigError: the suffix is no format matplotlib writes (the message lists them), or the
            file cannot be written (see :func:`~prosthesis_grasp.trajectories.io.
            check_output_file`).
    """
    from matplotlib.figure import Figure

    from prosthesis_grasp.trajectories.io import check_output_file

    out = Path(path)
    formats = sorted(Figure().canvas.get_supported_filetypes())
    if out.suffix.lower().lstrip(".") not in formats:
        raise ConfigError(
            f"plot file {str(out)!r}: the suffix {out.suffix!r} names no image format; "
            f"accepted: {', '.join('.' + f for f in formats)}"
        )
    return check_output_file(out, "plot file", "trajectories.png")


def plot_trajectories(
    trajectories: Sequence[Trajectory],
    out: str | Path,
    *,
    mesh: trimesh.Trimesh | None = None,
    dome_radius: float | None = None,
    center: Sequence[float] | None = None,
    title: str | None = None,
) -> Path:
    """Draw the palm (tool frame) paths, starts, goals and approach axes; save a PNG.

    Approach segments are drawn in colour, the rest (dwell, lift, retreat) in grey; starts are
    green dots, goals red dots with a short arrow along the goal approach axis (tool +z). A
    wireframe half dome of ``dome_radius`` around ``center`` (default: the ``object_center``
    in the first trajectory's metadata) and the mesh are drawn if given.

    Args:
        trajectories: one or more trajectories.
        out: the image file to write (format from its suffix).
        mesh: the object (m, world).
        dome_radius: radius (m) of the wireframe dome; none drawn if None.
        center: dome centre (m, world).
        title: figure title.

    Returns:
        The path written.

    Raises:
        ConfigError: no trajectories, or ``out`` cannot be written (:func:`check_image_file`).
    """
    import matplotlib.pyplot as plt

    items = list(trajectories)
    if not items:
        raise ConfigError("plot_trajectories needs at least one trajectory; got none")
    path = check_image_file(out)
    fig = plt.figure(figsize=(7.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 1.0, len(items)))
    starts, goals, axes = [], [], []
    for colour, traj in zip(colours, items, strict=True):
        p = traj.tool_positions
        goal_time = traj.events.get("goal", traj.events["end"])
        approach = traj.times <= goal_time + 1e-12
        ax.plot(*p[approach].T, color=colour, linewidth=1.0)
        ax.plot(*p[~approach].T, color="0.6", linewidth=0.8)
        k = int(np.flatnonzero(approach)[-1])
        starts.append(p[0])
        goals.append(p[k])
        w, x, y, z = traj.tool_quaternions[k]
        # Third column of the rotation matrix of (w, x, y, z): the tool +z axis in world.
        axes.append([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
    starts_a, goals_a, axes_a = np.array(starts), np.array(goals), np.array(axes)
    ax.scatter(*starts_a.T, color="tab:green", s=12, label="start")
    ax.scatter(*goals_a.T, color="tab:red", s=12, label="goal")
    ax.quiver(*goals_a.T, *axes_a.T, length=0.03, color="tab:red", linewidth=0.8)
    if mesh is not None:
        faces = np.asarray(mesh.faces)
        if len(faces) > _MAX_FACES:
            faces = faces[:: int(np.ceil(len(faces) / _MAX_FACES))]
        v = np.asarray(mesh.vertices)
        ax.plot_trisurf(v[:, 0], v[:, 1], v[:, 2], triangles=faces, color="tab:orange", alpha=0.6)
    if center is None and "object_center" in items[0].metadata:
        center = items[0].metadata["object_center"]
    if dome_radius is not None and center is not None:
        c = np.asarray(center, dtype=float)
        azimuth, polar = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi / 2, 7))
        ax.plot_wireframe(
            c[0] + dome_radius * np.sin(polar) * np.cos(azimuth),
            c[1] + dome_radius * np.sin(polar) * np.sin(azimuth),
            c[2] + dome_radius * np.cos(polar),
            color="0.8",
            linewidth=0.4,
        )
    everything = np.concatenate([t.tool_positions for t in items], axis=0)
    middle = (everything.max(axis=0) + everything.min(axis=0)) / 2.0
    half = float((everything.max(axis=0) - everything.min(axis=0)).max()) / 2.0 + 0.02
    ax.set_xlim(middle[0] - half, middle[0] + half)
    ax.set_ylim(middle[1] - half, middle[1] + half)
    # Nothing is drawn below the table: start the z axis at the lowest point drawn.
    z_low = float(everything[:, 2].min()) - 0.02
    if mesh is not None:
        z_low = min(z_low, float(mesh.bounds[0, 2]))
    ax.set_zlim(z_low, z_low + 2.0 * half)
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left")
    ax.set_title(title or f"{len(items)} approach trajectories (palm frame)")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
    except OSError as exc:
        raise ConfigError(f"cannot write plot file {str(path)!r}: {exc}") from exc
    finally:
        plt.close(fig)
    return path
