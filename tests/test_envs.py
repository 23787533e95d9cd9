"""Tests of the grasp environment: API checks, determinism, pickling, rendering, physics,
outcomes, the EMG trigger's gating and bad inputs."""

from __future__ import annotations

import pickle
import re
import warnings
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import prosthesis_grasp
from prosthesis_grasp.emg import TriggerState
from prosthesis_grasp.envs import OUTCOMES, MiaGraspEnv, make_env
from prosthesis_grasp.envs import mia_grasp as mia_grasp_module
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.policies.baselines import make_baseline

CANS = ["can_00", "can_01", "can_02", "can_03"]


@pytest.fixture(scope="module")
def env() -> gym.Env:
    environment = make_env("mia_grasp", objects=CANS)
    yield environment
    environment.close()


def run_episode(env: gym.Env, agent, seed: int) -> tuple[list[dict], list[float], dict]:
    obs, _ = env.reset(seed=seed)
    observations, rewards = [obs], []
    done = False
    info: dict = {}
    while not done:
        action, _ = agent.predict(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        rewards.append(reward)
        done = terminated or truncated
    return observations, rewards, info


def test_registered_once_and_make_env_is_an_alias() -> None:
    assert "prosthesis_grasp/MiaGrasp-v3" in gym.registry
    assert "prosthesis_grasp/MiaGrasp-v2" in gym.registry  # approach v2
    assert "prosthesis_grasp/MiaGrasp-v1" in gym.registry  # reward v1, the shipped policy's
    assert "prosthesis_grasp/MiaGrasp-v0" not in gym.registry  # v1 replaced it
    a = prosthesis_grasp.make_env("mia_grasp", objects=["can_00"])
    b = gym.make("prosthesis_grasp/MiaGrasp-v3", objects=["can_00"])
    assert a.spec is not None and a.spec.id == "prosthesis_grasp/MiaGrasp-v3"
    assert isinstance(a.unwrapped, MiaGraspEnv) and isinstance(b.unwrapped, MiaGraspEnv)
    assert a.spec is not None and a.spec.max_episode_steps == 400
    with pytest.raises(UnknownNameError, match="no environment 'mia_push'"):
        make_env("mia_push")


def test_gymnasium_and_sb3_env_checkers_pass() -> None:
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    environment = MiaGraspEnv(objects=["can_00"])
    check_env(environment, skip_render_check=True)
    sb3_check_env(environment, warn=True)


def test_same_seed_same_episode_bit_for_bit(env: gym.Env) -> None:
    agent = make_baseline("random", env)
    first = run_episode(env, agent, seed=3)
    agent = make_baseline("random", env)
    second = run_episode(env, agent, seed=3)
    assert len(first[0]) == len(second[0])
    for o1, o2 in zip(first[0], second[0], strict=True):
        for key in o1:
            assert np.array_equal(o1[key], o2[key]), key
    assert first[1] == second[1]
    assert first[2]["outcome"] == second[2]["outcome"]
    # A different seed gives a different episode.
    other = run_episode(env, make_baseline("random", env), seed=4)
    assert not np.array_equal(first[0][0]["points"], other[0][0]["points"])


def test_pickle_round_trip_keeps_arguments_and_behaviour() -> None:
    environment = MiaGraspEnv(objects=["can_01"], control_hz=25.0, n_points=128, n_imagined=32)
    clone = pickle.loads(pickle.dumps(environment))
    assert clone.control_dt == pytest.approx(0.04)
    o1, _ = environment.reset(seed=5)
    o2, _ = clone.reset(seed=5)
    assert o1["points"].shape == (160, 5)
    for key in o1:
        assert np.array_equal(o1[key], o2[key])


@pytest.mark.parametrize("mode", ["rgb_array", "depth_array"])
def test_render_modes_headless(mode: str) -> None:
    environment = MiaGraspEnv(objects=["can_00"], render_mode=mode)
    environment.reset(seed=0)
    image = environment.render()
    if mode == "rgb_array":
        assert image.shape == (480, 640, 3) and image.dtype == np.uint8
        assert image.std() > 5.0  # a scene, not a blank frame
    else:
        assert image.shape == (48, 64)
        assert np.isfinite(image).all() and image.max() > 0.0
    environment.close()


def test_render_fps_follows_the_control_rate() -> None:
    environment = make_env("mia_grasp", objects=["can_00"], control_hz=25.0)
    assert environment.metadata["render_fps"] == pytest.approx(25.0)
    assert environment.unwrapped.metadata["render_fps"] == pytest.approx(25.0)
    assert MiaGraspEnv.metadata["render_fps"] == pytest.approx(20.0)  # the default rate
    environment.close()


class _FakeViewer:
    """Stands in for MuJoCo's passive viewer, which needs a display."""

    def __init__(self, model: Any, data: Any) -> None:
        self.model, self.syncs, self.closed = model, 0, False

    def sync(self) -> None:
        self.syncs += 1

    def close(self) -> None:
        self.closed = True


def test_human_mode_renders_in_reset_and_step(monkeypatch: pytest.MonkeyPatch) -> None:
    viewers: list[_FakeViewer] = []

    def open_viewer(model: Any, data: Any) -> _FakeViewer:
        viewers.append(_FakeViewer(model, data))
        return viewers[-1]

    monkeypatch.setattr(mia_grasp_module, "_open_viewer", open_viewer)
    environment = MiaGraspEnv(objects=["can_00", "can_01"], render_mode="human")
    environment.reset(seed=0, options={"object": "can_00", "scale": 1.0})
    assert len(viewers) == 1 and viewers[0].syncs == 1
    assert viewers[0].model is environment.model
    for _ in range(3):
        environment.step(np.zeros(3, dtype=np.float32))
    assert viewers[0].syncs == 4
    assert environment.render() is None and viewers[0].syncs == 5
    # Another object's scene is another model: the viewer is reopened on it.
    environment.reset(seed=1, options={"object": "can_01", "scale": 1.0})
    assert viewers[0].closed and len(viewers) == 2 and viewers[1].syncs == 1
    environment.close()
    assert viewers[1].closed


def test_human_mode_without_a_display_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    environment = MiaGraspEnv(objects=["can_00"], render_mode="human")
    with pytest.raises(
        ConfigError,
        match=re.escape("render_mode 'human' needs a display for MuJoCo's viewer and none can be")
        + r" opened \(.+\); on a headless machine use render_mode 'rgb_array' or 'depth_array'",
    ):
        environment.reset(seed=0)
    with pytest.raises(ConfigError, match=re.escape("step() after a reset() that raised")):
        environment.step(np.zeros(3, dtype=np.float32))
    environment.close()


def test_record_episode_writes_gif_frames_at_the_frame_rate(tmp_path: Path) -> None:
    from PIL import Image

    from prosthesis_grasp.envs.wrappers import RecordEpisode

    recorder = RecordEpisode(MiaGraspEnv(objects=["can_00"]))
    recorder.reset(seed=0)
    recorder.step(np.zeros(3, dtype=np.float32))
    path = recorder.save(tmp_path / "episode.gif", fps=20.0)
    recorder.close()
    with Image.open(path) as gif:
        assert gif.n_frames == 2
        durations = []
        for frame in range(gif.n_frames):
            gif.seek(frame)
            durations.append(gif.info["duration"])
    assert durations == pytest.approx([50.0, 50.0])  # ms per frame at 20 fps


def test_human_render_mode_is_accepted_and_bad_mode_rejected() -> None:
    assert "human" in MiaGraspEnv.metadata["render_modes"]
    with pytest.raises(
        UnknownNameError,
        match="no render mode 'video'; render modes are: depth_array, human, rgb_array",
    ):
        MiaGraspEnv(render_mode="video")


def test_optional_images_in_the_observation() -> None:
    environment = MiaGraspEnv(objects=["can_00"], obs_images=True)
    obs, _ = environment.reset(seed=1)
    assert environment.observation_space.contains(obs)
    assert obs["depth"].shape == (48, 64) and obs["rgb"].shape == (480, 640, 3)
    environment.close()


def test_bad_actions_raise_clear_errors(env: gym.Env) -> None:
    env.reset(seed=0)
    with pytest.raises(ConfigError, match=r"action must be finite; got \[0.0, nan, 0.0\]"):
        env.step(np.array([0.0, np.nan, 0.0], dtype=np.float32))
    with pytest.raises(ConfigError, match=r"action must be finite; got \[inf, 0.0, 0.0\]"):
        env.step([np.inf, 0.0, 0.0])
    with pytest.raises(ConfigError, match=r"action must have shape \(3,\); got shape \(2,\)"):
        env.step(np.zeros(2, dtype=np.float32))


def test_out_of_range_actions_are_clipped_with_one_warning() -> None:
    clipped = MiaGraspEnv(objects=["can_00"])
    nominal = MiaGraspEnv(objects=["can_00"])
    clipped.reset(seed=0)
    nominal.reset(seed=0)
    with pytest.warns(
        UserWarning,
        match=re.escape(
            "action [0.0, 2.0, -3.0] lies outside the action space [-1, 1]; clipped to "
            "[0.0, 1.0, -1.0] (warned once per environment; clip to env.action_space.low / "
            "high to silence this)"
        ),
    ):
        obs, *_ = clipped.step(np.array([0.0, 2.0, -3.0], dtype=np.float32))
    reference, *_ = nominal.step(np.array([0.0, 1.0, -1.0], dtype=np.float32))
    np.testing.assert_array_equal(clipped.motors.positions, nominal.motors.positions)
    np.testing.assert_array_equal(obs["proprio"], reference["proprio"])
    # Once per env: the next clipped actions (array or list) pass without a warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clipped.step(np.array([5.0, 0.0, 0.0], dtype=np.float32))
        clipped.step([0.0, -1.5, 0.0])
    clipped.close()
    nominal.close()


def test_bad_arguments_raise_clear_errors() -> None:
    with pytest.raises(UnknownNameError, match="no camera preset 'kinect'"):
        MiaGraspEnv(camera="kinect")
    with pytest.raises(
        UnknownNameError, match="no autonomy mode 'manual'; autonomy modes are: autonomous, confirm"
    ):
        MiaGraspEnv(autonomy="manual")
    with pytest.raises(ConfigError, match=r"control rate must lie in \[5, 100\] Hz; got 1.0 Hz"):
        MiaGraspEnv(control_hz=1.0)
    with pytest.raises(UnknownNameError, match="no object 'teapot'"):
        MiaGraspEnv(objects=["teapot"])


def test_objects_takes_one_name_as_a_one_object_list() -> None:
    environment = make_env("mia_grasp", objects="bottle_00")
    assert environment.unwrapped.object_names == ("bottle_00",)
    _, info = environment.reset(seed=0)
    assert info["object"] == "bottle_00"
    environment.close()
    with pytest.raises(
        UnknownNameError,
        match=re.escape("no object 'bottle_0'; objects are: ball_00, ball_01, ball_02, ball_03, "),
    ):
        MiaGraspEnv(objects="bottle_0")
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "objects must name at least one catalog object; got an empty list (give "
            "objects=None to use the split)"
        ),
    ):
        MiaGraspEnv(objects=[])


def test_reset_options_are_checked(env: gym.Env) -> None:
    _, info = env.reset(seed=0, options={"object": "can_02", "scale": 1.1})
    assert info["object"] == "can_02" and info["scale"] == pytest.approx(1.1)
    with pytest.raises(
        UnknownNameError,
        match=re.escape("no reset option 'objekt'; reset options are: object, scale"),
    ):
        env.reset(seed=0, options={"objekt": "can_02"})
    with pytest.raises(UnknownNameError, match=re.escape("no object 'teapot'; objects are: ")):
        env.reset(seed=0, options={"object": "teapot"})
    with pytest.raises(
        ConfigError, match=re.escape("reset option scale must lie in [0.5, 2]; got 3.0")
    ):
        env.reset(seed=0, options={"scale": 3.0})
    with pytest.raises(
        ConfigError, match=re.escape("reset option scale must be a number; got 'big'")
    ):
        env.reset(seed=0, options={"scale": "big"})
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "reset options must be a dict with keys among object, scale; got ['object']"
        ),
    ):
        env.reset(seed=0, options=["object"])
    env.reset(seed=0)  # the fixture's next user gets a fresh episode


def test_step_after_a_reset_that_raised_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    environment = MiaGraspEnv(objects=CANS)
    environment.reset(seed=0)
    environment.step(np.zeros(3, dtype=np.float32))
    message = (
        "step() after a reset() that raised: the episode it began is incomplete; call reset() first"
    )
    with pytest.raises(UnknownNameError, match="no reset option 'objekt'"):
        environment.reset(seed=1, options={"objekt": "can_00"})
    with pytest.raises(ConfigError, match=re.escape(message)):
        environment.step(np.zeros(3, dtype=np.float32))

    # A failure part-way through reset (after the object's pose changed) is refused the same way.
    def fail(*args: Any, **kwargs: Any) -> None:
        raise RuntimeError("no trajectory")

    monkeypatch.setattr(environment.approach, "sample", fail)
    with pytest.raises(RuntimeError, match="no trajectory"):
        environment.reset(seed=2)
    with pytest.raises(ConfigError, match=re.escape(message)):
        environment.step(np.zeros(3, dtype=np.float32))
    monkeypatch.undo()
    environment.reset(seed=2)
    environment.step(np.zeros(3, dtype=np.float32))  # a complete reset starts a new episode
    environment.close()


def test_reset_reports_randomised_episode_and_step_before_reset_fails() -> None:
    environment = MiaGraspEnv(objects=CANS)
    with pytest.raises(ConfigError, match=r"step\(\) before reset\(\)"):
        environment.step(np.zeros(3, dtype=np.float32))
    masses = set()
    for seed in range(4):
        _, info = environment.reset(seed=seed)
        assert info["object"] in CANS and info["scale"] in (0.9, 1.0, 1.1)
        masses.add(float(environment.model.body_mass[environment.scene.object_body]))
    assert len(masses) == 4  # mass randomised per episode


@pytest.mark.slow
def test_rule_based_baseline_grasps_cans(env: gym.Env) -> None:
    """The physics allows a grasp: the rule-based baseline lifts and holds at least 80 % of 20
    seeded episodes with the catalog's cans (measured: 20 of 20)."""
    agent = make_baseline("rule_based", env)
    outcomes = [run_episode(env, agent, seed)[2]["outcome"] for seed in range(20)]
    assert all(o in OUTCOMES for o in outcomes)
    assert outcomes.count("success") >= 16, outcomes


@pytest.mark.slow
def test_rule_based_baseline_grasps_low_objects() -> None:
    """Bowls and irregular shapes under 10 cm, grasped with seed004's tilted palm (a top grasp
    puts the open thumb into the table in 29 of 40 episodes): measured 13 of 20 seeded
    episodes, 4 table collisions, 3 timeouts with the table's friction of 0.4 (15 of 20 with
    the objects' own 0.64-0.96 against the table)."""
    low = ["bowl_00", "bowl_02", "bowl_03", "irregular_00", "irregular_01", "irregular_03"]
    environment = make_env("mia_grasp", objects=low, approach="seed004")
    agent = make_baseline("rule_based", environment)
    outcomes = [run_episode(environment, agent, seed)[2]["outcome"] for seed in range(20)]
    environment.close()
    assert outcomes.count("success") >= 11, outcomes
    assert outcomes.count("table_collision") <= 6, outcomes


def _first_closing_actions(env: gym.Env, agent, seed: int, n: int) -> list[np.ndarray]:
    """The agent's first ``n`` actions from the step the approach reaches its goal."""
    obs, _ = env.reset(seed=seed)
    actions: list[np.ndarray] = []
    while len(actions) < n:
        action, _ = agent.predict(obs)
        if float(obs["task"][1]) <= 0.0:
            actions.append(action)
        obs, _, terminated, truncated, _ = env.step(action)
        assert not (terminated or truncated), "the episode ended before the grasp closed"
    return actions


def test_scripted_closing_leads_with_the_thumb(env: gym.Env) -> None:
    """At the goal the thumb closes alone, at full speed, for one control period (0.05 s at
    20 Hz); then every motor moves, synchronised. A second episode leads again."""
    from prosthesis_grasp.policies.baselines import THUMB_LEAD, CloseAtGoalBaseline

    agent = CloseAtGoalBaseline(env)
    assert THUMB_LEAD == 0.05 and agent.lead_steps == 1
    for seed in (0, 1):
        lead, after = _first_closing_actions(env, agent, seed, 2)
        np.testing.assert_array_equal(lead, [1.0, 0.0, 0.0])
        assert np.all(after != 0.0) and np.max(np.abs(after)) == pytest.approx(1.0)
    lead, _ = _first_closing_actions(env, CloseAtGoalBaseline(env, thumb_lead=0.0), 0, 2)
    assert np.all(lead != 0.0)  # no lead: synchronised from the first step


@pytest.mark.slow
def test_thumb_lead_keeps_the_ball_in_the_palm() -> None:
    """Closed synchronised, the index reaches the unseen 10 cm ball before the thumb and rolls
    it away; with the thumb's lead close-at-goal grasps it. Measured on seeds 0-9: 10 of 10
    with the lead, 7 of 10 without (2 timeouts, 1 push)."""
    from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline

    environment = make_env("mia_grasp", objects=["ball_02"], approach="seed004")
    successes = {}
    for lead in (0.05, 0.0):
        agent = CloseAtGoalBaseline(environment, thumb_lead=lead)
        outcomes = [run_episode(environment, agent, seed)[2]["outcome"] for seed in range(10)]
        successes[lead] = outcomes.count("success")
    environment.close()
    assert successes[0.05] >= 9 and successes[0.05] > successes[0.0], successes


def test_thumb_lead_out_of_range_is_rejected(env: gym.Env) -> None:
    from prosthesis_grasp.policies.baselines import CloseAtGoalBaseline, RuleBasedBaseline

    with pytest.raises(ConfigError, match=r"thumb_lead must lie in \[0, 1\] s; got -0.1 s"):
        CloseAtGoalBaseline(env, thumb_lead=-0.1)
    with pytest.raises(ConfigError, match=r"thumb_lead must lie in \[0, 1\] s; got nan s"):
        RuleBasedBaseline(env, thumb_lead=float("nan"))


def test_outcome_and_time_to_grasp_reported_at_episode_end(env: gym.Env) -> None:
    _, rewards, info = run_episode(env, make_baseline("close_at_goal", env), seed=0)
    assert info["outcome"] in OUTCOMES
    assert set(info["reward_terms"]) == {
        "reach",
        "contact",
        "lift",
        "control",
        "disturbance",
        "success",
        "failure",
    }
    if info["outcome"] == "success":
        assert info["is_success"] and np.isfinite(info["time_to_grasp"])
        assert rewards[-1] >= 10.0  # the success bonus


def _pooled_direct_fraction(env: gym.Env, agent, seed: int) -> tuple[float, dict]:
    """The episode's last info, and the visible fraction recomputed from each step's own
    counts: the latest VIEW_FRAMES steps with a projection, up to the grasp's trigger."""
    from prosthesis_grasp.envs.visibility import VIEW_FRAMES

    base = env.unwrapped
    obs, _ = env.reset(seed=seed)
    probe, pipeline = base._view.probe, base.pipeline
    steps = []
    done = False
    while not done:
        action, _ = agent.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
        counts = probe.counts(base.data, pipeline.camera_pose(base.data))
        steps.append((base.episode_time, counts))
    trigger = info["grasp_trigger_time"]
    end = trigger if np.isfinite(trigger) else info["episode_time"]
    kept = [c for t, c in steps if t <= end + 1e-9 and c.projected > 0][-VIEW_FRAMES:]
    if not kept:
        return float("nan"), info
    return sum(c.visible for c in kept) / sum(c.projected for c in kept), info


def test_visible_fraction_at_the_grasp_is_the_last_views_pooled(env: gym.Env) -> None:
    fraction, info = _pooled_direct_fraction(env, make_baseline("close_at_goal", env), seed=1)
    visible = info["visible_fraction"]
    assert np.isnan(visible) or 0.0 <= visible <= 1.0
    assert visible == pytest.approx(fraction, abs=1e-12, nan_ok=True)
    # The trigger is the closing's start, at or after the goal; the view at or before it.
    assert info["grasp_trigger_time"] >= env.unwrapped.goal_time - 1e-9
    if np.isfinite(visible):
        assert info["visibility_time"] <= info["grasp_trigger_time"] + 1e-9
    # The same seed, the same fraction (the Ray and parallel evaluations compare records).
    again = run_episode(env, make_baseline("close_at_goal", env), seed=1)[2]
    assert again["visible_fraction"] == pytest.approx(visible, abs=0.0, nan_ok=True)


def test_visible_fraction_of_an_episode_that_never_closes_is_its_last_views() -> None:
    class Open:
        def predict(self, obs, deterministic=True):
            return np.array([-1.0, -1.0, 0.0], dtype=np.float32), None

    environment = make_env("mia_grasp", objects=["can_01"])
    try:
        fraction, info = _pooled_direct_fraction(environment, Open(), seed=3)
    finally:
        environment.close()
    assert np.isnan(info["grasp_trigger_time"])
    assert np.isfinite(info["visible_fraction"])  # the can is in view as the hand comes
    assert info["visible_fraction"] == pytest.approx(fraction, abs=1e-12)


def test_open_hand_misses_and_never_grasps(env: gym.Env) -> None:
    class Open:
        def predict(self, obs, deterministic=True):
            return np.array([-1.0, -1.0, 0.0], dtype=np.float32), None

    outcomes = {run_episode(env, Open(), seed)[2]["outcome"] for seed in range(4)}
    assert "success" not in outcomes
    assert outcomes <= {"miss", "push", "timeout", "table_collision"}


@pytest.mark.slow
def test_ten_thousand_random_steps_stay_finite_without_warnings() -> None:
    # seed004's approach: with approach v2, random finger actions end some episodes unstable
    # (MuJoCo's QACC warning; 1.5 % of close-at-goal's unseen evaluation episodes, against
    # 0-0.3 % with seed004), a known issue of the v2 approach.
    environment = MiaGraspEnv(split="seen", n_points=64, n_imagined=16, approach="seed004")
    rng = np.random.default_rng(0)
    environment.reset(seed=0)
    outcomes = []
    for _ in range(10_000):
        obs, reward, terminated, truncated, info = environment.step(
            rng.uniform(-1.0, 1.0, 3).astype(np.float32)
        )
        assert np.isfinite(reward) and all(np.isfinite(v).all() for v in obs.values())
        assert sum(w.number for w in environment.data.warning) == 0
        if terminated or truncated:
            outcomes.append(info["outcome"])
            environment.reset(seed=int(rng.integers(1 << 30)))
    assert "unstable" not in outcomes and len(outcomes) > 50


def test_instability_ends_the_episode_as_unstable(env: gym.Env) -> None:
    env.reset(seed=0)
    base = env.unwrapped
    base.data.qvel[:] = np.nan  # a diverged simulation
    _, reward, terminated, _, info = env.step(np.zeros(3, dtype=np.float32))
    assert terminated and info["outcome"] == "unstable" and not info["is_success"]
    assert reward == pytest.approx(-base.reward_config.failure)


def test_sparse_reward_pays_only_success() -> None:
    environment = MiaGraspEnv(objects=CANS, sparse_reward=True)
    _, rewards, info = run_episode(environment, make_baseline("close_at_goal", environment), 0)
    assert set(rewards) <= {0.0, 1.0}
    assert (rewards[-1] == 1.0) == (info["outcome"] == "success")


# --------------------------------------------------------------------------- EMG gating
def test_confirm_mode_masks_closing_until_the_user_confirms() -> None:
    environment = MiaGraspEnv(objects=CANS, emg="simulated", autonomy="confirm")
    obs, _ = environment.reset(seed=2)
    base = environment
    close = np.array([1.0, 1.0, -1.0], dtype=np.float32)
    span = base.gate.preshape_span
    states, done, info = [], False, {}
    while not done:
        obs, _, terminated, truncated, info = environment.step(close)
        state = TriggerState(int(np.argmax(obs["task"][2:])))
        states.append(state)
        if state in (TriggerState.IDLE, TriggerState.ENGAGED):
            # Before the confirmation the motors stay within the pre-shape limit.
            assert np.all(np.abs(base.motors.positions) <= span + 1e-9)
        done = terminated or truncated
    assert states[0] == TriggerState.IDLE  # the user has not initiated yet
    assert TriggerState.CLOSING in states or TriggerState.HOLDING in states
    summary = info["emg"]
    assert summary["initiate_s"] is not None and summary["initiate_latency_s"] > 0.0
    assert summary["confirm_s"] is not None and summary["confirm_s"] > summary["initiate_s"]


def test_autonomous_mode_lets_the_policy_close_after_initiation() -> None:
    environment = MiaGraspEnv(objects=CANS, emg="simulated", autonomy="autonomous")
    environment.reset(seed=2)
    close = np.array([1.0, 1.0, -1.0], dtype=np.float32)
    engaged_closure = []
    for _ in range(30):
        obs, *_ = environment.step(close)
        if int(np.argmax(obs["task"][2:])) == int(TriggerState.ENGAGED):
            engaged_closure.append(float(np.abs(environment.motors.positions).max()))
    # Engaged in autonomous mode: the policy closes beyond the pre-shape limit.
    assert engaged_closure and max(engaged_closure) > 1.0


def test_hand_stays_still_before_initiation() -> None:
    environment = MiaGraspEnv(objects=CANS, emg="simulated", autonomy="autonomous")
    obs, _ = environment.reset(seed=2)
    obs, *_ = environment.step(np.array([1.0, 1.0, -1.0], dtype=np.float32))
    assert int(np.argmax(obs["task"][2:])) == int(TriggerState.IDLE)
    np.testing.assert_array_equal(environment.motors.positions, np.zeros(3))


def test_wrist_correction_adds_three_actions_and_turns_the_hand() -> None:
    environment = MiaGraspEnv(objects=["can_00"], wrist_correction=True)
    assert environment.action_space.shape == (6,)
    environment.reset(seed=0)
    palm = environment.model.body(environment.scene.prefix + "palm").id
    reference = MiaGraspEnv(objects=["can_00"])
    reference.reset(seed=0)
    for _ in range(10):
        environment.step(np.array([0, 0, 0, 1.0, 0, 0], dtype=np.float32))
        reference.step(np.zeros(3, dtype=np.float32))
    r1 = environment.data.xmat[palm].reshape(3, 3)
    r2 = reference.data.xmat[palm].reshape(3, 3)
    angle = np.arccos(np.clip((np.trace(r1.T @ r2) - 1) / 2, -1, 1))
    assert angle > 0.2  # 10 steps of 1 rad/s for 0.05 s: 0.3 rad before clipping at 0.3


def test_mujoco_model_has_the_wrist_camera() -> None:
    environment = MiaGraspEnv(objects=["can_00"])
    environment.reset(seed=0)
    camera = environment.model.camera(environment.scene.camera)
    assert camera.name.endswith("wrist_camera")
    assert mujoco.mj_name2id(environment.model, mujoco.mjtObj.mjOBJ_CAMERA, "scene") >= 0


def test_the_hand_joints_stop_at_their_limits_while_closing_on_an_object() -> None:
    """The joint limits are rigid end stops: closing on a mug (the object presses the thumb
    back), no hand joint leaves its range by more than 0.03 rad. With MuJoCo's default soft
    limits the same episode pressed a joint 0.24 rad past its stop."""
    env = make_env("mia_grasp", objects=["mug_00"])
    base = env.unwrapped
    try:
        agent = make_baseline("close_at_goal", env)
        obs, _ = env.reset(seed=2846006868)
        model = base.model
        hand = [
            j
            for j in range(model.njnt)
            if model.joint(j).name.startswith(base.scene.prefix) and model.jnt_limited[j]
        ]
        low, high = model.jnt_range[hand].T
        address = model.jnt_qposadr[hand]
        worst, touched = 0.0, False
        while True:
            action, _ = agent.predict(obs)
            obs, _, terminated, truncated, _ = env.step(action)
            q = base.data.qpos[address]
            worst = max(worst, float(np.max(np.maximum(low - q, q - high))))
            touched |= bool(base.contacts.read(base.data).groups)
            if terminated or truncated:
                break
    finally:
        env.close()
    assert touched  # the fingers met the object
    assert worst < 0.03
