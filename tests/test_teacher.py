"""The privileged teacher's config: a short PPO run on the privileged env completes, writes its
run directory (without an observation contract: no real hand provides the state), loads and
evaluates; a PointNet on an observation without a cloud is refused; the warm start's
demonstrators close the grip of the env they label."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import torch as th

from prosthesis_grasp.errors import ConfigError
from prosthesis_grasp.policies.loading import load_policy
from prosthesis_grasp.training.config import DEFAULT_ENV_ID, load_config
from prosthesis_grasp.training.evaluation import evaluate
from prosthesis_grasp.training.labellers import BaselineLabeller
from prosthesis_grasp.training.train import train
from prosthesis_grasp.training.vec import make_single_env, make_vec_env

#: The shipped teacher config cut to a run of seconds: one env in this process, one object, one
#: 64-step update, a small network.
TINY = {
    "n_envs": 1,
    "vec_env": "dummy",
    "n_steps": 64,
    "batch_size": 32,
    "n_epochs": 1,
    "checkpoint_freq": 64,
    "eval_episodes": 0,
    "net_arch_pi": [16],
    "net_arch_vf": [16],
}


def _config(**changes: object):
    config = load_config("teacher")
    kwargs = {**config.env_kwargs, "objects": ["can_00"], "approach": "v2"}
    return config.replace(env_kwargs=kwargs, **{**TINY, **changes})


def test_a_short_teacher_run_writes_a_run_that_loads_and_evaluates(tmp_path: Path) -> None:
    run = tmp_path / "teacher"
    train(_config(), 64, seed=0, out=run)
    for name in ("config.yaml", "args.json", "git.json", "model.zip", "train.json"):
        assert (run / name).is_file(), name
    assert not (run / "contract.json").exists()
    loaded = load_policy(run)
    space = loaded.model.observation_space
    assert set(space.spaces) == {"privileged", "proprio", "task"}
    result = evaluate(tmp_path / "eval", policy=run, episodes=2, workers=1, objects=["can_00"])
    assert len(result.records) == 2
    assert all(np.isnan(r.visible_fraction) for r in result.records)  # nothing rendered


def test_pointnet_on_the_privileged_observation_is_refused() -> None:
    with pytest.raises(
        ConfigError,
        match=re.escape("extractor 'pointnet' reads the fused cloud, which observation="),
    ):
        _config(extractor="pointnet")


def test_the_warm_start_tells_each_demonstrator_its_envs_grip() -> None:
    # The demonstrators are built on a probe env; each must close the grip its own env's user
    # selected: the precision grip on the thin short cylinder (19 x 67 mm), the power grasp on
    # the can.
    kwargs = {"objects": ["can_00"], "observation": "privileged", "approach": "v2_grip"}
    venv = make_vec_env(DEFAULT_ENV_ID, kwargs, 2, variants=[{}, {"objects": ["cylinder_10"]}])
    try:
        labeller = BaselineLabeller(venv, "close_at_goal", DEFAULT_ENV_ID, kwargs)
        agents = labeller.agents
        venv.seed(0)
        raw = venv.reset()
        # Before they are told, both read the probe's grip: neither pre-shapes to a pinch.
        assert [agent.selected_grip() is None for agent in agents] == [True, True]
        labeller.label(venv, raw, policy_drives=False)
        assert [agent.user_grip.name for agent in agents] == ["power", "precision"]
        assert agents[0].selected_grip() is None
        assert agents[1].selected_grip() is not None
    finally:
        venv.close()


def test_the_imitations_own_optimizer_fits_the_actions_and_leaves_the_critic() -> None:
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from prosthesis_grasp.training.train import build_model
    from prosthesis_grasp.training.warmstart import _demonstrations, _fit_policy, _fit_set

    config = _config()
    kwargs = config.env_kwargs
    venv = VecNormalize(DummyVecEnv([lambda: make_single_env(DEFAULT_ENV_ID, kwargs)]))
    try:
        venv.seed(0)
        labeller = BaselineLabeller(venv, "close_at_goal", DEFAULT_ENV_ID, kwargs)
        demos = _fit_set(venv, _demonstrations(venv, labeller, 200, 0.99))
        results = {}
        for lr in (1e-3, None):
            model = build_model(config, venv, seed=0, tensorboard_log=None)
            critic = {
                name: p.detach().clone()
                for name, p in model.policy.named_parameters()
                if name.startswith(("value_net.", "mlp_extractor.value_net.")) or name == "log_std"
            }
            rng = np.random.default_rng(0)
            results[lr] = _fit_policy(model, demos, 30, 64, rng, lr)
            params = dict(model.policy.named_parameters())
            unchanged = [bool(th.equal(params[name], value)) for name, value in critic.items()]
            # Its own optimizer moves only the actor; PPO's fits the values jointly.
            assert all(unchanged) if lr else not all(unchanged)
        (own_mse, own_value), (ppo_mse, ppo_value) = results[1e-3], results[None]
        assert np.isnan(own_value) and np.isfinite(ppo_value)
        assert own_mse < 0.5 * ppo_mse, results
    finally:
        venv.close()


def test_demonstrations_are_normalised_with_the_statistics_of_the_fits_time() -> None:
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from prosthesis_grasp.training.warmstart import _demonstrations, _fit_set

    kwargs = _config().env_kwargs
    venv = VecNormalize(
        DummyVecEnv([lambda: make_single_env(DEFAULT_ENV_ID, kwargs)]),
        norm_obs_keys=["privileged", "proprio", "task"],
    )
    try:
        venv.seed(0)
        labeller = BaselineLabeller(venv, "close_at_goal", DEFAULT_ENV_ID, kwargs)
        demos = _demonstrations(venv, labeller, 100, 0.99)
        early = _fit_set(venv, demos)["obs"]["privileged"]
        _demonstrations(venv, labeller, 100, 0.99)  # the statistics move on
        late = _fit_set(venv, demos)["obs"]["privileged"]
        # Kept raw: the first state is the first reset's observation, whatever the statistics.
        probe = make_single_env(DEFAULT_ENV_ID, kwargs)
        first, _ = probe.reset(seed=0)
        probe.close()
        np.testing.assert_allclose(demos["obs"]["privileged"][0], first["privileged"], atol=1e-6)
        # Normalised at the fit with the statistics of then, which the policy meets.
        rms = venv.obs_rms["privileged"]
        expected = (demos["obs"]["privileged"] - rms.mean) / np.sqrt(rms.var + venv.epsilon)
        np.testing.assert_allclose(late, np.clip(expected, -10.0, 10.0), atol=1e-4)
        assert not np.allclose(early, late, atol=1e-3)
    finally:
        venv.close()


def test_dagger_labels_on_position_actions_move_from_where_the_policy_left_the_motors() -> None:
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from prosthesis_grasp.envs.privileged import MOTOR_TARGETS
    from prosthesis_grasp.training.warmstart import _demonstrations

    kwargs = _config().env_kwargs
    venv = VecNormalize(
        DummyVecEnv([lambda: make_single_env(DEFAULT_ENV_ID, kwargs)]), norm_obs=False
    )

    class MidRange:
        """An actor holding every motor at the middle of its range, where no baseline goes."""

        def predict(self, obs: dict, deterministic: bool = True) -> tuple[np.ndarray, None]:
            return np.zeros((1, 3), np.float32), None

    try:
        venv.seed(0)
        labeller = BaselineLabeller(venv, "close_at_goal", DEFAULT_ENV_ID, kwargs)
        visited = _demonstrations(venv, labeller, 120, 0.99, actor=MidRange())
        # A label is one control period of the baseline's motion from the targets the policy
        # set (the privileged state's normalised targets), never a jump to where the
        # baseline alone would have its motors (open while it holds, far from mid-range).
        agent = labeller.agents[0]
        step = 2.0 * agent.speed * agent.dt / (agent.high - agent.low)
        gap = np.abs(visited["actions"] - visited["obs"]["privileged"][:, MOTOR_TARGETS])
        assert np.all(gap <= step + 1e-4), gap.max(axis=0)
        assert np.any(gap > 0.5 * step)  # and the baseline does move them
    finally:
        venv.close()
