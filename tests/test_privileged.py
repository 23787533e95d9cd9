"""The privileged observation (``observation="privileged"``): its layout, values checked against
the simulation, determinism, and an env that never renders."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

import prosthesis_grasp as pg
from prosthesis_grasp.envs.privileged import PRIVILEGED_KEY, PRIVILEGED_SIZE
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.perception import PerceptionPipeline
from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline

OBJECT = "can_00"
SEED = 3


def _env(**kwargs):
    return pg.make_env("mia_grasp", objects=[OBJECT], observation="privileged", **kwargs)


def _run(env, seed: int = SEED) -> tuple[list[dict], dict]:
    agent = CloseAtGoalBaseline(env)
    obs, _ = env.reset(seed=seed)
    observations = [obs]
    while True:
        action, _ = agent.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        observations.append(obs)
        if terminated or truncated:
            return observations, info


def test_the_space_holds_the_state_and_no_camera_data() -> None:
    env = _env()
    try:
        space = env.observation_space
        assert set(space.spaces) == {PRIVILEGED_KEY, "proprio", "task"}
        assert space[PRIVILEGED_KEY].shape == (PRIVILEGED_SIZE,) == (29,)
        obs, _ = env.reset(seed=SEED)
        assert space.contains(obs)
    finally:
        env.close()


def test_its_env_never_renders(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the privileged env rendered or read the camera")

    monkeypatch.setattr(mujoco.Renderer, "__init__", refuse)
    monkeypatch.setattr(PerceptionPipeline, "observe", refuse)
    monkeypatch.setattr(PerceptionPipeline, "render_depth", refuse)
    env = _env()
    try:
        _, info = _run(env)
    finally:
        env.close()
    assert info["outcome"] == "success"
    assert np.isnan(info["visible_fraction"])  # no camera, no view of the object
    assert info["grasp_trigger_time"] > 0.0  # the trigger is still timed


def test_values_match_the_simulation() -> None:
    env = _env()
    base = env.unwrapped
    try:
        obs, _ = env.reset(seed=SEED, options={"scale": 1.0})
        state = obs[PRIVILEGED_KEY].astype(float)
        model, data, scene = base.model, base.data, base.scene
        hand = model.body(scene.hand_bodies[0]).id
        hand_rot = data.xmat[hand].reshape(3, 3)
        object_rot = data.xmat[scene.object_body].reshape(3, 3)
        rotation = hand_rot.T @ object_rot
        np.testing.assert_allclose(state[3:6], rotation[:, 0], atol=1e-5)
        np.testing.assert_allclose(state[6:9], rotation[:, 1], atol=1e-5)
        # The can's collision box is its size: the catalog's mesh extents (m), within 2 mm.
        extents = base.catalog.get(OBJECT).load_mesh().extents
        np.testing.assert_allclose(np.sort(2 * state[9:12]), np.sort(extents), atol=2e-3)
        # The box centre, back in the world, lies inside the can's bounds around its body.
        centre = data.xpos[hand] + hand_rot @ state[0:3]
        offset = object_rot.T @ (centre - data.xpos[scene.object_body])
        assert np.all(np.abs(offset) <= state[9:12] + 1e-6)
        # At rest: no speed, no contact; open motors at the bottom of their ranges (the index's
        # range is symmetric: open is its middle); nothing to track.
        np.testing.assert_allclose(state[12:18], 0.0, atol=1e-3)
        np.testing.assert_array_equal(state[18:22], 0.0)
        np.testing.assert_allclose(state[22:25], [-1.0, -1.0, 0.0], atol=1e-6)
        np.testing.assert_allclose(state[25:28], 0.0, atol=1e-3)
        assert state[28] == 0.0  # approach v2: the power grasp
    finally:
        env.close()


def test_a_grasp_shows_in_contacts_targets_and_tracking() -> None:
    env = _env()
    try:
        observations, info = _run(env)
    finally:
        env.close()
    assert info["outcome"] == "success"
    last = observations[-1][PRIVILEGED_KEY]
    assert last[18] == 1.0 and max(last[19], last[20]) == 1.0  # the thumb and another digit
    assert last[22] == pytest.approx(1.0)  # the thumb's target: closed
    # The object stops the closed thumb short of its target.
    assert last[25] > 0.05


def test_same_seed_same_observations() -> None:
    first, second = _env(), _env()
    try:
        a, _ = _run(first)
        b, _ = _run(second)
    finally:
        first.close()
        second.close()
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x[PRIVILEGED_KEY], y[PRIVILEGED_KEY], rtol=0, atol=1e-6)


def test_bad_observation_settings_are_refused() -> None:
    with pytest.raises(
        UnknownNameError,
        match=re.escape("no observation 'lidar'; observations are: camera, privileged"),
    ):
        pg.make_env("mia_grasp", objects=[OBJECT], observation="lidar")
    with pytest.raises(ConfigError, match=re.escape("observation='privileged' renders nothing")):
        _env(obs_images=True)


def test_the_users_precision_grip_is_flagged() -> None:
    # A thin short cylinder (19 x 67 mm) gets the precision grip with approach v2_grip.
    env = pg.make_env(
        "mia_grasp", objects=["cylinder_10"], observation="privileged", approach="v2_grip"
    )
    try:
        obs, _ = env.reset(seed=SEED)
        assert env.unwrapped.grip.name == "precision"
        assert obs[PRIVILEGED_KEY][28] == 1.0
    finally:
        env.close()
