"""The approach v2 in the environment: goals outside cavities, the grasps it picks, the path
it plans, its cache, seed 004's goals kept, and the contact physics chosen with it."""

from __future__ import annotations

import json
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from prosthesis_grasp import make_env
from prosthesis_grasp.envs import MiaGraspEnv
from prosthesis_grasp.envs.approach import ApproachContext
from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach, cache_dir
from prosthesis_grasp.envs.scene import ArmImpedance
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.trajectories.grasps import ObjectGeometry

DATA = Path(__file__).parent / "data"


def _context(env: MiaGraspEnv, name: str, scale: float = 1.0) -> ApproachContext:
    """The context a reset would give the approach for ``name`` (object at the origin)."""
    env.reset(seed=0, options={"object": name, "scale": scale})
    scene = env.scene
    spec = env.catalog.get(name)
    spec = spec if scale == 1.0 else spec.with_scale(scale)
    return ApproachContext(
        hand=env.spec_hand,
        scene=scene,
        data=mujoco.MjData(scene.model),
        object_spec=spec,
        key=(name, scale),
        mesh=spec.load_mesh(),
        table_height=-0.0005,
        control_rate=20.0,
    )


@pytest.fixture(scope="module")
def env() -> MiaGraspEnv:
    environment = MiaGraspEnv(objects=["can_00"])
    yield environment
    environment.close()


def _hull_clearance(spec_name: str, points: np.ndarray) -> np.ndarray:
    spec = Catalog.load().get(spec_name)
    mesh = spec.load_mesh()
    hull = ObjectGeometry.from_pieces(
        mesh, [np.asarray(mesh.convex_hull.vertices)], [], friction=0.4, com=spec.com
    )
    return hull.clearance(points, cap=1.0)


def test_every_mug_and_cup_goal_lies_outside_its_cavity(env: MiaGraspEnv) -> None:
    """v2's goals stand off the convex hull, so none is inside an opening; seed004's rule puts
    some inside (its ray enters the opening), which is what the hull rays fix."""
    catalog = Catalog.load()
    names = [o.name for o in catalog if o.category in ("mug", "cup")]
    assert len(names) == 24
    approach = GraspSynthesisApproach()
    for name in names:
        goals = np.array([c.pose.pos for c in approach.candidates(_context(env, name))])
        # 5 mm off the hull along the approach axis; nearer to a face seen at a slant.
        assert _hull_clearance(name, goals).min() > 0.001, name
    seed004 = MiaGraspEnv(objects=["mug_00", "cup_01", "mug_03", "cup_03"], approach="seed004")
    inside = 0
    for seed in range(40):
        _, info = seed004.reset(seed=seed)
        goal = np.array(seed004.trajectory.metadata["goal_tool_pose"][:3])
        inside += bool(_hull_clearance(info["object"], goal[None])[0] < 0.0)
    seed004.close()
    assert inside >= 1


def test_cylinder_01_and_box_03_are_not_grasped_from_the_top(env: MiaGraspEnv) -> None:
    """seed004 meets the thin 8 cm cylinder from the top (the fingers close on it and tip it)
    and the tall flat box at 3/4 of its height from a high start. The score picks: for the box
    a side grasp (elevation 0; close-at-goal 9 of 10 seeded episodes), for the cylinder a
    slanted one at 0.55 of its height (2 of 10: still its weak case), both feasible and with the
    open thumb below the top."""
    approach = GraspSynthesisApproach()
    box = approach.candidates(_context(env, "box_03"))[0]
    assert box.elevation == pytest.approx(0.0), box.describe()
    cylinder = approach.candidates(_context(env, "cylinder_01"))[0]
    assert 0.0 < cylinder.elevation <= 1.0 + 1e-9, cylinder.describe()
    assert cylinder.aim_fraction <= 0.55 + 1e-9, cylinder.describe()
    for best in (box, cylinder):
        assert best.features["feasible"] == 1.0, best.describe()
        assert best.features["thumb_over_top"] == 0.0, best.describe()


def test_candidates_are_cached_on_disk_and_read_back_equal(env: MiaGraspEnv) -> None:
    ctx = _context(env, "box_01")
    first = GraspSynthesisApproach().candidates(ctx)
    files = list(cache_dir().glob("*.json"))
    assert files
    again = GraspSynthesisApproach().candidates(ctx)  # a new instance: read from the file
    assert len(again) == len(first)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_allclose(a.pose.pos, b.pose.pos, atol=1e-12)
        np.testing.assert_allclose(a.pose.quat, b.pose.quat, atol=1e-12)
        assert a.score == pytest.approx(b.score, abs=1e-12)
        assert a.features == pytest.approx(b.features, abs=1e-12)


def test_v2_reset_reports_the_grasp_and_plans_a_straight_final_segment() -> None:
    environment = make_env("mia_grasp", objects=["can_01", "mug_00"], approach="v2")
    u = environment.unwrapped
    assert u.approach.name == "v2"
    _, info = environment.reset(seed=11)
    assert info["approach_resamples"] >= 0
    assert info["approach_object_clearance"] >= 0.0
    assert {"elevation", "roll", "aim_fraction", "score", "standoff"} <= set(info["grasp"])
    t = u.trajectory
    segment = (t.times >= t.events["pregrasp"] - 1e-9) & (t.times <= t.events["goal"] + 1e-9)
    quats = t.quaternions[segment]
    np.testing.assert_allclose(np.abs(quats @ quats[-1]), 1.0, atol=1e-12)
    first = t.positions.copy()
    _, again = environment.reset(seed=11)
    np.testing.assert_array_equal(u.trajectory.positions, first)
    assert again["grasp"] == info["grasp"]
    environment.close()


def test_seed004_reproduces_the_first_release_goal_poses() -> None:
    """Goal and start poses recorded with the first release (MiaGrasp-v0) for these seeds."""
    reference = json.loads((DATA / "seed004_goals.json").read_text())
    environment = make_env("mia_grasp", split="seen", approach="seed004")
    u = environment.unwrapped
    for row in reference:
        _, info = environment.reset(seed=row["seed"], options={"object": row["object"]})
        assert info["scale"] == row["scale"]
        meta = u.trajectory.metadata
        np.testing.assert_allclose(meta["goal_tool_pose"], row["goal_tool_pose"], atol=1e-9)
        np.testing.assert_allclose(meta["start_tool_pose"], row["start_tool_pose"], atol=1e-9)
        pose = [*u.object_pose.pos, *u.object_pose.quat]
        np.testing.assert_allclose(pose, row["object_pose"], atol=1e-12)
    environment.close()


def test_object_table_friction_follows_the_object_friction_draw(env: MiaGraspEnv) -> None:
    env.reset(seed=5)
    scene, model = env.scene, env.model
    factor = model.geom_friction[scene.object_geoms, 0] / scene.default_friction[:, 0]
    assert np.ptp(factor) < 1e-12
    np.testing.assert_allclose(
        model.pair_friction[scene.table_pairs, :2],
        scene.default_table_friction[:, :2] * factor[0],
        rtol=1e-12,
    )
    assert 0.8 <= factor[0] <= 1.2


def test_a_compliant_arm_leads_the_mocap_and_the_hand_follows_its_path() -> None:
    environment = MiaGraspEnv(objects=["can_00"], arm="human")
    try:
        assert environment.arm == ArmImpedance()
        environment.reset(seed=2)
        assert environment.scene.arm == ArmImpedance()
        planned = environment.object_pose.apply(np.asarray(environment.trajectory.positions))
        hand = environment.scene.hand_root_qpos
        errors = []
        for k in range(int(environment.judge.t_goal * 20) - 4):
            environment.step(np.zeros(3, dtype=np.float32))
            errors.append(np.linalg.norm(environment.data.qpos[hand : hand + 3] - planned[k + 1]))
        # In free space the hand follows the planned path although the weld is soft.
        assert max(errors) < 0.01, max(errors)
    finally:
        environment.close()
    with pytest.raises(UnknownNameError, match=re.escape("no arm 'soft'; arms are: human, rigid")):
        MiaGraspEnv(objects=["can_00"], arm="soft")
    with pytest.raises(ConfigError, match=re.escape("arm must be one of rigid, human or an")):
        MiaGraspEnv(objects=["can_00"], arm=3)  # type: ignore[arg-type]
