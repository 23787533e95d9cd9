"""The handover task: a giver's hand brings the object, the prosthesis takes it.

Scripted episodes for each outcome (taken, dropped, missed, giver touched), the giver's path and
release, the static mode's wait, determinism, and bad inputs with their exact errors.
"""

from __future__ import annotations

import dataclasses
import re

import mujoco
import numpy as np
import pytest

import prosthesis_grasp
from prosthesis_grasp.envs.contacts import ContactReader, Contacts
from prosthesis_grasp.envs.handover import HandoverConfig, handover_config
from prosthesis_grasp.envs.rewards import Outcome
from prosthesis_grasp.envs.scene import GEOM_CODES, GIVER_PALM_HALF, build_scene
from prosthesis_grasp.errors import ProsthesisGraspError
from prosthesis_grasp.hands import get_hand
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.perception import camera_preset
from prosthesis_grasp.policies.baselines import make_baseline
from prosthesis_grasp.transforms import Pose

#: A can the scripted baseline takes from the giver in every seed tried (3 of 3, both modes of
#: the test's use), so the outcome tests do not hang on a borderline grasp.
OBJECT = "can_01"


def _env(handover: HandoverConfig | str = "static", **kwargs):
    return prosthesis_grasp.make_env(
        "mia_grasp", task="handover", handover=handover, objects=[OBJECT], **kwargs
    )


def _run(env, policy, seed: int, act=None):
    """One episode of ``policy`` (``act(obs, action) -> action`` may override it); returns the
    last info and the object's lowest height after the release."""
    base = env.unwrapped
    obs, info = env.reset(seed=seed)
    done = False
    while not done:
        action, _ = policy.predict(obs)
        if act is not None:
            action = act(obs, action)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    return info, base


def test_close_at_goal_takes_the_object_from_the_giver() -> None:
    env = _env()
    policy = make_baseline("close_at_goal", env)
    info, base = _run(env, policy, seed=0)
    assert info["outcome"] == Outcome.SUCCESS.value
    handover = info["handover"]
    assert handover["mode"] == "static" and handover["released"] is True
    # The giver lets go after the hand reached the object, and the object was lifted off the
    # exchange pose by the success height.
    assert handover["release_time"] > base.goal_time
    scene = base.scene
    lift = base.data.xpos[scene.object_body][2] - handover["exchange_height"]
    assert lift >= base.success_config.lift_height - 1e-6
    # The release ended: the weld is off and the giver no longer carries the object's weight.
    assert not base.data.eq_active[scene.giver_weld]
    assert base.model.body_gravcomp[scene.object_body] == 0.0
    env.close()


def test_opening_after_the_release_drops_the_object() -> None:
    env = _env()
    policy = make_baseline("close_at_goal", env)
    base = env.unwrapped
    open_q = base.motors.preset_positions("open")
    cfg = base.giver.config

    def open_after_release(obs, action):
        giver = base.giver
        if giver.released and base.episode_time > giver.release_time + cfg.release_duration:
            return policy._towards(obs, open_q)
        return action

    info, _ = _run(env, policy, seed=0, act=open_after_release)
    assert info["outcome"] == Outcome.DROP.value
    assert info["handover"]["released"] is True
    assert info["reward_terms"]["failure"] < 0.0
    env.close()


def test_a_late_giver_is_missed() -> None:
    # The giver arrives 1.5 s after the user's goal: the hand closes on empty air.
    env = _env(HandoverConfig(mode="dynamic", arrival_offset=(1.5, 1.5)))
    policy = make_baseline("close_at_goal", env)
    info, base = _run(env, policy, seed=0)
    assert info["outcome"] == Outcome.MISS.value
    assert info["handover"]["released"] is False
    assert info["handover"]["arrival"] == pytest.approx(base.goal_time + 1.5, abs=1e-9)
    env.close()


def test_touching_the_givers_hand_ends_the_episode() -> None:
    env = _env()
    base = env.unwrapped
    env.reset(seed=0)
    # The giver brings its palm into the waiting hand: the first hand-giver contact ends it.
    plan = base.giver.plan
    into_hand = Pose(base._traj_pos[0] - np.array([0.0, 0.0, 0.03]), plan.exchange.quat)
    base.giver.plan = dataclasses.replace(plan, exchange=into_hand)
    done, info = False, {}
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(3, dtype=np.float32))
        done = terminated or truncated
    assert info["outcome"] == Outcome.GIVER_CONTACT.value
    assert info["reward_terms"]["failure"] == -base.reward_config.failure
    assert base.episode_time < base.goal_time  # ended at the contact, not at the end
    env.close()


def test_contact_reader_sees_the_hand_on_the_givers_palm() -> None:
    hand = get_hand("mia_right")
    scene = build_scene(
        hand,
        Catalog.load().get(OBJECT),
        camera_preset("picoflexx"),
        giver=HandoverConfig().hold,
    )
    model = scene.model
    data = mujoco.MjData(model)
    assert len(scene.giver_geoms) == 1
    assert scene.geom_code[scene.giver_geoms[0]] == GEOM_CODES["giver"]
    # The palm under the hand's root: a hand geom overlaps it.
    mujoco.mj_forward(model, data)
    root = data.qpos[scene.hand_root_qpos : scene.hand_root_qpos + 3].copy()
    data.mocap_pos[scene.giver_mocap] = root
    data.qpos[scene.object_qpos : scene.object_qpos + 3] = root + np.array([0.5, 0.0, 0.0])
    mujoco.mj_forward(model, data)
    reader = ContactReader()
    reader.reset(scene)
    contacts = reader.read(data)
    assert contacts.giver is True
    assert contacts.groups == set() and not contacts.palm  # the object is away
    # Away from the hand, no giver contact.
    data.mocap_pos[scene.giver_mocap] = root + np.array([0.0, 0.0, -1.0])
    mujoco.mj_forward(model, data)
    assert reader.read(data).giver is False


def test_judge_gives_giver_contact_and_no_push_while_held() -> None:
    env = _env()
    base = env.unwrapped
    env.reset(seed=1)
    judge = base.judge
    # The giver carries the object far from where it is judged from: no push while held.
    contacts = Contacts(set(), False, False, 0.0)
    _, terms, outcome = judge.update(contacts, np.zeros(3), 0.05)
    assert outcome is None and not judge.pushed
    _, terms, outcome = judge.update(contacts._replace(giver=True), np.zeros(3), 0.1)
    assert outcome is Outcome.GIVER_CONTACT
    assert terms["failure"] == -base.reward_config.failure
    env.close()


def test_giver_carries_the_object_along_its_path_and_waits() -> None:
    env = _env()
    base = env.unwrapped
    env.reset(seed=2)
    plan = base.giver.plan
    scene, data = base.scene, base.data
    start_hand = data.qpos[scene.hand_root_qpos : scene.hand_root_qpos + 3].copy()
    errors, hand_moves = [], []
    while base.episode_time < plan.arrival + 0.2 - 1e-9:
        env.step(np.zeros(3, dtype=np.float32))
        object_pos = data.xpos[scene.object_body]
        errors.append(float(np.linalg.norm(object_pos - base.giver.position(base.episode_time))))
        hand = data.qpos[scene.hand_root_qpos : scene.hand_root_qpos + 3]
        hand_moves.append(float(np.linalg.norm(hand - start_hand)))
    # The hold's lead keeps the object on the giver's path (the lag uncompensated would be
    # (B v + m a) / K, about 28 mm at the transport's peak speed).
    assert max(errors) < 0.003
    assert np.linalg.norm(data.xpos[scene.object_body] - plan.exchange.pos) < 0.003
    # Static mode: the user waits at the start pose until the giver has stopped.
    assert plan.user_delay == pytest.approx(base.giver.config.transport_duration)
    n_wait = round(plan.user_delay / base.control_dt)
    assert max(hand_moves[: n_wait - 1]) < 1e-3
    assert hand_moves[-1] > 1e-3
    env.close()


def test_dynamic_mode_draws_the_exchange_about_the_prediction() -> None:
    cfg = HandoverConfig(mode="dynamic", location_sigma=0.02, arrival_offset=(-0.2, 0.1))
    env = _env(cfg)
    base = env.unwrapped
    errors, offsets = [], []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        plan = base.giver.plan
        errors.append(info["handover"]["exchange_error"])
        offsets.append(plan.arrival - base.goal_time)
        assert plan.user_delay == 0.0
        assert np.allclose(plan.predicted.quat, plan.exchange.quat)
    assert all(-0.2 - 1e-9 <= o <= 0.1 + 1e-9 for o in offsets)
    assert min(errors) > 0.0 and max(errors) < 0.2
    env.close()


def test_same_seed_same_handover() -> None:
    env = _env("dynamic")
    policy = make_baseline("close_at_goal", env)
    first, _ = _run(env, policy, seed=3)
    second, _ = _run(env, policy, seed=3)
    assert first["outcome"] == second["outcome"]
    for key, value in first["handover"].items():
        other = second["handover"][key]
        if isinstance(value, float):
            assert value == pytest.approx(other, abs=1e-9, nan_ok=True)
        else:
            assert value == other
    env.close()


def test_the_lightest_object_is_held_stably() -> None:
    # The hold's figures are capped by the object's mass and smallest inertia: the catalog's
    # lightest, thinnest cylinder is carried over the transport without a MuJoCo warning.
    env = prosthesis_grasp.make_env(
        "mia_grasp", task="handover", handover="static", objects=["cylinder_08"]
    )
    base = env.unwrapped
    env.reset(seed=0, options={"scale": 0.9})
    while base.episode_time < base.giver.plan.arrival:
        _, _, terminated, _, info = env.step(np.zeros(3, dtype=np.float32))
        assert not terminated, info
    assert int(base.data.warning.number.sum()) == 0
    env.close()


def test_grasp_task_scene_has_no_giver() -> None:
    env = prosthesis_grasp.make_env("mia_grasp", objects=[OBJECT])
    _, info = env.reset(seed=0)
    assert "handover" not in info and env.unwrapped.giver is None
    assert env.unwrapped.scene.giver_mocap == -1
    env.close()


def test_palm_is_an_adult_hand() -> None:
    # 90 x 100 mm, 30 mm thick (the scene's cited anthropometry).
    assert tuple(2 * h for h in GIVER_PALM_HALF) == pytest.approx((0.09, 0.10, 0.03))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"task": "handoff"},
            "no task 'handoff'; tasks are: grasp, handover",
        ),
        (
            {"handover": "dynamic"},
            "handover='dynamic' configures the handover task; give task='handover' with it "
            "(task is 'grasp')",
        ),
        (
            {"task": "handover", "handover": 3},
            "handover must be a mode (static, dynamic), a HandoverConfig or None; got 3",
        ),
    ],
)
def test_bad_env_arguments(kwargs, message) -> None:
    # An unknown name raises UnknownNameError, a misused argument ConfigError.
    with pytest.raises(ProsthesisGraspError, match=re.escape(message)):
        prosthesis_grasp.make_env("mia_grasp", **kwargs)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mode": "flying"}, "no handover mode 'flying'; handover modes are: dynamic, static"),
        (
            {"height": (0.05, 0.2)},
            "handover height must be (low, high) with 0.10 <= low <= high <= 0.6 m",
        ),
        (
            {"transport_rise": 0.2},
            "handover transport_rise 0.2 m must leave the giver's palm above the table",
        ),
        (
            {"arrival_offset": (0.5, -0.5)},
            "handover arrival_offset must be (low, high) with -2 <= low <= high <= 2 s; "
            "got (0.5, -0.5)",
        ),
        ({"release_hold": 0.0}, "handover release hold"),
    ],
)
def test_bad_handover_config(kwargs, message) -> None:
    with pytest.raises(ProsthesisGraspError, match=re.escape(message)):
        HandoverConfig(**kwargs)


def test_handover_config_names() -> None:
    assert handover_config(None) == HandoverConfig()
    assert handover_config("dynamic").mode == "dynamic"
    cfg = HandoverConfig(release_hold=0.2)
    assert handover_config(cfg) is cfg


def test_handover_plans_on_the_same_support_as_the_table(monkeypatch) -> None:
    # The palm is the support plane 0.5 mm under the base, as the table is: the approach sees
    # the same table height, the key of its grasp-synthesis cache, in both tasks.
    heights: dict[str, float] = {}
    for task in ("grasp", "handover"):
        env = prosthesis_grasp.make_env("mia_grasp", task=task, objects=[OBJECT])
        approach = env.unwrapped.approach
        sample = approach.sample

        def spy(ctx, rng, task=task, sample=sample):
            heights[task] = ctx.table_height
            return sample(ctx, rng)

        monkeypatch.setattr(approach, "sample", spy)
        env.reset(seed=0)
        env.close()
    assert heights["grasp"] == heights["handover"] == pytest.approx(-0.0005, abs=1e-12)


def test_record_writes_handover_episodes(tmp_path) -> None:
    pytest.importorskip("minari")
    from prosthesis_grasp.datasets import load_demonstrations, record_demonstrations

    out = tmp_path / "demos"
    result = record_demonstrations(
        out, "close_at_goal", 1, objects=[OBJECT], task="handover", handover="dynamic"
    )
    demos = load_demonstrations(out)
    assert demos.info["env_kwargs"]["task"] == "handover"
    assert demos.info["env_kwargs"]["handover"] == "dynamic"
    # The recorded episode is the one eval runs on the same plan: the same outcome as the env
    # gives directly for that reset seed.
    (record,) = result.records
    env = _env("dynamic", n_points=256, n_imagined=64)
    policy = make_baseline("close_at_goal", env)
    obs, info = env.reset(seed=record.reset_seed, options={"object": OBJECT})
    done = False
    while not done:
        action, _ = policy.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    assert info["outcome"] == record.outcome == demos.episodes[0].metadata["outcome"]
    env.close()
