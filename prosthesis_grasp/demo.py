"""``prosthesis-grasp demo``: the main job on its embedded defaults (``make demo``).

It runs the shipped policy with the EMG trigger (simulated user, ``autonomous`` mode) on seen
and unseen objects next to the scripted baselines with evaluation protocol v2 (see
:mod:`~prosthesis_grasp.training.evaluation`): every agent meets the same episodes (the same
plan of objects and reset seeds per split), 160 per split rounded up to a whole number per
object (the same as ``prosthesis-grasp eval --episodes 160 --emg simulated``), one evaluation
per worker process (two: one per core). The demo keeps that count below the eval command's
default of 300 so that it runs in about 6 minutes on two cores; the README's tables come from
``prosthesis-grasp eval``. It logs its tables and writes everything into the output folder:
``REPORT.md`` (each agent's success with its Wilson interval and the bootstrap-over-objects
mean, then the first agent paired against each other one: difference with Newcombe's interval
and McNemar's p), one evaluation folder per agent and split (JSON, CSV, markdown, per-object
plot), ``episode.gif`` with ``--video`` (default on) and ``mia_presets.png``. Without a shipped
policy it says so and evaluates the baselines only.

``episode.gif`` replays two episodes of the first agent's evaluation side by side: its first
success and its first failure in evaluation order (seen split first), so the same run always
shows the same episodes. Each panel holds the scene from a camera framing the hand and the
object over the whole episode, the wrist camera's depth image and the fused cloud the policy
observed (camera points and imagined hand points in two colours).
"""

from __future__ import annotations

import argparse
import copy
import logging
import math
import multiprocessing
import sys
from collections.abc import Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._logging import log_to_stderr

if TYPE_CHECKING:
    import mujoco

    from prosthesis_grasp.training.evaluation import EpisodeRecord

__all__ = [
    "EpisodePanel",
    "SceneView",
    "choose_episodes",
    "cloud_image",
    "compose_panel",
    "compose_video",
    "frame_camera",
    "record_panel",
    "register",
    "run_demo",
    "view_box",
    "write_gif",
]

logger = logging.getLogger(__name__)

#: EMG settings of the demo: the simulated user initiates with a co-contraction, the policy
#: closes by itself once engaged.
DEMO_ENV = {"emg": "simulated", "autonomy": "autonomous"}

#: Episodes per split and agent (a target, rounded up to a whole number per object), and seed
#: groups. 160 episodes give a Wilson interval of about +/- 7 points at 70 %; the full
#: protocol's 300 would take the demo from about 6 to about 11 minutes on two cores.
#: Measured: the 960 episodes and the video took 6.2 min with two workers on two otherwise
#: idle cores (AMD EPYC).
DEMO_EPISODES = 160
DEMO_SEEDS = 1
#: Worker processes (this machine and CI have two cores); each builds its own env and renderer.
DEMO_WORKERS = 2

#: Playback speed of ``episode.gif`` relative to the simulation: an episode lasts 1-3 s, too
#: short to follow at real time.
VIDEO_SPEED = 0.5
#: Seconds each panel holds its last frame before the GIF loops.
VIDEO_HOLD_S = 1.5
#: Scene view (width, height) in px; the depth image and the cloud share the row below it.
SCENE_SIZE = (480, 360)
#: Shadow map size (px) of the scene view's renderer (see :class:`SceneView`).
SHADOW_SIZE = 1024
#: Height (px) of a panel's title bar.
TITLE_HEIGHT = 26
#: Free-camera view direction of the scene view and the cloud (deg): from the table's front
#: right corner, as the scene's own camera, 30 deg down.
VIEW_AZIMUTH = 135.0
VIEW_ELEVATION = -30.0
#: Margin (m) added around the tracked points (origins of the hand's links, its grasp site,
#: fingertips and wrist camera, corners of the object's boxes) so the hand's links stay in
#: frame, not only their origins.
FRAME_MARGIN = 0.06
#: Colours (RGB) of the cloud's camera points and imagined hand points.
OBSERVED_COLOUR = (40, 110, 200)
IMAGINED_COLOUR = (240, 130, 20)
#: Title bar colours of a success and a failure.
_SUCCESS_COLOUR = (30, 130, 60)
_FAILURE_COLOUR = (170, 40, 40)
#: Gap (px) between panels.
_GAP = 6


# ------------------------------------------------------------------------------ evaluation
class _NotATerminal:
    """A stream that writes to another but is no terminal (``isatty()`` is false)."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        return self._stream.write(text)

    def flush(self) -> None:
        self._stream.flush()

    def isatty(self) -> bool:
        return False


def _init_worker() -> None:
    """Start a demo worker: its stderr reads as no terminal, so the evaluations' own progress
    bars stay off and the demo's one bar (in the main process) counts the episodes of each
    evaluation as it ends."""
    sys.stderr = _NotATerminal(sys.stderr)


def _evaluate_row(
    out: Path,
    name: str,
    split: str,
    episodes: int,
    seeds: int,
    objects: Sequence[str] | None = None,
) -> tuple[dict[str, Any], list[EpisodeRecord]]:
    """One (agent, split) evaluation of the demo, in a worker process; returns its summary
    and its episodes."""
    from prosthesis_grasp.training.evaluation import evaluate

    kwargs: dict[str, Any] = {} if name == "shipped" else {"baseline": name}
    result = evaluate(
        out / name / split,
        split=split,
        episodes=episodes,
        seeds=seeds,
        env_overrides=DEMO_ENV,
        objects=objects,
        **kwargs,
    )
    return result.summary, result.records


#: Columns of the demo's table.
TABLE_HEADER = (
    "agent", "split", "episodes", "success", "95 % CI", "object mean (95 %)", "miss", "push",
    "drop", "table", "early close", "timeout", "time to grasp (s)",
)  # fmt: skip


def _row(name: str, split: str, s: dict[str, Any]) -> list[str]:
    """The table's cells for one agent and split: the pooled success rate with its Wilson
    interval, and the mean of the per-object rates with its bootstrap interval over objects."""
    from prosthesis_grasp.training.report import format_interval

    o = s["outcomes"]
    ttg = s["time_to_grasp"].get("median")
    success = s["success"]
    return [
        name,
        split,
        str(s["episodes"]),
        f"{100 * success['rate']:.1f} %",
        format_interval(success["wilson_95"]),
        f"{100 * success['object_mean']:.1f} % ({format_interval(success['object_mean_95'])})",
        *(
            f"{100 * o[key]:.1f} %"
            for key in ("miss", "push", "drop", "table_collision", "early_close", "timeout")
        ),
        "-" if ttg is None else f"{ttg:.2f}",
    ]


def choose_episodes(
    records: Sequence[tuple[str, EpisodeRecord]],
) -> list[tuple[str, EpisodeRecord]]:
    """The episodes ``episode.gif`` shows: the first success and the first failure.

    Args:
        records: ``(split, record)`` in evaluation order (a seeded evaluation, so the choice
            is the same on every run of the same arguments).

    Returns:
        ``[success, failure]``, or the one kind that exists (logged), or nothing.
    """
    success = next(((s, r) for s, r in records if r.is_success), None)
    failure = next(((s, r) for s, r in records if not r.is_success), None)
    if success is None:
        logger.info("video: no successful episode in the evaluation; showing a failure only")
    if failure is None:
        logger.info("video: no failed episode in the evaluation; showing a success only")
    return [pair for pair in (success, failure) if pair is not None]


# ------------------------------------------------------------------------------ camera
def _view_axes(azimuth: float, elevation: float) -> NDArray[np.float64]:
    """Rows ``right, up, forward`` (world) of MuJoCo's free camera at these angles (deg)."""
    az, el = math.radians(azimuth), math.radians(elevation)
    forward = np.array(
        [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)], dtype=np.float64
    )
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return np.stack([right, up, forward])


def _view_centre(
    points: NDArray[np.float64], axes: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The centre (world, m) of the points' extent across a view (``axes`` as
    :func:`_view_axes` gives them), at their mean depth along it, and each point's offset
    from it along the axes ``(n, 3)`` (m)."""
    local = points @ axes.T
    mid = (local.min(axis=0) + local.max(axis=0)) / 2.0
    centre = mid[0] * axes[0] + mid[1] * axes[1] + local[:, 2].mean() * axes[2]
    return centre, (points - centre) @ axes.T


def frame_camera(
    points: NDArray[np.float64],
    fovy: float,
    *,
    aspect: float = SCENE_SIZE[0] / SCENE_SIZE[1],
    margin: float = FRAME_MARGIN,
    azimuth: float = VIEW_AZIMUTH,
    elevation: float = VIEW_ELEVATION,
) -> mujoco.MjvCamera:
    """A free camera that sees every one of ``points`` (world, m) with ``margin`` around them.

    It looks at the centre of their extent across the view from ``azimuth``/``elevation``,
    from the nearest distance at which each point, ``margin`` farther out from the view's
    axis, lies inside the vertical field of view ``fovy`` (deg) and the horizontal one at
    ``aspect`` (width / height).
    """
    import mujoco

    lookat, rel = _view_centre(points, _view_axes(azimuth, elevation))
    tan_v = math.tan(math.radians(fovy) / 2.0)
    # A point at (u, v, w) (right, up, forward from the look-at point) is inside the frustum
    # when |u| <= (d + w) tan(half width) and |v| <= (d + w) tan(half height).
    need = np.maximum(
        (np.abs(rel[:, 0]) + margin) / (aspect * tan_v), (np.abs(rel[:, 1]) + margin) / tan_v
    )
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = lookat
    camera.distance = float(np.max(need - rel[:, 2]))
    camera.azimuth = azimuth
    camera.elevation = elevation
    return camera


def view_box(
    points: NDArray[np.float64], aspect: float, margin: float = FRAME_MARGIN
) -> tuple[NDArray[np.float64], float]:
    """Centre (world, m) and half height (m) of an orthographic view along the scene view's
    direction that holds ``points`` (world, m) with ``margin`` around them, at ``aspect``."""
    center, rel = _view_centre(points, _view_axes(VIEW_AZIMUTH, VIEW_ELEVATION))
    width, height = 2.0 * np.abs(rel[:, :2]).max(axis=0)
    return center, max(width / aspect, height) / 2.0 + margin


class SceneView:
    """Renders states of a model from a free camera at :data:`SCENE_SIZE`.

    The renderer is created on the first :meth:`render`, in the process that renders (a GL
    context does not survive a fork); it renders a copy of the model with a
    :data:`SHADOW_SIZE` shadow map (the model's is 4096 px): the same shadows at this size, in
    half the time with a software GL (136 against 284 ms a frame at 480 x 360).

    Args:
        model: the compiled scene.
        camera: the view (see :func:`frame_camera`).
    """

    def __init__(self, model: mujoco.MjModel, camera: mujoco.MjvCamera) -> None:
        import mujoco

        self.model = copy.copy(model)
        self.model.vis.quality.shadowsize = min(int(self.model.vis.quality.shadowsize), SHADOW_SIZE)
        self.data = mujoco.MjData(self.model)
        self.camera = camera
        self._renderer: mujoco.Renderer | None = None

    @property
    def renderer(self) -> mujoco.Renderer:
        """The renderer (created on first use)."""
        import mujoco

        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, height=SCENE_SIZE[1], width=SCENE_SIZE[0])
        return self._renderer

    def render(
        self,
        qpos: NDArray[np.float64],
        mocap_pos: NDArray[np.float64],
        mocap_quat: NDArray[np.float64],
    ) -> NDArray[np.uint8]:
        """The RGB image ``(height, width, 3)`` of this state (positions, then ``mj_forward``)."""
        import mujoco

        data = self.data
        data.qpos[:] = qpos
        data.mocap_pos[:] = mocap_pos
        data.mocap_quat[:] = mocap_quat
        mujoco.mj_forward(self.model, data)
        renderer = self.renderer
        renderer.update_scene(data, camera=self.camera)
        # No mirror image of the hand in the table top: it reads as a second hand.
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return renderer.render().copy()

    def close(self) -> None:
        """Release the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


# ------------------------------------------------------------------------------ pictures
def _text(image: NDArray[np.uint8], xy: tuple[int, int], text: str, fill: tuple[int, ...]) -> None:
    """Draw ``text`` into ``image`` (in place) with Pillow's default font."""
    from PIL import Image, ImageDraw

    canvas = Image.fromarray(image)
    ImageDraw.Draw(canvas).text(xy, text, fill=fill)
    image[...] = np.asarray(canvas)


def cloud_image(
    points: NDArray[np.floating],
    center: NDArray[np.float64],
    half_extent: float,
    size: tuple[int, int],
    *,
    azimuth: float = VIEW_AZIMUTH,
    elevation: float = VIEW_ELEVATION,
) -> NDArray[np.uint8]:
    """An orthographic picture of a fused cloud: camera points and imagined hand points.

    Args:
        points: ``(n, 5)`` world ``x, y, z`` (m) then the one-hot labels observed / imagined
            (rows labelled ``[0, 0]`` are padding and not drawn).
        center: world point (m) at the picture's centre.
        half_extent: distance (m) from the centre to the picture's top and bottom edges.
        size: ``(width, height)`` px.
        azimuth: view direction as :func:`frame_camera`'s (deg).
        elevation: view elevation (deg).
    """
    width, height = size
    image = np.full((height, width, 3), 250, dtype=np.uint8)
    labels = points[:, 3:5]
    keep = labels.max(axis=1) > 0.5
    axes = _view_axes(azimuth, elevation)
    local = (points[keep, :3] - center) @ axes.T
    imagined = labels[keep, 1] > 0.5
    scale = 0.5 * height / half_extent
    u = np.round(width / 2 + scale * local[:, 0]).astype(np.int64)
    v = np.round(height / 2 - scale * local[:, 1]).astype(np.int64)
    # Far points first, so nearer ones are drawn over them.
    order = np.argsort(-local[:, 2])
    u, v, imagined = u[order], v[order], imagined[order]
    colours = np.where(imagined[:, None], IMAGINED_COLOUR, OBSERVED_COLOUR).astype(np.uint8)
    for du in (-1, 0, 1):
        for dv in (-1, 0, 1):
            uu, vv = u + du, v + dv
            inside = (uu >= 0) & (uu < width) & (vv >= 0) & (vv < height)
            image[vv[inside], uu[inside]] = colours[inside]
    _text(image, (6, 4), "fused cloud", (60, 60, 60))
    _text(image, (6, height - 28), "camera points", OBSERVED_COLOUR)
    _text(image, (6, height - 15), "imagined hand points", IMAGINED_COLOUR)
    return image


def _fit(image: NDArray[np.uint8], size: tuple[int, int]) -> NDArray[np.uint8]:
    """``image`` centred on a black canvas of ``size`` (width, height), cropped if larger."""
    width, height = size
    canvas = np.zeros((height, width, 3), dtype=np.uint8)
    h, w = min(height, image.shape[0]), min(width, image.shape[1])
    top, left = (height - h) // 2, (width - w) // 2
    canvas[top : top + h, left : left + w] = image[:h, :w]
    return canvas


def compose_panel(
    title: str,
    success: bool,
    scene: NDArray[np.uint8],
    depth: NDArray[np.uint8],
    cloud: NDArray[np.uint8],
) -> NDArray[np.uint8]:
    """One episode's frame: a title bar, the scene view, then the depth image and the cloud.

    The panel is as wide as ``scene``; the depth image and the cloud each take half of the row
    below it (centred, cropped if larger), as tall as the cloud.
    """
    width = scene.shape[1]
    half = width // 2
    row_height = cloud.shape[0]
    bar = np.empty((TITLE_HEIGHT, width, 3), dtype=np.uint8)
    bar[...] = _SUCCESS_COLOUR if success else _FAILURE_COLOUR
    _text(bar, (8, 7), title, (255, 255, 255))
    depth_cell = _fit(depth, (half, row_height))
    _text(depth_cell, (6, 4), "wrist depth", (230, 230, 230))
    row = np.concatenate([depth_cell, _fit(cloud, (width - half, row_height))], axis=1)
    return np.concatenate([bar, scene, row], axis=0)


def compose_video(panels: Sequence[Sequence[NDArray[np.uint8]]]) -> list[NDArray[np.uint8]]:
    """Frames of the panels side by side, ``_GAP`` px apart; a panel with fewer frames holds
    its last one until the longest ends.

    Raises:
        ConfigError: no panels, a panel without frames, or panels of different heights.
    """
    from prosthesis_grasp.errors import ConfigError

    if not panels or any(len(p) == 0 for p in panels):
        raise ConfigError(
            f"compose_video needs at least one panel, each with a frame; got frame counts "
            f"{[len(p) for p in panels]}"
        )
    heights = {p[0].shape[0] for p in panels}
    if len(heights) != 1:
        raise ConfigError(f"panels must be equally tall; got heights {sorted(heights)} px")
    (height,) = heights
    gap = np.full((height, _GAP, 3), 255, dtype=np.uint8)
    frames = []
    for i in range(max(len(p) for p in panels)):
        parts: list[NDArray[np.uint8]] = []
        for panel in panels:
            parts += [panel[min(i, len(panel) - 1)], gap]
        frames.append(np.concatenate(parts[:-1], axis=1))
    return frames


def write_gif(
    path: Path, frames: Sequence[NDArray[np.uint8]], fps: float, *, hold_s: float = 0.0
) -> Path:
    """Write ``frames`` as a looping GIF shown at ``fps``: each frame ``1000 / fps`` ms
    (rounded to GIF's 10 ms steps), the last one ``hold_s`` longer.

    Raises:
        ConfigError: no frames, ``fps`` outside 1-100 (GIF delays are 10 ms steps) or a
            negative ``hold_s``.
    """
    from PIL import Image

    from prosthesis_grasp.errors import ConfigError

    if not frames:
        raise ConfigError("write_gif needs at least one frame; got none")
    if not 1.0 <= fps <= 100.0:
        raise ConfigError(f"GIF frame rate must lie in [1, 100] frames/s; got {fps!r}")
    if not hold_s >= 0.0:
        raise ConfigError(f"GIF hold must be >= 0 s; got {hold_s!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    delay = 10 * round(100.0 / fps)
    images = [Image.fromarray(f).quantize(256, method=Image.Quantize.FASTOCTREE) for f in frames]
    images[0].save(
        path,
        save_all=True,
        append_images=images[1:],
        # Pillow takes milliseconds, per frame.
        duration=[delay] * (len(images) - 1) + [delay + 10 * round(100.0 * hold_s)],
        loop=0,
    )
    return path


# ------------------------------------------------------------------------------ episodes
@dataclass
class EpisodePanel:
    """One replayed episode as panel frames (see :func:`compose_panel`).

    Attributes:
        frames: one frame per control step, the reset's first.
        outcome: the episode's outcome as the env reported it.
        object: the object's catalog name.
        control_hz: the env's control rate (frames per simulated second).
    """

    frames: list[NDArray[np.uint8]]
    outcome: str
    object: str
    control_hz: float


def _agent_and_env(name: str, split: str) -> tuple[Any, Any]:
    """The agent and env of an evaluation row, built as ``evaluate`` builds them."""
    from prosthesis_grasp._registration import latest_version
    from prosthesis_grasp.training.config import load_config
    from prosthesis_grasp.training.evaluation import BASELINE_CONFIG
    from prosthesis_grasp.training.vec import make_single_env

    if name == "shipped":
        import torch

        from prosthesis_grasp.policies.loading import load_policy

        agent: Any = load_policy()
        config = load_config(agent.config_file)
        config = config.replace(env_id=latest_version(config.env_id))
        torch.set_num_threads(config.torch_threads)
    else:
        config = load_config(BASELINE_CONFIG, env_id=None)
    env = make_single_env(config.env_id, {**config.env_kwargs, **DEMO_ENV, "split": split})
    if name != "shipped":
        from prosthesis_grasp.policies.baselines import make_baseline

        agent = make_baseline(name, env)
    return agent, env


#: Signs of a box's 8 corners.
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


def _tracked_points(base: Any) -> NDArray[np.float64]:
    """World points (m) the scene view must keep in frame: the origins of the hand's links,
    its grasp site, fingertips and wrist camera, and the corners of the object's collision
    geoms' boxes (a long object lying down reaches far beyond its centre)."""
    scene, data = base.scene, base.data
    model = scene.model
    bodies = [model.body(name).id for name in scene.hand_bodies]
    grasp = model.site(scene.prefix + base.spec_hand.grasp_site.name).id
    geoms = np.asarray(scene.object_geoms)
    box = model.geom_aabb[geoms]  # centre and half sizes in each geom's frame
    local = box[:, None, :3] + _CORNERS[None] * box[:, None, 3:]
    rot = data.geom_xmat[geoms].reshape(-1, 3, 3)
    corners = data.geom_xpos[geoms][:, None] + np.einsum("kij,knj->kni", rot, local)
    return np.concatenate(
        [
            data.xpos[bodies],
            data.site_xpos[[grasp, *scene.tip_sites]],
            data.cam_xpos[[base.pipeline.camera_id]],
            corners.reshape(-1, 3),
        ]
    )


def record_panel(
    name: str,
    split: str,
    reset_seed: int,
    expected_outcome: str | None = None,
    *,
    obj: str | None = None,
    max_steps: int = 10_000,
) -> EpisodePanel:
    """Replay one evaluation episode of agent ``name`` and draw it as panel frames.

    The episode runs as ``evaluate`` ran it (same env settings, ``reset(seed=reset_seed,
    options={"object": obj})``, deterministic actions); its states are kept, then drawn from a
    camera framing every tracked point of the whole episode (:func:`frame_camera`). A replay
    whose outcome differs from ``expected_outcome`` is logged as a warning.

    Raises:
        DataFormatError: the episode does not end within ``max_steps``.
    """

    from prosthesis_grasp.envs.wrappers import depth_to_rgb
    from prosthesis_grasp.errors import DataFormatError

    agent, env = _agent_and_env(name, split)
    try:
        base = env.unwrapped
        obs, _ = env.reset(seed=reset_seed, options=None if obj is None else {"object": obj})
        env.action_space.seed(reset_seed)
        model = base.scene.model
        pipeline = base.pipeline
        states: list[tuple[NDArray[np.float64], ...]] = []
        depths: list[NDArray[np.float64]] = []
        clouds: list[NDArray[np.float64]] = []
        tracked: list[NDArray[np.float64]] = []
        cell = (SCENE_SIZE[0] // 2, SCENE_SIZE[0] * 3 // 8)

        def keep(obs: dict[str, Any]) -> None:
            data = base.data
            states.append((data.qpos.copy(), data.mocap_pos.copy(), data.mocap_quat.copy()))
            depths.append(pipeline.render_depth(data).copy())
            pos, rot = pipeline.hand_pose(data)
            cloud = np.array(obs["points"], dtype=np.float64)
            if pipeline.config.frame == "hand":
                cloud[:, :3] = pos + cloud[:, :3] @ rot.T
            clouds.append(cloud)
            tracked.append(_tracked_points(base))

        keep(obs)
        info: dict[str, Any] = {}
        for _ in range(max_steps):
            action, _ = agent.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            keep(obs)
            if terminated or truncated:
                break
        else:
            raise DataFormatError(
                f"the episode reset with seed {reset_seed} did not end within {max_steps} steps"
            )
        outcome, obj = str(info["outcome"]), str(info["object"])
        control_hz = float(base.metadata["render_fps"])
    finally:
        env.close()
    if expected_outcome is not None and outcome != expected_outcome:
        logger.warning(
            "video: the replay of %s's episode (seed %d) ended %s, its evaluation %s",
            name,
            reset_seed,
            outcome,
            expected_outcome,
        )
    points = np.concatenate(tracked)
    camera = frame_camera(points, float(model.vis.global_.fovy))
    # The cloud in the same direction, orthographic, fixed over the episode so it does not jump.
    center, half_extent = view_box(points, cell[0] / cell[1])
    # Grey levels over the depths this episode saw (the sensor's 3-4 m range would leave the
    # few tens of cm in front of the hand nearly white).
    seen = np.concatenate([d[d > 0.0] for d in depths])
    far = 1.1 * float(np.percentile(seen, 99)) if len(seen) else pipeline.config.camera.far
    title = f"{outcome.replace('_', ' ').upper()}: {name} on {obj} ({split} objects)"
    view = SceneView(model, camera)
    frames = []
    try:
        for state, depth, cloud in zip(states, depths, clouds, strict=True):
            picture = cloud_image(cloud, center, half_extent, cell)
            depth_rgb = depth_to_rgb(depth, cell[1], far=far)
            frames.append(
                compose_panel(title, outcome == "success", view.render(*state), depth_rgb, picture)
            )
    finally:
        view.close()
    return EpisodePanel(frames=frames, outcome=outcome, object=obj, control_hz=control_hz)


def _write_video(path: Path, panels: Sequence[EpisodePanel]) -> Path:
    """Write the panels side by side as ``path`` at :data:`VIDEO_SPEED`."""
    fps = VIDEO_SPEED * panels[0].control_hz
    return write_gif(path, compose_video([p.frames for p in panels]), fps, hold_s=VIDEO_HOLD_S)


# ------------------------------------------------------------------------------ the demo
def run_demo(
    out: Path,
    *,
    episodes: int = DEMO_EPISODES,
    seeds: int = DEMO_SEEDS,
    video: bool = True,
    workers: int = DEMO_WORKERS,
    objects: Mapping[str, Sequence[str]] | None = None,
) -> list[Path]:
    """Write the demo's outputs into ``out``; return the main files' paths (the presets
    picture, ``REPORT.md``, then ``episode.gif`` with ``video``).

    Args:
        out: the output folder.
        episodes: target episodes per split and agent (rounded up to a whole number per object).
        seeds: seed groups of the plan.
        video: write ``episode.gif``.
        workers: worker processes.
        objects: per split (``seen`` / ``unseen``), the objects of its plan (default: all of
            the split's); a quick run on a few objects.

    Raises:
        ConfigError: ``workers`` is not a positive integer.
    """
    from tqdm import tqdm
    from tqdm.contrib.logging import logging_redirect_tqdm

    from prosthesis_grasp.errors import ConfigError
    from prosthesis_grasp.hands import mia_right
    from prosthesis_grasp.hands.render import save_preset_grid
    from prosthesis_grasp.policies.loading import PolicyNotFoundError, shipped_policy_dir
    from prosthesis_grasp.training.evaluation import compare_records
    from prosthesis_grasp.training.report import COMPARE_HEADER, comparison_rows, markdown_table

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be a positive integer; got {workers!r}")
    out.mkdir(parents=True, exist_ok=True)
    written = [save_preset_grid(mia_right(), out / "mia_presets.png")]
    agents: list[str] = []
    try:
        shipped_policy_dir()
        agents.append("shipped")
    except PolicyNotFoundError as exc:
        logger.warning("%s; evaluating the scripted baselines only", exc)
    agents += ["rule_based", "close_at_goal"]
    jobs = [(name, split) for name in agents for split in ("seen", "unseen")]
    rows: dict[tuple[str, str], list[str]] = {}
    episodes_of: dict[tuple[str, str], list[EpisodeRecord]] = {}
    video_jobs: list[tuple[str, EpisodeRecord, Future[EpisodePanel]]] = []
    # Spawned workers: each process imports MuJoCo and creates its renderers itself (a forked
    # GL context is not usable).
    context = multiprocessing.get_context("spawn")
    with (
        ProcessPoolExecutor(
            max_workers=min(workers, len(jobs)), mp_context=context, initializer=_init_worker
        ) as pool,
        logging_redirect_tqdm(),
        tqdm(
            total=len(jobs) * episodes * seeds,
            unit="episode",
            desc="demo",
            disable=None,  # off when not a terminal
        ) as bar,
    ):
        futures = {
            job: pool.submit(
                _evaluate_row,
                out,
                job[0],
                job[1],
                episodes,
                seeds,
                None if objects is None else list(objects[job[1]]),
            )
            for job in jobs
        }
        first: list[tuple[str, EpisodeRecord]] = []
        for name, split in jobs:
            summary, records = futures[(name, split)].result()
            episodes_of[(name, split)] = records
            rows[(name, split)] = _row(name, split, summary)
            bar.update(len(records))
            logger.info("%s", " | ".join(rows[(name, split)]))
            if name == agents[0]:
                first += [(split, r) for r in records]
            if video and name == agents[0] and split == "unseen":
                # The first agent's rows are done: replay its chosen episodes in the workers
                # while the other rows finish.
                for s, r in choose_episodes(first):
                    future = pool.submit(
                        record_panel, name, s, r.reset_seed, r.outcome, obj=r.object
                    )
                    video_jobs.append((s, r, future))
        panels = [job.result() for *_, job in video_jobs]
    table = "\n".join(markdown_table(TABLE_HEADER, [rows[job] for job in jobs]))
    # The first agent against each other one, split by split, on the same episodes.
    paired = []
    for other in agents[1:]:
        for split in ("seen", "unseen"):
            comparison = compare_records(
                episodes_of[(agents[0], split)], episodes_of[(other, split)]
            )
            paired += comparison_rows((agents[0], other), split, comparison)
            logger.info("%s", " | ".join(paired[-1]))
    paired_table = "\n".join(markdown_table(COMPARE_HEADER, paired))
    report = out / "REPORT.md"
    report.write_text(
        "# prosthesis-grasp demo\n\nEMG trigger: simulated user, autonomous mode. Evaluation "
        f"protocol v2: every agent meets the same episodes, a target of {episodes} per split "
        f"and seed group rounded up to a whole number per object, {seeds} seed group(s); "
        f"command: `prosthesis-grasp demo --episodes {episodes} --seeds {seeds}`, the same "
        f"episodes as `prosthesis-grasp eval --split SPLIT --episodes {episodes} --seeds "
        f"{seeds} --emg simulated`. Success: the pooled rate with its Wilson 95 % interval and "
        "the mean of the per-object rates with its bootstrap 95 % interval over objects.\n\n"
        f"{table}\n\n## Paired comparisons\n\nA's success rate minus B's on the same "
        "episodes: Newcombe's interval for paired proportions and McNemar's exact p (a tie "
        f"when the interval contains 0).\n\n{paired_table}\n"
    )
    logger.info("wrote %s", report)
    written.append(report)
    if video and panels:
        gif = _write_video(out / "episode.gif", panels)
        for (split, record, _), panel in zip(video_jobs, panels, strict=True):
            logger.info(
                "video: %s on %s (%s, reset seed %d): %s",
                agents[0],
                panel.object,
                split,
                record.reset_seed,
                panel.outcome,
            )
        logger.info("wrote %s", gif)
        written.append(gif)
    return written


def _handler(args: argparse.Namespace) -> int:
    # The demo's progress and notes are log records at INFO, shown as bare lines on stderr.
    with log_to_stderr(logging.INFO):
        written = run_demo(
            args.out,
            episodes=args.episodes,
            seeds=args.seeds,
            video=args.video,
            workers=args.workers,
        )
    report = next(p for p in written if p.name == "REPORT.md")
    lines = report.read_text().splitlines()
    tables = [
        line if line.startswith("|") else "" for line in lines if line.startswith(("|", "## "))
    ]
    print("\n".join(tables).strip())
    print("\n".join(f"wrote {p}" for p in written))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``demo``."""
    parser = subparsers.add_parser("demo", help="run the main demo on its defaults")
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    parser.add_argument(
        "--episodes",
        type=int,
        default=DEMO_EPISODES,
        help="target episodes per split and agent, rounded up to a whole number per object",
    )
    parser.add_argument("--seeds", type=int, default=DEMO_SEEDS, help="seed groups of the plan")
    parser.add_argument(
        "--workers", type=int, default=DEMO_WORKERS, help="evaluation worker processes"
    )
    parser.add_argument(
        "--video",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="replay a success and a failure side by side as episode.gif",
    )
    parser.set_defaults(handler=_handler)
