"""Tests of the precision grip (``approach="v2_grip"``): the simulated user selects a pre-shaped
pinch for objects at most 4 cm tall (or thin and short), the synthesis places the tips' midpoint
at the object's mid-height with the line between them level and across its narrow side, and the
scripted baselines pre-shape to it during the reach and close it. A power grasp from the open
Mia cannot hold such objects (close_at_goal with v2_sweep: 5 of 64 episodes on the seen objects
at most 35 mm tall or 30 mm across)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import prosthesis_grasp as pg
from prosthesis_grasp.envs.approach import POWER_GRIP, Grip
from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach, PrecisionGrip
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.hands import MotorModel
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.trajectories.grasps import (
    PRECISION_ACROSS,
    PRECISION_LEVEL,
    footprint_axes,
)
from prosthesis_grasp.transforms import quat_to_matrix

#: A seen irregular pebble, 66 x 51 x 30 mm, 155 g: no power grasp holds it.
LOW = "irregular_08"
#: A seen can, 4 cm taller than the precision limit: the power grasp.
TALL = "can_01"


def _episode(env: Any, agent: Any, seed: int, obj: str) -> dict[str, Any]:
    obs, info = env.reset(seed=seed, options={"object": obj, "scale": 1.0})
    reset_info, done = info, False
    while not done:
        action, _ = agent.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    return {"reset": reset_info, "last": info}


def test_grip_and_precision_grip_refuse_bad_values() -> None:
    cases = [
        (lambda: Grip("precision", "pinch", 1.5), "grip pre-shape must lie in [0, 1]; got 1.5"),
        (
            lambda: PrecisionGrip(aims=()),
            "precision aims must hold at least one height fraction; got none",
        ),
        (lambda: PrecisionGrip(aims=(1.2,)), "precision aim must lie in [0, 1]; got 1.2"),
        (
            lambda: PrecisionGrip(preshape=0.3, meet=0.2),
            "precision meet must lie in [0.3, 1]; got 0.2",
        ),
        (
            lambda: PrecisionGrip(max_width=-0.01),
            "precision max_width must lie in [0, 1] m; got -0.01",
        ),
        (
            lambda: PrecisionGrip(table_clearance=-0.001),
            "precision table_clearance must lie in [0, 0.05] m; got -0.001",
        ),
    ]
    for make, message in cases:
        with pytest.raises(ConfigError) as excinfo:
            make()
        assert message in str(excinfo.value), (message, str(excinfo.value))
    with pytest.raises(UnknownNameError, match=r"^no grip 'fist'; grips are: power, precision$"):
        Grip("fist", "pinch")


def test_a_low_object_gets_the_precision_grip_and_a_tall_one_the_power_grasp() -> None:
    env = pg.make_env("mia_grasp", approach="v2_grip", objects=[LOW, TALL])
    _, info = env.reset(seed=0, options={"object": LOW, "scale": 1.0})
    grip = env.unwrapped.grip
    assert info["grip"] == "precision" and grip == PrecisionGrip().grip
    assert (grip.preset, grip.preshape) == ("pinch", 0.15)
    _, info = env.reset(seed=0, options={"object": TALL, "scale": 1.0})
    assert info["grip"] == "power" and env.unwrapped.grip == POWER_GRIP
    # Every other approach reports the power grasp, on the low object too.
    other = pg.make_env("mia_grasp", approach="v2", objects=[LOW])
    _, info = other.reset(seed=0, options={"object": LOW, "scale": 1.0})
    assert info["grip"] == "power" and other.unwrapped.grip == POWER_GRIP


def test_a_thin_short_object_gets_the_precision_grip_and_a_thin_tall_one_the_power_grasp() -> None:
    """cylinder_10 (19 mm across, 67 mm tall, 15 g) is pushed away by the power grasp's
    fingers; cylinder_00 (22 x 158 mm) is caught along its height."""
    env = pg.make_env("mia_grasp", approach="v2_grip", objects=["cylinder_10", "cylinder_00"])
    _, info = env.reset(seed=0, options={"object": "cylinder_10", "scale": 1.0})
    assert info["grip"] == "precision"
    _, info = env.reset(seed=0, options={"object": "cylinder_00", "scale": 1.0})
    assert info["grip"] == "power"
    # Without the thin rule the short cylinder keeps the power grasp too.
    approach = GraspSynthesisApproach(name="low only", precision=PrecisionGrip(max_width=0.0))
    low_only = pg.make_env("mia_grasp", approach=approach, objects=["cylinder_10"])
    _, info = low_only.reset(seed=0, options={"object": "cylinder_10", "scale": 1.0})
    assert info["grip"] == "power"


def test_precision_candidates_close_the_tips_level_across_the_middle() -> None:
    """Every candidate's pre-shaped tips: their midpoint on the object's vertical axis at one of
    the grip's aims, the line between them level and across the footprint's narrow axis, the
    hand above the table by the grip's clearance."""
    grip = PrecisionGrip()
    approach = GraspSynthesisApproach(name="v2_grip", precision=grip)
    contexts: dict[str, Any] = {}
    synthesis = approach._object

    def spy(ctx: Any) -> Any:
        contexts["ctx"] = ctx
        return synthesis(ctx)

    approach._object = spy  # type: ignore[method-assign]
    env = pg.make_env("mia_grasp", approach=approach, objects=[LOW])
    env.reset(seed=0, options={"object": LOW, "scale": 1.0})
    ctx = contexts["ctx"]
    geometry, grasps = approach._objects[ctx.key]
    hand, _ = approach._precision_hand(ctx, grip)
    assert approach.grip(ctx) == grip.grip
    assert len(grasps.candidates) >= 10
    low, high = geometry.bounds[:, 2]
    centre = geometry.bounds[:, :2].mean(axis=0)
    narrow, width = footprint_axes(geometry)
    assert width < hand.aperture  # the pre-shaped tips straddle its narrow side
    midpoint = 0.5 * (hand.thumb_tip + hand.finger_tip)
    for candidate in grasps.candidates:
        rotation = quat_to_matrix(candidate.pose.quat)
        tips_mid = candidate.pose.pos + rotation @ midpoint
        aim = (tips_mid[2] - low) / (high - low)
        assert min(abs(aim - a) for a in grip.aims) < 1e-6, aim
        np.testing.assert_allclose(tips_mid[:2], centre, atol=1e-9)
        across = rotation @ hand.closing_axis
        assert abs(across[2]) <= PRECISION_LEVEL + 1e-9
        assert abs(across @ narrow) >= PRECISION_ACROSS - 1e-9
        lowest = (hand.points @ rotation.T + candidate.pose.pos)[:, 2].min() - ctx.table_height
        assert lowest >= grip.table_clearance - 1e-9
        assert candidate.features["precision"] == 1.0
    # Mid-height is preferred to 0.6 of the height: the best candidate aims at 0.5.
    assert grasps.candidates[0].aim_fraction == pytest.approx(0.5)


def test_close_at_goal_preshapes_and_pinches_a_low_object_the_power_grasp_cannot_hold() -> None:
    """On the same seeds, close-at-goal holds the pebble with the precision grip and never
    with v2_sweep's power grasp; during the reach its motors stand at the grip's pre-shape,
    and the pinch leaves the middle, ring and little fingers open."""
    seeds = (0, 1, 2)
    grip_env = pg.make_env("mia_grasp", approach="v2_grip", objects=[LOW])
    agent = make_baseline("close_at_goal", grip_env)
    motors = MotorModel(grip_env.unwrapped.spec_hand)
    preshape = 0.15 * motors.range_closure("pinch")
    outcomes = []
    for seed in seeds:
        obs, info = grip_env.reset(seed=seed, options={"object": LOW, "scale": 1.0})
        assert info["grip"] == "precision"
        done, before_goal = False, None
        while not done:
            action, _ = agent.predict(obs)
            if float(obs["task"][1]) > 0.0:
                before_goal = grip_env.unwrapped.motors.positions.copy()
            obs, _, terminated, truncated, info = grip_env.step(action)
            done = terminated or truncated
        np.testing.assert_allclose(before_goal, preshape, atol=0.02)
        mrl = [i for i, m in enumerate(motors.spec.motors) if m.name == "mrl"]
        np.testing.assert_allclose(grip_env.unwrapped.motors.positions[mrl], 0.0, atol=0.02)
        outcomes.append(info["outcome"])
    assert outcomes.count("success") >= 2, outcomes
    power_env = pg.make_env("mia_grasp", approach="v2_sweep", objects=[LOW])
    power = make_baseline("close_at_goal", power_env)
    power_outcomes = [_episode(power_env, power, seed, LOW)["last"]["outcome"] for seed in seeds]
    assert "success" not in power_outcomes, power_outcomes


def test_rule_based_takes_the_users_precision_grip() -> None:
    env = pg.make_env("mia_grasp", approach="v2_grip", objects=[LOW])
    agent = make_baseline("rule_based", env)
    episode = _episode(env, agent, 0, LOW)
    assert episode["reset"]["grip"] == "precision"
    motors = env.unwrapped.motors
    mrl = [i for i, m in enumerate(motors.spec.motors) if m.name == "mrl"]
    # Its own rule would close the cylindrical grasp (the pebble is wider than its "small");
    # the user's pinch leaves the other fingers open.
    np.testing.assert_allclose(motors.positions[mrl], 0.0, atol=0.02)
    assert episode["last"]["outcome"] in ("success", "drop", "timeout", "push")
