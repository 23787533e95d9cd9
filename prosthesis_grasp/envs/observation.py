"""The agent's observation: the fused point cloud, proprioception, the task vector, images.

:class:`ObservationBuilder` owns the observation space and builds each step's observation
from an :class:`ObservationFrame` (the step's scene, data, perception pipeline, contacts, time
and trigger state). Further keys (a privileged observation, say) are :class:`ObservationPart`
objects given to the builder: each adds its key to the space and its value to every
observation, without changes to the environment.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple, Protocol

import mujoco
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.envs.contacts import Contacts
from prosthesis_grasp.envs.contract import ObservationContract
from prosthesis_grasp.envs.scene import TABLE_HEIGHT, CompiledScene
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hands import MotorModel
from prosthesis_grasp.perception import (
    CameraSpec,
    NoiseConfig,
    PerceptionConfig,
    PerceptionPipeline,
)

__all__ = [
    "TRIGGER_STATES",
    "ObservationBuilder",
    "ObservationFrame",
    "ObservationPart",
    "SceneCamera",
    "perception_config",
]

#: Trigger states in the observation's one-hot, in TriggerState order.
TRIGGER_STATES = tuple(TriggerState)
#: The scene camera's image size (px, height x width).
_RGB_SHAPE = (480, 640)


def perception_config(
    camera: CameraSpec,
    n_points: int,
    n_imagined: int,
    memory_frames: int,
    mount_translation: float,
    mount_rotation: float,
) -> PerceptionConfig:
    """The environment's perception: ``camera`` on the wrist, ``n_points`` observed and
    ``n_imagined`` imagined points over ``memory_frames`` frames, the camera mount's
    per-episode error sigmas (m, rad)."""
    return PerceptionConfig(
        camera=camera,
        n_observed=n_points,
        n_imagined=n_imagined,
        memory_frames=memory_frames,
        table_height=TABLE_HEIGHT,
        # 15 mm: the PicoFlexx's depth noise (2 % at 1 m, growing with distance) lifts table
        # points above a 5 mm margin; 0.6 m: beyond the dome's 0.55 m nothing matters.
        table_margin=0.015,
        workspace_radius=0.6,
        # Measured in this scene (bench/env.py, 64 x 48): the GL render takes 0.7-1.9 ms per
        # frame against 1.9-4.2 ms for mj_multiRay, whose cost grows with the objects'
        # visual mesh triangles (1,500-2,500 here); both agree within 2 mm.
        backend="gl",
        noise=NoiseConfig(mount_translation=mount_translation, mount_rotation=mount_rotation),
    )


class SceneCamera:
    """The scene camera's RGB image (480 x 640 x 3), one renderer kept per model."""

    def __init__(self) -> None:
        self._renderer: mujoco.Renderer | None = None
        self._model: mujoco.MjModel | None = None

    def render(self, model: mujoco.MjModel, data: mujoco.MjData) -> NDArray[np.uint8]:
        """The scene camera's image of ``data``."""
        if self._renderer is None or self._model is not model:
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = mujoco.Renderer(model, height=_RGB_SHAPE[0], width=_RGB_SHAPE[1])
            self._model = model
        self._renderer.update_scene(data, camera="scene")
        return self._renderer.render().copy()

    def close(self) -> None:
        """Release the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
            self._model = None


class ObservationFrame(NamedTuple):
    """What one step's observation is made from.

    Attributes:
        scene: the episode's compiled scene.
        data: the simulation state after the step.
        pipeline: the scene's perception pipeline.
        contacts: the step's contacts.
        time: episode time (s).
        t_goal: time (s) the approach reaches its goal.
        trigger_state: the EMG trigger's state (``engaged`` without EMG).
        rng: the episode's generator (observation noise).
        precision_grip: whether the user selected a precision grip this episode (``env.grip``).
    """

    scene: CompiledScene
    data: mujoco.MjData
    pipeline: PerceptionPipeline
    contacts: Contacts
    time: float
    t_goal: float
    trigger_state: TriggerState
    rng: np.random.Generator
    precision_grip: bool = False


class ObservationPart(Protocol):
    """A further observation key: its space, and its value in each step's frame."""

    key: str
    space: spaces.Space[Any]

    def observe(self, frame: ObservationFrame) -> NDArray[Any]:
        """The key's value for ``frame``."""
        ...


class ObservationBuilder:
    """The observation space and each step's observation (``docs/DESIGN.md``, MiaGraspEnv's
    Observation Space).

    The space of ``points``, ``proprio`` and ``task`` and their formulas are the
    :class:`~prosthesis_grasp.envs.contract.ObservationContract`'s (``contract``); the builder
    reads the simulation into them and adds the noise, the images and the parts.

    Arguments:
        motors: the hand's motors (their set-points sign the index motor's position).
        n_points: observed points of the cloud.
        n_imagined: imagined (hand model) points of the cloud.
        obs_noise: Gaussian sigma as a fraction of the range (points: of 10 cm; proprio: of
            its [-1, 1] range).
        images: scene camera for the ``depth`` and ``rgb`` keys; ``None`` for none.
        render_size: the depth image's (width, height) px.
        parts: further keys.
        cloud: whether the observation holds the fused cloud (``points``); without it nothing
            is rendered (a privileged teacher's observation, :mod:`.privileged`).
        contract: the observation contract (default: the hand's, with these point counts, at
            20 Hz).

    Raises:
        ConfigError: a part's key that the observation already has, or a contract of other
            point counts or motors.
    """

    def __init__(
        self,
        motors: MotorModel,
        n_points: int,
        n_imagined: int,
        obs_noise: float,
        images: SceneCamera | None,
        render_size: tuple[int, int],
        parts: Sequence[ObservationPart] = (),
        *,
        cloud: bool = True,
        contract: ObservationContract | None = None,
    ) -> None:
        if not cloud and images is not None:
            raise ConfigError(
                "an observation without the fused cloud renders nothing; it cannot hold the "
                "depth and rgb images (obs_images)"
            )
        self.motors = motors
        self.obs_noise = obs_noise
        self.images = images
        self.parts = tuple(parts)
        self.cloud = cloud
        spec = motors.spec
        if contract is None:
            contract = ObservationContract.for_env(spec, n_points, n_imagined, 20.0)
        elif (contract.n_observed, contract.n_imagined, contract.motor_names) != (
            n_points,
            n_imagined,
            spec.motor_names,
        ):
            raise ConfigError(
                f"the observation contract ({contract.n_observed} observed + "
                f"{contract.n_imagined} imagined points, motors {', '.join(contract.motor_names)})"
                f" is not the builder's ({n_points} + {n_imagined}, motors "
                f"{', '.join(spec.motor_names)})"
            )
        #: The observation's one definition: the space of its keys and their formulas.
        self.contract = contract
        # Which motors are signed (the index motor), for proprio().
        self._signed = [low < 0.0 for low, _ in contract.motor_ranges]
        keys: dict[str, spaces.Space[Any]] = dict(contract.space().spaces)
        if not cloud:
            del keys["points"]
        if images is not None:
            w, h = render_size
            keys["depth"] = spaces.Box(0.0, np.inf, (h, w), dtype=np.float32)
            keys["rgb"] = spaces.Box(0, 255, (*_RGB_SHAPE, 3), dtype=np.uint8)
        for part in self.parts:
            if part.key in keys:
                raise ConfigError(
                    f"observation part key {part.key!r} is taken; the observation has: "
                    f"{', '.join(keys)}"
                )
            keys[part.key] = part.space
        self.space = spaces.Dict(keys)

    def observe(self, frame: ObservationFrame) -> dict[str, NDArray[Any]]:
        """The observation of ``frame``."""
        scene, data, pipeline = frame.scene, frame.data, frame.pipeline
        points = pipeline.observe(scene.model, data) if self.cloud else None
        proprio = np.array(self.proprio(scene, data))
        task = self.contract.task(frame.time, frame.t_goal, frame.trigger_state)
        if self.obs_noise > 0.0:
            rng = frame.rng
            if points is not None:
                points = points.copy()
                points[:, :3] += rng.normal(0.0, self.obs_noise * 0.1, points[:, :3].shape)
            proprio = np.clip(
                proprio + rng.normal(0.0, 2.0 * self.obs_noise, proprio.shape), -1.0, 1.0
            )
        obs: dict[str, NDArray[Any]] = {}
        if points is not None:
            obs["points"] = points.astype(np.float32, copy=False)
        obs["proprio"] = proprio.astype(np.float32)
        obs["task"] = task
        if self.images is not None:
            obs["depth"] = pipeline.render_depth(data).astype(np.float32)
            obs["rgb"] = self.images.render(scene.model, data)
        for part in self.parts:
            obs[part.key] = part.observe(frame)
        return obs

    def proprio(self, scene: CompiledScene, data: mujoco.MjData) -> list[float]:
        """The contract's proprioception (float64 values in a list,
        :meth:`~prosthesis_grasp.envs.contract.ObservationContract.proprio_values`) of the
        motors in ``data``: each motor's primary joint position, signed as its motor, and
        velocity."""
        joint_q = data.qpos[scene.motor_joint_qpos].tolist()
        joint_v = data.qvel[scene.motor_joint_dof].tolist()
        motor_q = self.motors.positions.tolist()
        signed = self._signed
        positions = []
        for i, q in enumerate(joint_q):
            if signed[i]:
                # The index motor's sign is not in its joint (the finger flexes by |q|): take it
                # from the motor set-point, as the real hand's encoder reports the signed motor
                # position.
                q = (-1.0 if motor_q[i] < 0.0 else 1.0) * abs(q)
            positions.append(q)
        return self.contract.proprio_values(positions, joint_v)
