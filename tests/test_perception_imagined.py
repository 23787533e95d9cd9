"""Tests of the imagined hand cloud (Eqs. 5.7-5.9) on an inline two-link finger."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError
from prosthesis_grasp.perception import ImaginedHandCloud
from prosthesis_grasp.perception.imagined import allocate_counts, geom_surface_area

# A palm (box, visual mesh) and two finger links on hinges about their local z (as the Mia's
# joints), with visual geoms in group 2 and collision geoms in group 3.
FINGER_XML = """
<mujoco>
  <compiler angle="radian"/>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.03 0 0  0 0.02 0  0 0 0.01  0.03 0 0.01  0 0.02 0.01"/>
  </asset>
  <worldbody>
    <body name="palm" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
      <geom name="palm_visual" type="mesh" mesh="wedge" group="2" pos="0.01 0 0"/>
      <geom name="palm_collision" type="box" size="0.02 0.02 0.01" group="3"/>
      <body name="link1" pos="0.04 0 0">
        <joint name="j1" type="hinge" axis="0 0 1"/>
        <geom name="link1_visual" type="capsule" fromto="0 0 0 0.04 0 0" size="0.008" group="2"/>
        <geom name="link1_tip" type="sphere" pos="0.045 0 0" size="0.006" group="2"/>
        <body name="link2" pos="0.05 0 0">
          <joint name="j2" type="hinge" axis="0 0 1"/>
          <geom name="link2_visual" type="box" size="0.015 0.006 0.005" pos="0.015 0 0"
                euler="0.2 0.1 0" group="2"/>
          <geom name="link2_pad" type="cylinder" size="0.005 0.004" pos="0.025 0 0.006"
                group="2"/>
          <geom name="link2_ellipsoid" type="ellipsoid" size="0.004 0.003 0.002" group="3"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
LINKS = ["palm", "link1", "link2"]


@pytest.fixture(scope="module")
def finger() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(FINGER_XML)


def geom_surface_distance(model: mujoco.MjModel, geom: int, local: np.ndarray) -> np.ndarray:
    """Unsigned distance (m) of geom-frame points to the geom's surface."""
    kind = mujoco.mjtGeom(model.geom_type[geom])
    s = model.geom_size[geom]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return np.abs(np.linalg.norm(local, axis=1) - s[0])
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        z = np.clip(local[:, 2], -s[1], s[1])
        axis_point = np.column_stack([np.zeros_like(z), np.zeros_like(z), z])
        return np.abs(np.linalg.norm(local - axis_point, axis=1) - s[0])
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        radial = np.linalg.norm(local[:, :2], axis=1) - s[0]
        axial = np.abs(local[:, 2]) - s[1]
        return np.abs(
            np.where(
                (radial <= 0) & (axial <= 0),
                np.maximum(radial, axial),
                np.hypot(np.maximum(radial, 0), np.maximum(axial, 0)),
            )
        )
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        q = np.abs(local) - s
        return np.abs(np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0))
    mesh = model.geom_dataid[geom]
    v0, nv = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
    f0, nf = model.mesh_faceadr[mesh], model.mesh_facenum[mesh]
    tm = trimesh.Trimesh(model.mesh_vert[v0 : v0 + nv], model.mesh_face[f0 : f0 + nf])
    _, dist, _ = trimesh.proximity.closest_point(tm, local)
    return dist


def test_points_lie_on_link_surfaces_for_random_configurations(finger: mujoco.MjModel) -> None:
    rng = np.random.default_rng(0)
    cloud = ImaginedHandCloud(finger, LINKS, 300, rng)
    assert set(finger.geom_group[cloud.geom_ids]) == {2}  # visual geoms only
    data = mujoco.MjData(finger)
    for _ in range(5):
        data.qpos[:] = rng.uniform(-1.5, 1.5, finger.nq)
        mujoco.mj_forward(finger, data)
        world = cloud.points(data)
        for geom in cloud.geom_ids:
            mine = cloud.point_geoms == geom
            rot = data.geom_xmat[geom].reshape(3, 3)
            local = (world[mine] - data.geom_xpos[geom]) @ rot
            assert np.max(geom_surface_distance(finger, geom, local)) < 1e-9


def test_points_move_with_the_fingers_as_eq_5_9(finger: mujoco.MjModel) -> None:
    cloud = ImaginedHandCloud(finger, LINKS, 120, np.random.default_rng(1))
    data = mujoco.MjData(finger)
    mujoco.mj_forward(finger, data)
    link1 = mujoco.mj_name2id(finger, mujoco.mjtObj.mjOBJ_BODY, "link1")
    frame = (data.xpos[link1].copy(), data.xmat[link1].reshape(3, 3).copy())
    before = cloud.points(data, *frame)
    theta = 0.7
    data.qpos[1] = theta  # j2: link2 turns about its joint's z, at link2's origin in link1
    mujoco.mj_forward(finger, data)
    after = cloud.points(data, *frame)
    on_link2 = np.isin(finger.geom_bodyid[cloud.point_geoms], [link1 + 1])
    assert on_link2.any() and (~on_link2).any()
    origin = finger.body_pos[link1 + 1]
    rot_z = Rotation.from_euler("z", theta).as_matrix()
    expected = (before[on_link2] - origin) @ rot_z.T + origin  # Eq. 5.9: PC RotZ(theta)
    assert np.allclose(after[on_link2], expected, atol=1e-12)
    assert np.allclose(after[~on_link2], before[~on_link2], atol=1e-12)


def test_counts_follow_area_eq_5_8(finger: mujoco.MjModel) -> None:
    cloud = ImaginedHandCloud(finger, LINKS, 96, np.random.default_rng(2))
    assert cloud.counts.sum() == 96 == len(cloud.local_points)
    share = cloud.areas / cloud.areas.sum() * 96
    assert np.all(np.abs(cloud.counts - share) < 1.0)
    assert list(allocate_counts([1.0, 1.0, 2.0], 7)) == [2, 2, 3]
    assert allocate_counts([0.3, 0.3, 0.4], 10).sum() == 10


def test_primitive_and_mesh_areas(finger: mujoco.MjModel) -> None:
    byname = {
        mujoco.mj_id2name(finger, mujoco.mjtObj.mjOBJ_GEOM, g): g for g in range(finger.ngeom)
    }
    assert geom_surface_area(finger, byname["link1_tip"]) == pytest.approx(4 * np.pi * 0.006**2)
    r, h = 0.008, 0.02
    assert geom_surface_area(finger, byname["link1_visual"]) == pytest.approx(
        2 * np.pi * r * 2 * h + 4 * np.pi * r**2
    )
    # The wedge: two right triangles (0.03 x 0.02), three side faces.
    wedge = 2 * 0.5 * 0.03 * 0.02 + 0.01 * (0.03 + 0.02 + np.hypot(0.03, 0.02))
    assert geom_surface_area(finger, byname["palm_visual"]) == pytest.approx(wedge, rel=1e-6)
    sphere_like = geom_surface_area(finger, byname["link2_ellipsoid"])
    assert 4 * np.pi * 0.002**2 < sphere_like < 4 * np.pi * 0.004**2


def test_barycentric_sampling_is_uniform_over_area(finger: mujoco.MjModel) -> None:
    cloud = ImaginedHandCloud(finger, ["palm"], 20_000, np.random.default_rng(3))
    geom = int(cloud.geom_ids[0])
    mesh = finger.geom_dataid[geom]
    v0, nv = finger.mesh_vertadr[mesh], finger.mesh_vertnum[mesh]
    f0, nf = finger.mesh_faceadr[mesh], finger.mesh_facenum[mesh]
    tm = trimesh.Trimesh(
        finger.mesh_vert[v0 : v0 + nv], finger.mesh_face[f0 : f0 + nf], process=False
    )
    _, dist, triangle = trimesh.proximity.closest_point(tm, cloud.local_points)
    assert np.max(dist) < 1e-9
    share = np.bincount(triangle, minlength=len(tm.faces)) / len(triangle)
    assert share == pytest.approx(tm.area_faces / tm.area, abs=0.01)


def test_same_rng_same_points(finger: mujoco.MjModel) -> None:
    a = ImaginedHandCloud(finger, LINKS, 64, np.random.default_rng(5)).local_points
    b = ImaginedHandCloud(finger, LINKS, 64, np.random.default_rng(5)).local_points
    c = ImaginedHandCloud(finger, LINKS, 64, np.random.default_rng(6)).local_points
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_imagined_errors(finger: mujoco.MjModel) -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(UnknownNameError, match=r"no body 'thumb'; bodies are: world, palm, link1"):
        ImaginedHandCloud(finger, ["thumb"], 10, rng)
    with pytest.raises(ConfigError, match=r"no geom of bodies \['palm'\] is in geom groups \[5\]"):
        ImaginedHandCloud(finger, ["palm"], 10, rng, geom_groups=(5,))
    with pytest.raises(ConfigError, match=r"imagined point count must be an integer >= 1; got 0"):
        ImaginedHandCloud(finger, LINKS, 0, rng)
    plane = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body name="b"><geom type="plane" size="1 1 1" group="2"/>'
        "</body></worldbody></mujoco>"
    )
    with pytest.raises(MeshError, match=r"type mjGEOM_PLANE, which has no sampled surface"):
        ImaginedHandCloud(plane, ["b"], 10, rng)
