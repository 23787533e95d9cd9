"""Headless pictures of a hand in its preset grasps (offscreen OpenGL, EGL by default)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.hands.motors import MotorModel
from prosthesis_grasp.hands.scene import hand_scene
from prosthesis_grasp.hands.spec import HandSpec
from prosthesis_grasp.transforms import Pose

__all__ = ["render_presets", "save_preset_grid"]


def render_presets(
    spec: HandSpec, *, width: int = 320, height: int = 320, settle_s: float = 0.6
) -> dict[str, NDArray[np.uint8]]:
    """Render the hand in each preset, reached by simulation from open (not set kinematically).

    Args:
        spec: the hand.
        width: image width (px).
        height: image height (px).
        settle_s: simulated time given to each preset (s).

    Returns:
        preset name -> RGB image of shape (height, width, 3).
    """
    # Fingers up (+y_palm along world +z), palm facing world -y, towards the camera.
    s = np.sqrt(0.5)
    scene = hand_scene(spec, pose=Pose((0.0, 0.0, 0.2), (s, s, 0.0, 0.0)), free_floating=False)
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = (0.0, 0.0, 0.2 + 0.11)
    camera.distance = 0.38
    camera.azimuth = 60.0 if spec.side == "right" else 120.0
    camera.elevation = -15.0
    images = {}
    with mujoco.Renderer(model, height=height, width=width) as renderer:
        for preset in spec.presets:
            mujoco.mj_resetData(model, data)
            motors.reset("open")
            motors.set_preset(preset)
            for _ in range(round(settle_s / model.opt.timestep)):
                motors.step(model.opt.timestep)
                data.ctrl[:] = motors.servo_targets()
                mujoco.mj_step(model, data)
            renderer.update_scene(data, camera)
            images[preset] = renderer.render().copy()
    return images


def save_preset_grid(spec: HandSpec, path: str | Path, *, columns: int = 3) -> Path:
    """Write a titled grid of :func:`render_presets` images to ``path`` (PNG); return it."""
    import matplotlib.pyplot as plt

    images = render_presets(spec)
    rows = int(np.ceil(len(images) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(3.2 * columns, 3.3 * rows))
    for ax in np.ravel(axes):
        ax.axis("off")
    for ax, (name, image) in zip(np.ravel(axes), images.items(), strict=False):
        ax.imshow(image)
        ax.set_title(name)
    fig.suptitle(f"{spec.name}: preset grasps (simulated from open)")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
