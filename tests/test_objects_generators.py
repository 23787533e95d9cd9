"""Tests of the procedural object generators."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from prosthesis_grasp.errors import UnknownNameError
from prosthesis_grasp.objects.generators import PARAMETER_RANGES, generate, generate_params
from prosthesis_grasp.objects.geometry import critical_dimension, hull_mesh, mass_properties
from prosthesis_grasp.objects.spec import DEFAULT_MAX_APERTURE

CATEGORIES = sorted(PARAMETER_RANGES)


def test_every_issue_category_has_a_generator() -> None:
    wanted = {"bottle", "can", "mug", "cup", "bowl", "box", "ball", "cylinder", "irregular"}
    assert wanted <= set(PARAMETER_RANGES)


@pytest.mark.parametrize("category", CATEGORIES)
def test_same_seed_same_object_bit_for_bit(category: str) -> None:
    a = generate(category, np.random.default_rng(7))
    b = generate(category, np.random.default_rng(7))
    assert np.array_equal(a.visual.vertices, b.visual.vertices)
    assert np.array_equal(a.visual.faces, b.visual.faces)
    assert len(a.hulls) == len(b.hulls)
    assert all(np.array_equal(x, y) for x, y in zip(a.hulls, b.hulls, strict=True))
    assert a.mass == b.mass
    c = generate(category, np.random.default_rng(8))
    assert not np.array_equal(np.asarray(a.visual.bounds), np.asarray(c.visual.bounds))


@pytest.mark.parametrize("category", CATEGORIES)
def test_generated_object_is_a_graspable_daily_object(category: str) -> None:
    for seed in range(3):
        obj = generate(category, np.random.default_rng(seed))
        mesh = obj.visual
        assert mesh.is_watertight and mesh.volume > 0.0
        bounds = np.asarray(mesh.bounds)
        # Object frame: bottom centre of the bounding box at the origin.
        np.testing.assert_allclose(bounds[0, 2], 0.0, atol=1e-12)
        np.testing.assert_allclose(bounds[0, :2] + bounds[1, :2], 0.0, atol=1e-12)
        # Seed 004 2.1.1: under 1 kg, and a dimension the hand can close around.
        assert 0.0 < obj.mass < 1.0
        assert critical_dimension(np.asarray(mesh.vertices)) <= DEFAULT_MAX_APERTURE


@pytest.mark.parametrize("category", CATEGORIES)
def test_convex_pieces_lie_on_the_object_and_fill_it(category: str) -> None:
    obj = generate(category, np.random.default_rng(3))
    bounds = np.asarray(obj.visual.bounds)
    pieces = [hull_mesh(h) for h in obj.hulls]
    pieces += [
        trimesh.creation.icosphere(radius=s[3]).apply_translation(s[:3]) for s in obj.spheres
    ]
    for piece in pieces:
        assert piece.is_convex
        assert np.all(piece.vertices >= bounds[0] - 1e-6)
        assert np.all(piece.vertices <= bounds[1] + 1e-6)
    # Hulls approximate the solid: at least 85 % of its volume (chords of round walls lose a
    # little); at most 112 % except where lobes overlap on purpose (counted twice).
    total = sum(p.volume for p in pieces)
    assert total >= 0.85 * obj.visual.volume
    if category != "irregular":
        assert total <= 1.12 * obj.visual.volume
    # No piece sticks out of the visual solid by more than 1 mm: none bridges a cavity such as
    # a cup's inside or the hole of the mug's handle.
    rng = np.random.default_rng(0)
    for piece in pieces:
        points = np.vstack([piece.vertices, trimesh.sample.volume_mesh(piece, 60, seed=rng)])
        depth = trimesh.proximity.signed_distance(obj.visual, points)
        assert depth.min() > -0.001


def test_hollow_vessels_are_open_and_hollow() -> None:
    for category in ("cup", "mug", "bowl"):
        obj = generate(category, np.random.default_rng(1))
        height = float(obj.visual.bounds[1, 2])
        # A point on the axis at mid-height is in the cavity, not in the solid.
        assert not obj.visual.contains(
            [[0.0 if category != "mug" else obj.visual.bounds[0, 0] + 0.04, 0.0, 0.6 * height]]
        )[0]
        props = mass_properties(obj.visual, obj.hulls, obj.mass)
        # A hollow vessel is much lighter than its filled envelope.
        assert props.volume < 0.5 * hull_mesh(np.asarray(obj.visual.vertices)).volume


def test_parameters_stay_in_their_ranges() -> None:
    rng = np.random.default_rng(0)
    for category, ranges in PARAMETER_RANGES.items():
        for _ in range(20):
            params = generate_params(category, rng)
            for key, (low, high) in ranges.items():
                assert low <= params[key] <= high


def test_can_inertia_matches_a_solid_cylinder() -> None:
    obj = generate("cylinder", np.random.default_rng(2))
    props = mass_properties(obj.visual, obj.hulls, obj.mass)
    r = 0.5 * float(obj.visual.extents[0])
    h = float(obj.visual.extents[2])
    # 32-gon cross-section: area and second moment within ~1.5 % of the circle's.
    assert props.inertia[2] == pytest.approx(0.5 * obj.mass * r**2, rel=0.02)
    assert props.inertia[0] == pytest.approx(obj.mass * (3 * r**2 + h**2) / 12, rel=0.02)
    np.testing.assert_allclose(props.com, [0.0, 0.0, h / 2], atol=1e-9)


def test_unknown_category_is_refused_with_the_list() -> None:
    with pytest.raises(
        UnknownNameError,
        match="no generator category 'vase'; generator categorys are: ball, bottle",
    ):
        generate("vase", np.random.default_rng(0))
