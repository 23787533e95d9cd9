"""Tests of the object's visible fraction in the wrist camera (``envs/visibility.py``) against a
hand-made scene with a known occluder, and of the last views an episode pools."""

from __future__ import annotations

import math
import re

import mujoco
import numpy as np
import pytest

from prosthesis_grasp.envs.visibility import (
    VISIBILITY_BUCKETS,
    LastView,
    VisibilityCounts,
    VisibilityProbe,
    visibility_bucket,
)
from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.perception.camera import intrinsics_from_model

#: The image (px): fine enough for a 1-2 % discretisation of the object's projection.
WIDTH, HEIGHT = 640, 480
#: The camera's height (m) above the world's origin, looking straight down (a MuJoCo camera
#: looks along its -z), vertical field of view 60 deg.
CAMERA_Z = 1.0
#: The object: a flat box (m), half-sides 0.1, its top face 2 mm above the origin (thin, so that
#: its side faces add well under a pixel column to its projection off the axis).
HALF, TOP = 0.1, 0.002
#: The occluding plate's top face height (m); the plate is 2 mm thick.
PLATE_Z = 0.5


def _scene(plate: str = "") -> mujoco.MjModel:
    """The camera, the object (a free body) and an optional plate ``<geom>`` in the world."""
    xml = f"""
    <mujoco>
      <visual><global offwidth="{WIDTH}" offheight="{HEIGHT}"/></visual>
      <worldbody>
        <camera name="cam" pos="0 0 {CAMERA_Z}" fovy="60" resolution="{WIDTH} {HEIGHT}"/>
        {plate}
        <body name="object" pos="0 0 {TOP / 2}">
          <freejoint/>
          <geom name="object_box" type="box" size="{HALF} {HALF} {TOP / 2}" group="2"/>
        </body>
      </worldbody>
    </mujoco>
    """
    return mujoco.MjModel.from_xml_string(xml)


def _plate(x_edge: float, group: int = 0, name: str = "plate") -> str:
    """A plate at ``PLATE_Z`` covering every x below ``x_edge`` (m), 2 m deep in y."""
    return (
        f'<geom name="{name}" type="box" pos="{x_edge - 1.0} 0 {PLATE_Z - 0.001}" '
        f'size="1 1 0.001" group="{group}"/>'
    )


def _probe(model: mujoco.MjModel, **kwargs) -> tuple[VisibilityProbe, mujoco.MjData]:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    intrinsics = intrinsics_from_model(model, "cam", WIDTH, HEIGHT)
    return VisibilityProbe(model, "cam", intrinsics, model.body("object").id, **kwargs), data


def _object_width_px(probe: VisibilityProbe) -> float:
    """The object's top face's width in the image (px)."""
    return 2.0 * HALF / (CAMERA_Z - TOP) * probe.intrinsics.fx


def _analytic_fraction(x_edge: float) -> float:
    """The visible fraction of the object's top face under a plate covering x < ``x_edge``.

    A pixel ray of slope t = X / Z meets the plate's top at depth ``CAMERA_Z - PLATE_Z`` (x = t
    times that) and the object's top at ``CAMERA_Z - TOP``: it sees the object when
    |t| (CAMERA_Z - TOP) <= HALF and t (CAMERA_Z - PLATE_Z) >= x_edge. The face is a square, so
    the fraction is that of the slopes along x.
    """
    t_half = HALF / (CAMERA_Z - TOP)
    t_edge = x_edge / (CAMERA_Z - PLATE_Z)
    return float(np.clip((t_half - t_edge) / (2.0 * t_half), 0.0, 1.0))


def test_unoccluded_object_is_fully_visible() -> None:
    probe, data = _probe(_scene())
    counts = probe.counts(data)
    # The projection: the top face's square, about 130 px a side at 640 x 480.
    side = _object_width_px(probe)
    assert counts.projected == pytest.approx(side * side, rel=0.05)
    assert counts.visible == counts.projected
    assert probe.fraction(data) == 1.0


@pytest.mark.parametrize("x_edge", [0.0, 0.02, -0.03, 0.045])
def test_plate_covering_a_known_part_gives_the_analytic_fraction(x_edge: float) -> None:
    probe, data = _probe(_scene(_plate(x_edge)))
    expected = _analytic_fraction(x_edge)
    # Discretisation: each of the visible band's two edges moves by at most one pixel column.
    tolerance = 2.0 / _object_width_px(probe)
    assert probe.fraction(data) == pytest.approx(expected, abs=tolerance)
    if x_edge == 0.0:
        # The image's centre line (between two pixel columns) splits the object exactly.
        assert probe.fraction(data) == pytest.approx(0.5, abs=1e-12)


def test_plate_covering_the_whole_object_gives_zero() -> None:
    probe, data = _probe(_scene(_plate(0.5)))
    counts = probe.counts(data)
    assert counts.visible == 0 and counts.projected > 1000
    assert probe.fraction(data) == 0.0


def test_object_out_of_view_is_nan_not_zero() -> None:
    model = _scene(_plate(0.0))
    probe, data = _probe(model)
    for position in ((5.0, 0.0, TOP / 2), (0.0, 0.0, 2.0)):  # beside the image; behind the camera
        data.qpos[:3] = position
        mujoco.mj_forward(model, data)
        assert probe.counts(data) == VisibilityCounts(0, 0)
        assert math.isnan(probe.fraction(data))
        assert not probe.in_view(data)
    assert math.isnan(VisibilityCounts(0, 0).fraction)


def test_object_partly_outside_the_image_counts_its_pixels_inside() -> None:
    model = _scene()
    probe, data = _probe(model)
    # The image's right edge at the top face's depth lies at x = tan(fovx / 2) * depth; put the
    # object's centre there: half of it is inside, all of that visible.
    k = probe.intrinsics
    data.qpos[0] = (k.width / 2.0) / k.fx * (CAMERA_Z - TOP)
    mujoco.mj_forward(model, data)
    full = _object_width_px(probe) ** 2
    counts = probe.counts(data)
    assert counts.projected == pytest.approx(full / 2.0, rel=0.05)
    assert probe.fraction(data) == 1.0


def test_the_camera_sees_only_its_geom_groups_and_not_its_hidden_geoms() -> None:
    # A plate in group 3 (the collision hulls' group, unseen by default) occludes nothing.
    probe, data = _probe(_scene(_plate(0.0, group=3)))
    assert probe.fraction(data) == 1.0
    # Seen with group 3 in the camera's groups.
    probe, data = _probe(_scene(_plate(0.0, group=3)), geom_groups=(0, 1, 2, 3))
    assert probe.fraction(data) == pytest.approx(0.5, abs=1e-12)
    # A hidden plate (as the depth camera hides the hand with see_hand=False) occludes nothing.
    model = _scene(_plate(0.0))
    probe, data = _probe(model, hidden_geoms=[model.geom("plate").id])
    assert probe.fraction(data) == 1.0


def test_counts_restore_the_geom_groups_and_match_casting_every_pixel() -> None:
    model = _scene(_plate(0.02) + _plate(-0.2, name="far_plate"))
    probe, data = _probe(model)
    groups = model.geom_group.copy()
    # A tilted camera pose and a turned object: the bounding box of the projected corners
    # limits the first cast; casting every pixel finds the same counts.
    data.qpos[3:7] = (np.cos(0.3), 0.2 * np.sin(0.3), 0.0, np.sin(0.3) * 0.98)
    data.qpos[3:7] /= np.linalg.norm(data.qpos[3:7])
    mujoco.mj_forward(model, data)
    angle = 0.15
    rot = np.array(
        [[1.0, 0.0, 0.0], [0.0, np.cos(angle), -np.sin(angle)], [0.0, np.sin(angle), np.cos(angle)]]
    )
    pose = (np.array([0.02, -0.03, CAMERA_Z]), rot)
    boxed = probe.counts(data, pose)
    assert np.array_equal(model.geom_group, groups)
    every = np.arange(WIDTH * HEIGHT)
    probe._box_rays = lambda data, pose: every  # type: ignore[method-assign]
    assert probe.counts(data, pose) == boxed
    assert 0 < boxed.visible < boxed.projected


def test_bad_input_is_refused() -> None:
    model = _scene()
    data = mujoco.MjData(model)
    intrinsics = intrinsics_from_model(model, "cam", WIDTH, HEIGHT)
    with pytest.raises(ConfigError, match=re.escape("object body must be a body id in [1, 1]")):
        VisibilityProbe(model, "cam", intrinsics, 0)
    with pytest.raises(ConfigError, match=r"has no geom in the camera's geom groups \[0, 1\]"):
        VisibilityProbe(model, "cam", intrinsics, 1, geom_groups=(0, 1))
    with pytest.raises(ConfigError, match="needs a geom group the camera does not see"):
        VisibilityProbe(model, "cam", intrinsics, 1, geom_groups=range(6))
    with pytest.raises(ConfigError, match="maximum depth must be"):
        VisibilityProbe(model, "cam", intrinsics, 1, max_depth=0.0)
    probe = VisibilityProbe(model, "cam", intrinsics, 1)
    with pytest.raises(ConfigError, match="the camera pose must be finite"):
        probe.counts(data, (np.array([np.nan, 0.0, 1.0]), np.eye(3)))
    with pytest.raises(ConfigError, match=re.escape("a camera pose is (position (3,)")):
        probe.counts(data, (np.zeros(2), np.eye(3)))
    with pytest.raises(ConfigError, match="frames must be a positive integer; got 0"):
        LastView(probe, frames=0)


def test_buckets_and_their_boundaries() -> None:
    assert [label for label, _, _ in VISIBILITY_BUCKETS] == [
        "0-25 %",
        "25-50 %",
        "50-75 %",
        "75-100 %",
    ]
    cases = {0.0: "0-25 %", 0.2499: "0-25 %", 0.25: "25-50 %", 0.5: "50-75 %"}
    cases.update({0.7499: "50-75 %", 0.75: "75-100 %", 1.0: "75-100 %"})
    for fraction, label in cases.items():
        assert visibility_bucket(fraction) == label, fraction
    assert visibility_bucket(float("nan")) is None
    for bad in (1.01, -0.01, float("inf")):
        with pytest.raises(ConfigError, match="a visible fraction must lie in"):
            visibility_bucket(bad)


def test_last_view_pools_the_latest_frames_in_view() -> None:
    model = _scene(_plate(0.0))
    probe, data = _probe(model)
    view = LastView(probe, frames=2)
    pose = probe.camera_pose(data)

    def frame(x: float, time: float) -> VisibilityCounts:
        data.qpos[0] = x
        mujoco.mj_forward(model, data)
        view.update(data, pose, time)
        return probe.counts(data, pose)

    early = frame(-0.3, 0.0)  # under the plate: 0 visible
    clear = frame(0.3, 0.05)  # beside it: all visible
    half = frame(0.0, 0.1)  # half under it
    frame(5.0, 0.15)  # out of view: not kept
    assert early.visible == 0 and clear.fraction == 1.0 and half.fraction == pytest.approx(0.5)
    poses = [data.xipos.copy(), data.geom_xpos.copy(), data.geom_xmat.copy()]
    # The latest two frames in view, pooled by their pixels: each frame's counts as measured
    # at its step (the object has moved since).
    assert view.counts(data) == VisibilityCounts(
        clear.visible + half.visible, clear.projected + half.projected
    )
    assert view.time == pytest.approx(0.1)
    after = [data.xipos, data.geom_xpos, data.geom_xmat]
    assert all(np.array_equal(a, b) for a, b in zip(poses, after, strict=True))
    latest = LastView(probe, frames=1)
    latest.update(data, pose, 0.2)  # out of view now
    assert math.isnan(latest.measure(data)) and math.isnan(latest.time)
    assert view.measure(data) == (clear.visible + half.visible) / (clear.projected + half.projected)
    view.reset()
    assert math.isnan(view.measure(data))


def test_an_object_reaching_behind_the_camera_is_clipped_at_its_image_plane() -> None:
    # A long bar from 0.5 m above the camera to 0.5 m below it, beside the camera's axis: the
    # part in front of the camera is in view when it lies in the field of view, not otherwise.
    xml = f"""
    <mujoco>
      <worldbody>
        <camera name="cam" pos="0 0 {CAMERA_Z}" fovy="60" resolution="{WIDTH} {HEIGHT}"/>
        <body name="object" pos="0.1 0 {CAMERA_Z}">
          <freejoint/>
          <geom type="box" size="0.02 0.02 0.5" group="2"/>
        </body>
      </worldbody>
    </mujoco>
    """
    model = mujoco.MjModel.from_xml_string(xml)
    probe, data = _probe(model)
    every = np.arange(WIDTH * HEIGHT)
    for x, seen in ((0.1, True), (0.9, False)):  # in the view below the camera; beside it
        data.qpos[0] = x
        mujoco.mj_forward(model, data)
        counts = probe.counts(data)
        assert probe.in_view(data) is seen
        assert (counts.projected > 0) is seen and counts.visible == counts.projected
        boxed = VisibilityProbe(model, "cam", probe.intrinsics, 1)
        boxed._box_rays = lambda data, pose: every  # type: ignore[method-assign]
        assert boxed.counts(data) == counts
