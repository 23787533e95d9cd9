"""A :class:`~prosthesis_grasp.hardware.sim_hand.HandPlant` backed by the project's MuJoCo Mia
model: a fixed hand beside a table, an optional catalog object, physics stepped in real time.

Scene (world frame, m): a table top at ``z = TABLE_TOP_Z``; the hand fixed with its thumb up
(palm ``+x`` = world ``+z``), fingers along world ``+x`` and the palm facing world ``+y``; the
object's frame (its base) at the world ``x, y`` origin on the table. The hand is placed so that
the object stands in its grasp: the object's axis runs along the palm's ``x`` axis, its surface
``clearance_m`` off the palm and its centre ``distal_offset_m`` beyond the grasp site towards the
fingertips and ``radial_offset_m`` towards the thumb (as
:func:`prosthesis_grasp.hands.measure.grip_force` places its probe: 2 cm proximal and 2 cm
towards the little finger of the grasp site, where thumb and fingers close around a cylinder).
A placement whose open hand enters the table is refused (ConfigError).

Placements: ``table`` (the object on a free joint, standing on the table) or ``held`` (on a free
joint and a soft weld to a mocap body, as if a person held it; the mocap can bring the object in
from ``handover_start_m`` over ``handover_duration_s``).

``table`` does not hold a preset grasp: the catalog cylinders weigh about 0.3 kg, and the index
motor, which also turns the thumb into opposition, brings thumb and index onto the object
0.1 s into a cylindrical closure with about 55 N each while the MRL is still on its way; the free
cylinder tips (8 deg after 50 ms, about 40 deg at rest) and pushes the thumb back past its open
pose. Measured with the elliptic cones (impratio 10): object placements 2 cm proximal to 4 cm
distal, 3 and 15 mm clearance, grasp heights 7 and 9 cm, all motors at speed 30 or 90, the MRL
closing first: at best (2 cm distal) a 10-12 deg tilt with the thumb off the object. The hand is
fixed in this scene; a person would steady the object with the approach. Use ``held``.

Firmware units <-> the model: position targets (motor units) go through the published
transmissions (:func:`~prosthesis_grasp.hardware.transmission.units_to_rad`) to motor angles,
which a :class:`~prosthesis_grasp.hands.MotorModel` moves at its speed limits and maps through
the couplings to the servos. Positions and speeds are read from the joints (the index's sign is
the sign of its motor set-point), currents from the actuator forces, strain gauges from the
contact forces on each finger group.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import as_array, check_choice, check_positive, check_range
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.hardware.sim_hand import HandPlant
from prosthesis_grasp.hardware.transmission import (
    MAX_SPEED_UNITS,
    MOTOR_NAMES,
    POSITION_LIMITS_UNITS,
    motor_index,
    rad_s_to_speed_units,
    rad_to_units,
    units_to_rad,
)
from prosthesis_grasp.trajectories.timing import phase
from prosthesis_grasp.transforms import Pose, matrix_to_quat

__all__ = [
    "HAND_ROTATION",
    "PLACEMENTS",
    "TABLE_TOP_Z",
    "MujocoHandPlant",
    "MujocoPlantConfig",
]

#: Height of the table top above the floor, m (a common table height; the simulator's choice).
TABLE_TOP_Z = 0.75
#: Half extents of the table top, m (the simulator's choice).
TABLE_HALF_SIZE = (0.3, 0.3, 0.02)
#: Hand orientation (palm frame -> world): palm x (thumb side) up, fingers along world +x, palm
#: normal along world +y.
HAND_ROTATION: NDArray[np.float64] = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
HAND_ROTATION.flags.writeable = False
#: Object placements.
PLACEMENTS = ("table", "held")
#: Weld time constant and damping ratio of a held object (s, -): soft enough that the fingers
#: push it, stiff enough to carry it (the simulator's choice, twice the hand weld's 10 ms).
HOLD_SOLREF = (0.02, 1.0)
#: The index motor's set-point below which its sign counts as negative (opposed thumb), rad.
_SIGN_EPS = 1e-9


@dataclass(frozen=True)
class MujocoPlantConfig:
    """Settings of :class:`MujocoHandPlant`.

    Attributes:
        hand: a shipped hand (``mia_right`` or ``mia_left``).
        object_name: a catalog object (``cylinder_03``, ``can_00``, ...) or ``None`` for none.
        placement: ``table`` or ``held`` (module docstring).
        grasp_height_m: height of the grasp point (object axis level of the palm's grasp site)
            above the table top, m.
        distal_offset_m: object centre beyond the grasp site towards the fingertips, m.
        radial_offset_m: object centre beyond the grasp site towards the thumb, m.
        clearance_m: gap between the palm and the object's surface, m.
        handover_start_m: for ``held``: where the object starts, world offset from its grasp
            position (m); zeros: already in place.
        handover_delay_s: for ``held``: plant time at which the object starts moving in, s.
        handover_duration_s: for ``held``: time the minimum-jerk hand-over takes, s.
        camera: a perception camera preset added at the hand's ``wrist_camera`` mount
            (``picoflexx``, ``realsense_d415``) or ``None`` for no camera.
        strain_counts_per_n: strain gauge counts per newton (the simulator's own figure, the
            same as :class:`~prosthesis_grasp.hardware.sim_hand.PlantConfig`'s).
        idle_current: current reading of a free motor, firmware units (0-1024).
        catalog_root: catalog folder (default: the shipped catalog).
    """

    hand: str = "mia_right"
    object_name: str | None = "cylinder_03"
    placement: str = "table"
    grasp_height_m: float = 0.07
    distal_offset_m: float = -0.02
    radial_offset_m: float = -0.02
    clearance_m: float = 0.003
    handover_start_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    handover_delay_s: float = 0.5
    handover_duration_s: float = 2.0
    camera: str | None = "picoflexx"
    strain_counts_per_n: float = 50.0
    idle_current: float = 20.0
    catalog_root: Path | None = None

    def __post_init__(self) -> None:
        check_choice("hand", self.hand, ("mia_right", "mia_left"))
        check_choice("placement", self.placement, PLACEMENTS)
        check_range("grasp_height_m", self.grasp_height_m, 0.0, 0.5, unit="m")
        check_range("distal_offset_m", self.distal_offset_m, -0.1, 0.1, unit="m")
        check_range("radial_offset_m", self.radial_offset_m, -0.1, 0.1, unit="m")
        check_range("clearance_m", self.clearance_m, 0.0, 0.05, unit="m")
        start = as_array("handover_start_m", self.handover_start_m, (3,))
        if np.any(start != 0.0) and self.placement != "held":
            raise ConfigError(
                f"a hand-over needs placement 'held'; got placement {self.placement!r} with "
                f"handover_start_m {start.tolist()}"
            )
        check_positive("handover_delay_s", self.handover_delay_s, unit="s", allow_zero=True)
        check_positive("handover_duration_s", self.handover_duration_s, unit="s")
        if self.camera is not None:
            from prosthesis_grasp.perception.camera import CAMERA_PRESETS

            check_choice("camera preset", self.camera, CAMERA_PRESETS)
        check_positive("strain_counts_per_n", self.strain_counts_per_n)
        check_range("idle_current", self.idle_current, 0.0, 1024.0)


class MujocoHandPlant(HandPlant):
    """The MuJoCo Mia hand as a plant of the simulated firmware (thread-safe).

    Args:
        config: the scene and sensor settings.

    Attributes:
        model: the compiled scene.
        data: its state (hold :attr:`lock` while reading it from another thread).
        prefix: the hand's name prefix in the model (``mia_right/``).
        camera_name: the wrist camera's model name, or ``None``.
        hand_bodies: model names of the hand's links (for perception).
        grasp_point_hand: the object's grasp position in the palm frame, m.
        time: simulated time, s.
    """

    def __init__(self, config: MujocoPlantConfig | None = None) -> None:
        from prosthesis_grasp.hands import MotorModel, get_hand, hand_scene

        self.config = cfg = config or MujocoPlantConfig()
        self.spec = spec = get_hand(cfg.hand)
        self.lock = threading.RLock()
        obj = None
        radius = 0.03  # m, the grasp point's depth when there is no object
        if cfg.object_name is not None:
            from prosthesis_grasp.objects import Catalog

            obj = Catalog.load(cfg.catalog_root).get(cfg.object_name)
            lo, hi = np.asarray(obj.metadata.bbox_min), np.asarray(obj.metadata.bbox_max)
            radius = 0.5 * float(max(hi[0] - lo[0], hi[1] - lo[1]))
        site = spec.grasp_site.pose
        self.grasp_point_hand = (
            site.pos
            + site.rotation[:, 2] * (radius + cfg.clearance_m)
            + np.array([cfg.radial_offset_m, cfg.distal_offset_m, 0.0])
        )
        self.object_home = np.array([0.0, 0.0, TABLE_TOP_Z])
        grasp_world = self.object_home + np.array([0.0, 0.0, cfg.grasp_height_m])
        hand_pos = grasp_world - HAND_ROTATION @ self.grasp_point_hand
        scene = hand_scene(
            spec, pose=Pose(hand_pos, matrix_to_quat(HAND_ROTATION)), free_floating=False
        )
        arena = scene.arena
        half = TABLE_HALF_SIZE
        arena.worldbody.add(
            "geom",
            name="table",
            type="box",
            size=half,
            pos=(0.0, 0.0, TABLE_TOP_Z - half[2]),
            rgba=(0.55, 0.45, 0.35, 1.0),
        )
        self.camera_name: str | None = None
        if cfg.camera is not None:
            from prosthesis_grasp.perception.camera import add_camera, camera_preset

            palm = scene.hand.find("body", spec.links[0].name)
            mount = spec.mounts["wrist_camera"]
            add_camera(palm, camera_preset(cfg.camera), mount.pose, name="wrist_camera")
            self.camera_name = f"{scene.prefix}wrist_camera"
        self._object_body: str | None = None
        if obj is not None:
            obj_model = obj.mjcf_model()
            frame = arena.worldbody.attach(obj_model)
            frame.pos = tuple(self.object_home)
            frame.add("freejoint", name="object_free")
            self._object_body = f"{obj.name}/object"
            if cfg.placement == "held":
                mocap = arena.worldbody.add(
                    "body", name="object_mocap", mocap=True, pos=tuple(self.object_home)
                )
                arena.equality.add(
                    "weld",
                    name="object_hold",
                    body1=mocap,
                    body2=obj_model.find("body", "object"),
                    solref=HOLD_SOLREF,
                )
        self.model = scene.compile()
        self.data = mujoco.MjData(self.model)
        self.prefix = scene.prefix
        self.hand_bodies = tuple(f"{scene.prefix}{link.name}" for link in spec.links)
        self._motors = MotorModel(spec)
        self._build_indices(scene.prefix)
        self._render_data = mujoco.MjData(self.model)
        self.reset()
        self._check_open_hand_clears_the_table()

    # ------------------------------------------------------------------ set-up

    def _build_indices(self, prefix: str) -> None:
        model, spec = self.model, self.spec
        if tuple(spec.motor_names) != MOTOR_NAMES:
            raise ConfigError(
                f"the firmware's motors are {list(MOTOR_NAMES)}; hand {spec.name!r} has "
                f"{list(spec.motor_names)}"
            )
        # Primary joint of each motor (thumb: j_thumb_fle, mrl: j_mrl_fle, index: j_index_fle).
        joints = [model.joint(prefix + spec.primary_joint(m)) for m in MOTOR_NAMES]
        self._qpos_adr = np.array([j.qposadr[0] for j in joints])
        self._qvel_adr = np.array([j.dofadr[0] for j in joints])
        servos = spec.servo_couplings()
        primary = [next(i for i, c in enumerate(servos) if c.motor == m) for m in MOTOR_NAMES]
        self._primary_actuator = np.array(primary)
        self._actuator_motor = np.array([MOTOR_NAMES.index(c.motor) for c in servos])
        self._nominal_forcerange = model.actuator_forcerange.copy()
        self._max_speed = np.array([m.max_speed for m in spec.motors])  # rad/s at speed 90
        self._motor_low = np.array([m.range[0] for m in spec.motors])
        self._motor_high = np.array([m.range[1] for m in spec.motors])
        group_of_body = np.full(model.nbody, -1)
        for g, name in enumerate(MOTOR_NAMES):
            for link in spec.finger_links[name]:
                group_of_body[model.body(prefix + link).id] = g
        self._group_of_geom = group_of_body[model.geom_bodyid]
        hand_ids = [model.body(name).id for name in self.hand_bodies]
        self._hand_geom = np.isin(model.geom_bodyid, hand_ids)
        self._object_id = -1 if self._object_body is None else model.body(self._object_body).id
        self._mocap_id = -1
        if self.config.placement == "held" and self._object_body is not None:
            self._mocap_id = int(model.body("object_mocap").mocapid[0])

    def _check_open_hand_clears_the_table(self) -> None:
        """Raise ConfigError if a hand geom of the open hand touches the table."""
        table = self.model.geom("table").id
        n = self.data.ncon
        pairs = self.data.contact.geom[:n]
        hit = ((pairs[:, 0] == table) & self._hand_geom[pairs[:, 1]]) | (
            (pairs[:, 1] == table) & self._hand_geom[pairs[:, 0]]
        )
        if np.any(hit):
            depth = float(-np.min(self.data.contact.dist[:n][hit]))
            raise ConfigError(
                f"the open hand reaches {depth * 1000:.1f} mm into the table at grasp_height_m "
                f"{self.config.grasp_height_m:g} m (radial_offset_m "
                f"{self.config.radial_offset_m:g} m); raise grasp_height_m by at least that"
            )

    # ------------------------------------------------------------------ HandPlant

    def reset(self) -> None:
        """Open pose at rest, the object at its start, time 0, full force, position mode."""
        with self.lock:
            mujoco.mj_resetData(self.model, self.data)
            self._motors.reset("open")
            self._goal = self._motors.positions.copy()  # motor angle goals, rad
            self._speed_limit = np.full(3, float(MAX_SPEED_UNITS))  # speed units
            self._velocity = np.zeros(3)  # speed units, velocity mode
            self._velocity_mode = np.zeros(3, bool)
            self.model.actuator_forcerange[:] = self._nominal_forcerange
            self._force_fraction = np.ones(3)
            self._index_sign = 1.0
            self._remainder = 0.0
            self.time = 0.0
            self._place_object(0.0)
            self.data.ctrl[:] = self._motors.servo_targets()
            mujoco.mj_forward(self.model, self.data)

    def _object_offset(self, t: float) -> NDArray[np.float64]:
        cfg = self.config
        start = np.asarray(cfg.handover_start_m, float)
        # Minimum-jerk hand-over (Flash and Hogan 1985), as a person reaches.
        s = float(phase("minimum_jerk", (t - cfg.handover_delay_s) / cfg.handover_duration_s))
        return (1.0 - s) * start

    def _place_object(self, t: float) -> None:
        if self._object_id < 0:
            return
        pos = self.object_home + self._object_offset(t)
        if self._mocap_id >= 0:
            self.data.mocap_pos[self._mocap_id] = pos
        if t == 0.0:
            joint = self.model.body_jntadr[self._object_id]
            adr = self.model.jnt_qposadr[joint]
            self.data.qpos[adr : adr + 3] = pos
            self.data.qpos[adr + 3 : adr + 7] = (1.0, 0.0, 0.0, 0.0)

    def set_position_target(self, motor: str, position: float, speed: float = 90.0) -> None:
        """Drive ``motor`` to ``position`` (motor units, clamped to its command range) at up to
        ``speed`` (speed units)."""
        i = motor_index(motor)
        low, high = POSITION_LIMITS_UNITS[i]
        units = np.zeros(3)
        units[i] = np.clip(float(position), low, high)
        rad = float(units_to_rad(units)[i])
        speed = check_range("speed", abs(speed), 0.0, MAX_SPEED_UNITS)
        with self.lock:
            self._goal[i] = np.clip(rad, self._motor_low[i], self._motor_high[i])
            self._speed_limit[i] = speed
            self._velocity_mode[i] = False

    def set_velocity_target(self, motor: str, speed: float) -> None:
        """Run ``motor`` at ``speed`` (speed units, |speed| <= 90)."""
        i = motor_index(motor)
        speed = check_range("speed", speed, -MAX_SPEED_UNITS, MAX_SPEED_UNITS)
        with self.lock:
            self._velocity[i] = speed
            self._velocity_mode[i] = True

    def set_force_limit(self, motor: str, fraction: float) -> None:
        """Scale the torque limits of ``motor``'s servos to ``fraction`` (0..1) of nominal."""
        i = motor_index(motor)
        fraction = check_range("force fraction", fraction, 0.0, 1.0)
        with self.lock:
            self._force_fraction[i] = fraction
            scale = self._force_fraction[self._actuator_motor][:, None]
            self.model.actuator_forcerange[:] = self._nominal_forcerange * scale

    def step(self, dt: float) -> None:
        """Advance by ``dt`` s in physics steps of the model's timestep (the remainder carried
        to the next call). The whole ``dt`` is simulated; the firmware caps its real-time
        catch-up (:class:`~prosthesis_grasp.hardware.sim_hand.SimulatedMiaFirmware`)."""
        dt = check_positive("dt", dt, unit="s", allow_zero=True)
        with self.lock:
            h = float(self.model.opt.timestep)
            total = self._remainder + dt
            n = int(np.floor(total / h + 1e-9))
            self._remainder = total - n * h
        # The lock is taken per physics step, not for the whole catch-up: a reader (the
        # loop's camera snapshot, the firmware's stream) waits one step at most, even when the
        # stepping thread is preempted mid-way.
        for _ in range(n):
            with self.lock:
                self._physics_step(h)

    def _physics_step(self, h: float) -> None:
        motors = self._motors
        # Fractions of each motor's full speed: velocity mode runs at its command, position
        # mode moves towards its goal no faster than its commanded speed.
        limit = self._speed_limit / MAX_SPEED_UNITS
        error = (self._goal - motors.positions) / (self._max_speed * h)
        fraction = np.where(
            self._velocity_mode, self._velocity / MAX_SPEED_UNITS, np.clip(error, -limit, limit)
        )
        motors.step_velocity(np.clip(fraction, -1.0, 1.0), h)
        index = motors.positions[2]
        if abs(index) > _SIGN_EPS:
            self._index_sign = float(np.sign(index))
        self.data.ctrl[:] = motors.servo_targets()
        self.time += h
        self._place_object(self.time)
        mujoco.mj_step(self.model, self.data)

    def _signed_joint_rad(self) -> NDArray[np.float64]:
        q = self.data.qpos[self._qpos_adr].copy()
        q[2] *= self._index_sign
        return q

    def positions(self) -> NDArray[np.float64]:
        """Motor positions, motor units (thumb, mrl, index), from the joints."""
        with self.lock:
            return rad_to_units(self._signed_joint_rad())

    def speeds(self) -> NDArray[np.float64]:
        """Motor speeds, speed units, from the joint speeds."""
        with self.lock:
            omega = self.data.qvel[self._qvel_adr].copy()
            omega[2] *= self._index_sign
            return rad_s_to_speed_units(omega, rad_to_units(self._signed_joint_rad()))

    def currents(self) -> NDArray[np.float64]:
        """Motor currents, 0-1024: idle plus the primary servo's force over its nominal limit,
        scaled to the rest of the range."""
        with self.lock:
            force = np.abs(self.data.actuator_force[self._primary_actuator])
            limit = self._nominal_forcerange[self._primary_actuator, 1]
        idle = self.config.idle_current
        return np.clip(idle + (1024.0 - idle) * force / limit, 0.0, 1024.0)

    def contact_forces(self) -> NDArray[np.float64]:
        """Contact force on each finger group from anything but the hand itself, N, shape
        (3, 2): rows (thumb, mrl, index), columns (normal, tangential magnitude)."""
        out = np.zeros((3, 2))
        wrench = np.zeros(6)
        with self.lock:
            n = self.data.ncon
            if n == 0:
                return out
            geoms = self.data.contact.geom[:n]
            groups = self._group_of_geom[geoms]
            hand = self._hand_geom[geoms]
            # Finger-group geoms against non-hand geoms (objects, the table).
            pick = np.flatnonzero(
                ((groups[:, 0] >= 0) & ~hand[:, 1]) | ((groups[:, 1] >= 0) & ~hand[:, 0])
            )
            for k in pick:
                mujoco.mj_contactForce(self.model, self.data, int(k), wrench)
                g = groups[k, 0] if groups[k, 0] >= 0 else groups[k, 1]
                out[g, 0] += abs(wrench[0])
                out[g, 1] += float(np.hypot(wrench[1], wrench[2]))
        return out

    def strain_gauges(self) -> NDArray[np.float64]:
        """Strain gauge counts, (thumb, mrl, index) x (normal, tangential), from the contact
        forces."""
        return self.contact_forces() * self.config.strain_counts_per_n

    # ------------------------------------------------------------------ extras

    def object_position(self) -> NDArray[np.float64]:
        """World position of the object's frame, m (NaN without an object)."""
        if self._object_id < 0:
            return np.full(3, np.nan)
        with self.lock:
            return self.data.xpos[self._object_id].copy()

    def motor_setpoints_rad(self) -> NDArray[np.float64]:
        """The motor model's current set-points, rad (thumb, mrl, index)."""
        with self.lock:
            return self._motors.positions.copy()

    def snapshot(self) -> Any:
        """Copy the current state into a second ``MjData`` with its kinematics and cameras
        computed, for rendering outside the lock (overwritten by the next call)."""
        render = self._render_data
        with self.lock:
            render.qpos[:] = self.data.qpos
            render.mocap_pos[:] = self.data.mocap_pos
            render.mocap_quat[:] = self.data.mocap_quat
            render.time = self.data.time
        mujoco.mj_kinematics(self.model, render)
        mujoco.mj_camlight(self.model, render)
        return render
