"""Datasheet measurements on a hand model: closing time per preset and cylindrical grip force.

These are the experiments behind the figures in ``models/mia_hand/README.md`` and the physics
tests: each simulates the compiled model (servos, couplings, contacts), nothing is computed from
the spec alone except the prediction it is compared with.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from prosthesis_grasp.errors import ModelError
from prosthesis_grasp.hands.motors import MotorModel
from prosthesis_grasp.hands.scene import hand_scene
from prosthesis_grasp.hands.spec import HandSpec
from prosthesis_grasp.transforms import Pose

__all__ = ["GripMeasurement", "closing_time", "grip_force"]

#: A joint counts as arrived within this angle of its target (rad, about 1.1 deg).
ARRIVAL_TOLERANCE = 0.02


def closing_time(spec: HandSpec, preset: str, *, horizon_s: float = 2.0) -> tuple[float, float]:
    """Simulate open -> ``preset`` on an empty hand.

    Returns:
        (measured, predicted): the first time (s) at which every joint is within
        :data:`ARRIVAL_TOLERANCE` of its target, and the time the motors' speed limits predict,
        ``max_i |target_i - open_i| / max_speed_i``.
    """
    scene = hand_scene(spec, free_floating=False, floor=False)
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    motors.reset("open")
    goal = motors.preset_positions(preset)
    predicted = float(np.max(np.abs(goal - motors.positions) / [m.max_speed for m in spec.motors]))
    targets = motors.joint_targets(goal)
    addresses = [model.joint(scene.prefix + name).qposadr[0] for name in targets]
    wanted = np.array(list(targets.values()))
    motors.set_preset(preset)
    dt = model.opt.timestep
    for step in range(round(horizon_s / dt)):
        motors.step(dt)
        data.ctrl[:] = motors.servo_targets()
        mujoco.mj_step(model, data)
        if np.all(np.abs(data.qpos[addresses] - wanted) < ARRIVAL_TOLERANCE):
            return (step + 1) * dt, predicted
    return float("inf"), predicted


@dataclass(frozen=True)
class GripMeasurement:
    """Contact forces of a grasp on a fixed cylinder.

    Attributes:
        grip_force: the force a free grip dynamometer between thumb and fingers would read (N):
            in equilibrium both sides press equally, so the weaker side bounds it,
            ``min(thumb, all other groups + palm)``. (The fixed probe here takes the imbalance.)
        by_group: normal force magnitude (N) summed per finger group, plus ``palm``.
        diameter: cylinder diameter (m).
    """

    grip_force: float
    by_group: dict[str, float]
    diameter: float


def grip_force(
    spec: HandSpec,
    preset: str = "cylindrical",
    *,
    diameter: float = 0.065,
    length: float = 0.2,
    close_s: float = 1.0,
    distal_offset: float = -0.02,
    radial_offset: float = -0.02,
) -> GripMeasurement:
    """Close ``preset`` on a fixed cylinder and measure the contact forces.

    The cylinder's axis runs along the palm's x axis (parallel to the finger flexion axes), its
    surface 3 mm off the palm along the palm normal and its centre shifted from the grasp site
    by ``distal_offset`` (m, along +y, towards the fingertips) and ``radial_offset`` (m, along
    +x, towards the thumb). The defaults put it 4 cm distal of the Mia's palm face centre,
    where thumb and fingers meet around it in a power grasp; it touches nothing while the hand
    is open. The hand is fixed with its root frame at
    the world origin, so palm and world coordinates agree.
    """
    scene = hand_scene(spec, pose=Pose(), free_floating=False, floor=False)
    site = spec.grasp_site.pose
    normal = site.rotation[:, 2]
    centre = (
        site.pos + normal * (diameter / 2 + 0.003) + np.array([radial_offset, distal_offset, 0.0])
    )
    # Cylinder z axis along palm x: rotate 90 deg about palm y.
    axis_pose = Pose(centre, (np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0))
    cylinder = scene.arena.worldbody.add(
        "body", name="probe", pos=tuple(axis_pose.pos), quat=tuple(axis_pose.quat)
    )
    cylinder.add(
        "geom",
        name="probe",
        type="cylinder",
        size=(diameter / 2, length / 2),
        condim=4,
        friction=(1.0, 0.02, 0.0002),
        rgba=(0.8, 0.4, 0.2, 1.0),
    )
    model = scene.compile()
    data = mujoco.MjData(model)
    motors = MotorModel(spec)
    motors.reset("open")
    mujoco.mj_forward(model, data)
    probe = model.geom("probe").id
    touching = [
        i for i in range(data.ncon) if probe in (data.contact[i].geom1, data.contact[i].geom2)
    ]
    if touching:
        raise ModelError(
            f"the {diameter * 1000:.0f} mm probe touches the open hand of {spec.name!r}; "
            "move it with distal_offset"
        )
    motors.set_preset(preset)
    for _ in range(round(close_s / model.opt.timestep)):
        motors.step(model.opt.timestep)
        data.ctrl[:] = motors.servo_targets()
        mujoco.mj_step(model, data)
    group_of_body = {
        model.body(scene.prefix + link).id: group
        for group, links in spec.finger_links.items()
        for link in links
    }
    by_group = {group: 0.0 for group in (*spec.finger_links, "palm")}
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        if probe not in (contact.geom1, contact.geom2):
            continue
        other = contact.geom2 if contact.geom1 == probe else contact.geom1
        mujoco.mj_contactForce(model, data, i, wrench)
        normal_force = float(abs(wrench[0]))
        group = group_of_body.get(int(model.geom_bodyid[other]), "palm")
        by_group[group] += normal_force
    thumb_side = by_group.get("thumb", 0.0)
    finger_side = sum(v for k, v in by_group.items() if k != "thumb")
    return GripMeasurement(
        float(min(thumb_side, finger_side)), {k: float(v) for k, v in by_group.items()}, diameter
    )
