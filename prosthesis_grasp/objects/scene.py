"""Minimal scenes of one object: the drop test on a table and the catalog image grid.

The drop scene is a 0.6 m x 0.6 m table whose top is at z = 0 (world frame), a light, a camera
and the object attached with a free joint added after attaching (dm_control convention), its
object frame 10 mm above the table. Physics: timestep :data:`~prosthesis_grasp.objects.spec.
DROP_TIMESTEP` (2 ms), the implicit-fast integrator (stable for stiff contacts), and the table's
contacts using the object's parameters (MuJoCo mixes them per pair).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import ConfigError, ModelError
from prosthesis_grasp.objects.spec import DROP_TIMESTEP, ObjectSpec

if TYPE_CHECKING:
    import mujoco
    from dm_control import mjcf

__all__ = [
    "MAX_TILE_SIZE",
    "MIN_TILE_SIZE",
    "DropResult",
    "compile_drop_scene",
    "drop_scene",
    "render_grid",
    "simulate_drop",
]

#: Offscreen framebuffer of the drop scene (pixels, square): the largest tile render_grid draws.
#: 640 px shows a 0.3 m object at 2 px/mm; the whole grid stays a few tens of MB (6 x 6 tiles
#: of 640 px: 44 MB of RGB).
MAX_TILE_SIZE = 640
#: Smallest tile (pixels): the object name label needs about 16 px.
MIN_TILE_SIZE = 16

#: Height (m) of the object frame above the table top at the start of a drop.
DROP_HEIGHT = 0.01
#: Linear (m/s) and angular (rad/s) speeds below which the object counts as at rest.
REST_LINEAR_SPEED = 0.005
REST_ANGULAR_SPEED = 0.05


def drop_scene(spec: ObjectSpec, *, height: float = DROP_HEIGHT) -> mjcf.RootElement:
    """Return an MJCF scene: table (top at z = 0), light, camera, ``spec`` on a free joint.

    Args:
        spec: the object.
        height: height (m) of the object frame above the table top.
    """
    from dm_control import mjcf

    arena = mjcf.RootElement(model=f"drop_{spec.name}")
    arena.option.timestep = DROP_TIMESTEP
    arena.option.integrator = "implicitfast"
    arena.visual.headlight.set_attributes(
        ambient=[0.4, 0.4, 0.4], diffuse=[0.6, 0.6, 0.6], specular=[0.1, 0.1, 0.1]
    )
    arena.visual.get_children("global").set_attributes(
        offwidth=MAX_TILE_SIZE, offheight=MAX_TILE_SIZE
    )
    c = spec.contact
    arena.worldbody.add(
        "geom",
        name="table",
        type="box",
        size=[0.3, 0.3, 0.02],
        pos=[0.0, 0.0, -0.02],
        rgba=[0.55, 0.45, 0.35, 1.0],
        condim=c.condim,
        friction=list(spec.friction),
        solref=list(c.solref),
        solimp=list(c.solimp),
    )
    arena.worldbody.add("light", pos=[0.3, -0.3, 1.0], dir=[-0.3, 0.3, -1.0])
    extent = float(np.max(spec.metadata.extents))
    centre_z = 0.5 * (spec.metadata.bbox_min[2] + spec.metadata.bbox_max[2])
    distance = 2.2 * extent + 0.05
    arena.worldbody.add(
        "camera",
        name="view",
        pos=[0.0, -distance, centre_z + 0.7 * distance],
        xyaxes=[1, 0, 0, 0, 0.6, 0.8],
    )
    frame = arena.worldbody.attach(spec.mjcf_model())
    frame.pos = [0.0, 0.0, height]
    frame.add("freejoint", name="object_free")
    return arena


def compile_drop_scene(spec: ObjectSpec) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Compile the drop scene of ``spec``; return the MuJoCo model and data.

    Raises:
        ModelError: MuJoCo rejects the model (message names the object and MuJoCo's reason).
    """
    import mujoco
    from dm_control import mjcf

    arena = drop_scene(spec)
    try:
        xml = arena.to_xml_string()
        model = mujoco.MjModel.from_xml_string(xml, arena.get_assets())
    except (ValueError, mjcf.element.mjcf_errors.Error) as exc:
        raise ModelError(f"object {spec.name!r}: the drop scene does not compile ({exc})") from exc
    return model, mujoco.MjData(model)


@dataclass(frozen=True)
class DropResult:
    """Outcome of :func:`simulate_drop`.

    Attributes:
        rest_time: first time (s) after which the object stayed at rest, or ``inf``.
        max_penetration: deepest penetration (m, positive) of any contact during the drop.
        warnings: MuJoCo warning counts by warning name (empty when none fired).
        final_position: object body position (m, world) at the end.
        final_speed: (linear m/s, angular rad/s) at the end.
    """

    rest_time: float
    max_penetration: float
    warnings: dict[str, int]
    final_position: NDArray[np.float64]
    final_speed: tuple[float, float]


def simulate_drop(spec: ObjectSpec, *, duration: float = 1.0) -> DropResult:
    """Drop ``spec`` on the table and simulate ``duration`` s.

    The object is at rest when its linear speed is below :data:`REST_LINEAR_SPEED` and its
    angular speed below :data:`REST_ANGULAR_SPEED` from that time to the end.
    """
    import mujoco

    duration = check_positive("drop duration", duration, unit="s")
    model, data = compile_drop_scene(spec)
    steps = round(duration / model.opt.timestep)
    body = next(i for i in range(model.nbody) if model.body(i).name.endswith("object"))
    lin = np.empty(steps)
    ang = np.empty(steps)
    deepest = 0.0
    velocity = np.zeros(6)
    for k in range(steps):
        mujoco.mj_step(model, data)
        if data.ncon:
            deepest = max(deepest, float(-data.contact.dist[: data.ncon].min()))
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, velocity, 0)
        ang[k] = np.linalg.norm(velocity[:3])
        lin[k] = np.linalg.norm(velocity[3:])
    moving = np.flatnonzero((lin >= REST_LINEAR_SPEED) | (ang >= REST_ANGULAR_SPEED))
    if len(moving) == 0:
        rest_time = 0.0
    elif moving[-1] == steps - 1:
        rest_time = float("inf")
    else:
        rest_time = float((moving[-1] + 1) * model.opt.timestep)
    warnings = {
        mujoco.mjtWarning(i).name: int(data.warning[i].number)
        for i in range(len(data.warning))
        if data.warning[i].number
    }
    return DropResult(
        rest_time=rest_time,
        max_penetration=deepest,
        warnings=warnings,
        final_position=np.array(data.xpos[body]),
        final_speed=(float(lin[-1]), float(ang[-1])),
    )


def render_grid(
    specs: Sequence[ObjectSpec],
    out: Path,
    *,
    columns: int = 6,
    size: int = 160,
    settle: float = 0.3,
) -> NDArray[np.uint8]:
    """Render each object on the table and save a labelled image grid (PNG) to ``out``.

    Each scene is simulated ``settle`` s so that the object rests, then ``mj_forward`` runs and
    one offscreen renderer per scene draws ``size`` x ``size`` pixels (headless with
    ``MUJOCO_GL=egl``).

    Returns:
        The grid image, (rows * size, columns * size, 3) uint8, without labels.

    Raises:
        ConfigError: no object given, ``columns`` below 1 or ``size`` outside
            [:data:`MIN_TILE_SIZE`, :data:`MAX_TILE_SIZE`] pixels.
    """
    import matplotlib.pyplot as plt
    import mujoco

    if not specs:
        raise ConfigError("render_grid needs at least one object; got none")
    if not isinstance(columns, int) or columns < 1:
        raise ConfigError(f"columns must be an integer >= 1; got {columns!r}")
    if not isinstance(size, int) or not MIN_TILE_SIZE <= size <= MAX_TILE_SIZE:
        raise ConfigError(
            f"size must be an integer in [{MIN_TILE_SIZE}, {MAX_TILE_SIZE}] pixels per object "
            f"(the drop scene's offscreen framebuffer is {MAX_TILE_SIZE} px); got {size!r}"
        )
    columns = min(columns, len(specs))
    rows = -(-len(specs) // columns)
    grid = np.full((rows * size, columns * size, 3), 255, dtype=np.uint8)
    for index, spec in enumerate(specs):
        model, data = compile_drop_scene(spec)
        for _ in range(int(settle / model.opt.timestep)):
            mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)
        with mujoco.Renderer(model, size, size) as renderer:
            renderer.update_scene(data, camera="view")
            image = renderer.render()
        r, c = divmod(index, columns)
        grid[r * size : (r + 1) * size, c * size : (c + 1) * size] = image
    fig = plt.figure(figsize=(columns * size / 100, rows * size / 100), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(grid)
    ax.set_axis_off()
    for index, spec in enumerate(specs):
        r, c = divmod(index, columns)
        ax.text(
            c * size + 4,
            r * size + 14,
            spec.name,
            fontsize=7,
            color="white",
            bbox={"facecolor": "black", "alpha": 0.6, "pad": 1.5, "linewidth": 0},
        )
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return grid
