"""The privileged observation: the simulator's state that a teacher policy learns from.

A privileged teacher (the teacher-student scheme of Chen et al., "Learning by cheating", CoRL
2019, used for dexterous grasping by Chen et al., "A system for general in-hand object
re-orientation", CoRL 2021) is trained on state no real sensor gives, without rendering, and is
then distilled into the point-cloud student. :class:`PrivilegedState` is its observation key
(``privileged``), an :class:`~prosthesis_grasp.envs.observation.ObservationPart`; the env's
``observation="privileged"`` puts it in place of the fused cloud and renders nothing.

Its vector, every quantity in the hand frame (the fused cloud's frame: the hand's root body),
in metres, radians and seconds:

- 0-2: the centre of the object's bounding box (below);
- 3-8: the object's orientation, the first two columns of its rotation matrix (a continuous
  6-D rotation, Zhou et al., CVPR 2019);
- 9-11: the half extents of that box along the object's own axes (the bounding box of its
  collision geoms);
- 12-14: the object's linear velocity (at its centre of mass, m/s);
- 15-17: the object's angular velocity (rad/s);
- 18-21: contact flags, thumb, index, MRL and palm on the object;
- 22-24: the motors' position targets, normalised to [-1, 1] over each motor's range;
- 25-27: the motors' tracking errors: the angle each motor drives its primary joint to minus
  the joint's angle (a finger the object blocks lags its motor), as fractions of the motor's
  range;
- 28: 1 when the user selected a precision grip this episode (``approach="v2_grip"``; a
  prosthesis controller knows its user's grip pattern), else 0.

The approach's phase and the time to the goal are in the ``task`` key, the joints' positions
and velocities in ``proprio``, both kept beside it.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from prosthesis_grasp.envs.observation import ObservationFrame
from prosthesis_grasp.hands import MotorModel

__all__ = ["MOTOR_TARGETS", "PRIVILEGED_KEY", "PRIVILEGED_SIZE", "PrivilegedState"]

#: The observation key.
PRIVILEGED_KEY = "privileged"
#: Finger groups in the contact flags' order (the palm follows).
_GROUPS = ("thumb", "index", "mrl")
#: Length of the vector (the list in the module docstring).
PRIVILEGED_SIZE = 3 + 6 + 3 + 3 + 3 + len(_GROUPS) + 1 + 3 + 3 + 1
#: Where the motors' normalised position targets sit in the vector (22-24 in that list).
MOTOR_TARGETS = slice(3 + 6 + 3 + 3 + 3 + len(_GROUPS) + 1, 3 + 6 + 3 + 3 + 3 + len(_GROUPS) + 4)
#: The unit box's eight corners (signs of the half extents).
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


class PrivilegedState:
    """The ``privileged`` observation key (its layout is in the module docstring).

    Arguments:
        motors: the hand's motors (targets and set-points; ranges normalise them).

    The hand frame is the scene's first hand body (``CompiledScene.hand_bodies[0]``), the
    frame the perception pipeline expresses the fused cloud in.
    """

    key: str = PRIVILEGED_KEY
    space: spaces.Space[Any]

    def __init__(self, motors: MotorModel) -> None:
        self.motors = motors
        low = np.array([m.range[0] for m in motors.spec.motors])
        high = np.array([m.range[1] for m in motors.spec.motors])
        self._centre, self._half_range = (high + low) / 2.0, (high - low) / 2.0
        self._span = high - low
        spec = motors.spec
        self._primary = [spec.primary_joint(name) for name in spec.motor_names]
        self.space = spaces.Box(-np.inf, np.inf, (PRIVILEGED_SIZE,), dtype=np.float32)
        # Per compiled model (by id, with the model to tell a reused id): the hand body's id and
        # the object's bounding box (centre, half extents) in its own frame, fixed for a rigid
        # object at one scale.
        self._per_model: dict[
            int, tuple[mujoco.MjModel, int, NDArray[np.float64], NDArray[np.float64]]
        ] = {}

    def observe(self, frame: ObservationFrame) -> NDArray[np.float32]:
        """The vector of ``frame``'s state."""
        scene, data = frame.scene, frame.data
        hand, box_centre, half_extents = self._model_constants(scene, data)
        body = scene.object_body
        hand_rot = data.xmat[hand].reshape(3, 3)
        object_rot = data.xmat[body].reshape(3, 3)
        centre = data.xpos[body] + object_rot @ box_centre
        position = hand_rot.T @ (centre - data.xpos[hand])
        rotation = hand_rot.T @ object_rot
        velocity = data.cvel[body]  # [angular, linear], the linear at the object's centre of mass
        contacts = frame.contacts
        flags = [float(group in contacts.groups) for group in _GROUPS] + [float(contacts.palm)]
        targets = self.motors.targets
        driven_to = self.motors.joint_targets()
        tracking = (
            np.array([driven_to[j] for j in self._primary]) - data.qpos[scene.motor_joint_qpos]
        )
        return np.concatenate(
            [
                position,
                rotation[:, 0],
                rotation[:, 1],
                half_extents,
                hand_rot.T @ velocity[3:],
                hand_rot.T @ velocity[:3],
                flags,
                (targets - self._centre) / self._half_range,
                tracking / self._span,
                [float(frame.precision_grip)],
            ]
        ).astype(np.float32)

    def _model_constants(
        self, scene: Any, data: mujoco.MjData
    ) -> tuple[int, NDArray[np.float64], NDArray[np.float64]]:
        model = scene.model
        cached = self._per_model.get(id(model))
        if cached is not None and cached[0] is model:
            return cached[1], cached[2], cached[3]
        hand = int(model.body(scene.hand_bodies[0]).id)
        centre, half = _object_box(model, data, scene.object_body, scene.object_geoms)
        self._per_model[id(model)] = (model, hand, centre, half)
        return hand, centre, half


def _object_box(
    model: mujoco.MjModel, data: mujoco.MjData, body: int, geoms: Any
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Centre and half extents (m), in the object's body frame, of the bounding box of its
    collision geoms' own bounding boxes (MuJoCo's ``geom_aabb``: centre and half sizes in each
    geom's frame), from the current state's poses (the geoms are rigid on the object)."""
    rot = data.xmat[body].reshape(3, 3)
    origin = data.xpos[body]
    corners = []
    for geom in np.asarray(geoms, dtype=int).tolist():
        centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
        local = centre + _CORNERS * half
        world = data.geom_xpos[geom] + local @ data.geom_xmat[geom].reshape(3, 3).T
        corners.append((world - origin) @ rot)
    points = np.concatenate(corners)
    low, high = points.min(axis=0), points.max(axis=0)
    return (low + high) / 2.0, (high - low) / 2.0
